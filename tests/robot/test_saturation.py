"""The public saturation factor: the paper's scale, for the contacts reported right now."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.robot.contacts import lever_arms
from fuzzynav.robot.kinematics import shaft_speeds
from fuzzynav.robot.params import (
    AssemblyKind,
    DriveParams,
    PlatformGeometry,
    PlatformParams,
    SensorParams,
)
from fuzzynav.robot.platform import Platform
from fuzzynav.robot.platform_batch import PlatformBatch
from fuzzynav.sim.plant import PlatformPlant

LONG = AssemblyKind.LONGITUDINAL
PARAMS = PlatformParams(sensors=SensorParams.ideal(), drives=DriveParams(tau_s=0.0))
SPEED = st.floats(-1.0, 1.0, allow_nan=False)


def _independent_factor(p: Platform, v: tuple[float, float, float]) -> float:
    """min(1, w_max / max|w|) from eq. 10 with the lever arms of the reported contacts."""
    arms = lever_arms(p.params.nominal, p.params.kind, p.estimate.contact_state)
    w_max = float(np.max(np.abs(shaft_speeds(*v, 0.1, arms))))
    return 1.0 if w_max == 0.0 else min(1.0, 10.0 / w_max)  # a subnormal command: w underflows


@settings(deadline=None, max_examples=60)
@given(vx=SPEED, vy=SPEED, rate=st.floats(-4.0, 4.0), phase=st.floats(0.0, 6.3))
def test_factor_is_the_papers_scale_for_the_reported_contacts(
    vx: float, vy: float, rate: float, phase: float
) -> None:
    p = Platform(PARAMS, None, shaft_angles_rad=(phase, 2.0 * phase, 0.5))
    for _ in range(3):  # move on, so that the reported contacts are some state
        p.step(0.1, 0.0, 0.5)
    if max(abs(vx), abs(vy), abs(rate)) == 0.0:
        assert p.saturation_factor(vx, vy, rate) == 1.0
        return
    assert p.saturation_factor(vx, vy, rate) == pytest.approx(
        _independent_factor(p, (vx, vy, rate)), rel=1e-13)


def test_pure_rotation_factor_depends_on_the_wheels_that_touch() -> None:
    # wheel A (inner, L = 0.24 m) of every assembly at φ = π/2, wheel B (outer, 0.46 m) at 0
    inner = Platform(PARAMS, None, shaft_angles_rad=(math.pi / 2,) * 3)
    outer = Platform(PARAMS, None, shaft_angles_rad=(0.0, 0.0, 0.0))
    assert inner.estimate.contact_state == 7 and outer.estimate.contact_state == 0
    rate = 5.0  # needs w = 5 L / R: 12 rad/s inner, 23 rad/s outer
    assert inner.saturation_factor(0.0, 0.0, rate) == pytest.approx(10.0 * 0.1 / (rate * 0.24))
    assert outer.saturation_factor(0.0, 0.0, rate) == pytest.approx(10.0 * 0.1 / (rate * 0.46))
    assert inner.saturation_factor(0.0, 0.0, 1.0) == 1.0  # 2.4 rad/s: below the limit


def test_step_scales_the_command_by_exactly_the_factor() -> None:
    v = (0.8, -0.5, 4.0)
    a = Platform(PARAMS, None, shaft_angles_rad=(0.3, 1.9, 2.2))
    b = Platform(PARAMS, None, shaft_angles_rad=(0.3, 1.9, 2.2))
    k = a.saturation_factor(*v)
    assert k < 1.0
    a.step(*v)
    b.step(k * v[0], k * v[1], k * v[2])  # pre-scaled: no saturation left to apply
    np.testing.assert_allclose(a.command, b.command, rtol=1e-14)
    assert max(abs(c) for c in a.command) == pytest.approx(10.0)


def test_polar_factor_and_the_tracking_plant_use_the_same_scale() -> None:
    p = Platform(PARAMS, None, shaft_angles_rad=(0.3, 1.9, 2.2))
    speed, theta, rate = 1.2, 2.1, -3.0
    cartesian = p.saturation_factor(speed * math.cos(theta), speed * math.sin(theta), rate)
    assert p.saturation_factor_polar(speed, theta, rate) == cartesian
    assert PlatformPlant(p).saturation_factor(speed, theta, rate) == cartesian
    assert cartesian < 1.0


def test_batch_factor_matches_single_platforms() -> None:
    rng = np.random.default_rng(5)
    angles = rng.uniform(0.0, 6.0, (8, 3))
    commands = rng.uniform(-1.0, 1.0, (8, 3)) * [0.8, 0.8, 4.0]
    batch = PlatformBatch(PARAMS, 8, None, shaft_angles_rad=angles)
    singles = [Platform(PARAMS, None, shaft_angles_rad=tuple(a)) for a in angles]
    factors = batch.saturation_factor(*commands.T)
    expected = [p.saturation_factor(*c) for p, c in zip(singles, commands, strict=True)]
    np.testing.assert_allclose(factors, expected, rtol=1e-14)
    assert 0.0 < min(expected) < 1.0 == max(expected)  # both regimes covered


def test_factor_uses_the_nominal_geometry_not_the_true_one() -> None:
    true = PlatformGeometry(wheel_radius_m=(0.12,) * 3, centre_distance_m=(0.40,) * 3)
    p = Platform(PlatformParams(true=true, sensors=SensorParams.ideal()), None)
    q = Platform(PlatformParams(sensors=SensorParams.ideal()), None)
    assert p.saturation_factor(0.5, 0.5, 3.0) == q.saturation_factor(0.5, 0.5, 3.0)
    assert p.params.kind is LONG
