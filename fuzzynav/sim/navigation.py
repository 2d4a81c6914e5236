"""Sensor-based navigation (SPEC 9): sonar ring, fuzzy navigator and platform in one loop.

`run_navigation(world, rulebase, config, seed=...)` drives the platform from the world's
start towards its goal in the loop of `fuzzynav.sim.navsim` (`NavigationSimulation`, what
one 100 Hz step does), with the trace recorder, the time limit (`Outcome.TIME_LIMIT`,
truncated) and whatever the caller adds (progress) around it. One seed drives two
independent streams (platform, sonar), so one seed gives one trace, bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzynav.control.navigator import Navigator
from fuzzynav.control.protocol import navigator_geometry
from fuzzynav.errors import ControllerError, ParameterError
from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.model import RuleBase
from fuzzynav.robot.platform import Platform
from fuzzynav.sensors import RAY_CASTER
from fuzzynav.sim.loop import Observer, Outcome, run
from fuzzynav.sim.navsim import NavigationSimulation, SensingController
from fuzzynav.sim.navsummary import navigation_summary
from fuzzynav.sim.navtrace import NavigationTrace
from fuzzynav.sim.observers import TimeLimit
from fuzzynav.sim.plant import PlatformPlant
from fuzzynav.sim.runconfig import RunConfig
from fuzzynav.sim.spots import goal_problem, start_problem
from fuzzynav.sim.trace import TraceRecorder
from fuzzynav.world.model import World

__all__ = [
    "NavigationResult",
    "NavigationSimulation",
    "Recording",
    "RunConfig",
    "SensingController",
    "goal_problem",
    "navigation_engine",
    "navigation_simulation",
    "rulebase_labelled",
    "run_goal",
    "run_navigation",
    "simulate",
    "start_and_goal",
    "start_problem",
    "start_recording",
]

_PREALLOCATED_ROWS = 360_002  # one simulated hour at 100 Hz


@dataclass(frozen=True)
class NavigationResult:
    """How a run ended, its summary (the summary.json fields) and its trace."""

    outcome: Outcome
    summary: dict[str, Any]
    trace: NavigationTrace
    config: RunConfig



def start_and_goal(world: World, config: RunConfig) -> tuple[tuple[float, float, float],
                                                            tuple[float, float]]:
    """The run's start pose and goal: the config's, else the world's (both needed)."""
    start = config.start if config.start is not None else world.start
    goal = run_goal(world, config)
    if start is None or goal is None:
        missing = " and no ".join(n for n, v in (("start", start), ("goal", goal)) if v is None)
        raise ParameterError(f"world '{world.name}' has no {missing}: give it in the world "
                             f"file or in RunConfig (on the command line: --set goal=X,Y, "
                             f"--set start=X,Y,PSI_DEG)")
    return (start[0], start[1], start[2]), (goal[0], goal[1])


def run_goal(world: World, config: RunConfig) -> tuple[float, float] | None:
    """The run's goal: the config's, else the world's own, else None; `ParameterError` if
    it cannot be reached (`goal_problem`)."""
    goal = config.goal if config.goal is not None else world.goal
    if goal is None:
        return None
    problem = goal_problem(world, goal, goal_radius_m=config.goal_radius_m,
                           footprint_radius_m=config.footprint_radius_m)
    if problem is not None:
        whose = "" if config.goal is not None else " (the world's own goal)"
        raise ParameterError(f"goal: {problem}{whose}")
    return goal[0], goal[1]


def run_navigation(world: World, rulebase: RuleBase | Engine, config: RunConfig | None = None,
                   *, seed: int, observers: Sequence[Observer] = (),
                   record_fuzzy: bool = True) -> NavigationResult:
    """Navigate ``world`` from its start to its goal with ``rulebase`` (module docstring).

    ``rulebase`` may be a compiled `Engine` (reused across runs: compiling is the slow
    part of a short run); ``config.mode`` then must be None or the engine's mode.
    ``observers`` run after the recorder and the time limit (e.g. progress, interruption).
    ``record_fuzzy=False`` leaves the fuzzy variables out of the trace (for benchmarks).
    """
    cfg = RunConfig() if config is None else config
    engine = navigation_engine(rulebase, cfg)
    start, goal = start_and_goal(world, cfg)
    navigator = Navigator.for_settings(engine, goal, cfg)
    try:
        result = simulate(world, navigator, cfg, seed=seed, start=start, goal=goal,
                          engine=engine, observers=observers, record_fuzzy=record_fuzzy)
    except ControllerError as exc:  # the part that ran carries the rule base's name too
        if exc.partial is not None:
            rulebase_labelled(exc.partial, engine)
        raise
    return rulebase_labelled(result, engine)


