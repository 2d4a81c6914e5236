# yaml-language-server: $schema=../../../fuzzynav/data/rulebase.schema.json
#
# The default navigator before issue 14, kept for the replay tests (no map, no echo
# memory): goal seeking, obstacle avoidance and wall following, the elemental
# behaviours of goal_seek.yaml, avoid.yaml and wall_follow.yaml, combined *by rules* in the
# spirit of the ORNL "fuzzy behaviorist" rule bases. Every behaviour rule carries its
# context in its antecedent ("following is on/off"), and the avoidance rules (front near)
# override both: nothing here is decided in Python.
#
# Arbitration is a Bug-like switch written as rules, with memory: the input `following` is
# the output `follow` of the previous inference ({previous: follow}), so the switch holds
# between its two conditions:
#   - start following the wall when the way to the goal is blocked close ahead
#     (goal_range near and goal_free blocked);
#   - keep following while the goal stays hidden (goal_free blocked);
#   - leave the wall as soon as the sonars see past the goal along its bearing (goal_free
#     free), and seek the goal again.
# The wall is kept on the right. A second memory, `turning` ({previous: turn_rate}),
# commits the follower to a right turn once started, so that it gets round a thin wall end
# into a door (the office's 1.4 m doors for a 0.9 m platform) instead of hesitating.
#
# Sources (see fuzzynav.fuzzy.model.SourceKind): sonar sectors [m] (index 0 faces the
# platform's +x, counting counter-clockwise at 15 deg: left ~6, right ~18); goal_bearing
# [deg]; goal_range, the sonar range toward the goal interpolated between the two beams
# around it [m]; goal_free = goal_range - goal distance [m] (> 0: the way is free).
# goal_fine is the goal bearing again on a narrow universe: on the board's 64-element
# universes, [-180, 180] deg comes in 5.7 deg steps, [-20, 20] in 0.63 deg steps, which
# is what aiming through a 1.3 m doorway from 3.5 m needs.
#
# Outputs: speed |V| [m/s]; heading theta [deg], the direction of travel in the platform
# frame: 0 (face where you go) plus a sidestep away from a close side, which the holonomic
# platform makes without turning; turn_rate psi-dot [deg/s] steers; follow (0 seek, 1
# follow) only feeds the memory. On the board of 1990 chips (102 rules, 4 input and 2 output
# ports each) its 33 rules (34 after one "or" splits, more where a rule's outputs are split
# between chips) take 9 chips; `fuzzynav analyze` prints which rules sit on which chip.
name: reactive_navigator
description: Seek the goal, avoid obstacles, follow the wall on the right while the goal is hidden.
engine: {mode: board, resolution: 101}
board: {elements: 64, grade_bits: 4, rules_per_chip: 102, inputs_per_chip: 4, outputs_per_chip: 2, chips: 9}
inputs:
  front:                               # straight ahead [m]
    range: [0.0, 4.0]
    source: {sonar: [0], reduce: min}
    terms:
      very_near: {trapezoid: [0.0, 0.0, 0.3, 0.5]}
      near: {trapezoid: [0.0, 0.0, 0.45, 0.8]}
      medium: {triangle: [0.45, 1.0, 1.6]}
      far: {trapezoid: [1.0, 1.8, 4.0, 4.0]}
  front_left:                          # 15-45 deg left [m]
    range: [0.0, 4.0]
    source: {sonar: [1, 2, 3], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.3, 0.6]}
      far: {trapezoid: [0.3, 0.8, 4.0, 4.0]}
  front_right:                         # 15-45 deg right [m]
    range: [0.0, 4.0]
    source: {sonar: [21, 22, 23], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.3, 0.6]}
      far: {trapezoid: [0.3, 0.8, 4.0, 4.0]}
  left:                                # 60-120 deg left [m]
    range: [0.0, 4.0]
    source: {sonar: [4, 5, 6, 7, 8], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.25, 0.45]}
  right:                               # 75-90 deg right: the followed wall [m]
    range: [0.0, 4.0]
    source: {sonar: [18, 19], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.2, 0.35]}
      ok: {trapezoid: [0.2, 0.35, 0.6, 0.9]}
      far: {trapezoid: [0.6, 0.9, 4.0, 4.0]}
  goal_bearing:                        # goal direction, platform frame [deg]
    range: [-180, 180]
    source: goal_bearing
    terms:
      hard_right: {trapezoid: [-180, -180, -90, -45]}
      right: {trapezoid: [-90, -45, -20, -4]}
      ahead: {triangle: [-20, 0, 20]}
      left: {trapezoid: [4, 20, 45, 90]}
      hard_left: {trapezoid: [45, 90, 180, 180]}
  goal_fine:                           # the same, finely quantized [deg]
    range: [-20, 20]
    source: goal_bearing
    terms:
      right: {trapezoid: [-20, -20, -10, 0]}
      zero: {triangle: [-4, 0, 4]}
      left: {trapezoid: [0, 10, 20, 20]}
  goal_range:                          # sonar range toward the goal [m]
    range: [0.0, 4.0]
    source: goal_range
    terms:
      near: {trapezoid: [0.0, 0.0, 0.6, 1.0]}
  goal_free:                           # goal_range - goal distance [m]
    range: [-3.0, 3.0]
    source: goal_free
    terms:
      blocked: {trapezoid: [-3.0, -3.0, -0.4, 0.0]}
      free: {trapezoid: [-0.4, 0.0, 3.0, 3.0]}
  following:                           # memory: follow, one inference ago
    range: [0.0, 1.0]
    source: {previous: follow}
    terms:
      off: {trapezoid: [0.0, 0.0, 0.35, 0.65]}
      on: {trapezoid: [0.35, 0.65, 1.0, 1.0]}
  turning:                             # memory: turn_rate, one inference ago [deg/s]
    range: [-60, 60]
    source: {previous: turn_rate}
    terms:
      right: {trapezoid: [-60, -60, -15, -5]}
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
      right: {triangle: [-60, -30, 0]}
      straight: {triangle: [-15, 0, 15]}
      left: {triangle: [0, 30, 60]}
  turn_rate:                           # psi-dot [deg/s], counter-clockwise positive
    range: [-60, 60]
    default: 0.0
    terms:
      right_fast: {trapezoid: [-60, -60, -45, -25]}
      right: {triangle: [-35, -18, 0]}
      slight_right: {triangle: [-20, -10, 0]}
      none: {triangle: [-8, 0, 8]}
      slight_left: {triangle: [0, 10, 20]}
      left: {triangle: [0, 18, 35]}
      left_fast: {trapezoid: [25, 45, 60, 60]}
  follow:                              # 0: seek the goal, 1: follow the wall
    range: [0.0, 1.0]
    default: 0.0
    terms:
      off: {trapezoid: [0.0, 0.0, 0.1, 0.3]}
      on: {trapezoid: [0.7, 0.9, 1.0, 1.0]}
