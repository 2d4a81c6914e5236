"""One platform: drives, truth with exact switch instants, sensing, dead reckoning."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fuzzynav.errors import ParameterError
from fuzzynav.robot.contacts import contact_sector_scalar, lever_arms
from fuzzynav.robot.kinematics import body_velocity, shaft_speeds
from fuzzynav.robot.params import (
    AssemblyKind,
    DriveParams,
    OdometryScheme,
    PlatformGeometry,
    PlatformParams,
    SensorParams,
)
from fuzzynav.robot.platform import Platform
from fuzzynav.robot.trace import PlatformTrace

IDEAL = SensorParams.ideal()
LAT = AssemblyKind.LATERAL
LONG = AssemblyKind.LONGITUDINAL


def _params(**changes: object) -> PlatformParams:
    return dataclasses.replace(PlatformParams(sensors=IDEAL), **changes)  # type: ignore[arg-type]


def _run(p: Platform, command: tuple[float, float, float], n: int) -> dict[str, np.ndarray]:
    trace = PlatformTrace(p)
    trace.record()
    for _ in range(n):
        p.step(*command)
        trace.record()
    return trace.to_arrays()


def _arc(pose: np.ndarray, v: tuple[float, float, float], t: float) -> np.ndarray:
    """Independent closed form: ∫ R(ψ0 + ω s) (vx, vy) ds, without the chord formula."""
    x, y, psi = pose
    vx, vy, om = v
    if abs(om) < 1e-12:
        ic, is_ = math.cos(psi) * t, math.sin(psi) * t
    else:
        ic = (math.sin(psi + om * t) - math.sin(psi)) / om
        is_ = (math.cos(psi) - math.cos(psi + om * t)) / om
    return np.array([x + vx * ic - vy * is_, y + vx * is_ + vy * ic, psi + om * t])


# -- drives and sensing ----------------------------------------------------------------------

def test_one_cycle_follows_the_exact_first_order_response() -> None:
    p = Platform(_params(kind=LAT), None, shaft_speeds_rad_s=(1.0, -2.0, 0.5))
    p.step_shaft_speeds(5.0, 5.0, -5.0)
    e = math.exp(-0.01 / 0.02)
    lag = 0.02 * (1 - e)
    np.testing.assert_allclose(p.truth.w_rad_s, [5 + (1 - 5) * e, 5 + (-2 - 5) * e, -5 + 5.5 * e])
    expected = [5 * 0.01 - 4 * lag, 0.05 - 7 * lag, -0.05 + 5.5 * lag]
    np.testing.assert_allclose(p.truth.phi_rad, expected)


def test_biased_tachometer_reads_the_command_while_the_shaft_runs_slower() -> None:
    sensors = SensorParams(tach_scale_bias=(0.01, -0.02, 0.005), tach_noise_std_rad_s=0.0)
    p = Platform(_params(kind=LAT, sensors=sensors), None)
    for _ in range(300):  # 3 s = 150 time constants
        p.step_shaft_speeds(4.0, 4.0, 4.0)
    np.testing.assert_allclose(p.shaft_speeds, [4.0, 4.0, 4.0], rtol=1e-12)
    np.testing.assert_allclose(p.truth.w_rad_s, [4 / 1.01, 4 / 0.98, 4 / 1.005], rtol=1e-12)


def test_drives_clip_at_w_max() -> None:
    p = Platform(_params(kind=LAT, drives=DriveParams(tau_s=0.0)), None)
    p.step_shaft_speeds(30.0, -30.0, 3.0)
    assert p.truth.w_rad_s == (10.0, -10.0, 3.0)


def test_tachometer_noise_needs_a_generator() -> None:
    with pytest.raises(ParameterError, match=r"rng: expected a numpy\.random\.Generator"):
        Platform(PlatformParams(), None)


def test_tachometer_noise_has_the_configured_spread() -> None:
    sensors = SensorParams(tach_scale_bias=(0.0, 0.0, 0.0), tach_noise_std_rad_s=0.05)
    p = Platform(_params(kind=LAT, sensors=sensors), np.random.default_rng(5),
                 shaft_speeds_rad_s=(2.0, 2.0, 2.0))
    readings = []
    for _ in range(3000):
        p.step_shaft_speeds(2.0, 2.0, 2.0)
        readings.append(p.shaft_speeds)
    errors = np.array(readings) - 2.0
    assert abs(errors.mean()) < 0.003
    assert errors.std() == pytest.approx(0.05, rel=0.05)


# -- commands --------------------------------------------------------------------------------

def test_body_command_uses_nominal_geometry_and_detected_contacts() -> None:
    p = Platform(_params(drives=DriveParams(tau_s=0.0)), None, shaft_angles_rad=(0.0, 1.0, 2.0))
    p.step(0.2, -0.1, 0.5)
    detected = p.estimate.contact_state  # the photosensors at t = 0 saw the same contacts
    L = lever_arms(PlatformGeometry(), LONG, detected)
    np.testing.assert_allclose(p.command, shaft_speeds(0.2, -0.1, 0.5, 0.1, L), rtol=1e-14)


def test_saturation_in_step_scales_all_shafts_together() -> None:
    p = Platform(_params(kind=LAT), None)
    p.step(0.5, 0.4, 2.0)
    wanted = shaft_speeds(0.5, 0.4, 2.0, 0.1, (0.35, 0.35, 0.35))
    assert max(abs(c) for c in p.command) == pytest.approx(10.0)
    np.testing.assert_allclose(np.array(p.command) / wanted, 10.0 / np.max(np.abs(wanted)))


def test_polar_command_is_the_cartesian_one() -> None:
    a = Platform(_params(), None)
    b = Platform(_params(), None)
    for _ in range(50):
        a.step_polar(0.3, 2.0, -0.4)
        b.step(0.3 * math.cos(2.0), 0.3 * math.sin(2.0), -0.4)
    assert a.true_pose == b.true_pose
    assert a.estimate.pose == b.estimate.pose


# -- contact switches ------------------------------------------------------------------------

def test_lateral_assemblies_never_step_at_a_switch() -> None:
    p = Platform(_params(kind=LAT), None)
    rec = _run(p, (0.0, 0.0, 0.8), 400)
    sectors = np.array([[contact_sector_scalar(v) for v in rec[f"phi{i}_rad"]] for i in (1, 2, 3)])
    assert np.count_nonzero(np.diff(sectors, axis=1)) > 20  # the wheels did change over
    for i in (1, 2, 3):
        assert np.ptp(rec[f"cmd_w{i}_rad_s"][1:]) == 0.0


@pytest.mark.parametrize("kind", [LAT, LONG])
def test_contacts_follow_the_shaft_angles_and_are_detected_at_loop_instants(
    kind: AssemblyKind,
) -> None:
    p = Platform(_params(kind=kind), None, shaft_angles_rad=(0.3, 1.0, 2.5))
    rec = _run(p, (0.1, -0.2, 0.9), 300)
    bits = [(np.floor((rec[f"phi{i}_rad"] - math.pi / 4) / (math.pi / 2)) % 2 == 0) << (i - 1)
            for i in (1, 2, 3)]
    expected = bits[0] | bits[1] | bits[2]
    assert len(set(expected.tolist())) > 3  # the contacts did change
    np.testing.assert_array_equal(rec["true_contact_state"], expected)
    np.testing.assert_array_equal(rec["detected_contact_state"], expected)
    assert p.contacts == p.truth.contacts


def test_longitudinal_assemblies_step_by_psidot_delta_l_over_r_one_instant_late() -> None:
    rate = 0.8
    p = Platform(_params(), None)
    rec = _run(p, (0.0, 0.0, rate), 400)
    boundaries = math.pi / 4 + np.arange(0, 40) * math.pi / 2
    steps_seen = 0
    for i in (1, 2, 3):
        cmd = rec[f"cmd_w{i}_rad_s"][1:]  # command sent at t_k = k h, k = 0..n-1
        phi = rec[f"phi{i}_rad"]  # shaft angle at t_k
        bit = 1 << (i - 1)
        arms = np.where(rec["detected_contact_state"].astype(int) & bit, 0.24, 0.46)
        for k in range(1, cmd.size):
            jump = cmd[k] - cmd[k - 1]
            crossed = np.any((phi[k - 1] < boundaries) & (boundaries <= phi[k]))
            if crossed:  # switch inside cycle k-1, seen at t_k: the step lands at t_k
                assert jump == pytest.approx(rate * (arms[k] - arms[k - 1]) / 0.1, abs=1e-12)
                assert abs(jump) == pytest.approx(rate * 0.22 / 0.1, abs=1e-12)
                steps_seen += 1
            else:
                assert jump == 0.0
    assert steps_seen > 20


def _switch_times(w: tuple[float, float, float], t_end: float) -> list[tuple[float, int]]:
    """Independent: shaft i (φ = w_i t from 0) crosses π/4 + kπ/2 at t = (π/4 + kπ/2) / w_i."""
    return sorted((t, i) for i, wi in enumerate(w) for k in range(-2000, 2000)
                  if 0.0 < (t := (math.pi / 4 + k * math.pi / 2) / wi) < t_end)


@pytest.mark.parametrize("w", [(3.7, 5.3, 8.1), (137.0, -253.0, 381.0)],
                         ids=["one-switch-a-cycle", "many-switches-a-cycle"])
def test_true_heading_integrates_exactly_across_sub_step_switches(
    w: tuple[float, float, float],
) -> None:
    # unequal speeds, so switches fall anywhere inside the 10 ms cycles (up to 3 a shaft)
    drives = DriveParams(tau_s=0.0, w_max_rad_s=400.0)
    p = Platform(_params(drives=drives), None)
    for _ in range(300):
        p.step_shaft_speeds(*w)
    arms = [0.46, 0.46, 0.46]  # φ = 0: outer wheel B everywhere
    psi, t = 0.0, 0.0
    for t_switch, i in [*_switch_times(w, 3.0), (3.0, -1)]:
        psi += 0.1 * sum(w) / sum(arms) * (t_switch - t)  # eq. 13, third row
        t = t_switch
        if i >= 0:
            arms[i] = 0.24 if arms[i] == 0.46 else 0.46
    assert len(_switch_times(w, 3.0)) > 25
    assert p.truth.psi_rad == pytest.approx(psi, abs=1e-12)


def test_true_pose_integrates_exactly_across_sub_step_switches() -> None:
    w = (3.7, -5.3, 8.1)
    p = Platform(_params(drives=DriveParams(tau_s=0.0)), None)
    for _ in range(100):
        p.step_shaft_speeds(*w)
    arms, pose, t = [0.46, 0.46, 0.46], np.zeros(3), 0.0
    for t_switch, i in [*_switch_times(w, 1.0), (1.0, -1)]:
        v = tuple(float(c) for c in body_velocity(np.array(w), 0.1, tuple(arms)))
        pose = _arc(pose, v, t_switch - t)  # type: ignore[arg-type]
        t = t_switch
        if i >= 0:
            arms[i] = 0.24 if arms[i] == 0.46 else 0.46
    np.testing.assert_allclose(p.true_pose, pose, atol=1e-12)


# -- truth integration -----------------------------------------------------------------------

def test_true_motion_is_the_exact_arc_and_converges_with_fine_euler() -> None:
    v = (0.3, -0.1, 0.9)
    p = Platform(_params(kind=LAT, drives=DriveParams(tau_s=0.0)), None, pose=(1.0, 2.0, 0.5))
    for _ in range(100):
        p.step(*v)
    exact = _arc(np.array([1.0, 2.0, 0.5]), v, 1.0)
    np.testing.assert_allclose(p.true_pose, exact, atol=1e-13)
    n = 100_000
    dt = 1.0 / n
    x, y, psi = 1.0, 2.0, 0.5
    for _ in range(n):
        x += (v[0] * math.cos(psi) - v[1] * math.sin(psi)) * dt
        y += (v[0] * math.sin(psi) + v[1] * math.cos(psi)) * dt
        psi += v[2] * dt
    np.testing.assert_allclose(p.true_pose, (x, y, psi), atol=5e-6)


def test_true_motion_during_drive_transients_stays_close_to_a_fine_reference() -> None:
    # with tau > 0 each cycle moves on the arc of its mean body velocity: exact in heading,
    # second order in position; check against a fine Euler of the exponential speeds
    params = _params(kind=LAT)
    p = Platform(params, None)
    w_cmd = shaft_speeds(0.4, 0.1, 1.5, 0.1, (0.35, 0.35, 0.35))
    for _ in range(30):
        p.step_shaft_speeds(*w_cmd)
    n_sub = 2000
    dt = 0.01 / n_sub
    x = y = psi = 0.0
    w = np.zeros(3)
    for _ in range(30 * n_sub):
        vx, vy, om = body_velocity(w, 0.1, (0.35, 0.35, 0.35))
        x += (vx * math.cos(psi) - vy * math.sin(psi)) * dt
        y += (vx * math.sin(psi) + vy * math.cos(psi)) * dt
        psi += om * dt
        w = w + (np.asarray(w_cmd) - w) / 0.02 * dt
    np.testing.assert_allclose(p.true_pose, (x, y, psi), atol=2e-5)


# -- dead reckoning --------------------------------------------------------------------------

def _steady(kind: AssemblyKind, v: tuple[float, float, float], **changes: object) -> Platform:
    L = lever_arms(PlatformGeometry(), kind, 0)
    w = tuple(float(c) for c in shaft_speeds(*v, 0.1, L))
    return Platform(_params(kind=kind, **changes), None, shaft_speeds_rad_s=w)  # type: ignore[arg-type]


def test_arc_dead_reckoning_is_exact_with_ideal_sensors() -> None:
    v = (0.25, 0.15, 0.7)
    p = _steady(LAT, v, odometry=OdometryScheme.ARC)
    for _ in range(1000):
        p.step(*v)
    np.testing.assert_allclose(p.estimate.pose, p.true_pose, atol=1e-12)
    np.testing.assert_allclose(p.true_pose, _arc(np.zeros(3), v, 10.0), atol=1e-11)


def test_midpoint_dead_reckoning_overshoots_an_arc_by_one_over_sinc() -> None:
    v = (0.25, 0.15, 0.7)
    p = _steady(LAT, v)
    for _ in range(1000):
        p.step(*v)
    half = 0.7 * 0.01 / 2
    sinc = math.sin(half) / half
    est, true = np.array(p.estimate.pose), np.array(p.true_pose)
    np.testing.assert_allclose(est[:2], true[:2] / sinc, atol=1e-12)
    assert est[2] == pytest.approx(true[2], abs=1e-12)


def test_one_dead_reckoning_cycle_is_the_papers_scheme_term_by_term() -> None:
    params = PlatformParams()  # longitudinal, biased noisy tachometers
    p = Platform(params, np.random.default_rng(2), pose=(0.3, -0.2, 1.1),
                 shaft_speeds_rad_s=(2.0, -1.0, 3.0), shaft_angles_rad=(0.2, 1.0, 2.0))
    x, y, psi = p.estimate.pose
    p.step(0.1, 0.2, 0.3)
    w = np.array(p.shaft_speeds)  # measured at the loop instant
    L = lever_arms(params.nominal, LONG, p.estimate.contact_state)
    vx, vy, rate = (float(c) for c in body_velocity(w, 0.1, L))
    dt = 0.01
    dpsi = rate * dt
    mid = psi + dpsi / 2
    expected = (x + (vx * math.cos(mid) - vy * math.sin(mid)) * dt,
                y + (vx * math.sin(mid) + vy * math.cos(mid)) * dt, psi + dpsi)
    np.testing.assert_allclose(p.estimate.pose, expected, rtol=0, atol=1e-15)


def test_encoders_remove_the_tachometer_integration_error() -> None:
    v = (0.3, 0.0, 0.5)
    biased = SensorParams(tach_scale_bias=(0.005, 0.005, 0.005), tach_noise_std_rad_s=0.0)
    with_encoders = dataclasses.replace(biased, encoder_counts_per_rev=4096)
    errors = []
    for sensors in (biased, with_encoders):
        p = Platform(_params(kind=LAT, sensors=sensors), None)
        for _ in range(2000):
            p.step(*v)
        errors.append(np.hypot(*(np.array(p.estimate.pose[:2]) - p.true_pose[:2])))
    assert errors[0] > 0.02  # 0.5 % of ~6 m of path
    assert errors[1] < 1e-3  # quantisation only (2π/4096 rad of shaft a count)


def test_a_larger_true_wheel_goes_further_than_the_estimate() -> None:
    true = PlatformGeometry(wheel_radius_m=0.101)
    v = (0.3, 0.1, 0.0)
    p = _steady(LAT, v, true=true)
    for _ in range(500):
        p.step(*v)
    est, real = np.array(p.estimate.pose), np.array(p.true_pose)
    assert np.hypot(*real[:2]) / np.hypot(*est[:2]) == pytest.approx(1.01, rel=1e-3)


def test_longitudinal_fast_spins_drift_in_rotation_while_lateral_do_not() -> None:
    # the paper's rotation-error source: compensating steps land up to one period late
    errors = {}
    for kind in (LAT, LONG):
        p = _steady(kind, (0.0, 0.0, 2.0))  # from steady speeds: no start-up transient
        for _ in range(2000):
            p.step(0.0, 0.0, 2.0)
        errors[kind] = abs(p.estimate.psi_rad - p.truth.psi_rad) / abs(p.truth.psi_rad)
    assert errors[LAT] < 1e-12
    assert errors[LONG] > 1e-3


# -- determinism -----------------------------------------------------------------------------

def _trajectory(seed: int) -> dict[str, np.ndarray]:
    p = Platform(PlatformParams(), np.random.default_rng(seed), shaft_angles_rad=(0.1, 0.2, 0.3))
    return _run(p, (0.2, -0.1, 0.6), 3000)  # > one noise block


def test_same_seed_same_trajectory_bit_for_bit() -> None:
    a, b = _trajectory(7), _trajectory(7)
    for name in a:
        assert a[name].tobytes() == b[name].tobytes(), name


def test_different_seeds_differ() -> None:
    a, b = _trajectory(7), _trajectory(8)
    assert not np.array_equal(a["est_x_m"], b["est_x_m"])
    np.testing.assert_array_equal(a["x_m"], b["x_m"])  # noise only touches the readings...
    assert not np.array_equal(a["meas_w1_rad_s"], b["meas_w1_rad_s"])
