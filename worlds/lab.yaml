# The open lab floor of the paper's trajectory experiments (about 8 m x 6 m): room to drive
# the via-point paths, a bench and a cabinet against the walls.
name: lab
description: Open lab floor, 8 m x 6 m, for trajectory experiments.
bounds: [0, 0, 8, 6]
obstacles:
  - polygon: [[0, 5.3], [3, 5.3], [3, 6], [0, 6]]          # bench
  - polygon: [[7.3, 0], [8, 0], [8, 1.2], [7.3, 1.2]]      # cabinet
start: {x: 1.5, y: 1.5, psi: 0}
