"""Tracking runs: determinism, the summary against independent sums, saturation, physics."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.control.follower import FollowerParams
from fuzzynav.control.paths import ViaPointPath, load_via_points
from fuzzynav.robot.kinematics import shaft_speeds
from fuzzynav.robot.params import AssemblyKind, PlatformParams, SensorParams
from fuzzynav.robot.platform import Platform
from fuzzynav.sim.loop import Outcome
from fuzzynav.sim.plant import PLANT_COLUMNS, PlatformPlant
from fuzzynav.sim.track import realistic_platform, run_tracking

TRAJECTORIES = Path(__file__).resolve().parents[2] / "worlds" / "trajectories"
LAT, LON = AssemblyKind.LATERAL, AssemblyKind.LONGITUDINAL


def _ideal(kind: AssemblyKind) -> PlatformParams:
    return PlatformParams(kind=kind, sensors=SensorParams.ideal())


def _square() -> ViaPointPath:
    return load_via_points(TRAJECTORIES / "square.yaml")


def test_same_seed_same_trace_bit_for_bit() -> None:
    a = run_tracking(_square(), realistic_platform(LON), seed=7)
    b = run_tracking(_square(), realistic_platform(LON), seed=7)
    c = run_tracking(_square(), realistic_platform(LON), seed=8)
    assert a.trace.data.tobytes() == b.trace.data.tobytes()
    assert a.summary == b.summary
    assert a.trace.data.shape != c.trace.data.shape or not np.array_equal(a.trace.data,
                                                                           c.trace.data)


def _brute_distance(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    best = np.full(len(points), np.inf)
    for a, b in itertools.pairwise(line):
        ab = b - a
        t = np.clip(((points - a) @ ab) / max(ab @ ab, 1e-300), 0.0, 1.0)
        best = np.minimum(best, np.hypot(*(points - (a + t[:, None] * ab)).T))
    return best


def test_summary_against_independent_computations() -> None:
    path = _square()
    result = run_tracking(path, realistic_platform(LON), seed=3)
    s, tr = result.summary, result.trace
    assert result.outcome is Outcome.PATH_FINISHED and s["outcome"] == "path_finished"
    x, y, psi = tr.column("x_m"), tr.column("y_m"), tr.column("psi_rad")
    ex, ey, epsi = tr.column("est_x_m"), tr.column("est_y_m"), tr.column("est_psi_rad")
    assert s["path_length_m"] == pytest.approx(4.0, abs=1e-12)
    assert s["duration_s"] == pytest.approx((tr.rows - 1) * 0.01, abs=1e-9)
    assert s["steps"] == tr.rows - 1
    assert s["end_error_m"] == pytest.approx(math.hypot(x[-1], y[-1]), abs=1e-15)
    assert s["odometry_error_m"] == pytest.approx(math.hypot(x[-1] - ex[-1], y[-1] - ey[-1]),
                                                  abs=1e-15)
    brute = _brute_distance(np.column_stack([x, y]), path.points[:, :2])
    assert s["max_tracking_error_m"] == pytest.approx(brute.max(), abs=1e-12)
    assert s["rotation_commanded_deg"] == pytest.approx(360.0, abs=1e-12)
    assert s["rotation_error_deg"] == pytest.approx(math.degrees(psi[-1] - psi[0]) - 360.0,
                                                    abs=1e-9)
    assert s["rotation_error_pct"] == pytest.approx(abs(s["rotation_error_deg"]) / 3.6, abs=1e-9)
    assert s["heading_odometry_error_deg"] == pytest.approx(math.degrees(epsi[-1] - psi[-1]))
    assert s["via_points_reached"] == 5 == s["via_points"]
    assert s["travelled_m"] == pytest.approx(np.sum(np.hypot(np.diff(x), np.diff(y))))


def test_trace_holds_truth_estimate_target_commands_and_contacts() -> None:
    result = run_tracking(_square(), realistic_platform(LON), seed=1)
    frame = result.trace.frame()
    for name in (*PLANT_COLUMNS, "time_s", "cmd_speed_m_s", "cmd_theta_rad",
                 "cmd_psidot_rad_s", "target_x_m", "target_y_m", "target_psi_rad",
                 "target_index"):
        assert name in frame.columns
    assert frame["contact_state"].dtype == np.int64
    assert set(frame["contact_state"].unique()) <= set(range(8))
    assert frame["contact_state"].nunique() > 1      # longitudinal: the contacts switch
    assert frame["target_index"].is_monotonic_increasing
    # The run ends at rest: the last rows hold the stop command and still shafts.
    tail = frame.tail(3)
    assert (tail["cmd_speed_m_s"] == 0.0).all()
    assert np.abs(tail[["w1_rad_s", "w2_rad_s", "w3_rad_s"]].to_numpy()).max() < 1e-2


def test_ideal_platform_tracks_to_the_follower_tolerance() -> None:
    path = _square()
    lat = run_tracking(path, _ideal(LAT), seed=0).summary
    # Ideal sensors, lateral: only the paper's rectangle-rule integration of the tachometers.
    assert lat["odometry_error_m"] < 1e-5
    assert lat["end_error_m"] <= path.params.r_new_m + 1e-3   # + the coasting of the stop
    assert abs(lat["rotation_error_deg"]) <= math.degrees(path.params.psi_new_rad) + 0.01
    # Longitudinal: the contact switches, seen at loop instants only, add odometry error.
    lon = run_tracking(path, _ideal(LON), seed=0).summary
    assert 1e-4 < lon["odometry_error_m"] < 0.01
    assert lon["end_error_m"] <= path.params.r_new_m + lon["odometry_error_m"] + 1e-3


def test_saturation_factor_is_what_the_platform_applies() -> None:
    robot = Platform(_ideal(LAT))
    plant = PlatformPlant(robot)
    speed, theta, rate = 0.4, 0.3, 2.5   # needs more than w_max = 10 rad/s
    factor = plant.saturation_factor(speed, theta, rate)
    w = shaft_speeds(speed * math.cos(theta), speed * math.sin(theta), rate, 0.10,
                     [0.35, 0.35, 0.35])
    assert factor == pytest.approx(10.0 / np.max(np.abs(w)), rel=1e-12)
    plant.step(speed, theta, rate)
    np.testing.assert_allclose(robot.command, w * factor, rtol=1e-12)
    assert plant.saturation_factor(0.1, 0.0, 0.0) == 1.0


def test_spin_while_translating_is_decoupled() -> None:
    """Fig. 12: a straight 3 m line with two full turns on the way."""
    path = load_via_points(TRAJECTORIES / "spin-line.yaml")
    s = run_tracking(path, _ideal(LAT), seed=0).summary
    assert s["rotation_true_deg"] == pytest.approx(720.0, abs=1.5)
    assert s["max_tracking_error_m"] < 0.01 * s["path_length_m"]


def test_longitudinal_fast_spins_lose_more_rotation_than_lateral() -> None:
    """The paper: contact switches seen at 100 Hz only hurt the longitudinal assembly."""
    spin = ViaPointPath("spin", np.array([[0, 0, 0], [0, 0, 10 * 2 * math.pi]]),
                        FollowerParams(turn_rate_max_radps=2.5, turn_accel_radps2=5.0))
    noiseless = SensorParams.ideal()
    err = {kind: abs(run_tracking(spin, PlatformParams(kind=kind, sensors=noiseless),
                                  seed=2).summary["heading_odometry_error_deg"])
           for kind in (LAT, LON)}
    # Lateral: only the integration of lagging tachometer speeds (~1e-3 deg in 3600 deg).
    assert err[LAT] < 0.01
    assert err[LON] > 20 * err[LAT]


def test_time_limit_truncates() -> None:
    result = run_tracking(_square(), realistic_platform(LAT), seed=0, time_limit_s=1.0)
    assert result.outcome is Outcome.TIME_LIMIT
    assert result.summary["steps"] == 100
    assert result.summary["via_points_reached"] < 5


@pytest.mark.parametrize("path", sorted(TRAJECTORIES.glob("*.yaml")), ids=lambda p: p.stem)
def test_every_shipped_trajectory_runs_to_its_end(path: Path) -> None:
    via = load_via_points(path)
    kind = AssemblyKind(via.assembly)
    result = run_tracking(via, realistic_platform(kind), seed=0)
    assert result.outcome is Outcome.PATH_FINISHED
    s = result.summary
    assert s["via_points_reached"] == s["via_points"]
    # Pure translation ends within 1 % of the length; 8 fast turns on 4 m (spin-fast,
    # longitudinal) within 2 %: the heading errors of the spins bend the translation.
    assert s["end_error_m"] < 0.02 * s["path_length_m"]
    assert s["max_tracking_error_m"] < 0.03 * s["path_length_m"]
