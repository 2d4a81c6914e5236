"""Where a lockstep batch's time goes: CPU time per robot-step of each phase of a cycle.

    taskset -c 0 python benchmarks/profile_batch.py [--robots 256 16] [--seconds 20]

The office world, the shipped navigator, board mode, ``traces=False`` (as
``bench_batch.py``). Each cycle is `NavigationBatch.step` taken apart, phase by phase, each
phase timed for all robots (``time.process_time``: the process's own CPU time, steadier on
a shared machine than wall time):

- ``infer``: the navigators' inputs (``Navigator.due``, every robot), the inference of
  those due (board batch from `INFER_BATCH_FROM` rows) and ``take``, the inference log;
- ``commanded``: each command limited and counted (`NavigationSimulation.commanded`), and
  whether a sonar group fires in the cycle (``firing_start``);
- ``platform``: every platform's 100 Hz cycle (`cycle_kernel.step_many`: one compiled call
  where `_cplatform` was built, Python for the cycles it leaves);
- ``advanced``: the firings due collected, the step counted (``advanced``);
- ``scan``: the firings cast (per world and group, `scan_group_many`), each robot's sonar
  noise from its own stream, the readings queued (``_scan``);
- ``judge``: readings handed to the navigators, collision and goal on the true pose;
- ``record``, ``limit``: the summary recorder's row (x, y) and the time limit.

The results are checked equal to `run_navigation_batch`'s for the first seeds (the phases
are the batch's own calls, in its order).
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict

from _table import print_table  # the script's own folder is on sys.path

from fuzzynav.fuzzy.engine import Engine
from fuzzynav.robot.cycle_kernel import COMPILED, step_many
from fuzzynav.rulebase import load_rulebase
from fuzzynav.sim.lockstep import NavigationBatch, run_navigation_batch
from fuzzynav.sim.navigation import NavigationResult, RunConfig
from fuzzynav.sim.shipped import shipped_rulebase, shipped_world
from fuzzynav.world import load_world
from fuzzynav.world.model import World

PHASES = ("infer", "commanded", "platform", "advanced", "scan", "judge", "record", "limit")


def _profiled(world: World, engine: Engine, config: RunConfig, robots: int
              ) -> tuple[dict[str, float], int, list[NavigationResult]]:
    """Run a batch to its end, phase by phase: CPU seconds per phase, robot-steps, results."""
    cpu: dict[str, float] = defaultdict(float)
    clock = time.process_time
    batch = NavigationBatch(world, engine, config, seeds=range(robots))
    steps = 0
    while batch.active:
        robots_now = batch.active
        steps += len(robots_now)
        t = clock()
        batch._infer(robots_now)
        t1 = clock()
        commands, starts = [], []
        for robot in robots_now:
            sim = robot.sim
            commands.append(sim.commanded(sim.steps * sim.dt_s, robot.nav.command))
            starts.append(sim.firing_start())
        t2 = clock()
        step_many([robot.platform for robot in robots_now], commands)
        t3 = clock()
        firings: list[tuple[float, int, tuple[float, float, float]]] = []
        fired = []
        for robot, command, start in zip(robots_now, commands, starts, strict=True):
            sim = robot.sim
            before = len(firings)
            sim.advanced(command, sim.steps * sim.dt_s, start, firings)
            fired += [(robot, k) for k in range(before, len(firings))]
        t4 = clock()
        if fired:
            batch._scan(fired, firings)
        t5 = clock()
        outcomes = [robot.sim.judge(robot.sim.steps * robot.sim.dt_s) for robot in robots_now]
        t6 = clock()
        for robot in robots_now:
            robot.recorder.after_step(robot.sim)
        t7 = clock()
        ended = []
        for robot, judged in zip(robots_now, outcomes, strict=True):
            outcome = judged or robot.limit.after_step(robot.sim)
            if outcome is not None:
                batch.outcomes[robot.index] = outcome
                ended.append(robot.index)
        batch.active = [r for r in batch.active if r.index not in set(ended)]
        t8 = clock()
        for name, a, b in zip(PHASES, (t, t1, t2, t3, t4, t5, t6, t7),
                              (t1, t2, t3, t4, t5, t6, t7, t8), strict=True):
            cpu[name] += b - a
    return cpu, steps, batch.results()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", type=int, nargs="+", default=[256, 16])
    parser.add_argument("--seconds", type=float, default=20.0)
    args = parser.parse_args()
    world = load_world(shipped_world("office"))
    engine = load_rulebase(shipped_rulebase()).engine("board")
    config = RunConfig(duration_s=args.seconds)
    run_navigation_batch(world, engine, RunConfig(duration_s=1.0), seeds=range(8))  # warm
    columns, totals = {}, {}
    for n in args.robots:
        cpu, steps, results = _profiled(world, engine, config, n)
        check = run_navigation_batch(world, engine, config, seeds=range(min(n, 4)))
        assert [r.summary for r in check] == [r.summary for r in results[:4]]
        columns[n] = [cpu[p] / steps * 1e6 for p in PHASES]
        totals[n] = sum(cpu.values()) / steps * 1e6
    print(f"office world, {args.seconds:g} s per run, board, traces=False, compiled platform "
          f"cycle: {COMPILED}; CPU us per robot-step (share of the cycle)")
    rows = [[p] + [f"{columns[n][i]:.2f} ({columns[n][i] / totals[n]:.0%})"
                   for n in args.robots] for i, p in enumerate(PHASES)]
    rows.append(["all"] + [f"{totals[n]:.2f} ({1e6 / totals[n]:,.0f} robot-steps/s)"
                           for n in args.robots])
    print_table(["phase"] + [f"{n} robots" for n in args.robots], rows)


if __name__ == "__main__":
    main()
