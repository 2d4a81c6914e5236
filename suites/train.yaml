# Bench suite: fuzzynav bench suites/train.yaml --out runs/bench-train
# The three shipped suites use disjoint world seeds (train 0.., test 100000.., ci 200000..);
# tests/bench/test_suites.py holds them apart.
name: train
description: "Tune on these worlds (seeds 0-49 of every family); report on suites/test.yaml."
seeds: 1
families:
  forest: {count: 50, seed_start: 0}
  rooms: {count: 50, seed_start: 0}
  maze: {count: 50, seed_start: 0}
  field: {count: 50, seed_start: 0}
  trap: {count: 50, seed_start: 0}
  clutter: {count: 50, seed_start: 0}
