"""Parameter dataclasses: SPEC defaults, coercion and clear errors."""

from __future__ import annotations

import dataclasses

import pytest

from fuzzynav.errors import ParameterError
from fuzzynav.robot.params import (
    AssemblyKind,
    DriveParams,
    OdometryScheme,
    PlatformGeometry,
    PlatformParams,
    SensorParams,
)


def test_defaults_are_the_spec_defaults() -> None:
    p = PlatformParams()
    assert p.kind is AssemblyKind.LONGITUDINAL
    assert p.nominal.wheel_radius_m == (0.10, 0.10, 0.10)
    assert p.nominal.centre_distance_m == (0.35, 0.35, 0.35)
    assert p.nominal.wheel_spacing_m == (0.22, 0.22, 0.22)
    assert p.drives == DriveParams(w_max_rad_s=10.0, tau_s=0.020)
    assert p.sensors.tach_scale_bias == (0.005, 0.005, 0.005)
    assert p.loop_period_s == 0.01
    assert (p.v_max_m_s, p.psidot_max_rad_s) == (0.5, 1.0)
    assert p.odometry is OdometryScheme.MIDPOINT
    assert p.true_geometry is p.nominal


def test_scalars_apply_to_all_three_assemblies() -> None:
    g = PlatformGeometry(wheel_radius_m=0.12, centre_distance_m=[0.3, 0.31, 0.32])  # type: ignore[arg-type]
    assert g.wheel_radius_m == (0.12, 0.12, 0.12)
    assert g.centre_distance_m == (0.3, 0.31, 0.32)
    with pytest.raises(dataclasses.FrozenInstanceError):
        g.wheel_radius_m = (1.0, 1.0, 1.0)  # type: ignore[misc]


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: PlatformGeometry(wheel_radius_m=(0.1, 0.1)),
         r"wheel_radius_m: expected 3 values"),
        (lambda: PlatformGeometry(wheel_radius_m=-0.1),
         r"wheel_radius_m: expected positive finite"),
        (lambda: PlatformGeometry(centre_distance_m=0.1, wheel_spacing_m=0.22),
         r"wheel_spacing_m: expected d/2 < centre_distance_m .* got d = 0.22 m with Lc = 0.1 m"),
        (lambda: PlatformGeometry(direction_error_rad="x"),
         r"direction_error_rad: expected numbers"),
        (lambda: DriveParams(w_max_rad_s=0.0), r"w_max_rad_s: expected > 0, but got 0.0"),
        (lambda: DriveParams(tau_s=-1.0), r"tau_s: expected >= 0, but got -1.0"),
        (lambda: SensorParams(tach_noise_std_rad_s=-1.0), r"tach_noise_std_rad_s: expected >= 0"),
        (lambda: SensorParams(encoder_counts_per_rev=0),
         r"encoder_counts_per_rev: expected an integer >= 1"),
        (lambda: SensorParams(tach_scale_bias=-1.0), r"tach_scale_bias: expected > -1"),
        (lambda: PlatformParams(kind="lateral"),
         r"kind: expected an AssemblyKind, but got 'lateral'"),
        (lambda: PlatformParams(loop_period_s=0.0), r"loop_period_s: expected > 0, but got 0.0"),
    ],
)
def test_bad_values_are_refused_with_the_field_name(make: object, message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        make()  # type: ignore[operator]


def test_ideal_sensors_have_no_bias_and_no_noise() -> None:
    s = SensorParams.ideal()
    assert s.tach_scale_bias == (0.0, 0.0, 0.0)
    assert s.tach_noise_std_rad_s == 0.0
    assert s.encoder_counts_per_rev is None
