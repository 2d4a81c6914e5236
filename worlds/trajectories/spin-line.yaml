# The paper's Fig. 12: spin while translating along a straight line. 3 m with two full
# turns (720 deg, unwrapped) commanded in one go: translation and rotation are decoupled.
# heading_lead 0.02 s (the drives' time constant) aims with the heading the body will have
# when the wheels respond; with 0 (the paper's law) the held command drifts sideways.
name: spin-line
description: 3 m straight line with 2 full turns while translating
assembly: lateral
limits: {speed: 0.3, turn_rate: 90, accel: 0.5, turn_accel: 180}  # m/s, deg/s, m/s^2, deg/s^2
follower: {r_slow: 0.10, psi_slow: 10, r_new: 0.005, psi_new: 1, heading_lead: 0.02}
via_points:          # x [m], y [m], psi [deg]
  - [0, 0, 0]
  - [3, 0, 720]
