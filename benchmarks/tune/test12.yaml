# The held-out subset of the demonstration: 12 worlds from suites/test.yaml's seeds.
name: demo-test
description: "fuzzynav tune demonstration, held out: 3 worlds each of forest, rooms, field and clutter (test seeds)."
seeds: 1
families:
  forest: {count: 3, seed_start: 100000}
  rooms: {count: 3, seed_start: 100000}
  field: {count: 3, seed_start: 100000}
  clutter: {count: 3, seed_start: 100000}
