"""Many navigation runs stepped in lockstep: `run_navigation_batch` and `NavigationBatch`.

Each robot of a batch is the single run's own loop (`NavigationSimulation`, built by
`prepared_simulation` from its seed: the same two spawned streams, the same `Platform`,
`Navigator`, trace and summary), so every result equals ``run_navigation(world, rulebase,
config, seed=s)`` bit for bit: outcome, steps, every summary number, the trace. The batch
runs each phase of a step (`NavigationSimulation.commanded`, ``advance``, ``judge``)
for all robots still running, and does together what can be done together without
changing a bit:

- **platform**: every robot's 100 Hz cycle in one call of the compiled loop-platform
  kernel (`fuzzynav.robot.cycle_kernel.step_many`; `NavigationSimulation.advance` taken
  apart as ``firing_start``, the platforms' cycles, ``advanced``), the same kernel a single
  run's `Platform.step_polar` calls, so the bits are the single run's;
- **sonar**: every robot fires the same group at the same step (one schedule); the poses
  are cast together, per world (`fuzzynav.sensors.groupscan.scan_group_many`: the compiled
  kernel's ``cast_many`` is its ``cast`` in a loop), each robot's noise from its own stream;
- **inference**: in board mode the due rows of all robots, when `INFER_BATCH_FROM` or more
  are due at once (below, row by row is faster), go through `Engine.infer_batch` at once
  (measured bit-identical to `Engine.infer_row` row by row, on this machine, for the
  shipped rule bases; tests/sim/test_lockstep.py checks it); in float
  mode, or when an output locks its previous value (the batch would forward-fill across
  robots), row by row: the float batch sums in another order (1,990 of 20,000 outputs
  differ in the last bits, measured).

What decided the design (measured on this machine, numpy 2.4, Python 3.11): numpy's
sin, cos, exp and atan2 agree bit for bit with `math`'s on float64 (300,000 arguments),
but ``np.hypot`` differs from Python 3.11's own ``math.hypot`` in 1,191 of 300,000, and
``np.remainder`` is a floor modulo, not IEEE ``math.remainder``. So an array twin of the
platform and navigator would need its own hypot and remainder and a proof of equal
operation order. The navigator's inputs, the judge and the record stay per robot (the
single run's code, called per robot); the platform cycle, the sonar cast and the board
inference are batched: a lockstep batch is faster than single runs by what those save, far
from the 20x of issue 16 (benchmarks/bench_batch.py, benchmarks/profile_batch.py and README:
the Python left costs ~15 us a robot-step, spread over every phase). `PlatformBatch`
equals `Platform` bit for bit given one Generator per platform (tests/robot/test_twins.py),
but it steps all its columns with one noise cursor, while this batch steps subsets
(finished robots drop out, `step_until_readings`, `restart`); the compiled cycle steps any
subset in place.

Tried and left out: an array twin of the common platform cycle (no contact switch) that
reads each `Platform`'s state lists, steps them on (N, 3) arrays and writes them back,
falling back to `Platform.step_polar` for the ~5 % of cycles with a switch. It was bit for
bit the scalar cycle (3,000 cycles x 64 platforms, random commands), but slower: 0.7-0.9x
of the scalar loop at N = 256 (CPU time, under load), the gathering and writing back per
platform costing what the arithmetic saved. A judge filter in C (which robots have
readings due or are near an obstacle or the goal; the others' judge skipped) cost about
what it saved (~1.7 us a robot for its attribute reads). A further gain needs the state to
live in arrays, with the judge, the record and the navigators' inputs reading them there.

Finished robots drop out: the batch steps only the robots still running.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Collection, Mapping, Sequence
from typing import Any

import numpy as np

from fuzzynav.control.navigator import Navigator
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.model import Mode, RuleBase
from fuzzynav.robot.cycle_kernel import step_many
from fuzzynav.sensors.groupscan import scan_group_many
from fuzzynav.sim.loop import Outcome
from fuzzynav.sim.navigation import (
    NavigationResult,
    finished_result,
    navigation_engine,
    prepared_simulation,
    rulebase_labelled,
    start_and_goal,
)
from fuzzynav.sim.observers import TimeLimit
from fuzzynav.sim.runconfig import RunConfig
from fuzzynav.sim.summaryrecord import FiringCount, SummaryRecorder
from fuzzynav.world.model import World

__all__ = ["INFER_BATCH_FROM", "NavigationBatch", "run_navigation_batch"]

Pose = tuple[float, float, float]
#: Robots due at once from which board inference goes through `Engine.infer_batch`; fewer go
#: row by row. Measured (shipped navigator, board, one core, under load, 2026-12-25):
#: infer_batch costs ~440 us a call whatever the rows up to 64 (561 us at 256), infer_row
#: ~12 us a row, so rows win below ~36 (16 rows: 204 vs 452 us; 64: 772 vs 452 us). A
#: batch read it when it is made; both paths give the same bits (module docstring).
INFER_BATCH_FROM = 40
_MAX_ROWS = 360_002  # preallocated x, y rows: up to a simulated hour (then they grow)


class _Robot:
    """One run of the batch: its loop, recorder, time limit and identity."""

    __slots__ = ("goal", "index", "limit", "nav", "platform", "recorder", "seed", "sim", "start",
                 "world")

    def __init__(self, index: int, world: World, engine: Engine, config: RunConfig, *,
                 seed: int, traces: bool) -> None:
        self.index, self.world, self.seed = index, world, seed
        self.start, self.goal = start_and_goal(world, config)
        self.nav = Navigator.for_settings(engine, self.goal, config)
        self.sim, self.recorder = prepared_simulation(
            world, self.nav, config, seed=seed, start=self.start, goal=self.goal,
            engine=engine, record_fuzzy=True)
        if not traces:  # only what the summary needs (fuzzynav.sim.summaryrecord)
            trace = self.sim.trace
            assert trace is not None
            rows = min(math.ceil(config.duration_s / self.sim.dt_s) + 2, _MAX_ROWS)
            self.recorder = trace.steps = SummaryRecorder(  # type: ignore[assignment]
                self.sim.plant, rows)
            trace.firings = FiringCount(trace.firings.columns)  # type: ignore[assignment]
            # small chunks: a thousand runs' lists of pending Python floats add up
            trace.inferences.flush_at = 16 * trace.inferences.width
        self.platform = self.sim.plant.platform
        self.limit = TimeLimit(config.duration_s)
        self.recorder.start(self.sim)
        self.limit.start(self.sim)


class NavigationBatch:
    """N navigation runs in lockstep (module docstring): `step` advances every robot still
    running by one 100 Hz cycle; `result` of a finished one, `results` once `done`.
    ``worlds``: one world for every seed, or one per seed; ``traces``: as
    `run_navigation_batch`'s. `restart` begins a new run in a finished robot's slot (a
    vector environment's reset; `stop` ends one early), `step` takes external commands in
    place of the navigators' (a policy's actions), and `step_until_readings` holds such
    commands per robot until its next readings (a vector environment's step)."""

    def __init__(self, worlds: World | Sequence[World], rulebase: RuleBase | Engine,
                 config: RunConfig | None = None, *, seeds: Sequence[int],
                 traces: bool = False) -> None:
        self.config = cfg = RunConfig() if config is None else config
        self.engine = navigation_engine(rulebase, cfg)
        self.traces = traces
        seed_list = _checked_seeds(seeds)
        per_robot = _checked_worlds(worlds, len(seed_list))
        self.robots = [_Robot(i, w, self.engine, cfg, seed=s, traces=traces)
                       for i, (w, s) in enumerate(zip(per_robot, seed_list, strict=True))]
        self.active: list[_Robot] = list(self.robots)
        self.outcomes: list[Outcome | None] = [None] * len(self.robots)
        self._results: list[NavigationResult | None] = [None] * len(self.robots)
        outputs = self.engine.rulebase.outputs.values()
        self._batched = (self.engine.mode is Mode.BOARD  # see the module docstring
                         and not any(o.lock_previous for o in outputs))
        self._infer_batch_from = max(2, INFER_BATCH_FROM)
        self._ring = cfg.sonar

    @property
    def done(self) -> bool:
        """Whether every run has ended."""
        return not self.active

    def step(self, commands: Sequence[tuple[float, float, float]] | None = None
             ) -> list[int]:
        """One cycle for every robot still running (`active`, in that order); the indices
        of those that ended. ``commands``: one body command (|V| [m/s], θ [rad], ψ̇
        [rad/s]) per active robot instead of its navigator's (limited and counted as
        theirs would be)."""
        robots = self.active
        if commands is None:
            self._infer(robots)
            held = [robot.nav.command for robot in robots]
        else:
            held = _checked_commands(commands, len(robots))
        return self._cycle(robots, held, external=commands is not None)

    def step_until_readings(self, commands: Mapping[int, Sequence[float]], *,
                            all_reported: Collection[int] = ()) -> list[int]:
        """Robots ``commands`` names (index -> body command, as `step`'s) hold their command,
        cycle after cycle, until their next readings arrive, those in ``all_reported`` (a
        fresh run's) until every transducer has reported, or until their run ends; each
        takes at least one cycle and the other robots stand by. One step of a Gymnasium
        vector environment (`fuzzynav.gym.vector`). The indices of those that ended."""
        robots = []
        for index in commands:
            if not 0 <= index < len(self.robots) or self.outcomes[index] is not None:
                raise ParameterError(f"commands: robot {index} is not running")
            robots.append(self.robots[index])
        held = _checked_commands(list(commands.values()), len(robots))
        full = set(all_reported)
        heard = {robot.index: _heard(robot) for robot in robots}
        waiting = list(zip(robots, held, strict=True))
        ended: list[int] = []
        while waiting:
            now = self._cycle([r for r, _ in waiting], [c for _, c in waiting],
                              external=True)
            ended += now
            gone = set(now)
            waiting = [(r, c) for r, c in waiting if r.index not in gone and (
                not r.nav.ready if r.index in full else _heard(r) == heard[r.index])]
        return ended

    def _cycle(self, robots: list[_Robot], held: list[tuple[float, float, float]], *,
               external: bool) -> list[int]:
        """One cycle of ``robots`` with the commands ``held``; the indices that ended."""
        firings: list[tuple[float, int, Pose]] = []
        fired: list[tuple[_Robot, int]] = []
        commands, starts = [], []
        for robot, command in zip(robots, held, strict=True):
            if external:  # nobody places the arrived readings for an inference
                robot.nav.drop_arrived()
            sim = robot.sim
            commands.append(sim.commanded(sim.steps * sim.dt_s, command))
            starts.append(sim.firing_start())
        # every platform's cycle in one call (`NavigationSimulation.advance` in three parts)
        step_many([robot.platform for robot in robots], commands)
        for robot, command, start in zip(robots, commands, starts, strict=True):
            sim = robot.sim
            before = len(firings)
            sim.advanced(command, sim.steps * sim.dt_s, start, firings)
            if len(firings) > before:
                fired += [(robot, k) for k in range(before, len(firings))]
        if fired:
            self._scan(fired, firings)
        return self._judge(robots)

    def run(self) -> None:
        """Step until every run has ended. Ctrl-C ends the runs still going with
        `Outcome.INTERRUPTED` (as `fuzzynav.sim.loop.run` does), so their results can
        still be had."""
        try:
            while self.active:
                self.step()
        except KeyboardInterrupt:
            for robot in self.active:
                self.outcomes[robot.index] = Outcome.INTERRUPTED
            self.active = []

    def result(self, index: int) -> NavigationResult:
        """The result of robot ``index``'s run, once it ended (as `run_navigation`'s)."""
        index = self._index(index, "result")
        found = self._results[index]
        if found is not None:
            return found
        outcome = self.outcomes[index]
        if outcome is None:
            raise ParameterError(f"result: robot {index}'s run is still going; step until "
                                 f"it ends (or call run())")
        robot = self.robots[index]
        robot.recorder.finish(robot.sim, outcome)
        result = finished_result(robot.sim, outcome, self.config, seed=robot.seed,
                                 start=robot.start, goal=robot.goal, engine=self.engine)
        self._results[index] = rulebase_labelled(result, self.engine)
        return result

    def results(self) -> list[NavigationResult]:
        """Each run's result, in robot order (as `run_navigation`'s)."""
        if self.active:
            raise ParameterError(f"results: {len(self.active)} runs are still going; "
                                 f"call run() first")
        return [self.result(i) for i in range(len(self.robots))]

    def stop(self, index: int) -> None:
        """End robot ``index``'s run now, as `Outcome.INTERRUPTED` (a vector environment's
        partial reset); nothing happens to a finished one."""
        index = self._index(index, "stop")
        if self.outcomes[index] is None:
            self.outcomes[index] = Outcome.INTERRUPTED
            self.active = [r for r in self.active if r.index != index]

    def restart(self, index: int, *, seed: int, world: World | None = None) -> None:
        """A new run in robot ``index``'s slot, from ``seed`` (and ``world``, default its
        last), as ``run_navigation`` would start it; the finished run's result is dropped
        (take it with `result` first)."""
        index = self._index(index, "restart")
        if self.outcomes[index] is None:
            raise ParameterError(f"restart: robot {index}'s run is still going")
        (seed,) = _checked_seeds([seed])
        world = self.robots[index].world if world is None else _checked_worlds([world], 1)[0]
        robot = _Robot(index, world, self.engine, self.config, seed=seed, traces=self.traces)
        self.robots[index] = robot
        self.outcomes[index] = None
        self._results[index] = None
        self.active.append(robot)

    def _index(self, index: Any, what: str) -> int:
        """``index`` as a robot's index (a negative one would pick a robot from the end)."""
        n = len(self.robots)
        if isinstance(index, bool) or not isinstance(index, numbers.Integral) \
                or not 0 <= int(index) < n:
            raise ParameterError(f"{what}: expected a robot index from 0 to {n - 1}, but got "
                                 f"{index!r}")
        return int(index)

    def _judge(self, robots: list[_Robot]) -> list[int]:
        """Readings handed over, outcomes judged, rows recorded; finished runs dropped."""
        ended = []
        for robot in robots:
            sim = robot.sim
            outcome = sim.judge(sim.steps * sim.dt_s)
            robot.recorder.after_step(sim)
            if outcome is None:
                outcome = robot.limit.after_step(sim)
            if outcome is not None:
                self.outcomes[robot.index] = outcome
                ended.append(robot.index)
        if ended:  # `robots` may be some of the active ones (step_until_readings)
            gone = set(ended)
            self.active = [r for r in self.active if r.index not in gone]
        return ended

    def _infer(self, robots: Sequence[_Robot]) -> None:
        """The navigators' inferences due now: together (board) or row by row."""
        due: list[tuple[_Robot, list[float]]] = []
        for robot in robots:
            if not robot.nav.news:  # most cycles: nothing arrived (~0.5 us a robot saved)
                continue
            sim = robot.sim
            x, y, psi = sim.plant.estimate()
            values = robot.nav.due(sim.steps * sim.dt_s, x, y, psi)
            if values is not None:
                due.append((robot, values))
        if not due:
            return
        engine = self.engine
        columns = np.array([v for _, v in due], dtype=np.float64).T
        if not self._batched or len(due) < self._infer_batch_from \
                or not np.isfinite(columns).all():
            for robot, values in due:  # the single run's own call (and its errors)
                result = engine.infer_row(values)
                robot.nav.take(values, result.outputs, result)
            return
        batch = engine.infer_batch(dict(zip(engine.input_names, columns, strict=True)))
        names = engine.output_names
        outs = np.array([batch.outputs[n] for n in names]).T.tolist()
        empties = np.array([batch.no_rule_fired[n] for n in names]).T.tolist()
        for (robot, values), out, empty in zip(due, outs, empties, strict=True):
            outputs = dict(zip(names, out, strict=True))
            robot.nav.take(values, outputs, None)
            # logged here, as `commanded` logs a single run's inference
            robot.sim.log_inference(values, outputs,
                                    {n for n, e in zip(names, empty, strict=True) if e})

    def _scan(self, fired: list[tuple[_Robot, int]],
              firings: list[tuple[float, int, Pose]]) -> None:
        """Cast the firings of this cycle together, per world and group; queue them."""
        by_key: dict[tuple[int, int], list[tuple[_Robot, int]]] = {}
        for robot, k in fired:
            by_key.setdefault((id(robot.world), firings[k][1]), []).append((robot, k))
        for (_, group), members in by_key.items():
            world = members[0][0].world
            poses = [firings[k][2] for _, k in members]
            rngs = [robot.sim.sonar_rng for robot, _ in members]
            readings = scan_group_many(self._ring, world, poses, group, rngs)
            for (robot, k), ranges in zip(members, readings, strict=True):
                t_fire, _, pose = firings[k]
                robot.sim.queue_readings(t_fire, group, ranges, pose)


def run_navigation_batch(worlds: World | Sequence[World], rulebase: RuleBase | Engine,
                         config: RunConfig | None = None, *, seeds: Sequence[int],
                         traces: bool = False) -> list[NavigationResult]:
    """``run_navigation(world, rulebase, config, seed=s)`` for every seed, in lockstep
    (module docstring): one result per seed, in order, each equal to the single run's bit
    for bit. ``worlds``: one `World` for every seed, or a sequence of one per seed.
    ``traces=False`` records only what the summaries need (`fuzzynav.sim.summaryrecord`:
    the results' ``trace`` then has the true x and y of every row, the last row of the
    other columns, the inference log, and a count of the firings); True records the whole
    traces (~2.6 MB a robot for 120 s)."""
    batch = NavigationBatch(worlds, rulebase, config, seeds=seeds, traces=traces)
    batch.run()
    return batch.results()


def _heard(robot: _Robot) -> int:
    """How many firings robot has been handed so far (its trace counts them)."""
    trace = robot.sim.trace
    assert trace is not None  # prepared_simulation made it
    return trace.firings.rows


def _checked_seeds(seeds: Any) -> list[int]:
    """The seeds as ints: a non-empty sequence of whole numbers (bool is no seed)."""
    if isinstance(seeds, (str, bytes)) or not isinstance(seeds, Sequence | np.ndarray):
        raise ParameterError(f"seeds: expected a sequence of whole numbers, but got "
                             f"{type(seeds).__name__}")
    if len(seeds) == 0:
        raise ParameterError("seeds: expected at least one seed, but got none")
    bad = [f"seeds[{i}] = {s!r}" for i, s in enumerate(seeds)
           if isinstance(s, bool) or not isinstance(s, numbers.Integral) or int(s) < 0]
    if bad:
        raise ParameterError("seeds: expected whole numbers >= 0, but got "
                             + ", ".join(bad[:5]) + (f" (and {len(bad) - 5} more)"
                                                     if len(bad) > 5 else ""))
    return [int(s) for s in seeds]


def _checked_commands(commands: Any, n: int) -> list[tuple[float, float, float]]:
    """One finite body command (three numbers) per active robot."""
    try:
        rows = np.asarray(commands, dtype=np.float64)
    except (TypeError, ValueError):
        raise ParameterError("commands: expected numbers, one (|V|, theta, psidot) row per "
                             "running robot") from None
    if rows.shape != (n, 3):
        raise ParameterError(f"commands: expected shape ({n}, 3), one (|V| [m/s], theta "
                             f"[rad], psidot [rad/s]) per running robot, but got "
                             f"{rows.shape}")
    bad = np.flatnonzero(~np.isfinite(rows).all(axis=1)).tolist()
    if bad:
        raise ParameterError(f"commands: rows {bad[:5]} are not finite")
    return [(a, b, c) for a, b, c in rows.tolist()]


def _checked_worlds(worlds: Any, n: int) -> list[World]:
    """One world per seed: ``worlds`` repeated, or checked to be ``n`` worlds."""
    if isinstance(worlds, World):
        return [worlds] * n
    if isinstance(worlds, (str, bytes)) or not isinstance(worlds, Sequence):
        raise ParameterError(f"worlds: expected a World or a sequence of them, but got "
                             f"{type(worlds).__name__} (load files with load_world)")
    if len(worlds) != n:
        raise ParameterError(f"worlds: expected one world for every seed ({n}), or a single "
                             f"World, but got {len(worlds)} worlds")
    bad = [f"worlds[{i}] is {type(w).__name__}" for i, w in enumerate(worlds)
           if not isinstance(w, World)]
    if bad:
        raise ParameterError("worlds: expected World objects, but " + ", ".join(bad[:5]))
    return list(worlds)
