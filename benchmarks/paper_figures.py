"""The seed paper's trajectory figures, reproduced in simulation (issue 5, SPEC section 10).

    python benchmarks/paper_figures.py --figure {note,translation,systematic,rotation,spin,all}
                                       [--seeds N] [--window-error DEG]
                                       [--switch-timing {stamped,predictive,loop}]
                                       [--first-seed K] [--calibrated]

Every run uses `fuzzynav.sim.track.realistic_platform` (a calibrated platform whose real
wheel radii, lever arms, mounting and tachometer gains differ slightly from the nominal
values the controller uses; tachometer noise; contact switches of longitudinal assemblies
seen at 100 Hz only), with seeds K..K+N-1 (K = 0 unless ``--first-seed``: the README's
figures use 0..19; 1000..1019 are seeds held out, never looked at while choosing). Prints
one markdown table row per figure: paper against fuzzynav. The single-run rows match
``fuzzynav track`` with the same seed.

``--switch-timing loop`` runs the paper's contact-switch timing (commands step at the loop
instant after a switch is seen), ``predictive`` the predicted-instant steps with a dead
reckoning cut at the predictions, instead of the default ``stamped`` (`SwitchTiming`), for
the figures as they were before them.

``--calibrated`` calibrates the realistic platforms first (`fuzzynav.calibrate`, seed 0,
worlds/lab.yaml) and runs every figure with the calibration applied.

``--window-error DEG`` adds to the rotation row the same runs with a photosensor window
calibration error of DEG degrees of shaft angle (`SensorParams.contact_window_error_rad`):
the one mechanism of the model whose contact errors do not cancel between switches.
"""

from __future__ import annotations

import argparse
import functools
import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from fuzzynav.control.paths import ViaPointPath, load_via_points
from fuzzynav.robot.params import AssemblyKind, PlatformParams, SensorParams, SwitchTiming
from fuzzynav.sim import track
from fuzzynav.sim.track import run_tracking
from fuzzynav.viz.handwriting import text_path

TRAJECTORIES = Path(__file__).resolve().parents[1] / "worlds" / "trajectories"
LAT, LON = AssemblyKind.LATERAL, AssemblyKind.LONGITUDINAL
NOTE_TEXT = "ornl"
TIMING = [SwitchTiming.STAMPED]  # set by --switch-timing
SEEDS = [0]  # the first seed, set by --first-seed
CALIBRATED: dict[AssemblyKind, PlatformParams] = {}  # filled by --calibrated


def realistic_platform(kind: AssemblyKind) -> PlatformParams:
    """`fuzzynav.sim.track.realistic_platform` with the switch timing of --switch-timing,
    calibrated (``fuzzynav calibrate --seed 0`` in worlds/lab.yaml) with --calibrated."""
    return CALIBRATED.get(kind) or replace(track.realistic_platform(kind),
                                           switch_timing=TIMING[0])


def _calibrate_all() -> None:
    from fuzzynav.sim.calibrate import calibrate
    from fuzzynav.world import load_world

    lab = load_world(TRAJECTORIES.parent / "lab.yaml")
    for kind in (LAT, LON):
        real = realistic_platform(kind)
        CALIBRATED[kind] = calibrate(real, lab, seed=0).calibration.apply(real)


def _runs(path: ViaPointPath, kind: AssemblyKind, seeds: int,
          platform: PlatformParams | None = None) -> list[dict[str, Any]]:
    params = realistic_platform(kind) if platform is None else platform
    return [run_tracking(path, params, seed=s).summary
            for s in range(SEEDS[0], SEEDS[0] + seeds)]


def _systematic_share(vectors: list[list[float]]) -> tuple[float, float, float]:
    """(norm of the mean [m], RMS [m], their ratio) of 2-D error vectors over repeated runs."""
    e = np.asarray(vectors)
    mean = float(np.hypot(*e.mean(axis=0)))
    rms = float(np.sqrt(np.mean(np.sum(e**2, axis=1))))
    return mean, rms, mean / rms