rules:
  # ---- arbitration: seek the goal, or follow the wall until the way to the goal is free
  - if goal_free is free then follow is off
  - if following is off and goal_range is not near then follow is off
  - if following is on and goal_free is blocked then follow is on
  - if goal_range is near and goal_free is blocked then follow is on
  # ---- obstacle avoidance: overrides both behaviours (stop, turn away; sidestep)
  - if front is near and following is off then speed is stop
  - if front is very_near then speed is stop and turn_rate is left_fast
  - if front is near and following is on and turning is not right then speed is stop and turn_rate is left_fast
  - if front is near and following is off and front_right is near then turn_rate is left_fast
  - if front is near and following is off and front_left is near and front_right is far then turn_rate is right_fast
  - if front is near and following is off and front_right is far and (goal_bearing is right or goal_bearing is hard_right) then turn_rate is right_fast
  - if front is near and following is off and front_left is far and goal_bearing is not right and goal_bearing is not hard_right then turn_rate is left_fast
  - if left is near and right is not near then heading is right
  - if right is near and left is not near then heading is left
  - if front_left is near and front_right is far then heading is right
  - if front_right is near and front_left is far then heading is left
  - if left is not near and right is not near and front_left is far and front_right is far then heading is straight
  - if left is near and right is near then heading is straight
  # ---- goal seeking (turn to the goal; fast when it is ahead and the way clear)
  - if following is off and front is not near and goal_bearing is hard_left then turn_rate is left_fast and speed is slow
  - if following is off and front is not near and goal_bearing is left then turn_rate is left and speed is cruise
  - if following is off and front is not near and goal_bearing is ahead and goal_fine is left then turn_rate is slight_left
  - if following is off and front is not near and goal_fine is zero then turn_rate is none
  - if following is off and front is not near and goal_bearing is ahead and goal_fine is right then turn_rate is slight_right
  - if following is off and front is not near and goal_bearing is right then turn_rate is right and speed is cruise
  - if following is off and front is not near and goal_bearing is hard_right then turn_rate is right_fast and speed is slow
  - if following is off and front is far and goal_bearing is ahead then speed is fast
  - if following is off and front is medium and goal_bearing is ahead then speed is cruise
  # ---- wall following, wall on the right (turn left at inside corners, right round ends)
  - if following is on and front is not near and front_right is near and turning is not right then turn_rate is left and speed is slow
  - if following is on and front is not near and front_right is far and right is near then turn_rate is left and speed is cruise
  - if following is on and front_right is far and right is ok and turning is not right then turn_rate is none
  - if following is on and front is medium and right is ok then speed is cruise
  - if following is on and front is far and front_right is not near and right is ok then speed is fast
  - if following is on and front is not near and front_right is far and right is far then turn_rate is right and speed is slow
  - if following is on and turning is right and front_right is not near and right is not near then turn_rate is right and speed is slow
