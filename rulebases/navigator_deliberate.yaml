# yaml-language-server: $schema=../fuzzynav/data/rulebase.schema.json
#
# The sub-goal navigator (issue 14, opt-in: --rulebase rulebases/navigator_deliberate.yaml):
# a safety layer that dominates, and sub-goal seeking.
#
# Where to go next is the navigator's decision-making module's choice (SPEC 9,
# fuzzynav.control.deliberate): an occupancy grid built from the readings and the
# dead-reckoned estimate only, the occupied cells inflated by the footprint, unknown cells
# taken as free, a shortest route to the goal on it, and the farthest point of the route
# within 1.5 m that is in sight: the sub-goal, given to this rule base as `sub` (its bearing
# in the platform frame) and `sub_dist`. Every steering decision is here, on the board.
#
# Safety, first and dominant: `travel` is the free travel of the footprint along the held
# heading and along the sub-goal's bearing (10 deg either side each; echoes under 0.8 m
# remembered 2 s), and the output `speed_limit` bounds the speed: the navigator commands
# min(speed, max(speed_limit, 0)), so no other rule can outvote it, and `halt` (centroid
# < 0) is an exact stop. Its terms keep v * 0.5 s <= travel - 1 cm: the 0.5 s budget is
# the oldest a beam can be (6 pings), its listening window and one held command
# (tests/control/test_sensed.py checks the whole curve). `closest` (the whole ring) slows
# it beside anything.
#
# Motion: the platform is holonomic, so it travels straight at the sub-goal whatever way it
# faces (`heading` is relative to `sub`: its default 0 is "at the sub-goal"), and turns its
# body toward it meanwhile, so that a turn at a corner is mostly done by the time the
# route bends; it slows where the sub-goal is near (a sharp bend of the route, the goal).
#
# Outputs: speed |V| [m/s]; speed_limit [m/s]; heading theta [deg], the direction of travel
# in the platform frame relative to the sub-goal's bearing; turn_rate psi-dot [deg/s].
# On the board of 1990 chips (102 rules, 4 input and 2 output ports each) its rules take
# the chips the `board` block declares; `fuzzynav analyze` prints which rules sit where.
name: navigator-deliberate
description: Go to the sub-goal planned on the sonar map; the speed bounded by the free travel.
engine: {mode: board, resolution: 101}
board: {elements: 64, grade_bits: 4, rules_per_chip: 102, inputs_per_chip: 4, outputs_per_chip: 2, chips: 2}
inputs:
  sub:                                 # sub-goal direction, platform frame [deg]
    range: [-180, 180]
    source: subgoal_bearing
    terms:
      hard_right: {trapezoid: [-180, -180, -90, -45]}
      right: {trapezoid: [-90, -45, -20, -4]}
      ahead: {triangle: [-20, 0, 20]}
      left: {trapezoid: [4, 20, 45, 90]}
      hard_left: {trapezoid: [45, 90, 180, 180]}
  sub_dist:                            # sub-goal distance [m]
    range: [0.0, 2.0]
    source: subgoal_distance
    terms:
      short: {trapezoid: [0.0, 0.0, 0.4, 0.8]}
  closest:                             # the nearest echo of the whole ring [m]
    range: [0.0, 4.0]
    source: {sonar: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23], reduce: min}
    terms:
      near: {trapezoid: [0.0, 0.0, 0.17, 0.25]}
  travel:                              # free travel of the footprint along the heading [m]
    range: [0.0, 2.0]
    source: travel_range
    terms:
      blocked: {trapezoid: [0.0, 0.0, 0.04, 0.08]}
      tight: {triangle: [0.04, 0.1, 0.18]}
      close: {triangle: [0.12, 0.2, 0.3]}
      open: {trapezoid: [0.2, 0.3, 2.0, 2.0]}
outputs:
  speed:                               # |V| wanted [m/s], within V_max; min with speed_limit
    range: [0.0, 0.5]
    default: 0.0
    terms:
      cruise: {triangle: [0.25, 0.38, 0.5]}
      fast: {trapezoid: [0.43, 0.45, 0.5, 0.5]}
  speed_limit:                         # the safety bound: speed <= max(speed_limit, 0) [m/s]
    range: [-0.5, 0.5]
    default: 0.5
    terms:
      halt: {trapezoid: [-0.5, -0.5, -0.3, -0.1]}
      crawl: {triangle: [0.06, 0.12, 0.18]}
      slow: {triangle: [0.2, 0.3, 0.4]}
      free: {trapezoid: [0.45, 0.5, 0.5, 0.5]}
  heading:                             # theta, platform frame, relative to the sub-goal [deg]
    range: [-60, 60]
    default: 0.0
    relative_to: sub
    terms:
      straight: {triangle: [-15, 0, 15]}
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
  # ---- safety: the speed bounded by the free travel along the heading (dominates: a min)
  - if travel is blocked then speed_limit is halt
  - if travel is tight then speed_limit is crawl
  - if travel is close then speed_limit is slow
  - if travel is open and closest is not near then speed_limit is free
  - if travel is open and closest is near then speed_limit is slow
  # ---- go at the sub-goal (holonomic: straight at it, whatever way the body faces)
  - if sub_dist is not short then heading is straight and speed is fast
  - if sub_dist is short then heading is straight and speed is cruise
  # ---- face it meanwhile
  - if sub is hard_left then turn_rate is left_fast
  - if sub is left then turn_rate is left
  - if sub is ahead then turn_rate is none
  - if sub is right then turn_rate is right
  - if sub is hard_right then turn_rate is right_fast
