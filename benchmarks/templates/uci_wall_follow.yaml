# Learning template for the UCI "Wall-Following Robot Navigation" data (benchmarks/data/,
# `bench_learn.py --uci`): four arcs of adjacent transducers (each input the nearest echo of
# its arc, as the data set's own "simplified distances" are minima over 60-degree arcs by
# UCI's description, as recalled),
# 9 terms each, chosen on the training rows alone (the first 75 % of the log = the robot's
# first three rounds of the room, 1364 rows each; the last 25 % = its fourth round). The
# data's US1..US24 are read as sonar 0..23 in the data's own order; only the columns matter
# for learning and classifying the log.
#
# How the arcs were chosen (2026-12-25, the second choice; `benchmarks/uci_arcs.py` repeats
# it): leave-one-round-out on the three training rounds (train on two, validate on the
# third), a crisp tree (scikit-learn, <= 102 leaves) on board-quantised minima over every
# arc of 1 to 7 adjacent transducers (168 candidates). The two best pairs, 17-19 with 8-14
# (95.23 % mean) and 17-19 with 11-14 (95.04 %), then greedy forward selection to the chip's
# 4 input ports: + 3-5, + 12-14: 96.60 %; + 14-17, + 11-12: 96.75 %, kept. `tree` (this
# template) on the same three folds: 96.04 / 97.07 / 97.29 %, mean 96.80 % (the unlimited
# crisp tree 96.82 %); on the brief's validation split (the training rows' last quarter)
# 96.68 %, 48 rules. 5 terms each gave 96.77 % mean, 13 terms 96.80 %, 64 96.80 %: 9 kept.
#
# The first template (transducers 11, 14, 18, 19 alone, 9 terms each) gave 93.94 % mean on
# the same three folds (the crisp tree 93.67 %), 96.09 % on the last quarter, and 94.43 %
# on the held-out round (its one look).
name: uci-wall-follow-learnt
description: Wall following learnt from the UCI wall-following log by fuzzynav learn.
engine: {mode: board}
inputs:
  a17_19: {range: [0, 5], source: {sonar: [17, 18, 19], reduce: min}, terms: 9}
  a11_14: {range: [0, 5], source: {sonar: [11, 12, 13, 14], reduce: min}, terms: 9}
  a14_17: {range: [0, 5], source: {sonar: [14, 15, 16, 17], reduce: min}, terms: 9}
  a11_12: {range: [0, 5], source: {sonar: [11, 12], reduce: min}, terms: 9}
outputs:
  turn_rate: {range: [-60, 60], default: 0, terms: 4}   # psi-dot [deg/s]
rules: []
