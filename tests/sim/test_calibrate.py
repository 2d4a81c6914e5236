"""The calibration: the procedure's placement, the estimator against the hidden truth, files."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely

from fuzzynav.calibfile import calibration_yaml, load_calibration
from fuzzynav.errors import CalibrationFileError, ParameterError
from fuzzynav.robot.calibration import (
    Calibration,
    deviation_vector,
    effective_geometry,
    geometry_from_deviations,
    parameter_names,
)
from fuzzynav.robot.params import AssemblyKind, PlatformGeometry, PlatformParams, SensorParams
from fuzzynav.sim.calibrate import CalibrationResult, calibrate, true_deviations
from fuzzynav.sim.calibration_procedure import place_strip, procedure_paths
from fuzzynav.world.model import World

LAT, LON = AssemblyKind.LATERAL, AssemblyKind.LONGITUDINAL
ROOM = World("room", (0.0, 0.0, 5.0, 3.0))


def _platform(kind: AssemblyKind) -> PlatformParams:
    true = PlatformGeometry(wheel_radius_m=(0.1003, 0.0998, 0.1001),
                            centre_distance_m=(0.351, 0.349, 0.3505),
                            direction_error_rad=(0.0, math.radians(0.15), math.radians(-0.1)))
    sensors = SensorParams(tach_scale_bias=(0.002, -0.001, 0.0), tach_noise_std_rad_s=0.01)
    return PlatformParams(kind=kind, true=true, sensors=sensors)


@pytest.fixture(scope="module")
def lateral() -> CalibrationResult:
    return calibrate(_platform(LAT), ROOM, seed=3, leg_m=3.0)


def test_deviations_round_trip_and_effective_radius() -> None:
    nominal = PlatformGeometry()
    x = np.arange(12) * 1e-4
    geometry = geometry_from_deviations(x, nominal, LON)
    assert geometry.wheel_radius_m[1] == pytest.approx(0.1 * 1.0001)
    assert geometry.direction_error_rad[2] == pytest.approx(11e-4)
    np.testing.assert_allclose(deviation_vector(geometry, nominal, LON), x, atol=1e-15)
    assert len(parameter_names(LAT)) == 9  # no wheel spacing for lateral assemblies
    eff = effective_geometry(nominal, SensorParams(tach_scale_bias=(0.01, 0.0, -0.01)))
    assert eff.wheel_radius_m == pytest.approx((0.1 / 1.01, 0.1, 0.1 / 0.99))


def test_apply_keeps_the_truth_and_refuses_the_other_kind() -> None:
    cal = Calibration(LAT, PlatformGeometry(wheel_radius_m=0.099))
    params = cal.apply(PlatformParams(kind=LAT))
    assert params.nominal.wheel_radius_m == (0.099,) * 3
    assert params.true_geometry.wheel_radius_m == (0.1,) * 3  # true was nominal: kept
    with pytest.raises(ParameterError, match="for a lateral platform, but the platform is "
                                             "longitudinal"):
        cal.apply(PlatformParams(kind=LON))


def test_the_procedure_fits_the_room_or_is_refused_with_the_room_it_needs() -> None:
    strip = place_strip(ROOM, length_m=3.0)
    assert (strip.x_m, strip.y_m, strip.angle_rad) == (1.0, 1.5, 0.0)
    paths = procedure_paths(strip)
    assert len(paths) == 30  # 24 legs, 2 spins, 4 spin-lines
    assert place_strip(ROOM).length_m == 3.75  # the longest that fits: 5 m - 2 x 0.55 m
    turns = [abs(p.points[-1, 2] - p.points[0, 2]) / (2 * math.pi) for p in paths]
    assert sorted(set(np.round(turns, 9))) == [0.0, 2.5]
    with pytest.raises(ParameterError, match=r"needs a free straight strip 4.10 m long and "
                                             r"1.10 m wide \(legs of at least 3 m"):
        place_strip(World("box", (0.0, 0.0, 4.0, 4.0),
                          obstacles=shapely.box(1.8, 1.0, 2.2, 3.0)))


def test_the_estimate_finds_the_hidden_effective_geometry(lateral: CalibrationResult) -> None:
    truth = true_deviations(_platform(LAT))
    z = (lateral.deviations - truth) / lateral.deviation_std
    assert np.all(np.abs(z) < 4.0), dict(zip(lateral.parameter_names, z, strict=True))
    radii = slice(0, 3)  # well observed: a few hundredths of a percent
    assert np.all(lateral.deviation_std[radii] < 5e-4)
    np.testing.assert_allclose(lateral.deviations[radii], truth[radii], atol=1e-3)
    assert 0.5 < lateral.residual_rms < 3.0


def test_the_calibration_cuts_the_dead_reckoning_error(lateral: CalibrationResult) -> None:
    from fuzzynav.control.paths import ViaPointPath
    from fuzzynav.sim.track import run_tracking

    path = ViaPointPath("zigzag", np.array([[0, 0, 0], [6, 1, 0], [0, 2, 0], [6, 3, 0]]))
    real = _platform(LAT)
    before = run_tracking(path, real, seed=9).summary["odometry_error_m"]
    after = run_tracking(path, lateral.calibration.apply(real), seed=9).summary
    assert after["odometry_error_m"] < before / 3.0


def test_calibration_file_round_trip(lateral: CalibrationResult, tmp_path: Path) -> None:
    file = tmp_path / "cal.yaml"
    file.write_text(calibration_yaml(lateral.calibration, {"seed": 3}))
    loaded = load_calibration(file, kind=LAT)
    for name in ("wheel_radius_m", "centre_distance_m", "direction_error_rad"):
        np.testing.assert_allclose(getattr(loaded.geometry, name),
                                   getattr(lateral.calibration.geometry, name), rtol=1e-8,
                                   atol=1e-12)
        np.testing.assert_allclose(loaded.std[name], lateral.calibration.std[name], rtol=1e-8)
    with pytest.raises(CalibrationFileError, match=r"cal.yaml:4:13: calibration.assembly: "
                                                   r"expected a calibration for the "
                                                   r"longitudinal platform"):
        load_calibration(file, kind=LON)


@pytest.mark.parametrize(("text", "message"), [
    ("calibration: {assembly: lateral, wheel_radius_m: [0.1, 0.1, 0.1], "
     "direction_error_deg: [0, 0, 0]}\n",
     r"1:14: calibration: missing required key 'centre_distance_m'"),
    ("calibration: {assembly: longitudinal, wheel_radius_m: [0.1, 0.1, 0.1], "
     "centre_distance_m: [0.35, 0.35, 0.35], direction_error_deg: [0, 0, 0]}\n",
     r"calibration: missing required key 'wheel_spacing_m'"),
    ("calibration: {assembly: lateral, wheel_radius_m: [0.1, 0.1], centre_distance_m: "
     "[0.35, 0.35, 0.35], direction_error_deg: [0, 0, 0], sonar: 1}\n",
     r"calibration.wheel_radius_m: expected at least 3 items|sonar"),
])
def test_bad_calibration_files_are_located(tmp_path: Path, text: str, message: str) -> None:
    file = tmp_path / "bad.yaml"
    file.write_text(text)
    with pytest.raises(CalibrationFileError, match=message):
        load_calibration(file)

