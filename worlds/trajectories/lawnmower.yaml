# A long open run (22 m): the lawnmower pattern over a 4 m x 2 m area, heading held at 0.
# Used for the paper's dead-reckoning figures: translational error well under 1 % of the
# length, and the share of the end-point error that is systematic over repeated runs.
name: lawnmower
description: 22 m lawnmower pattern over 4 m x 2 m, pure translation
assembly: longitudinal
limits: {speed: 0.3, turn_rate: 45, accel: 0.5, turn_accel: 90}   # m/s, deg/s, m/s^2, deg/s^2
follower: {r_slow: 0.10, psi_slow: 10, r_new: 0.005, psi_new: 1}  # m, deg, m, deg
via_points:          # x [m], y [m], psi [deg]
  - [0, 0, 0]
  - [4, 0, 0]
  - [4, 0.5, 0]
  - [0, 0.5, 0]
  - [0, 1.0, 0]
  - [4, 1.0, 0]
  - [4, 1.5, 0]
  - [0, 1.5, 0]
  - [0, 2.0, 0]
  - [4, 2.0, 0]
