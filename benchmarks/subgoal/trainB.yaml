# Paired sub-goal navigator comparisons (README "The sub-goal navigator, fourth session"): train
# world seeds 20-39 of rooms and maze, 2 run seeds a world (the seed noise: README). Tune here only.
#   fuzzynav bench benchmarks/subgoal/trainB.yaml --rulebase rulebases/navigator_deliberate.yaml --out runs/B
#   python benchmarks/bench_compare.py runs/BASE runs/NEW
name: trainB
seeds: 2
families:
  rooms: {count: 20, seed_start: 20}
  maze: {count: 20, seed_start: 20}
