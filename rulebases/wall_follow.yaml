# yaml-language-server: $schema=../fuzzynav/data/rulebase.schema.json
#
# Wall following, wall on the right: an elemental behaviour in the spirit of the ORNL "fuzzy
# behaviorist" rule bases. The platform keeps the nearest wall at its right side, about
# 0.35-0.6 m from the transducers (0.65-0.9 m from its centre), turns left at an inside
# corner and round an outside corner or a wall end to the right. It knows nothing of a
# goal: navigator.yaml switches it on when the way to the goal is blocked.
#
# Sonar index 0 faces the platform's +x (forward), counting counter-clockwise at 15 deg:
# right is around 18. Outputs follow the navigator convention: speed |V| [m/s], heading
# theta [deg] (direction of travel in the platform frame: a small sidestep away from a wall
# that is too close, which a holonomic platform makes without turning) and turn_rate
# psi-dot [deg/s]. On the board it takes 2 chips (three outputs, two output ports a chip).
name: wall-follow
description: Follow the wall on the right; turn left at inside corners, right round ends.
engine: {mode: board, resolution: 101}
board: {elements: 64, grade_bits: 4, rules_per_chip: 102, inputs_per_chip: 4, outputs_per_chip: 2, chips: 2}
inputs:
  front:
    range: [0.0, 4.0]                  # straight ahead [m]
    source: {sonar: [0], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.45, 0.8]}
      far: {trapezoid: [1.0, 1.8, 4.0, 4.0]}
  front_right:
    range: [0.0, 4.0]                  # 15-30 deg to the right [m]
    source: {sonar: [22, 23], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.3, 0.6]}
      far: {trapezoid: [0.3, 0.8, 4.0, 4.0]}
  right:
    range: [0.0, 4.0]                  # 75-105 deg to the right [m]
    source: {sonar: [17, 18, 19], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.2, 0.35]}
      ok: {trapezoid: [0.2, 0.35, 0.6, 0.9]}
      far: {trapezoid: [0.6, 0.9, 4.0, 4.0]}
outputs:
  speed:                               # |V| [m/s], within the platform's V_max
    range: [0.0, 0.5]
    default: 0.0
    terms:
      stop: {triangle: [0.0, 0.0, 0.08]}
      slow: {triangle: [0.1, 0.15, 0.2]}
      cruise: {triangle: [0.25, 0.38, 0.5]}
      fast: {trapezoid: [0.43, 0.45, 0.5, 0.5]}
  heading:                             # theta, platform frame [deg]
    range: [-60, 60]
    default: 0.0
    terms:
      straight: {triangle: [-15, 0, 15]}
      left: {triangle: [0, 30, 60]}
  turn_rate:                           # psi-dot [deg/s], counter-clockwise positive
    range: [-60, 60]
    default: 0.0
    terms:
      right: {triangle: [-35, -18, 0]}
      none: {triangle: [-8, 0, 8]}
      left: {triangle: [0, 18, 35]}
      left_fast: {trapezoid: [25, 45, 60, 60]}
rules:
  # A wall ahead (inside corner, or the wall first met head-on): stop and turn left
  # until it lies on the right.
  - if front is near then speed is stop and turn_rate is left_fast
  # Something ahead on the right: bear left.
  - if front is not near and front_right is near then turn_rate is left and speed is slow
  # Keep the wall at the right distance: too close, bear away; right, go straight on.
  - if front is not near and front_right is far and right is near then turn_rate is left and speed is cruise
  - if front is not near and front_right is far and right is ok then turn_rate is none and speed is cruise
  - if front is far and front_right is far and right is ok then speed is fast
  # The wall falls away (outside corner, wall end) or is not there yet: turn right to it.
  - if front is not near and front_right is far and right is far then turn_rate is right and speed is slow
  # Sidestep: a holonomic platform moves away from a too-close wall without turning.
  - if right is near then heading is left
  - if right is not near then heading is straight
