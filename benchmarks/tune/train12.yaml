# A small demonstration training suite: 12 worlds from suites/train.yaml's seeds.
name: demo-train
description: "fuzzynav tune demonstration: 3 worlds each of forest, rooms, field and clutter (train seeds)."
seeds: 1
families:
  forest: {count: 3, seed_start: 0}
  rooms: {count: 3, seed_start: 0}
  field: {count: 3, seed_start: 0}
  clutter: {count: 3, seed_start: 0}
