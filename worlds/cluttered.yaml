# A hall of pillars (radius 0.3 m) on a 2.2 m staggered grid: every gap between pillars is
# at least 1.6 m, so the 0.9 m robot always fits, but never by much.
name: cluttered
description: Hall of pillars on a staggered 2.2 m grid.
bounds: [0, 0, 14, 10]
obstacles:
  - circle: {center: [2.5, 1.5], radius: 0.3}
  - circle: {center: [4.7, 1.5], radius: 0.3}
  - circle: {center: [6.9, 1.5], radius: 0.3}
  - circle: {center: [9.1, 1.5], radius: 0.3}
  - circle: {center: [11.3, 1.5], radius: 0.3}
  - circle: {center: [3.6, 3.7], radius: 0.3}
  - circle: {center: [5.8, 3.7], radius: 0.3}
  - circle: {center: [8.0, 3.7], radius: 0.3}
  - circle: {center: [10.2, 3.7], radius: 0.3}
  - circle: {center: [12.4, 3.7], radius: 0.3}
  - circle: {center: [2.5, 5.9], radius: 0.3}
  - circle: {center: [4.7, 5.9], radius: 0.3}
  - circle: {center: [6.9, 5.9], radius: 0.3}
  - circle: {center: [9.1, 5.9], radius: 0.3}
  - circle: {center: [11.3, 5.9], radius: 0.3}
  - circle: {center: [3.6, 8.1], radius: 0.3}
  - circle: {center: [5.8, 8.1], radius: 0.3}
  - circle: {center: [8.0, 8.1], radius: 0.3}
  - circle: {center: [10.2, 8.1], radius: 0.3}
  - circle: {center: [12.4, 8.1], radius: 0.3}
  # Two square columns.
  - polygon: [[7.7, 7.6], [8.3, 7.6], [8.3, 7.0], [7.7, 7.0]]
  - polygon: [[5.5, 2.9], [6.1, 2.9], [6.1, 2.3], [5.5, 2.3]]
start: {x: 1, y: 4.8, psi: 0}
goal: {x: 13.2, y: 4.8}