def _row(figure: str, paper: str, ours: str, command: str) -> None:
    print(f"| {figure} | {paper} | {ours} | `{command}` |")


def note(seeds: int) -> None:
    path = text_path(NOTE_TEXT)
    spacing = np.hypot(*np.diff(path.points[:, :2], axis=0).T)
    one = run_tracking(path, realistic_platform(LON), seed=SEEDS[0]).summary
    many = _runs(path, LON, seeds)
    ends = [r["end_error_m"] for r in many]
    _row("handwriting note (longitudinal)",
         "~6 m, points ~3 cm apart, end error ~2 cm",
         f"{path.length_m:.2f} m, {len(path.points)} points {100 * spacing.mean():.1f} cm "
         f"apart (max {100 * spacing.max():.1f}), end error {100 * one['end_error_m']:.2f} cm "
         f"(seed {SEEDS[0]}; {100 * min(ends):.2f}-{100 * max(ends):.2f} cm over {seeds} "
         f"seeds), of "
         f"which dead reckoning {100 * one['odometry_error_m']:.2f} cm",
         f"fuzzynav track --text {NOTE_TEXT} --seed {SEEDS[0]}")


def translation(seeds: int) -> None:
    for name, path in (("note", text_path(NOTE_TEXT)),
                       ("lawnmower", load_via_points(TRAJECTORIES / "lawnmower.yaml"))):
        for kind in (LON, LAT):
            runs = _runs(path, kind, seeds)
            worst = max(r["max_odometry_error_m"] for r in runs) / path.length_m
            end = max(r["end_error_m"] for r in runs) / path.length_m
            command = (f"fuzzynav track --text {NOTE_TEXT}" if name == "note" else
                       "fuzzynav track worlds/trajectories/lawnmower.yaml")
            _row(f"translational error, {name} {path.length_m:.1f} m ({kind.value})",
                 "always much less than 1 % of the length",
                 f"dead reckoning at most {100 * worst:.2f} %, end error at most "
                 f"{100 * end:.2f} % ({seeds} seeds)",
                 f"{command} --assembly {kind.value} --seed {SEEDS[0]}..{SEEDS[0] + seeds - 1}")


def systematic(seeds: int) -> None:
    for name, path in (("lawnmower 22 m", load_via_points(TRAJECTORIES / "lawnmower.yaml")),
                       ("note 6 m", text_path(NOTE_TEXT))):
        runs = _runs(path, LON, seeds)
        m_odo, r_odo, s_odo = _systematic_share([r["odometry_error_xy_m"] for r in runs])
        m_end, r_end, s_end = _systematic_share([r["end_error_xy_m"] for r in runs])
        _row(f"systematic share of end-point error, {name} (longitudinal)",
             "~80 % systematic",
             f"dead reckoning: mean vector {1000 * m_odo:.1f} mm / RMS {1000 * r_odo:.1f} mm = "
             f"{100 * s_odo:.0f} %; pen vs last point: {1000 * m_end:.1f} / "
             f"{1000 * r_end:.1f} mm = {100 * s_end:.0f} % ({seeds} seeds)",
             "python benchmarks/paper_figures.py --figure systematic")


def _window_error(params: PlatformParams, error_deg: float) -> PlatformParams:
    """``params`` with photosensor windows ``error_deg`` wider than the contact windows."""
    sensors = replace(params.sensors, contact_window_error_rad=(math.radians(error_deg),) * 3)
    return replace(params, sensors=sensors)


