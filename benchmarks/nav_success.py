"""Navigation success per shipped world: the default navigator, 20 seeds, board and float.

    python benchmarks/nav_success.py [--seeds 20] [--worlds office,u_trap] [--modes board]
                                     [--rulebase rulebases/navigator.yaml] [--duration 120]

Issue 6, item 4: on every shipped world with a start and a goal, >= 90 % of 20 seeds reach
the goal and none collides, in board mode (float mode beside it). Each run is the full loop
(`fuzzynav.sim.navigation.run_navigation`: platform dynamics, sonar schedule and noise,
dead reckoning), with the default `RunConfig` (120 s, goal radius 0.25 m, footprint 0.45 m).
Prints one markdown row per world and mode; any single run of it is reproduced by
``fuzzynav run worlds/WORLD.yaml --mode MODE --seed N`` (the command column).

Columns: goal / collision / time-out counts; the mean time to the goal [s] over the runs that
reached it; the smallest clearance of the footprint over all runs [m] (0 is a touch); the
mean path length [m]; the seeds that failed; wall time per run [s] (single core).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from fuzzynav.fuzzy.engine import Engine
from fuzzynav.rulebase import load_rulebase
from fuzzynav.sim.loop import Outcome
from fuzzynav.sim.navigation import RunConfig, run_navigation
from fuzzynav.world import World, load_world

ROOT = Path(__file__).resolve().parents[1]
TARGET_RATE = 0.9


@dataclass
class Row:
    """The tally of one world in one arithmetic."""

    world: str
    mode: str
    outcomes: list[Outcome] = field(default_factory=list)
    goal_times_s: list[float] = field(default_factory=list)
    path_lengths_m: list[float] = field(default_factory=list)
    min_clearance_m: float = float("inf")
    failed_seeds: list[int] = field(default_factory=list)
    wall_s: float = 0.0

    def count(self, outcome: Outcome) -> int:
        return self.outcomes.count(outcome)

    @property
    def meets_target(self) -> bool:
        n = len(self.outcomes)
        return (self.count(Outcome.COLLISION) == 0
                and self.count(Outcome.GOAL_REACHED) >= TARGET_RATE * n)


def _goal_worlds(names: list[str] | None) -> list[tuple[str, World]]:
    paths = sorted((ROOT / "worlds").glob("*.yaml"))
    worlds = [(p.stem, load_world(p)) for p in paths if names is None or p.stem in names]
    return [(name, w) for name, w in worlds if w.start is not None and w.goal is not None]


def _tally(name: str, world: World, engine: Engine, cfg: RunConfig, seeds: int) -> Row:
    row = Row(name, engine.mode.value)
    t0 = time.perf_counter()
    for seed in range(seeds):
        result = run_navigation(world, engine, cfg, seed=seed)
        row.outcomes.append(result.outcome)
        summary = result.summary
        row.path_lengths_m.append(float(summary["path_length_m"]))
        row.min_clearance_m = min(row.min_clearance_m, float(summary["min_clearance_m"]))
        if result.outcome is Outcome.GOAL_REACHED:
            row.goal_times_s.append(float(summary["time_s"]))
        else:
            row.failed_seeds.append(seed)
    row.wall_s = (time.perf_counter() - t0) / max(seeds, 1)
    return row


def _markdown(rows: list[Row], seeds: int, rulebase: str) -> str:
    lines = [
        f"Rule base `{rulebase}`, {seeds} seeds per world and mode, default RunConfig.",
        "",
        "| world | mode | goal | collision | time-out | mean time [s] | min clearance [m] "
        "| mean path [m] | failed seeds | met | s/run | reproduce |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        mean_t = f"{statistics.fmean(r.goal_times_s):.1f}" if r.goal_times_s else "-"
        failed = ", ".join(map(str, r.failed_seeds[:8])) + (
            " ..." if len(r.failed_seeds) > 8 else "") or "-"
        seed = r.failed_seeds[0] if r.failed_seeds else 0
        command = f"`fuzzynav run worlds/{r.world}.yaml --mode {r.mode} --seed {seed}`"
        lines.append(
            f"| {r.world} | {r.mode} | {r.count(Outcome.GOAL_REACHED)}/{len(r.outcomes)} "
            f"| {r.count(Outcome.COLLISION)} | {r.count(Outcome.TIME_LIMIT)} | {mean_t} "
            f"| {r.min_clearance_m:.3f} | {statistics.fmean(r.path_lengths_m):.1f} "
            f"| {failed} | {'yes' if r.meets_target else 'NO'} | {r.wall_s:.2f} | {command} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--worlds", default=None, help="comma-separated world names")
    parser.add_argument("--modes", default="board,float")
    parser.add_argument("--rulebase", default=str(ROOT / "rulebases" / "navigator.yaml"))
    parser.add_argument("--duration", type=float, default=RunConfig().duration_s)
    args = parser.parse_args(argv)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    rulebase = load_rulebase(args.rulebase)
    worlds = _goal_worlds(args.worlds.split(",") if args.worlds else None)
    cfg = RunConfig(duration_s=args.duration)
    rows = []
    for mode in args.modes.split(","):
        engine = rulebase.engine(mode)
        for name, world in worlds:
            rows.append(_tally(name, world, engine, cfg, args.seeds))
            print(f"  {name} {mode}: {rows[-1].count(Outcome.GOAL_REACHED)}/{args.seeds}",
                  file=sys.stderr, flush=True)
    rows.sort(key=lambda r: (r.world, r.mode))
    print(_markdown(rows, args.seeds, Path(args.rulebase).name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
