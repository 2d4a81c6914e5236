"""Benchmark the calibration (issue 18): dead-reckoning end errors before and after.

    python benchmarks/bench_calibration.py [--platforms N] [--seeds S] [--noise RAD_S] [--quick]
                                           [--assembly {longitudinal,lateral}]
                                           [--switch-timing {stamped,predictive,loop}]

For N platforms per assembly drawn with random systematic errors (uniform: wheel radii
+-0.2 %, centre distances and wheel spacings +-0.3 %, mountings +-0.2 deg, tachometer gains
+-0.3 %; tachometer noise --noise, default `SensorParams`' 0.01 rad/s; switch timing
--switch-timing, default stamped as the realistic platform's), `fuzzynav.calibrate` runs
its procedure in worlds/lab.yaml on seed 0. Then paths the procedure never drove, on seeds
1..S: a ~30 m meander of straight legs (open, heading held), the lawnmower (open, 22 m), a
star (closed, heading held); reported, not targeted: the handwriting note (closed) and the
meander turning 90 deg a leg while translating (a longitudinal platform's contact switches
make that mostly random error). Printed per path and assembly: the mean dead-reckoning end
error |true - estimate| pooled over platforms and seeds, uncalibrated and calibrated, their ratio
(targets: >= 4x open, >= 2x closed), the floor a perfect calibration would reach (the
hidden effective geometry itself: what remains is the random error of the tachometer
noise and the contact switches), and the systematic share (norm of the mean error vector
over RMS, per platform over seeds, then averaged) before and after. Also the slowest
calibration's wall time (target <= 30 s). Pins core 0.
"""

from __future__ import annotations

import argparse
import math
import os
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from _table import print_table  # the script's own folder is on sys.path

from fuzzynav.control.follower import FollowerParams
from fuzzynav.control.paths import ViaPointPath, load_via_points
from fuzzynav.robot.calibration import Calibration, effective_geometry
from fuzzynav.robot.params import (
    AssemblyKind,
    PlatformGeometry,
    PlatformParams,
    SensorParams,
    SwitchTiming,
)
from fuzzynav.sim.calibrate import calibrate
from fuzzynav.sim.track import run_tracking
from fuzzynav.viz.handwriting import text_path
from fuzzynav.world import load_world

ROOT = Path(__file__).resolve().parents[1]
FOLLOW = FollowerParams(r_new_m=0.005, psi_new_rad=math.radians(1.0))


def meander(turn_deg: float = 0.0) -> ViaPointPath:
    """Six straight 5 m legs at 0, 60, 0, -60, 0, 60 deg; the heading held, or turning
    ``turn_deg`` a leg (while translating)."""
    points = [(0.0, 0.0, 0.0)]
    for k, direction in enumerate((0.0, 60.0, 0.0, -60.0, 0.0, 60.0)):
        x, y, _ = points[-1]
        a = math.radians(direction)
        points.append((x + 5.0 * math.cos(a), y + 5.0 * math.sin(a),
                       math.radians(turn_deg * (k + 1))))
    name = "meander 30 m" + (f", turning {turn_deg:g} deg a leg" if turn_deg else "")
    return ViaPointPath(name, np.asarray(points), FOLLOW)


def star() -> ViaPointPath:
    """A five-pointed star of radius 2 m from and back to its first tip, heading held."""
    tips = [(2.0 * math.cos(math.radians(90 + 144 * k)), 2.0 * math.sin(math.radians(90 + 144 * k)),
             0.0) for k in range(6)]
    return ViaPointPath("star 19 m (closed)", np.asarray(tips), FOLLOW)


def draw_platform(kind: AssemblyKind, rng: np.random.Generator, noise_rad_s: float = 0.01,
                  timing: SwitchTiming = SwitchTiming.STAMPED) -> PlatformParams:
    def u(scale: float) -> tuple[float, float, float]:
        a, b, c = rng.uniform(-scale, scale, 3)
        return (float(a), float(b), float(c))

    nominal = PlatformGeometry()
    true = PlatformGeometry(
        wheel_radius_m=tuple(r * (1 + e) for r, e in zip(nominal.wheel_radius_m, u(0.002),
                                                          strict=True)),  # type: ignore[arg-type]
        centre_distance_m=tuple(r * (1 + e) for r, e in zip(nominal.centre_distance_m, u(0.003),
                                                             strict=True)),  # type: ignore[arg-type]
        wheel_spacing_m=tuple(r * (1 + e) for r, e in zip(nominal.wheel_spacing_m, u(0.003),
                                                           strict=True)),  # type: ignore[arg-type]
        direction_error_rad=u(math.radians(0.2)),
    )
    sensors = SensorParams(tach_scale_bias=u(0.003), tach_noise_std_rad_s=noise_rad_s)
    return PlatformParams(kind=kind, true=true, sensors=sensors, switch_timing=timing)


