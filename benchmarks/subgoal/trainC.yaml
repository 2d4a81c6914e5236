# Paired sub-goal navigator comparisons (README "The sub-goal navigator, fourth session"): train
# world seeds 40-59 of rooms and maze, 2 run seeds a world (the seed noise: README). Tune here only.
#   fuzzynav bench benchmarks/subgoal/trainC.yaml --rulebase rulebases/navigator_deliberate.yaml --out runs/C
#   python benchmarks/bench_compare.py runs/BASE runs/NEW
name: trainC
seeds: 2
families:
  rooms: {count: 20, seed_start: 40}
  maze: {count: 20, seed_start: 40}
