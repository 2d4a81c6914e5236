# A 1 m square, turning 90 degrees at each corner while translating: one full turn in all.
name: square
description: 1 m square, heading advancing 90 deg per side (one full turn, unwrapped)
assembly: lateral
limits: {speed: 0.3, turn_rate: 45, accel: 0.5, turn_accel: 90}   # m/s, deg/s, m/s^2, deg/s^2
follower: {r_slow: 0.10, psi_slow: 10, r_new: 0.005, psi_new: 1}  # m, deg, m, deg
via_points:          # x [m], y [m], psi [deg]
  - [0, 0, 0]
  - [1, 0, 90]
  - [1, 1, 180]
  - [0, 1, 270]
  - [0, 0, 360]
