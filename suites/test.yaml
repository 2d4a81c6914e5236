# Bench suite: fuzzynav bench suites/test.yaml --out runs/bench-test
# The three shipped suites use disjoint world seeds (train 0.., test 100000.., ci 200000..);
# tests/bench/test_suites.py holds them apart.
name: test
description: "Report on these worlds (seeds 100000-100049 of every family); never tune on them."
seeds: 1
families:
  forest: {count: 50, seed_start: 100000}
  rooms: {count: 50, seed_start: 100000}
  maze: {count: 50, seed_start: 100000}
  field: {count: 50, seed_start: 100000}
  trap: {count: 50, seed_start: 100000}
  clutter: {count: 50, seed_start: 100000}