def _share(vectors: list[list[float]]) -> float:
    e = np.asarray(vectors)
    return float(np.hypot(*e.mean(axis=0)) / np.sqrt(np.mean(np.sum(e**2, axis=1))))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--platforms", type=int, default=4, help="platforms per assembly")
    parser.add_argument("--seeds", type=int, default=5, help="evaluation seeds 1..S")
    parser.add_argument("--noise", type=float, default=SensorParams().tach_noise_std_rad_s,
                        help="tachometer noise [rad/s] (default: %(default)s)")
    parser.add_argument("--quick", action="store_true", help="2 platforms, 2 seeds")
    parser.add_argument("--assembly", choices=[k.value for k in AssemblyKind],
                        help="one assembly only (default: both)")
    parser.add_argument("--switch-timing", choices=[t.value for t in SwitchTiming],
                        default=SwitchTiming.STAMPED.value,
                        help="longitudinal contact-switch timing (default: %(default)s)")
    args = parser.parse_args()
    timing = SwitchTiming(args.switch_timing)
    n_platforms, n_seeds = (2, 2) if args.quick else (args.platforms, args.seeds)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    world = load_world(ROOT / "worlds" / "lab.yaml")
    paths = [meander(), load_via_points(ROOT / "worlds" / "trajectories" / "lawnmower.yaml"),
             star(), text_path("ornl"), meander(90.0)]
    rows, walls = [], []
    for kind in (AssemblyKind.LONGITUDINAL, AssemblyKind.LATERAL):
        if args.assembly not in (None, kind.value):
            continue
        rng = np.random.default_rng(18 if kind is AssemblyKind.LONGITUDINAL else 81)
        errors: dict[tuple[str, str], list[float]] = {}
        shares: dict[tuple[str, str], list[float]] = {}
        for _ in range(n_platforms):
            real = draw_platform(kind, rng, args.noise, timing)
            started = time.perf_counter()
            calibrated = calibrate(real, world, seed=0).calibration.apply(real)
            walls.append(time.perf_counter() - started)
            perfect = Calibration(kind, effective_geometry(real.true_geometry,
                                                           real.sensors)).apply(real)
            for path in paths:
                for cal, params in (("before", real), ("after", calibrated),
                                    ("perfect", perfect)):
                    runs = [run_tracking(replace(path, assembly=None), params, seed=s).summary
                            for s in range(1, n_seeds + 1)]
                    errors.setdefault((path.name, cal), []).extend(
                        r["odometry_error_m"] for r in runs)
                    shares.setdefault((path.name, cal), []).append(
                        _share([r["odometry_error_xy_m"] for r in runs]))
        for path in paths:
            before, after, floor = (float(np.mean(errors[path.name, c]))
                                    for c in ("before", "after", "perfect"))
            rows.append((kind.value, path.name, f"{1000 * before:.1f}", f"{1000 * after:.1f}",
                         f"{before / after:.1f}x", f"{1000 * floor:.1f}",
                         f"{100 * np.mean(shares[path.name, 'before']):.0f} %",
                         f"{100 * np.mean(shares[path.name, 'after']):.0f} %"))
    print(f"{n_platforms} platforms per assembly, evaluation seeds 1..{n_seeds}, tachometer "
          f"noise {args.noise:g} rad/s, switch timing {timing.value}")
    print_table(("assembly", "path", "DR end error before [mm]", "after [mm]", "ratio",
                 "perfect [mm]", "systematic before", "after"), rows)
    print(f"calibration wall time: mean {np.mean(walls):.1f} s, max {max(walls):.1f} s "
          f"(target <= 30 s)")


if __name__ == "__main__":
    main()
