"""The via-point follower of SPEC section 4: ramps, slow zones, switching, unwrapping, stop."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.control.follower import Follower, FollowerParams
from fuzzynav.errors import ParameterError

DT = 0.01
P = FollowerParams(speed_max_mps=0.3, turn_rate_max_radps=1.0, accel_mps2=0.5,
                   turn_accel_radps2=2.0, r_slow_m=0.10, psi_slow_rad=0.2,
                   r_new_m=0.01, psi_new_rad=0.02)


def test_speed_ramps_up_linearly_to_the_maximum() -> None:
    f = Follower([[0, 0, 0], [10, 0, 0]], P)
    speeds = [f.step(0.0, 0.0, 0.0, DT)[0] for _ in range(70)]
    # Step k commands min(0.005 k, 0.3): 60 steps of ramp, then the preset maximum.
    expected = [min(0.005 * k, 0.3) for k in range(1, 71)]
    assert speeds == pytest.approx(expected, abs=1e-12)
    assert f.index == 1


def test_direction_is_target_bearing_minus_heading() -> None:
    f = Follower([[3, 4, 0]], P)
    _, theta, _ = f.step(0.0, 0.0, 0.0, DT)
    assert theta == pytest.approx(math.atan2(4, 3), abs=1e-15)
    f = Follower([[0, 1, 0]], P)
    _, theta, _ = f.step(0.0, 0.0, math.pi / 2, DT)  # straight ahead of a platform facing +y
    assert theta == pytest.approx(0.0, abs=1e-15)
    f = Follower([[-1, 0, 0]], P)
    _, theta, _ = f.step(0.0, 0.0, math.pi / 2, DT)  # target behind-left -> to the platform's left
    assert theta == pytest.approx(math.pi / 2, abs=1e-15)


def test_speed_ramps_down_linearly_inside_r_slow() -> None:
    f = Follower([[1, 0, 0]], P)
    for _ in range(100):
        f.step(0.0, 0.0, 0.0, DT)  # at full speed, far away
    for dist in (0.08, 0.05, 0.02):
        speed, _, _ = f.step(1.0 - dist, 0.0, 0.0, DT)
        assert speed == pytest.approx(0.3 * dist / 0.10, abs=1e-12)


def test_after_a_slow_zone_the_speed_climbs_again_from_where_it_was() -> None:
    f = Follower([[0, 0, 0], [0.5, 0, 0], [2, 0, 0]], P)
    for _ in range(100):
        f.step(0.0, 0.0, 0.0, DT)
    slow, _, _ = f.step(0.49, 0.0, 0.0, DT)          # 1 cm out: 0.03 m/s
    assert slow == pytest.approx(0.03, abs=1e-12)
    speed, _, _ = f.step(0.495, 0.0, 0.0, DT)        # inside r_new: next target, ramp from 0.03
    assert f.index == 2
    assert speed == pytest.approx(0.03 + 0.005, abs=1e-12)


def test_turn_rate_ramps_up_and_down_with_the_heading_error() -> None:
    f = Follower([[0, 0, 1.0]], P)
    rates = [f.step(0.0, 0.0, 0.0, DT)[2] for _ in range(60)]
    assert rates == pytest.approx([min(0.02 * k, 1.0) for k in range(1, 61)], abs=1e-12)
    rate = f.step(0.0, 0.0, 0.9, DT)[2]              # 0.1 rad left, psi_slow 0.2
    assert rate == pytest.approx(1.0 * 0.1 / 0.2, abs=1e-12)


def test_turning_the_other_way_restarts_the_rate_ramp() -> None:
    f = Follower([[0, 0, 1.0]], P)
    for _ in range(60):
        f.step(0.0, 0.0, 0.0, DT)
    rate = f.step(0.0, 0.0, 1.3, DT)[2]              # overshot: turn back, from zero
    assert rate == pytest.approx(-0.02, abs=1e-12)


def test_switches_only_when_position_and_heading_are_both_inside() -> None:
    f = Follower([[0, 0, 0], [1, 0, 0.5], [2, 0, 0.5]], P)
    f.step(0.0, 0.0, 0.0, DT)
    assert f.index == 1
    f.step(0.995, 0.0, 0.0, DT)          # position inside r_new, heading 0.5 rad off
    assert f.index == 1
    f.step(0.995, 0.0, 0.49, DT)         # both inside
    assert f.index == 2
    f.step(1.5, 0.0, 0.49, DT)           # heading inside, position not
    assert f.index == 2


def test_stops_at_the_end_of_the_list() -> None:
    f = Follower([[0, 0, 0], [1, 0, 0]], P)
    assert f.step(0.0, 0.0, 0.0, DT)[0] > 0.0
    assert f.step(1.0, 0.0, 0.0, DT) == (0.0, 0.0, 0.0)
    assert f.finished
    assert f.target == (1.0, 0.0, 0.0)
    assert f.step(0.5, 0.0, 0.0, DT) == (0.0, 0.0, 0.0)  # stays stopped
    f.reset()
    assert not f.finished and f.index == 0


def test_headings_are_unwrapped_so_360_deg_is_one_full_turn() -> None:
    targets = [[0, 0, math.radians(a)] for a in (0, 90, 180, 270, 360)]
    f = Follower(targets, P)
    psi, turned = 0.0, 0.0
    for _ in range(5000):
        if f.finished:
            break
        rate = f.step(0.0, 0.0, math.remainder(psi, 2 * math.pi), DT)[2]  # odometry wraps
        psi += rate * DT
        turned += abs(rate) * DT
    assert f.finished
    assert psi == pytest.approx(2 * math.pi, abs=P.psi_new_rad)
    assert turned == pytest.approx(2 * math.pi, abs=P.psi_new_rad)  # never turned back


def test_continuous_heading_follows_a_wrapping_estimate() -> None:
    f = Follower([[0, 0, 0]], P)
    values = [f.heading(a) for a in (3.1, -3.1, -2.0, 3.0)]
    assert values == pytest.approx([3.1, 2 * math.pi - 3.1, 2 * math.pi - 2.0, 3.0], abs=1e-12)


def test_saturation_limit_scales_speed_and_rate_together() -> None:
    calls: list[tuple[float, float, float]] = []

    def half(v: float, theta: float, rate: float) -> float:
        calls.append((v, theta, rate))
        return 0.5

    f = Follower([[1, 0, 1.0]], P, limit=half)
    v, _, rate = f.step(0.0, 0.0, 0.0, DT)
    assert (v, rate) == pytest.approx((0.0025, 0.01), abs=1e-15)
    v, _, rate = f.step(0.0, 0.0, 0.0, DT)          # ramps from what was commanded
    assert (v, rate) == pytest.approx(((0.0025 + 0.005) / 2, (0.01 + 0.02) / 2), abs=1e-15)
    assert calls[0] == pytest.approx((0.005, 0.0, 0.02))


def test_bad_parameters_and_points_are_refused() -> None:
    with pytest.raises(ParameterError, match=r"r_new_m = 0"):
        FollowerParams(r_new_m=0)
    with pytest.raises(ParameterError, match=r"speed_max_mps = nan"):
        FollowerParams(speed_max_mps=math.nan)
    with pytest.raises(ParameterError, match=r"shape \(2,\)"):
        Follower([1, 2], P)
    with pytest.raises(ParameterError, match="finite"):
        Follower([[0, 0, math.inf]], P)


def _drive(f: Follower, start: tuple[float, float, float], steps: int) -> list[tuple[float, ...]]:
    """An ideal plant: the estimate moves exactly as commanded (exact arc not needed here)."""
    x, y, psi = start
    log = []
    for _ in range(steps):
        v, theta, rate = f.step(x, y, psi, DT)
        x += v * math.cos(psi + theta) * DT
        y += v * math.sin(psi + theta) * DT
        psi += rate * DT
        log.append((x, y, psi, v, rate))
        if f.finished:
            break
    return log


@settings(deadline=None, max_examples=25)
@given(st.lists(st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(-7, 7)),
                min_size=1, max_size=5))
def test_reaches_every_via_point_within_limits(points: list[tuple[float, float, float]]) -> None:
    targets = [(0.0, 0.0, 0.0), *points]
    f = Follower(targets, P)
    log = _drive(f, (0.0, 0.0, 0.0), 200_000)
    assert f.finished
    x, y, psi = log[-1][:3] if log else (0.0, 0.0, 0.0)
    tx, ty, tpsi = targets[-1]
    assert math.hypot(tx - x, ty - y) <= P.r_new_m + 1e-12
    assert abs(tpsi - psi) <= P.psi_new_rad + 1e-12
    prev_v = 0.0
    for *_, v, rate in log:
        assert 0.0 <= v <= P.speed_max_mps + 1e-12
        assert abs(rate) <= P.turn_rate_max_radps + 1e-12
        assert v - prev_v <= P.accel_mps2 * DT + 1e-12
        prev_v = v


def test_heading_lead_aims_with_the_heading_expected_ahead() -> None:
    lead = FollowerParams(turn_rate_max_radps=1.0, turn_accel_radps2=2.0, heading_lead_s=0.02)
    f = Follower([[1, 1, 3.0]], lead)
    _, theta, rate = f.step(0.0, 0.0, 0.0, DT)
    assert rate == pytest.approx(0.02, abs=1e-15)
    assert theta == pytest.approx(math.pi / 4 - 0.02 * 0.02, abs=1e-15)
    paper = Follower([[1, 1, 3.0]], replace(lead, heading_lead_s=0.0))
    assert paper.step(0.0, 0.0, 0.0, DT)[1] == pytest.approx(math.pi / 4, abs=1e-15)
    with pytest.raises(ParameterError, match=r"heading_lead_s = -0.1"):
        FollowerParams(heading_lead_s=-0.1)
