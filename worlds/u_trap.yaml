# The classic local minimum of reactive navigation: a U open towards the start, with the
# goal straight behind it. A navigator that only follows the goal bearing drives into the
# U and stays there.
name: u_trap
description: U-shaped trap between start and goal.
bounds: [0, 0, 12, 10]
obstacles:
  - polygon: [[6, 2.8], [8.2, 2.8], [8.2, 7.2], [6, 7.2], [6, 7.0], [8.0, 7.0], [8.0, 3.0],
              [6, 3.0]]
start: {x: 2, y: 5, psi: 0}
goal: {x: 10.5, y: 5}
