# An S-shaped corridor 1.8 m wide with four right-angle turns: the robot follows walls
# from the bottom-left to the top-right.
name: corridor
description: S-shaped corridor, 1.8 m wide, four turns.
bounds: [0, 0, 14, 10]
obstacles:
  - polygon: [[0, 1.8], [12, 1.8], [12, 3.8], [0, 3.8]]     # leaves the passage x 12..14
  - polygon: [[2, 5.6], [14, 5.6], [14, 7.6], [2, 7.6]]     # leaves the passage x 0..2
start: {x: 1, y: 0.9, psi: 0}
goal: {x: 12.5, y: 8.8}
