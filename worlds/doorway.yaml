# Two rooms joined by one narrow doorway: 1.3 m, for a robot 0.9 m across.
# doorway.geojson is the same world in GeoJSON.
name: doorway
description: Narrow 1.3 m doorway between two rooms.
bounds: [0, 0, 10, 6]
obstacles:
  - wall: {from: [5, 0], to: [5, 2.35], thickness: 0.15}
  - wall: {from: [5, 3.65], to: [5, 6], thickness: 0.15}
start: {x: 1.5, y: 1.5, psi: 0}
goal: {x: 8.5, y: 4.5}
