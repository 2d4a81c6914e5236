# An office: two rooms below a hall, joined to it by 1.4 m doors in a 10 cm wall.
# The robot starts in the left room and must reach the right one through the hall.
name: office
description: Two rooms and a hall, 1.4 m doors.
bounds: [0, 0, 12, 8]
obstacles:
  # The wall between the rooms and the hall (y = 4), with doors at x 2..3.4 and 8..9.4.
  - wall: {from: [0, 4], to: [2, 4], thickness: 0.1}
  - wall: {from: [3.4, 4], to: [8, 4], thickness: 0.1}
  - wall: {from: [9.4, 4], to: [12, 4], thickness: 0.1}
  # The wall between the two rooms, and a partition in the hall.
  - wall: {from: [6, 0], to: [6, 4], thickness: 0.1}
  - wall: {from: [6, 8], to: [6, 6.2], thickness: 0.1}
  # Furniture.
  - polygon: [[0.2, 0.2], [1.4, 0.2], [1.4, 0.8], [0.2, 0.8]]   # cabinet
  - polygon: [[1, 6], [2.6, 6], [2.6, 6.8], [1, 6.8]]           # desk
  - circle: {center: [9.5, 6.3], radius: 0.5}                   # round table
  - wkt: "POLYGON ((10.8 0.2, 11.8 0.2, 11.8 1.4, 10.8 1.4, 10.8 0.2))"  # shelf
start: {x: 1.5, y: 2.5, psi: 90}
goal: {x: 10, y: 2}
