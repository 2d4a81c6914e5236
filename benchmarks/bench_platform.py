"""Benchmark the platform model (issue 3): one control cycle, and 10,000 platforms at once.

    python benchmarks/bench_platform.py [--quick]

A cycle is the whole 100 Hz step: body command -> shaft speeds with saturation, the exact
drive response, the true motion split at contact switches, tachometer noise, photosensors and
dead reckoning. The single-cycle workload is teleoperation at (Vx, Vy, ψ̇) = (0.2 m/s,
0.1 m/s, 1 rad/s) on the default longitudinal platform (contact switches included, about 6 %
of cycles) and the lateral one. The batch gets constant random commands (|Vx|, |Vy| <= 0.3
m/s, |ψ̇| <= 1 rad/s): a shaft whose required speed changes sign between its inner and outer
wheel gets trapped at a contact boundary and switches every cycle, so after a few hundred
cycles some 11 % of the longitudinal platforms switch in every cycle (timed over cycles
50-500). Requirements (issue 3): one cycle <= 10 us; 10,000 platforms stepped together
>= 2,000,000 platform-steps/s.

Anchors, measured in the same run: for one cycle, the same cycle written the plain numpy way
(arrays, the inverse kinematic matrix precomputed once as ours is, no switching: the least a
numpy version pays); for the batch,
`Platform` stepped one platform after another. Medians of repeats, on one core, in CPU time
of this process (`time.process_time`): the machine is shared, and wall time would count the
time other processes hold the core.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time
from collections.abc import Callable

import numpy as np
from _table import print_table  # the script's own folder is on sys.path

from fuzzynav.robot.contacts import contact_tables
from fuzzynav.robot.params import AssemblyKind, PlatformParams, SensorParams
from fuzzynav.robot.platform import Platform
from fuzzynav.robot.platform_batch import PlatformBatch

SEED = 20260103
COMMAND = (0.2, 0.1, 1.0)


def _median_time(run: Callable[[], None], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.process_time()
        run()
        times.append(time.process_time() - start)
    return statistics.median(times)


def bench_single(params: PlatformParams, cycles: int, repeats: int) -> float:
    """Seconds per cycle of one `Platform`."""
    platform = Platform(params, np.random.default_rng(SEED), shaft_angles_rad=(0.3, 1.1, 2.0))
    step = platform.step
    vx, vy, rate = COMMAND

    def run() -> None:
        for _ in range(cycles):
            step(vx, vy, rate)

    run()  # warm-up
    return _median_time(run, repeats) / cycles


def _numpy_cycle(params: PlatformParams) -> Callable[[], None]:
    """The same cycle (no switch splitting) in plain numpy: the single-cycle anchor."""
    forward, inverse = contact_tables(params.nominal, params.kind)
    a, a_inv = forward[0], inverse[0]  # precomputed, as the platform's own tables are
    rng = np.random.default_rng(SEED)
    h, tau, w_max = params.loop_period_s, params.drives.tau_s, params.drives.w_max_rad_s
    bias = np.asarray(params.sensors.tach_scale_bias)
    sigma = params.sensors.tach_noise_std_rad_s
    state = {"w": np.zeros(3), "pose": np.zeros(3), "est": np.zeros(3)}
    command = np.asarray(COMMAND)

    def arc(pose: np.ndarray, body: np.ndarray) -> None:
        mid = pose[2] + 0.5 * body[2]
        rot = np.array([[np.cos(mid), -np.sin(mid)], [np.sin(mid), np.cos(mid)]])
        pose[:2] += rot @ body[:2]
        pose[2] += body[2]

    def cycle() -> None:
        w_cmd = a @ command
        w_cmd *= min(1.0, w_max / np.max(np.abs(w_cmd)))
        target = np.clip(w_cmd / (1 + bias), -w_max, w_max)
        decay = np.exp(-h / tau)
        dphi = target * h + (state["w"] - target) * tau * (1 - decay)
        state["w"] = target + (state["w"] - target) * decay
        arc(state["pose"], a_inv @ dphi)
        reading = state["w"] * (1 + bias) + sigma * rng.standard_normal(3)
        arc(state["est"], a_inv @ (reading * h))

    return cycle


def bench_numpy_anchor(params: PlatformParams, cycles: int, repeats: int) -> float:
    cycle = _numpy_cycle(params)

    def run() -> None:
        for _ in range(cycles):
            cycle()

    run()
    return _median_time(run, repeats) / cycles


def bench_batch(params: PlatformParams, n: int, cycles: int, repeats: int) -> float:
    """Platform-steps per second of `PlatformBatch` with ``n`` platforms."""
    rng = np.random.default_rng(SEED)
    batch = PlatformBatch(params, n, rng, shaft_angles_rad=rng.uniform(0, 2 * math.pi, (n, 3)))
    vx = rng.uniform(-0.3, 0.3, n)
    vy = rng.uniform(-0.3, 0.3, n)
    rate = rng.uniform(-1.0, 1.0, n)

    def run() -> None:
        for _ in range(cycles):
            batch.step(vx, vy, rate)

    run()
    return n * cycles / _median_time(run, repeats)


def bench_loop_anchor(params: PlatformParams, n: int, cycles: int, repeats: int) -> float:
    """Platform-steps per second of `Platform` stepped one after another (the batch anchor)."""
    rng = np.random.default_rng(SEED)
    angles = rng.uniform(0, 2 * math.pi, (n, 3))
    platforms = [Platform(params, np.random.default_rng(SEED + i), shaft_angles_rad=tuple(a))
                 for i, a in enumerate(angles)]
    commands = np.column_stack((rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n),
                                rng.uniform(-1.0, 1.0, n))).tolist()
    pairs = [(p.step, c) for p, c in zip(platforms, commands, strict=True)]

    def run() -> None:
        for _ in range(cycles):
            for step, (vx, vy, rate) in pairs:
                step(vx, vy, rate)

    run()
    return n * cycles / _median_time(run, repeats)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer cycles and repeats")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    cycles, repeats = (5_000, 5) if args.quick else (20_000, 9)
    n_batch, batch_cycles = 10_000, (20 if args.quick else 50)

    rows: list[tuple[str, str, str, str, str]] = []
    anchor = bench_numpy_anchor(PlatformParams(), cycles // 4, repeats)
    for kind in AssemblyKind:
        for label, sensors in (("tachometers", SensorParams()),
                               ("encoders", SensorParams(encoder_counts_per_rev=4096))):
            params = PlatformParams(kind=kind, sensors=sensors)
            ours = bench_single(params, cycles, repeats)
            rows.append((f"1 cycle, {kind.value}, {label}", f"{ours * 1e6:.2f} us",
                         f"{anchor * 1e6:.2f} us (plain numpy)", f"{anchor / ours:.1f}x faster",
                         "<= 10 us: " + ("met" if ours <= 10e-6 else "NOT met")))
    for kind in AssemblyKind:
        params = PlatformParams(kind=kind)
        ours = bench_batch(params, n_batch, batch_cycles, repeats)
        loop = bench_loop_anchor(params, 500, 20 if args.quick else 40, max(3, repeats // 3))
        rows.append((f"{n_batch} platforms, {kind.value}", f"{ours / 1e6:.2f} M steps/s",
                     f"{loop / 1e6:.3f} M steps/s (Platform loop)", f"{ours / loop:.1f}x",
                     ">= 2 M/s: " + ("met" if ours >= 2e6 else "NOT met")))
    print_table(("benchmark", "fuzzynav", "anchor", "ratio", "requirement"), rows)


if __name__ == "__main__":
    main()