def rotation(seeds: int, window_error_deg: float = 0.0) -> None:
    path = load_via_points(TRAJECTORIES / "spin-fast.yaml")
    total = math.degrees(float(np.sum(np.abs(np.diff(path.points[:, 2])))))
    cells = {}
    for kind in (LON, LAT):
        platforms = [("realistic", realistic_platform(kind)),
                     ("contacts only", PlatformParams(kind=kind, sensors=SensorParams.ideal(),
                                                      switch_timing=TIMING[0]))]
        if window_error_deg:
            platforms.append(("window", _window_error(realistic_platform(kind),
                                                      window_error_deg)))
        for label, platform in platforms:
            runs = _runs(path, kind, seeds, platform)
            pct = [abs(r["rotation_error_pct"]) for r in runs]
            cells[kind, label] = f"{np.mean(pct):.3f} % (max {max(pct):.3f} %)"
    window = (f"; realistic with photosensor windows {window_error_deg:g} deg wider than the "
              f"contact windows: longitudinal {cells[LON, 'window']}, lateral "
              f"{cells[LAT, 'window']}" if window_error_deg else "")
    _row(f"rotation error, fast spins at 150 deg/s near w_max, {total:.0f} deg",
         "longitudinal up to ~3 % of the total rotation; lateral does not suffer",
         f"longitudinal {cells[LON, 'realistic']}, lateral {cells[LAT, 'realistic']}; "
         f"with ideal sensors and geometry (contact switches only): longitudinal "
         f"{cells[LON, 'contacts only']}, lateral {cells[LAT, 'contacts only']}{window} "
         f"({seeds} seeds)",
         "fuzzynav track worlds/trajectories/spin-fast.yaml --assembly {longitudinal,lateral}")


def spin(seeds: int) -> None:
    path = load_via_points(TRAJECTORIES / "spin-line.yaml")
    paper_law = replace(path, params=replace(path.params, heading_lead_s=0.0))
    for kind in (LAT, LON):
        cells = []
        for label, p in (("", path), (" paper's law (no heading lead)", paper_law)):
            runs = _runs(p, kind, seeds)
            drift = max(r["max_tracking_error_m"] for r in runs) / path.length_m
            turns = np.mean([r["rotation_true_deg"] for r in runs]) / 360.0
            cells.append(f"{label.strip()}{': ' if label else ''}drift at most {100 * drift:.2f} % "
                         f"of the length, {turns:.3f} turns")
        _row(f"spin while translating, 3 m line, 2 turns ({kind.value})",
             "decoupled: a straight line while spinning",
             "; ".join(cells) + f" ({seeds} seeds)",
             f"fuzzynav track worlds/trajectories/spin-line.yaml --assembly {kind.value}")


FIGURES: dict[str, Callable[[int], None]] = {
    "note": note, "translation": translation, "systematic": systematic,
    "rotation": rotation, "spin": spin,
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figure", choices=[*FIGURES, "all"], default="all")
    parser.add_argument("--seeds", type=int, default=20, help="repeated runs (seeds 0..N-1)")
    parser.add_argument("--window-error", type=float, default=0.0, metavar="DEG",
                        help="rotation figure: also run with photosensor windows DEG degrees "
                             "of shaft angle wider than the contact windows (default: off)")
    parser.add_argument("--first-seed", type=int, default=0, metavar="K",
                        help="run seeds K..K+N-1 (default 0; 1000: the held-out seeds)")
    parser.add_argument("--switch-timing", choices=[t.value for t in SwitchTiming],
                        default=SwitchTiming.STAMPED.value,
                        help="when longitudinal commands step at a contact switch and how the "
                             "dead reckoning cuts the cycle (default: stamped; predictive: cut "
                             "at the predictions; loop: the paper's, at the next loop instant)")
    parser.add_argument("--calibrated", action="store_true",
                        help="calibrate the realistic platforms first (fuzzynav calibrate, "
                             "seed 0, worlds/lab.yaml) and run every figure calibrated")
    args = parser.parse_args()
    TIMING[0] = SwitchTiming(args.switch_timing)
    SEEDS[0] = args.first_seed
    if args.calibrated:
        _calibrate_all()
    figures = dict(FIGURES)
    if args.window_error:
        figures["rotation"] = functools.partial(rotation, window_error_deg=args.window_error)
    print("| figure | paper | fuzzynav | command |")
    print("|---|---|---|---|")
    for name, figure in figures.items():
        if args.figure in (name, "all"):
            figure(args.seeds)


if __name__ == "__main__":
    main()
