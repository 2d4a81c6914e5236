# Paired sub-goal navigator comparisons (README "The sub-goal navigator, fourth session"): train
# world seeds 0-19 of rooms and maze, 2 run seeds a world (the seed noise: README). Tune here only.
#   fuzzynav bench benchmarks/subgoal/trainA.yaml --rulebase rulebases/navigator_deliberate.yaml --out runs/A
#   python benchmarks/bench_compare.py runs/BASE runs/NEW
name: trainA
seeds: 2
families:
  rooms: {count: 20, seed_start: 0}
  maze: {count: 20, seed_start: 0}
