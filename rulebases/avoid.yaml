# yaml-language-server: $schema=../fuzzynav/data/rulebase.schema.json
#
# Obstacle avoidance on sonar sectors while heading for the goal: an elemental behaviour
# in the spirit of the ORNL "fuzzy behaviorist" rule bases. Sonar index 0 faces the
# platform's +x (forward), indices count counter-clockwise at 15 deg: left is around 6,
# back around 12, right around 18. Each sector takes the nearest of five readings.
# Outputs are the command of SPEC section 9: |V| [m/s], theta (the direction of travel,
# relative to the goal bearing) [deg] and psi-dot [deg/s]. On 1990 chips (4 input, 2 output
# ports) the rules take 3 chips: `fuzzynav analyze` prints which rules sit on which chip.
name: avoid-obstacles
description: Keep clear of obstacles while heading for the goal.
engine: {mode: board, resolution: 101}
board: {elements: 64, grade_bits: 4, rules_per_chip: 102, inputs_per_chip: 4, outputs_per_chip: 2, chips: 3}
inputs:
  front:
    range: [0.0, 4.0]                  # [m]
    source: {sonar: [22, 23, 0, 1, 2], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.4, 1.0]}
      medium: {triangle: [0.5, 1.25, 2.0]}
      far: {trapezoid: [1.5, 2.5, 4.0, 4.0]}
  left:
    range: [0.0, 4.0]                  # [m]
    source: {sonar: [4, 5, 6, 7, 8], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.4, 1.2]}
      far: {trapezoid: [0.6, 1.5, 4.0, 4.0]}
  right:
    range: [0.0, 4.0]                  # [m]
    source: {sonar: [16, 17, 18, 19, 20], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.4, 1.2]}
      far: {trapezoid: [0.6, 1.5, 4.0, 4.0]}
  back:
    range: [0.0, 4.0]                  # [m]
    source: {sonar: [10, 11, 12, 13, 14], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.3, 0.8]}
      far: {trapezoid: [0.5, 1.2, 4.0, 4.0]}
  goal_bearing:
    range: [-180, 180]                 # goal direction in the platform frame [deg]
    source: goal_bearing
    terms:
      right: {trapezoid: [-180, -180, -60, -5]}
      ahead: {triangle: [-30, 0, 30]}
      left: {trapezoid: [5, 60, 180, 180]}
outputs:
  speed:                               # |V| [m/s]
    range: [0.0, 0.5]
    default: 0.0
    terms:
      stop: {triangle: [0.0, 0.0, 0.1]}
      slow: {triangle: [0.05, 0.15, 0.25]}
      cruise: {triangle: [0.2, 0.3, 0.4]}
      fast: {trapezoid: [0.35, 0.45, 0.5, 0.5]}
  heading:                             # theta = goal_bearing + this [deg]
    range: [-90, 90]
    default: 0.0
    relative_to: goal_bearing
    terms:
      hard_right: {trapezoid: [-90, -90, -70, -45]}
      right: {triangle: [-60, -30, 0]}
      straight: {triangle: [-20, 0, 20]}
      left: {triangle: [0, 30, 60]}
      hard_left: {trapezoid: [45, 70, 90, 90]}
  turn_rate:                           # psi-dot [deg/s], counter-clockwise positive
    range: [-30, 30]
    default: 0.0
    terms:
      right_fast: {trapezoid: [-30, -30, -20, -10]}
      right: {triangle: [-20, -10, 0]}
      none: {triangle: [-5, 0, 5]}
      left: {triangle: [0, 10, 20]}
      left_fast: {trapezoid: [10, 20, 30, 30]}
rules:
  # Speed: as fast as the way ahead allows.
  - if front is far and left is far and right is far then speed is fast
  - if front is far and (left is near or right is near) then speed is cruise
  - if front is medium then speed is cruise with 0.8
  - if front is near and (left is far or right is far) then speed is slow
  # Direction of travel: straight for the goal when clear, else around the obstacle.
  - if front is not near and left is far and right is far then heading is straight
  - if front is near and left is far then heading is hard_left
  - if front is near and left is near and right is far then heading is hard_right
  - if front is medium and left is far and right is near then heading is left
  - if front is medium and left is near and right is far then heading is right
  - if front is far and left is near and right is far then heading is right with 0.5
  - if front is far and left is far and right is near then heading is left with 0.5
  - if front is not near and left is near and right is near then heading is straight
  # Turn to face the goal, gently when something is close.
  - if goal_bearing is left and front is not near then turn_rate is left_fast
  - if goal_bearing is right and front is not near then turn_rate is right_fast
  - if goal_bearing is left and front is near then turn_rate is left
  - if goal_bearing is right and front is near then turn_rate is right
  - if goal_bearing is ahead then turn_rate is none
  # Boxed in on three sides: stop and turn round (written as two rules, one per chip:
  # a chip has two output ports).
  - if front is near and left is near and right is near and back is far then speed is stop and turn_rate is left_fast
  - if front is near and left is near and right is near and back is far then heading is straight
  - if front is near and left is near and right is near and back is near then speed is stop and heading is straight
