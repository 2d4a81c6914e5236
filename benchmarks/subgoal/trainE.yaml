# Paired sub-goal navigator comparisons (README "The sub-goal navigator, fourth session"): train
# world seeds 80-99 of rooms and maze, 2 run seeds a world (the seed noise: README). Tune here only.
#   fuzzynav bench benchmarks/subgoal/trainE.yaml --rulebase rulebases/navigator_deliberate.yaml --out runs/E
#   python benchmarks/bench_compare.py runs/BASE runs/NEW
name: trainE
seeds: 2
families:
  rooms: {count: 20, seed_start: 80}
  maze: {count: 20, seed_start: 80}
