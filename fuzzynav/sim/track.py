"""Trajectory tracking: the via-point follower driving a simulated platform.

`run_tracking` puts the pieces together: a `Platform` (seeded), the `Follower` on its
estimate, the generic loop, a trace recorder and a time limit; `tracking_summary` turns
the trace into the numbers the paper reports (end error, odometry error, rotation error).

`realistic_platform` is the platform the paper figures are reproduced on: systematic
error from tachometer scale biases, wheel radii and mounting that differ from the nominal
values, random error from tachometer noise and (longitudinal) from the contact switches
the photosensors report only at the 100 Hz loop instants, starting from a random shaft
phase. Every value is listed there, with why.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.control.follower import Follower
from fuzzynav.control.paths import ViaPointPath, path_length
from fuzzynav.geometry import pose_fields
from fuzzynav.robot.params import (
    AssemblyKind,
    PlatformGeometry,
    PlatformParams,
    SensorParams,
    SwitchTiming,
)
from fuzzynav.robot.platform import Platform
from fuzzynav.sim.loop import CommandLimits, Observer, Outcome, Simulation, run
from fuzzynav.sim.navsummary import SUMMARY_VERSION
from fuzzynav.sim.observers import TimeLimit
from fuzzynav.sim.plant import PlatformPlant
from fuzzynav.sim.trace import TraceRecorder

__all__ = [
    "FollowerController",
    "TrackingResult",
    "default_time_limit",
    "error_series",
    "realistic_platform",
    "run_tracking",
    "tracking_summary",
]

#: Time the platform is left to come to rest after the last via point [s] (5 tau).
SETTLE_S = 0.1


class FollowerController:
    """The `Follower` as a loop `Controller`: done `SETTLE_S` after its last via point."""

    trace_columns: tuple[str, ...] = ("target_x_m", "target_y_m", "target_psi_rad",
                                      "target_index")
    trace_int_columns: frozenset[str] = frozenset({"target_index"})

    def __init__(self, follower: Follower, dt_s: float, settle_s: float = SETTLE_S) -> None:
        self.follower = follower
        self.dt_s = dt_s
        self.settle_steps = math.ceil(settle_s / dt_s - 1e-9)
        self.outcome: Outcome | None = None
        self._rest = 0

    def reset(self) -> None:
        self.follower.reset()
        self.outcome = None
        self._rest = 0

    def act(self, t_s: float, x_m: float, y_m: float, psi_rad: float) -> tuple[float, float, float]:
        command = self.follower.step(x_m, y_m, psi_rad, self.dt_s)
        if self.follower.finished:
            self._rest += 1
            if self._rest > self.settle_steps:
                self.outcome = Outcome.PATH_FINISHED
        return command

    def trace_row(self) -> tuple[float, ...]:
        return (*self.follower.target, self.follower.index)


def realistic_platform(kind: AssemblyKind) -> PlatformParams:
    """The platform of the paper figures: one real, calibrated platform, off its nominal values.

    Systematic (the same every run), as residuals after the usual calibration of the
    common tachometer gain: tachometer scale biases +0.15 %, -0.10 %, +0.20 %; true wheel
    radii 100.10, 99.95, 100.05 mm against 100 mm nominal (tyre tolerance ~0.1 %); centre
    distances 350.5, 349.5, 350.3 mm against 350 mm; assembly 2 mounted 0.1 deg off.
    Random (per seed): tachometer noise 0.02 rad/s per reading (~0.5 % of a typical
    4 rad/s), the start shaft phase and, for longitudinal assemblies, the contact switches.
    Their commands step at the predicted switch instants and the dead reckoning cuts each
    cycle at the photosensor edges' time stamps, integrating along the drives' response
    (`SwitchTiming.STAMPED`); ``replace(realistic_platform(kind),
    switch_timing=SwitchTiming.LOOP)`` is the paper's timing, at the 100 Hz loop instant
    after the photosensors report the switch (``PREDICTIVE``: the dead reckoning cut at the
    predicted instants).
    """
    true = PlatformGeometry(
        wheel_radius_m=(0.10010, 0.09995, 0.10005),
        centre_distance_m=(0.3505, 0.3495, 0.3503),
        direction_error_rad=(0.0, math.radians(0.1), 0.0),
    )
    sensors = SensorParams(tach_scale_bias=(0.0015, -0.0010, 0.0020), tach_noise_std_rad_s=0.02)
    return PlatformParams(kind=kind, true=true, sensors=sensors,
                          switch_timing=SwitchTiming.STAMPED)


def default_time_limit(path: ViaPointPath) -> float:
    """A generous simulated-time budget [s] for ``path``: 5x the unhindered time + 2 s/point."""
    p = path.params
    turn = float(np.sum(np.abs(np.diff(path.points[:, 2]))))
    return 5.0 * (path.length_m / p.speed_max_mps + turn / p.turn_rate_max_radps) + \
        2.0 * len(path.points) + 10.0


@dataclass(frozen=True)
class TrackingResult:
    """What a tracking run gives: how it ended, its trace, and the summary numbers."""

    outcome: Outcome
    trace: TraceRecorder
    summary: dict[str, Any]


def run_tracking(
    path: ViaPointPath,
    platform: PlatformParams,
    *,
    seed: int,
    time_limit_s: float | None = None,
    observers: Sequence[Observer] = (),
    limits: tuple[float | None, float | None] = (None, None),
) -> TrackingResult:
    """Follow ``path`` on a platform built from ``platform`` and ``seed``; start on its first
    via point. ``observers`` run beside the recorder and the time limit (e.g. progress).

    Every command is clipped to preset limits (V_max [m/s], psidot_max [rad/s]): those of
    ``limits``, where None (the default) takes the path's own maxima (its ``limits``: the
    follower's preset maxima of SPEC 4, so a follower within them is never clipped).
    ``platform.v_max_m_s`` and ``psidot_max_rad_s`` are for the navigation loop.
    """
    rng = np.random.default_rng(seed)
    start = tuple(float(v) for v in path.points[0])
    phases = tuple(float(v) for v in rng.uniform(0.0, 2.0 * math.pi, 3))
    robot = Platform(platform, rng, pose=start, shaft_angles_rad=phases)  # type: ignore[arg-type]
    plant = PlatformPlant(robot)
    follower = Follower(path.points, path.params, limit=plant.saturation_factor)
    controller = FollowerController(follower, plant.dt_s)
    v_max, rate_max = limits
    clip = CommandLimits(path.params.speed_max_mps if v_max is None else v_max,
                         path.params.turn_rate_max_radps if rate_max is None else rate_max)
    sim = Simulation(plant, controller, clip)
    limit_s = default_time_limit(path) if time_limit_s is None else time_limit_s
    recorder = TraceRecorder([plant, controller],
                             capacity=min(int(limit_s / plant.dt_s) + 2, 200_000))
    outcome = run(sim, [recorder, TimeLimit(limit_s), *observers])
    summary = tracking_summary(recorder, path.points)
    summary.update(summary_version=SUMMARY_VERSION, outcome=outcome.value, seed=seed,
                   assembly=platform.kind.value, path_name=path.name,
                   **clip.summary(summary["steps"]))
    return TrackingResult(outcome, recorder, summary)


def _distance_to_polyline(points: FloatArray, line: FloatArray) -> FloatArray:
    """Distance [m] from each (x, y) of ``points`` to the polyline ``line`` (M, 2) (GEOS)."""
    import shapely

    ref = shapely.points(line[0]) if len(line) == 1 else shapely.linestrings(line)
    return np.asarray(shapely.distance(shapely.points(points), ref), dtype=np.float64)


def error_series(trace: TraceRecorder, via_points: FloatArray) -> dict[str, FloatArray]:
    """Per-row errors [m, rad]: tracking (true position to the reference polyline),
    odometry (true to estimated position) and heading (estimated minus true)."""
    true_xy = np.column_stack([trace.column("x_m"), trace.column("y_m")])
    est_xy = np.column_stack([trace.column("est_x_m"), trace.column("est_y_m")])
    return {
        "tracking_m": _distance_to_polyline(true_xy, np.asarray(via_points)[:, :2]),
        "odometry_m": np.hypot(*(true_xy - est_xy).T),
        "heading_rad": trace.column("est_psi_rad") - trace.column("psi_rad"),
    }


def tracking_summary(trace: TraceRecorder, via_points: FloatArray) -> dict[str, Any]:
    """The numbers of a tracking run, from its trace and via points (SI in, degrees out)."""
    true_xy = np.column_stack([trace.column("x_m"), trace.column("y_m")])
    est_xy = np.column_stack([trace.column("est_x_m"), trace.column("est_y_m")])
    psi, est_psi = trace.column("psi_rad"), trace.column("est_psi_rad")
    last = via_points[-1]
    length = path_length(via_points)
    rotation_cmd = float(last[2] - via_points[0, 2])
    rotation_true = float(psi[-1] - psi[0])
    rotation_err = rotation_true - rotation_cmd
    total_turn = float(np.sum(np.abs(np.diff(via_points[:, 2]))))
    end_error = float(math.hypot(*(true_xy[-1] - last[:2])))
    errors = error_series(trace, via_points)
    tracking, odometry = errors["tracking_m"], errors["odometry_m"]
    index = trace.column("target_index")
    return {
        "path_length_m": length,
        "via_points": len(via_points),
        "via_points_reached": int(index[-1]),
        "duration_s": float(trace.column("time_s")[-1]),
        "steps": trace.rows - 1,
        "travelled_m": path_length(true_xy),
        "end_error_m": end_error,
        "end_error_pct_of_length": 100.0 * end_error / length if length > 0 else None,
        "end_error_xy_m": [float(v) for v in true_xy[-1] - last[:2]],
        "odometry_error_m": float(odometry[-1]),
        "odometry_error_xy_m": [float(v) for v in true_xy[-1] - est_xy[-1]],
        "max_odometry_error_m": float(np.max(odometry)),
        "max_tracking_error_m": float(np.max(tracking)),
        "rms_tracking_error_m": float(np.sqrt(np.mean(tracking**2))),
        "rotation_commanded_deg": math.degrees(rotation_cmd),
        "total_rotation_commanded_deg": math.degrees(total_turn),
        "rotation_true_deg": math.degrees(rotation_true),
        "rotation_error_deg": math.degrees(rotation_err),
        "rotation_error_pct": 100.0 * abs(rotation_err) / total_turn if total_turn > 0 else None,
        "heading_odometry_error_deg": math.degrees(float(est_psi[-1] - psi[-1])),
        "final_true_pose": pose_fields(true_xy[-1, 0], true_xy[-1, 1], psi[-1]),
        "final_estimated_pose": pose_fields(est_xy[-1, 0], est_xy[-1, 1], est_psi[-1]),
    }

