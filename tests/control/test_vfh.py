"""The VFH+ baseline: histogram weights and spread, valleys, direction, speed, hysteresis."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fuzzynav import ParameterError, RunConfig
from fuzzynav.control.vfh import VFHController, VFHParams, _valleys, make_vfh

CFG = RunConfig()
MAX = CFG.sonar.max_range_m


def _full(vfh: VFHController, ranges: list[float]) -> None:
    vfh.sense(range(24), ranges)


def test_density_of_one_echo_by_hand() -> None:
    vfh = VFHController((10.0, 0.0), CFG)
    ranges = [MAX] * 24
    ranges[6] = 1.2                                   # the +y transducer (90 deg)
    _full(vfh, ranges)
    h = vfh.density()
    p = VFHParams()
    d = 1.2 + 0.30
    weight = ((p.window_m - d) / (p.window_m - 0.45)) ** 2
    spread_deg = math.degrees(math.asin((0.45 + p.safety_m) / d)) + 2.5
    for k in range(72):
        centre = 5.0 * k + 2.5
        inside = abs(centre - 90.0) <= spread_deg
        assert h[k] == pytest.approx(weight if inside else 0.0), k
    assert (h > 0).sum() == 10                       # 90 +- 24.0 deg: centres 67.5..112.5


def test_echoes_beyond_the_window_weigh_nothing_and_the_largest_wins() -> None:
    vfh = VFHController((10.0, 0.0), CFG)
    ranges = [MAX] * 24
    ranges[0], ranges[1] = 3.0, 0.5                  # 3.3 m: out of the 1.6 m window
    _full(vfh, ranges)
    h = vfh.density()
    assert h[0] == pytest.approx(((1.6 - 0.8) / 1.15) ** 2)   # 0 deg: reached by #1's spread
    assert h[36] == 0.0


def test_valleys_wrap_round() -> None:
    blocked = np.array([False, False, True, True, False, False, False, False])
    assert _valleys(blocked) == [(4, 6)]             # 4..7 then 0, 1
    assert _valleys(np.array([True, False, True, False])) == [(1, 1), (3, 1)]
    assert _valleys(np.ones(5, dtype=bool)) == []


def test_waits_for_the_whole_ring_then_heads_for_a_free_goal_at_full_speed() -> None:
    vfh = make_vfh((5.0, 5.0), CFG, np.random.default_rng(0))
    vfh.sense(range(12), [MAX] * 12)
    assert vfh.act(0.0, 0.0, 0.0, 0.0) == (0.0, 0.0, 0.0)
    vfh.sense(range(12, 24), [MAX] * 12)
    v, theta, rate = vfh.act(0.1, 0.0, 0.0, math.pi / 2)
    assert (v, rate) == (CFG.platform.v_max_m_s, 0.0)
    assert theta == pytest.approx(-math.pi / 4)      # 45 deg in the world, body at 90 deg
    assert vfh.act(0.2, 1.0, 1.0, 0.0) == (v, theta, rate)   # held until new readings


def test_a_wall_across_the_goal_sends_it_round_and_slows_it() -> None:
    vfh = VFHController((10.0, 0.0), CFG)
    ranges = [MAX] * 24
    for i in (22, 23, 0, 1, 2):                      # -30..30 deg: an obstacle 0.8 m ahead
        ranges[i] = 0.5
    _full(vfh, ranges)
    v, theta, _ = vfh.act(0.0, 0.0, 0.0, 0.0)
    d = 0.8
    assert vfh.density()[0] > VFHParams().high       # blocked ahead
    enlarged = math.asin(0.55 / d) + math.radians(30.0)
    assert abs(theta) > enlarged                     # outside the blocked arc
    assert abs(theta) < enlarged + math.radians(10.0 + 40.0 + 5.0)  # a border + half wide
    assert 0.0 < v <= CFG.platform.v_max_m_s


def test_blocked_all_round_it_stops() -> None:
    vfh = VFHController((10.0, 0.0), CFG)
    _full(vfh, [0.3] * 24)
    assert vfh.act(0.0, 0.0, 0.0, 0.0) == (0.0, 0.0, 0.0)


def test_hysteresis_keeps_a_sector_between_the_thresholds() -> None:
    params = VFHParams()
    vfh = VFHController((10.0, 0.0), CFG, params)
    ranges = [MAX] * 24

    def at(weight: float) -> float:                  # the range that gives this weight
        return params.window_m - math.sqrt(weight) * (params.window_m - 0.45) - 0.30

    ranges[6] = at(0.6)                              # above high: blocked
    _full(vfh, ranges)
    vfh.act(0.0, 0.0, 0.0, 0.0)
    assert vfh.blocked[18]
    ranges[6] = at(0.38)                             # between low and high: still blocked
    _full(vfh, ranges)
    vfh.act(0.1, 0.0, 0.0, 0.0)
    assert vfh.blocked[18]
    ranges[6] = at(0.2)                              # below low: free again
    _full(vfh, ranges)
    vfh.act(0.2, 0.0, 0.0, 0.0)
    assert not vfh.blocked[18]


def test_bad_params_are_refused_together() -> None:
    with pytest.raises(ParameterError, match=r"sectors: expected > 0.*low, high: expected"):
        VFHParams(sectors=0, low=0.8, high=0.5)
