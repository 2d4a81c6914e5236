# Bench suite: fuzzynav bench suites/ci.yaml --out runs/bench-ci
# The three shipped suites use disjoint world seeds (train 0.., test 100000.., ci 200000..);
# tests/bench/test_suites.py holds them apart.
name: ci
description: "CI's smoke bench (seeds 200000-200004 of every family): 30 worlds."
seeds: 1
families:
  forest: {count: 5, seed_start: 200000}
  rooms: {count: 5, seed_start: 200000}
  maze: {count: 5, seed_start: 200000}
  field: {count: 5, seed_start: 200000}
  trap: {count: 5, seed_start: 200000}
  clutter: {count: 5, seed_start: 200000}
