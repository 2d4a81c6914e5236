"""Benchmark trajectory tracking: follower + platform steps/s and the CLI's wall time (issue 5).

    python benchmarks/bench_track.py [--quick]

Rows (medians of repeats on one core):
- follower + platform: `Follower.step` on the estimate and `Platform.step_polar`, the
  per-cycle work of the tracking loop (requirement: >= 50,000 steps/s);
- the same through `Simulation` + `run` with the trace recorder and time limit;
- anchor: the same follower law and platform model written the textbook numpy way (arrays
  per step, ``np.linalg.solve`` for eq. 13), to show what plain floats buy;
- ``fuzzynav track --text ornl`` end to end in a subprocess (requirement: < 2 s, no --gif).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from fuzzynav.control.follower import Follower
from fuzzynav.robot.kinematics import kinematic_matrix
from fuzzynav.robot.params import AssemblyKind
from fuzzynav.robot.platform import Platform
from fuzzynav.sim.loop import Simulation, run
from fuzzynav.sim.observers import TimeLimit
from fuzzynav.sim.plant import PlatformPlant
from fuzzynav.sim.trace import TraceRecorder
from fuzzynav.sim.track import FollowerController, realistic_platform
from fuzzynav.viz.handwriting import text_path

STEPS = 20_000


def _median_rate(fn: Callable[[], int], repeats: int) -> float:
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        n = fn()
        rates.append(n / (time.perf_counter() - t0))
    return statistics.median(rates)


def _ours(kind: AssemblyKind, steps: int) -> int:
    via = text_path("ornl")
    robot = Platform(realistic_platform(kind), np.random.default_rng(1))
    follower = Follower(via.points, via.params)
    est = robot.estimate
    dt = robot.params.loop_period_s
    step = robot.step_polar
    for _ in range(steps):
        x, y, psi = est.pose
        v, th, r = follower.step(x, y, psi, dt)
        step(v, th, r)
    return steps


def _ours_loop(kind: AssemblyKind, steps: int) -> int:
    via = text_path("ornl")
    robot = Platform(realistic_platform(kind), np.random.default_rng(1))
    plant = PlatformPlant(robot)
    follower = Follower(via.points, via.params, limit=plant.saturation_factor)
    controller = FollowerController(follower, plant.dt_s)
    sim = Simulation(plant, controller)
    recorder = TraceRecorder([plant, controller], capacity=steps + 2)
    run(sim, [recorder, TimeLimit(steps * plant.dt_s)])
    return sim.steps


def _anchor(steps: int) -> int:
    """Same follower law, drives and dead reckoning, in per-step numpy arrays (lateral)."""
    via = text_path("ornl")
    points, p = via.points, via.params
    R, dt, tau, w_max = 0.1, 0.01, 0.02, 10.0
    A = kinematic_matrix([0.35, 0.35, 0.35])
    bias = np.array([1.006, 1.003, 1.008])
    rng = np.random.default_rng(1)
    w = np.zeros(3)
    true, est = np.zeros(3), np.zeros(3)
    speed = rate = 0.0
    k, decay = 0, math.exp(-dt / tau)
    for _ in range(steps):
        err = points[min(k, len(points) - 1)] - est
        dist = float(np.linalg.norm(err[:2]))
        if dist <= p.r_new_m and abs(err[2]) <= p.psi_new_rad and k < len(points) - 1:
            k += 1
        speed = min(speed + p.accel_mps2 * dt, p.speed_max_mps, p.speed_max_mps * dist / p.r_slow_m)
        rate = min(abs(rate) + p.turn_accel_radps2 * dt, p.turn_rate_max_radps,
                   p.turn_rate_max_radps * abs(err[2]) / p.psi_slow_rad) * np.sign(err[2])
        theta = np.arctan2(err[1], err[0]) - est[2]
        cmd = A @ np.array([speed * np.cos(theta), speed * np.sin(theta), rate]) / R
        cmd *= min(1.0, w_max / max(np.max(np.abs(cmd)), 1e-300))
        w = cmd / bias + (w - cmd / bias) * decay
        for pose, speeds in ((true, w), (est, w * bias + rng.normal(0, 0.02, 3))):
            body = np.linalg.solve(A, speeds) * R * dt
            mid = pose[2] + body[2] / 2
            rot = np.array([[np.cos(mid), -np.sin(mid)], [np.sin(mid), np.cos(mid)]])
            pose[:2] += rot @ body[:2]
            pose[2] += body[2]
    return steps


def _cli_wall_s(repeats: int) -> float:
    times = []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(repeats):
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "fuzzynav", "track", "--text", "ornl",
                            "--out", str(Path(out) / "run")], check=True,
                           stdout=subprocess.DEVNULL, env={**os.environ, "MPLBACKEND": "Agg"})
            times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps and repeats")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    steps = STEPS // 4 if args.quick else STEPS
    repeats = 3 if args.quick else 7
    anchor = _median_rate(lambda: _anchor(steps // 4), repeats)
    rows = [
        ("follower + platform, lateral", _median_rate(
            lambda: _ours(AssemblyKind.LATERAL, steps), repeats), 50_000),
        ("follower + platform, longitudinal", _median_rate(
            lambda: _ours(AssemblyKind.LONGITUDINAL, steps), repeats), 50_000),
        ("Simulation + recorder, longitudinal", _median_rate(
            lambda: _ours_loop(AssemblyKind.LONGITUDINAL, steps), repeats), None),
    ]
    print(f"{'case':40s} {'steps/s':>12s} {'anchor':>12s} {'ratio':>7s} {'required':>10s}")
    print(f"{'anchor: per-step numpy arrays, lateral':40s} {anchor:12,.0f}")
    for name, rate, need in rows:
        ok = "" if need is None else (">= 50,000 ok" if rate >= need else ">= 50,000 NOT MET")
        print(f"{name:40s} {rate:12,.0f} {anchor:12,.0f} {rate / anchor:6.1f}x {ok:>10s}")
    wall = _cli_wall_s(1 if args.quick else 3)
    verdict = "ok" if wall < 2.0 else "NOT MET"
    print(f"{'fuzzynav track --text ornl (wall)':40s} {wall:11.2f}s {'':12s} {'':7s} "
          f"< 2 s {verdict}")


if __name__ == "__main__":
    main()
