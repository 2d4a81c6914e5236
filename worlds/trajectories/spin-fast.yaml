# Fast spins near the motor limits (the paper's rotation-error test): a 1 m square with two
# full turns on every side at 150 deg/s, so the shafts saturate at w_max = 10 rad/s.
# 2880 deg of rotation in all; run it with --assembly lateral and --assembly longitudinal.
name: spin-fast
description: 1 m square, 2 turns per side at 150 deg/s (8 turns, near the motor limits)
assembly: longitudinal
limits: {speed: 0.2, turn_rate: 150, accel: 0.5, turn_accel: 300}  # m/s, deg/s, m/s^2, deg/s^2
follower: {r_slow: 0.10, psi_slow: 10, r_new: 0.005, psi_new: 1, heading_lead: 0.02}
via_points:          # x [m], y [m], psi [deg]
  - [0, 0, 0]
  - [1, 0, 720]
  - [1, 1, 1440]
  - [0, 1, 2160]
  - [0, 0, 2880]
