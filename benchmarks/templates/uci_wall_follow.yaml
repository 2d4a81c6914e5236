# Learning template for the UCI "Wall-Following Robot Navigation" data (benchmarks/data/,
# `bench_learn.py --uci`): four single transducers, 9 terms each, chosen on the training rows
# alone (the first 75 % of the log, split again 75/25: validation = the last quarter of
# the training rows). The data's US1..US24 are read as sonar 0..23 in the data's own order:
# US1 faces forward; the informative transducers (a crisp tree's importances on the training
# rows: 14, 18, 11, 19) sit behind and on the side of the wall the robot follows. On our
# ring (index 0 = +x, counter-clockwise) the file's order would be the mirror image if the
# SCITOS numbers its sonars clockwise, which its simplified files (SD_front, SD_left) suggest;
# for learning and classifying the log only the columns matter.
#
# Chosen by validation (tree method, seed 0, 2026-12-25): terms 3: 92.1 %, 4: 95.0 %,
# 5: 95.1 %, 6: 95.2 %, 9: 96.1 % (78 rules; the crisp tree on the same inputs 95.4 %);
# six inputs (adding 13 and 17, 5 terms) 92.6 %; three sectors as in wall_follow_left.yaml
# (front, front-left, left under a counter-clockwise reading, the template fixed before the
# data was at hand) 63.9 % held out, which is why the transducers were chosen from the data.
name: uci-wall-follow-learnt
description: Wall following learnt from the UCI wall-following log by fuzzynav learn.
engine: {mode: board}
inputs:
  s11: {range: [0, 5], source: {sonar: [11], reduce: min}, terms: 9}
  s14: {range: [0, 5], source: {sonar: [14], reduce: min}, terms: 9}
  s18: {range: [0, 5], source: {sonar: [18], reduce: min}, terms: 9}
  s19: {range: [0, 5], source: {sonar: [19], reduce: min}, terms: 9}
outputs:
  turn_rate: {range: [-60, 60], default: 0, terms: 4}   # psi-dot [deg/s]
rules: []
