# The example of issue 7: the combined navigator against plain obstacle avoidance, on two
# worlds, in both arithmetics, 20 seeds, with and without sonar noise (320 runs).
#   fuzzynav sweep tests/data/sweeps/navigator-vs-avoid.yaml --out sweep-out
name: navigator-vs-avoid
worlds: [../../../worlds/office.yaml, ../../../worlds/cluttered.yaml]
rulebases: [../../../rulebases/navigator.yaml, ../../../rulebases/avoid.yaml]
modes: [board, float]
seeds: {start: 0, count: 20}
duration: 120                      # s of simulated time per run
overrides:                         # optional grid over run parameters
  sonar.noise: [0.0, 0.01]
