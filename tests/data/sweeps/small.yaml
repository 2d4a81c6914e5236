# A small sweep over the shipped files (paths are relative to this file).
name: small
worlds: [../../../worlds/office.yaml, ../../../worlds/empty.yaml]
rulebases: [../../../rulebases/avoid.yaml]
modes: [board, float]
seeds: {start: 0, count: 2}
duration: 3
overrides:
  sonar.noise: [0.0, 0.02]