def rulebase_labelled(result: NavigationResult, engine: Engine) -> NavigationResult:
    """``result`` with the rule base's name, file and mode in its summary and trace
    metadata (what `run_navigation` and a lockstep batch add)."""
    result.summary.update(rulebase=engine.rulebase.name, rulebase_file=engine.rulebase.file,
                          mode=engine.mode.value)
    result.trace.metadata.update(rulebase_file=engine.rulebase.file, mode=engine.mode.value)
    return result


def simulate(world: World, controller: SensingController, config: RunConfig, *, seed: int,
             start: tuple[float, float, float], goal: tuple[float, float] | None,
             engine: Engine | None = None, observers: Sequence[Observer] = (),
             record_fuzzy: bool = True, controller_name: str = "") -> NavigationResult:
    """Run ``controller`` in the navigation loop from ``start`` (goal None: none to reach).

    ``engine`` is the controller's rule base, if it has one: with ``record_fuzzy`` the
    trace holds its variables (`fuzzynav.sim.inferlog`), else only the inference rows.
    ``controller_name`` is what errors call it (default its class name). A controller
    that fails (`ControllerError`) ends the run: the error is raised with ``partial`` the
    result of the part that ran (outcome ``interrupted``, the summary's ``error`` its text).
    """
    recording = start_recording(world, controller, config, seed=seed, start=start, goal=goal,
                                engine=engine, observers=observers, record_fuzzy=record_fuzzy,
                                controller_name=controller_name)
    try:
        outcome = run(recording.sim, recording.observers)
    except ControllerError as exc:  # what ran is kept, as for Ctrl-C
        exc.partial = recording.result(Outcome.INTERRUPTED)
        exc.partial.summary["error"] = str(exc)
        raise
    return recording.result(outcome)


@dataclass
class Recording:
    """A navigation run being recorded: step it with ``Episode(sim, observers)`` (what
    `simulate` does through `run`), then `result` gives the summary and the trace."""

    sim: NavigationSimulation
    observers: tuple[Observer, ...]    # the recorder, the time limit, the caller's
    engine: Engine | None              # the rule base whose variables the trace holds
    seed: int
    start: tuple[float, float, float]
    goal: tuple[float, float] | None
    config: RunConfig

    @property
    def world(self) -> World:
        return self.sim.world

    @property
    def trace(self) -> NavigationTrace:
        assert self.sim.trace is not None  # set by prepared_simulation
        return self.sim.trace

    def result(self, outcome: Outcome) -> NavigationResult:
        """The run so far, ended by ``outcome`` (the observers told already)."""
        return finished_result(self.sim, outcome, self.config, seed=self.seed,
                               start=self.start, goal=self.goal, engine=self.engine)


def start_recording(world: World, controller: SensingController, config: RunConfig, *,
                    seed: int, start: tuple[float, float, float],
                    goal: tuple[float, float] | None, engine: Engine | None = None,
                    observers: Sequence[Observer] = (), record_fuzzy: bool = True,
                    controller_name: str = "") -> Recording:
    """The loop of `simulate` with its trace recorder and time limit, ready to step."""
    sim, recorder = prepared_simulation(world, controller, config, seed=seed, start=start,
                                        goal=goal, engine=engine, record_fuzzy=record_fuzzy,
                                        controller_name=controller_name)
    return Recording(sim, (recorder, TimeLimit(config.duration_s), *observers),
                     engine if record_fuzzy else None, seed, start, goal, config)


