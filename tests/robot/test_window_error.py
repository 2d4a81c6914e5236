"""Photosensor window calibration error: the contact error that does not cancel."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fuzzynav.errors import ParameterError
from fuzzynav.robot.contacts import (
    contact_sector,
    contact_state,
    detected_state,
    detected_state_arrays,
)
from fuzzynav.robot.params import AssemblyKind, PlatformParams, SensorParams
from fuzzynav.robot.platform import Platform
from fuzzynav.robot.platform_batch import PlatformBatch

LAT = AssemblyKind.LATERAL
LONG = AssemblyKind.LONGITUDINAL
Q = math.pi / 4


def _sensors(window_deg: float) -> SensorParams:
    return SensorParams(tach_scale_bias=(0.0, 0.0, 0.0), tach_noise_std_rad_s=0.0,
                        contact_window_error_rad=(math.radians(window_deg),) * 3)


def test_a_zero_error_reports_the_true_contacts() -> None:
    phi = np.random.default_rng(0).uniform(-20.0, 20.0, (3, 500))
    truth = contact_state(contact_sector(phi).T)
    np.testing.assert_array_equal(detected_state_arrays(phi, np.zeros((3, 1))), truth)
    assert [detected_state(tuple(p), (0.0, 0.0, 0.0)) for p in phi.T] == truth.tolist()


@pytest.mark.parametrize(("phi", "eps", "wheel_a"), [
    (Q - 0.01, 0.04, True),            # a wider window starts ε/2 early ...
    (Q - 0.03, 0.04, False),
    (3 * Q + 0.01, 0.04, True),        # ... and ends ε/2 late
    (3 * Q + 0.03, 0.04, False),
    (Q + 0.01, -0.04, False),          # a narrower one starts ε/2 late
    (Q + 0.03, -0.04, True),
    (3 * Q - 0.01, -0.04, False),      # and ends ε/2 early
    (Q + math.pi - 0.01, 0.04, True),  # the next wheel-A window, half a turn on
    (Q - math.pi - 0.01, 0.04, True),  # negative angles
])
def test_the_window_is_wider_or_narrower_by_eps_at_each_edge(
    phi: float, eps: float, wheel_a: bool
) -> None:
    assert detected_state((phi, phi, phi), (eps, 0.0, 0.0)) & 1 == int(wheel_a)
    assert detected_state((phi, phi, phi), (0.0, 0.0, eps)) & 4 == 4 * int(wheel_a)
    arrays = detected_state_arrays(np.full((3, 1), phi), np.array([[eps], [0.0], [0.0]]))
    assert int(arrays[0]) & 1 == int(wheel_a)


def test_window_error_is_checked() -> None:
    with pytest.raises(ParameterError, match=r"contact_window_error_rad: expected \|ε\| < π/2"):
        SensorParams(contact_window_error_rad=(2.0, 0.0, 0.0))
    with pytest.raises(ParameterError, match="contact_window_error_rad: expected 3 values"):
        SensorParams(contact_window_error_rad=(0.1, 0.2))  # type: ignore[arg-type]
    scalar = SensorParams(contact_window_error_rad=0.05)  # type: ignore[arg-type]
    assert scalar.contact_window_error_rad == (0.05,) * 3  # one value for all three


def _spin_error(kind: AssemblyKind, window_deg: float, rate: float, seed: int) -> float:
    """Relative heading error (estimate - truth) / truth of a 30 s spin, ideal otherwise."""
    phases = tuple(float(v) for v in np.random.default_rng(seed).uniform(0.0, 6.3, 3))
    p = Platform(PlatformParams(kind=kind, sensors=_sensors(window_deg)), None,
                 shaft_angles_rad=phases)  # type: ignore[arg-type]
    for _ in range(3000):
        p.step(0.0, 0.0, rate)
    return (p.estimate.psi_rad - p.truth.psi_rad) / p.truth.psi_rad


def test_lateral_assemblies_are_unaffected_bit_for_bit() -> None:
    def run(window_deg: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
        p = Platform(PlatformParams(kind=LAT, sensors=_sensors(window_deg)), None,
                     shaft_angles_rad=(0.2, 1.3, 2.9))
        for _ in range(1500):
            p.step(0.1, 0.05, 2.0)
        return p.true_pose, p.estimate.pose

    assert run(5.0) == run(0.0)


def _mean_error(window_deg: float, rate: float) -> float:
    return float(np.mean([_spin_error(LONG, window_deg, rate, s) for s in range(4)]))


def test_the_detection_delay_alone_leaves_a_small_bias_that_grows_with_spin_rate() -> None:
    # the errors of inner->outer and outer->inner switches cancel to first order; what is
    # left is of order (d/ΣL)^2 times the share of time a switch is still unseen (which
    # grows with the shaft speed): the estimate turns a little slower than the truth
    slow, fast = _mean_error(0.0, 0.8), _mean_error(0.0, 2.0)
    assert -0.005 < fast < slow < 0.0
    assert fast < 2.0 * slow


def test_longitudinal_error_does_not_cancel_and_matches_first_order() -> None:
    # with a window ε too wide the inner wheel is reported for an extra 2ε of every shaft
    # revolution while the outer one touches (ΣL ~ L_out + 2 Lc): the controller and the
    # dead reckoning see ΣL short by d, so the estimate turns d / (ΣL - d) faster than the
    # truth for that share ε/π of the time, at each of the three assemblies; too narrow a
    # window reports the outer wheel over the inner one (ΣL ~ L_in + 2 Lc, seen d long)
    share = 3.0 * math.radians(3.0) / math.pi
    rate = 0.8  # shafts at 2-4 rad/s: a cycle turns them 1-2 deg, well below the 3 deg
    plain = _mean_error(0.0, rate)
    wider = _mean_error(3.0, rate) - plain
    assert wider == pytest.approx(share * 0.22 / (0.46 + 0.70 - 0.22), rel=0.25)
    narrower = _mean_error(-3.0, rate) - plain
    assert narrower == pytest.approx(-share * 0.22 / (0.24 + 0.70 + 0.22), rel=0.25)
    assert _mean_error(6.0, rate) - plain == pytest.approx(2.0 * wider, rel=0.2)  # ∝ ε


def test_longitudinal_window_error_is_a_fraction_of_rotation_at_any_spin_rate() -> None:
    # a fixed error in shaft angle: about the same share of the rotation, slow or near
    # w_max (the 100 Hz sampling blurs it once a cycle turns a shaft by ~ε)
    slow = _mean_error(3.0, 0.8) - _mean_error(0.0, 0.8)
    fast = _mean_error(3.0, 2.0) - _mean_error(0.0, 2.0)
    assert fast == pytest.approx(slow, rel=0.25)


def test_batch_reports_the_same_miscalibrated_contacts() -> None:
    params = PlatformParams(sensors=dataclasses.replace(
        _sensors(4.0), contact_window_error_rad=(0.07, -0.03, 0.05)))
    rng = np.random.default_rng(4)
    angles = rng.uniform(0.0, 6.0, (5, 3))
    commands = rng.uniform(-1.0, 1.0, (5, 3)) * [0.3, 0.3, 2.0]
    batch = PlatformBatch(params, 5, None, shaft_angles_rad=angles)
    singles = [Platform(params, None, shaft_angles_rad=tuple(a)) for a in angles]
    differ = 0
    for _ in range(800):
        batch.step(*commands.T)
        for p, c in zip(singles, commands, strict=True):
            p.step(*c)
        differ += int(np.count_nonzero(batch.estimate.contact_state != batch.truth.state))
    assert differ > 50  # the reported contacts did differ from the true ones
    np.testing.assert_array_equal(batch.estimate.contact_state,
                                  [p.estimate.contact_state for p in singles])
    np.testing.assert_allclose(batch.truth.pose, [p.true_pose for p in singles], atol=1e-11)
    np.testing.assert_allclose(batch.estimate.pose, [p.estimate.pose for p in singles],
                               atol=1e-11)
