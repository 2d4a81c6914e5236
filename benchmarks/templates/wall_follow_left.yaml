# Learning template: wall following with the wall on the left (the UCI "Wall-Following
# Robot Navigation" robot, SCITOS G5, goes round its room clockwise), the mirror image of
# wall_follow_right.yaml: front, front-left (15-30 deg) and left (75-105 deg) sectors.
name: wall-follow-left-learnt
description: Wall following (wall on the left) learnt from a sonar log by fuzzynav learn.
engine: {mode: board}
inputs:
  front: {range: [0, 5], source: {sonar: [0], reduce: min}, terms: 4}
  front_left: {range: [0, 5], source: {sonar: [1, 2], reduce: min}, terms: 4}
  left: {range: [0, 5], source: {sonar: [5, 6, 7], reduce: min}, terms: 4}
outputs:
  turn_rate: {range: [-60, 60], default: 0, terms: 4}   # psi-dot [deg/s]
rules: []
