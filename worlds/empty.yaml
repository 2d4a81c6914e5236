# An empty room: the outer walls only. The reference for sensor tests and goal seeking.
name: empty
description: Empty 10 m x 8 m room.
bounds: [0, 0, 10, 8]
obstacles: []
start: {x: 1, y: 1, psi: 0}
goal: {x: 9, y: 7}