def prepared_simulation(world: World, controller: SensingController, config: RunConfig, *,
                        seed: int, start: tuple[float, float, float],
                        goal: tuple[float, float] | None, engine: Engine | None,
                        record_fuzzy: bool, controller_name: str = ""
                        ) -> tuple[NavigationSimulation, TraceRecorder]:
    """`simulate`'s loop with its trace (``sim.trace``) and the recorder that fills it."""
    cfg = config
    sim = navigation_simulation(world, controller, cfg, seed=seed, start=start, goal=goal,
                                controller_name=controller_name)
    plant = sim.plant
    # Rows for the budget, up to a simulated hour: the buffers double if a run needs more.
    capacity = min(math.ceil(cfg.duration_s / plant.dt_s) + 2, _PREALLOCATED_ROWS)
    recorder = TraceRecorder([plant], capacity=capacity)
    groups = cfg.sonar.schedule.groups
    if not record_fuzzy:
        engine = None
    trace = NavigationTrace(recorder, n_transducers=cfg.sonar.n_transducers, groups=groups,
                            input_names=engine.input_names if engine else (),
                            output_names=engine.output_names if engine else (),
                            capacity=capacity)
    sim.trace = trace
    trace.metadata.update(goal=None if goal is None else [goal[0], goal[1]],
                          start=list(start), geometry=navigator_geometry(cfg))
    return sim, recorder


def finished_result(sim: NavigationSimulation, outcome: Outcome, config: RunConfig, *,
                    seed: int, start: tuple[float, float, float],
                    goal: tuple[float, float] | None, engine: Engine | None
                    ) -> NavigationResult:
    """The result of a finished loop: its trace completed and summed up (``engine``: the
    rule base whose variables the trace holds, None: not recorded)."""
    trace = sim.trace
    assert trace is not None and sim.limits is not None  # set by prepared_simulation
    cfg, world = config, sim.world
    trace.finish(engine)
    summary = navigation_summary(trace, world, outcome, start=start, goal=goal,
                                 footprint_radius_m=cfg.footprint_radius_m, engine=engine)
    # ray_caster: the compiled and numpy kernels agree to rounding, not bit for bit
    summary.update(seed=seed, world=world.name, assembly=cfg.platform.kind.value,
                   duration_s=cfg.duration_s, ray_caster=RAY_CASTER,
                   footprint_radius_m=cfg.footprint_radius_m, goal_radius_m=cfg.goal_radius_m)
    summary.update(sim.limits.summary(summary["steps"]))
    return NavigationResult(outcome, summary, trace, cfg)


def navigation_simulation(world: World, controller: SensingController, config: RunConfig, *,
                          seed: int, start: tuple[float, float, float],
                          goal: tuple[float, float] | None,
                          controller_name: str = "") -> NavigationSimulation:
    """The loop of a run, ready to step: the platform and sonar streams of ``seed`` (one
    seed, two spawned streams), the wheels' shaft angles drawn from the platform's."""
    platform_rng, sonar_rng = np.random.default_rng(seed).spawn(2)
    phases = tuple(float(v) for v in platform_rng.uniform(0.0, 2.0 * math.pi, 3))
    robot = Platform(config.platform, platform_rng, pose=start,
                     shaft_angles_rad=phases)  # type: ignore[arg-type]
    return NavigationSimulation(PlatformPlant(robot), controller, world, config.sonar,
                                sonar_rng, goal_xy=goal, goal_radius_m=config.goal_radius_m,
                                footprint_radius_m=config.footprint_radius_m,
                                controller_name=controller_name)


def navigation_engine(rulebase: RuleBase | Engine, cfg: RunConfig) -> Engine:
    """The engine a run uses: ``rulebase`` compiled for ``cfg.mode``, or the engine given
    (its mode must agree)."""
    if isinstance(rulebase, Engine):
        if cfg.mode is not None and cfg.mode is not rulebase.mode:
            raise ParameterError(f"mode: the config asks for {cfg.mode.value} but the engine "
                                 f"given runs {rulebase.mode.value}; pass the rule base")
        return rulebase
    if not isinstance(rulebase, RuleBase):
        raise ParameterError(f"rulebase: expected a RuleBase or an Engine, but got "
                             f"{type(rulebase).__name__}")
    return rulebase.engine(cfg.mode)
