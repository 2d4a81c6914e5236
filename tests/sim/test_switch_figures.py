"""The paper figures that contact-switch timing moves, on fixed seeds (issue 18, item 4).

`benchmarks/paper_figures.py` runs 20 seeds (and 20 held out); these hold the same figures
on a few: the longitudinal spin-while-translating drift (max cross-track error over the
length) and the fast spins' end rotation error near w_max, for the realistic platform.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fuzzynav.control.paths import load_via_points
from fuzzynav.robot.params import AssemblyKind, SwitchTiming
from fuzzynav.sim.track import realistic_platform, run_tracking

TRAJECTORIES = Path(__file__).resolve().parents[2] / "worlds" / "trajectories"
LAT, LON = AssemblyKind.LATERAL, AssemblyKind.LONGITUDINAL


def _drift_pct(kind: AssemblyKind, timing: SwitchTiming, seeds: range) -> float:
    path = load_via_points(TRAJECTORIES / "spin-line.yaml")
    params = replace(realistic_platform(kind), switch_timing=timing)
    worst = max(run_tracking(path, params, seed=s).summary["max_tracking_error_m"]
                for s in seeds)
    return 100.0 * worst / path.length_m


def test_realistic_platform_is_stamped() -> None:
    assert realistic_platform(LON).switch_timing is SwitchTiming.STAMPED


def test_spin_line_drift_below_one_percent_with_stamped_timing() -> None:
    seeds = range(5)
    stamped = _drift_pct(LON, SwitchTiming.STAMPED, seeds)
    predictive = _drift_pct(LON, SwitchTiming.PREDICTIVE, seeds)
    assert stamped == pytest.approx(0.668, abs=0.005)  # golden, seeds 0..4
    assert predictive == pytest.approx(1.018, abs=0.005)  # the same seeds, cut at predictions
    assert stamped < 1.0 < predictive
    # the lateral assembly has no switch to time: bit for bit the same run
    assert _drift_pct(LAT, SwitchTiming.STAMPED, range(1)) == _drift_pct(
        LAT, SwitchTiming.LOOP, range(1))


def test_fast_spin_rotation_error_not_worse_than_predictive() -> None:
    path = load_via_points(TRAJECTORIES / "spin-fast.yaml")

    def errors(timing: SwitchTiming) -> np.ndarray:
        params = replace(realistic_platform(LON), switch_timing=timing)
        return np.array([abs(run_tracking(path, params, seed=s).summary["rotation_error_pct"])
                         for s in range(3)])

    stamped, predictive = errors(SwitchTiming.STAMPED), errors(SwitchTiming.PREDICTIVE)
    assert stamped == pytest.approx([0.0817, 0.0809, 0.0878], abs=5e-4)  # golden [%]
    assert stamped.mean() <= predictive.mean() and stamped.max() <= predictive.max()


def test_switch_boost_cuts_the_followers_part_of_the_drift_with_ideal_sensors() -> None:
    from fuzzynav.robot.params import SensorParams

    path = load_via_points(TRAJECTORIES / "spin-line.yaml")

    def drift(boost: float) -> float:
        params = replace(realistic_platform(LON), sensors=SensorParams.ideal(), true=None,
                         switch_boost=boost)
        return 100.0 * max(run_tracking(path, params, seed=s).summary["max_tracking_error_m"]
                           for s in range(5)) / path.length_m

    off, on = drift(0.0), drift(1.0)
    assert off == pytest.approx(0.785, abs=0.005) and on == pytest.approx(0.455, abs=0.005)
