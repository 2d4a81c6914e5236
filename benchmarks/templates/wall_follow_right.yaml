# Learning template: wall following with the wall on the right, from a 24-sonar log.
# The sectors are those of rulebases/wall_follow.yaml (the teacher of our own logs):
# sonar index 0 faces +x (forward), counting counter-clockwise at 15 deg. The learner
# places the terms (terms: N) and learns the rules (rules left empty).
name: wall-follow-learnt
description: Wall following (wall on the right) learnt from a sonar log by fuzzynav learn.
engine: {mode: board}
inputs:
  front: {range: [0, 4], source: {sonar: [0], reduce: min}, terms: 4}
  front_right: {range: [0, 4], source: {sonar: [22, 23], reduce: min}, terms: 4}
  right: {range: [0, 4], source: {sonar: [17, 18, 19], reduce: min}, terms: 4}
outputs:
  turn_rate: {range: [-60, 60], default: 0, terms: 4}   # psi-dot [deg/s]
rules: []
