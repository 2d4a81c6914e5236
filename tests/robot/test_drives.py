"""The first-order velocity loop, integrated exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.robot.drives import decay, drive_response, drive_target, lag_integral, turning_time


@settings(deadline=None, max_examples=50)
@given(st.floats(-10, 10), st.floats(-10, 10), st.floats(0, 0.05), st.floats(0.001, 0.1))
def test_response_is_the_closed_form(w0: float, s: float, t: float, tau: float) -> None:
    w, dphi = drive_response(w0, s, t, tau)
    assert float(w) == pytest.approx(s + (w0 - s) * math.exp(-t / tau), abs=1e-12)
    expected = s * t + (w0 - s) * tau * (1 - math.exp(-t / tau))
    assert float(dphi) == pytest.approx(expected, abs=1e-12)


def test_response_matches_a_fine_euler_integration() -> None:
    w0, s, tau, h = 1.0, 8.0, 0.02, 0.01
    n = 200_000
    dt = h / n
    w, phi = w0, 0.0
    for _ in range(n):  # explicit Euler of dw/dt = (s - w)/tau, dphi/dt = w
        phi += w * dt
        w += (s - w) / tau * dt
    w_exact, phi_exact = drive_response(w0, s, h, tau)
    assert w == pytest.approx(float(w_exact), rel=1e-5)
    assert phi == pytest.approx(float(phi_exact), rel=1e-5)


def test_ideal_drive_follows_at_once() -> None:
    assert decay(0.01, 0.0) == 0.0
    assert lag_integral(0.01, 0.0) == 0.0
    w, dphi = drive_response(3.0, -2.0, 0.01, 0.0)
    assert (float(w), float(dphi)) == (-2.0, -0.02)


def test_target_divides_by_the_tachometer_gain_and_clips() -> None:
    np.testing.assert_allclose(drive_target([5.0, -20.0, 20.0], [0.01, 0.0, 0.0], 10.0),
                               [5.0 / 1.01, -10.0, 10.0])


def test_turning_time_is_where_speed_crosses_zero() -> None:
    tau = 0.02
    t = turning_time(4.0, -6.0, tau)
    assert -6.0 + 10.0 * math.exp(-t / tau) == pytest.approx(0.0, abs=1e-12)
    assert turning_time(4.0, 6.0, tau) == math.inf
    assert turning_time(4.0, -6.0, 0.0) == math.inf
