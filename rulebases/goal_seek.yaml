# yaml-language-server: $schema=../fuzzynav/data/rulebase.schema.json
#
# Goal seeking: an elemental behaviour in the spirit of the ORNL "fuzzy behaviorist" rule
# bases. It uses what only a holonomic platform can do: it travels straight at the goal
# whatever way it faces (heading is relative to the goal bearing, and 0 means "at the goal"),
# and meanwhile turns to face the goal, so that the sonars look where it goes. It slows down
# near the goal and when something is close in front. It does not avoid obstacles: that is
# the job of the other behaviours (avoid.yaml, wall_follow.yaml) and of navigator.yaml,
# which combines them.
#
# Sonar index 0 faces the platform's +x (forward), counting counter-clockwise at 15 deg.
# Outputs follow the navigator convention: speed |V| [m/s], heading theta [deg] (direction
# of travel; here relative to the goal bearing), turn_rate psi-dot [deg/s].
# On the board its 11 rules take 2 chips (three outputs, two output ports a chip).
name: goal-seek
description: Travel straight at the goal, turning to face it; slow near it.
engine: {mode: board, resolution: 101}
board: {elements: 64, grade_bits: 4, rules_per_chip: 102, inputs_per_chip: 4, outputs_per_chip: 2, chips: 2}
inputs:
  goal_bearing:
    range: [-180, 180]                 # goal direction in the platform frame [deg]
    source: goal_bearing
    terms:
      hard_right: {trapezoid: [-180, -180, -90, -45]}
      right: {trapezoid: [-90, -45, -20, -4]}
      ahead: {triangle: [-20, 0, 20]}
      left: {trapezoid: [4, 20, 45, 90]}
      hard_left: {trapezoid: [45, 90, 180, 180]}
  goal_distance:
    range: [0.0, 5.0]                  # [m]
    source: goal_distance
    terms:
      close: {trapezoid: [0.0, 0.0, 0.3, 0.8]}
      medium: {triangle: [0.4, 1.0, 1.8]}
      far: {trapezoid: [1.2, 2.0, 5.0, 5.0]}
      anywhere: {trapezoid: [0.0, 0.0, 5.0, 5.0]}
  front:
    range: [0.0, 4.0]                  # [m]
    source: {sonar: [23, 0, 1], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.4, 0.8]}
      far: {trapezoid: [0.4, 0.8, 4.0, 4.0]}
outputs:
  speed:                               # |V| [m/s], within the platform's V_max
    range: [0.0, 0.5]
    default: 0.0
    terms:
      slow: {triangle: [0.1, 0.15, 0.2]}
      cruise: {triangle: [0.25, 0.38, 0.5]}
      fast: {trapezoid: [0.43, 0.45, 0.5, 0.5]}
  heading:                             # theta = goal_bearing + this [deg]
    range: [-30, 30]
    default: 0.0
    relative_to: goal_bearing
    terms:
      at_goal: {triangle: [-10, 0, 10]}
  turn_rate:                           # psi-dot [deg/s], counter-clockwise positive
    range: [-60, 60]
    default: 0.0
    terms:
      right_fast: {trapezoid: [-60, -60, -45, -25]}
      right: {triangle: [-35, -18, 0]}
      none: {triangle: [-8, 0, 8]}
      left: {triangle: [0, 18, 35]}
      left_fast: {trapezoid: [25, 45, 60, 60]}
rules:
  # Direction of travel: at the goal, always (the platform is holonomic).
  - if goal_distance is anywhere then heading is at_goal
  # Face the goal: the sonars then look the way the platform goes.
  - if goal_bearing is hard_left then turn_rate is left_fast
  - if goal_bearing is left then turn_rate is left
  - if goal_bearing is ahead then turn_rate is none
  - if goal_bearing is right then turn_rate is right
  - if goal_bearing is hard_right then turn_rate is right_fast
  # Speed: fast when far and facing the goal with nothing in front, slower otherwise.
  - if goal_distance is far and goal_bearing is ahead and front is far then speed is fast
  - if goal_distance is far and goal_bearing is not ahead then speed is cruise
  - if goal_distance is medium and front is far then speed is cruise
  - if goal_distance is close then speed is slow
  - if front is near then speed is slow
