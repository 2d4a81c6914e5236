"""The navigation loop (SPEC 9): one 100 Hz step of sonar ring, controller and platform.

One step (`NavigationSimulation.step`):

1. the navigator (or your own controller, `fuzzynav.control.protocol`) gets the
   dead-reckoned estimate and returns the body command; it runs the rule base only when
   new readings arrived (the sonar rate), else holds its command; the command is clipped
   to the platform's preset limits (`CommandLimits`, counted; NaN is `ControllerError`);
2. the platform moves one loop period under it (with the paper's saturation);
3. the simulator fires the sonar groups whose firing time falls in the period, each at the
   true pose at its firing time (interpolated over the period), and hands the readings to
   the navigator when the group's listening window ends (one ping period later: the echo
   of the farthest wall is back by then), in time for the next step;
4. the simulator checks the true pose: the footprint touching an obstacle ends the run
   (`Outcome.COLLISION`), the centre within the goal radius too (`Outcome.GOAL_REACHED`).

Observers stand around it: the trace recorder, the time limit (`Outcome.TIME_LIMIT`,
truncated) and whatever the caller adds (progress). One seed drives two independent
streams (platform, sonar), so one seed gives one trace, bit for bit.
"""

from __future__ import annotations

import collections
import math
from collections.abc import Sequence
from typing import Protocol

import numpy as np

from fuzzynav.errors import ControllerError, ParameterError
from fuzzynav.fuzzy.engine import InferenceResult
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.sim.loop import CommandLimits, Controller, Outcome, Simulation
from fuzzynav.sim.navtrace import NavigationTrace
from fuzzynav.sim.plant import PlatformPlant
from fuzzynav.sim.spots import start_problem
from fuzzynav.world.model import World

__all__ = ["NavigationSimulation", "SensingController"]

_EPS_S = 1e-9  # [s] time comparisons of firing and delivery against loop instants
#: A firing whose echoes are still on their way: (ready time [s], group, ranges [m],
#: firing time [s], true pose at the firing time).
_Pending = tuple[float, int, list[float], float, tuple[float, float, float]]


class SensingController(Controller, Protocol):
    """A loop controller that takes sonar readings (a `Navigator`, a scripted joystick)."""

    #: Rule-base inferences so far, and the crisp inputs of the last one (engine order).
    inferences: int
    last_inputs: tuple[float, ...]
    last_result: InferenceResult | None

    def sense(self, indices: Sequence[int], ranges_m: Sequence[float]) -> None:
        """New readings [m] of the transducers ``indices``."""
        ...


class NavigationSimulation(Simulation):
    """The loop of `fuzzynav.sim.loop` with a sonar ring fired by the simulator and the
    outcomes judged on the true pose. Without a goal, only a collision ends the run."""

    controller: SensingController
    plant: PlatformPlant

    def __init__(self, plant: PlatformPlant, controller: SensingController, world: World,
                 sonar: SonarRing, sonar_rng: np.random.Generator, *,
                 goal_xy: tuple[float, float] | None, goal_radius_m: float,
                 footprint_radius_m: float, controller_name: str = "") -> None:
        params = plant.platform.params
        super().__init__(plant, controller,
                         CommandLimits(params.v_max_m_s, params.psidot_max_rad_s))
        self.world = world
        self.sonar = sonar
        self.trace: NavigationTrace | None = None
        self._truth = plant.platform.truth
        self._estimate = plant.platform.estimate
        # Bound once: the per-step code makes no attribute look-ups it can avoid.
        self._plant_step = plant.platform.step_polar
        self._act = controller.act
        self._sense = controller.sense
        assert self.limits is not None  # set above (for mypy)
        self._v_max = params.v_max_m_s
        self._rate_max = params.psidot_max_rad_s
        self._clip = self.limits.clip
        self.controller_name = controller_name or type(controller).__name__  # for errors
        self._scan = sonar.scan_group
        #: The sonar's noise stream (None when the ring is noiseless): a lockstep batch casts
        #: many robots' firings at once, each with its own.
        self.sonar_rng = sonar_rng if (sonar.noise or sonar.dropout or sonar.crosstalk) else None
        self._schedule = sonar.schedule
        self._groups = sonar.schedule.groups
        self._next_firing = 0
        self._next_firing_s = self._schedule.time_of(0)
        self._pending: collections.deque[_Pending] = collections.deque()
        self._next_ready_s = math.inf       # ready time of the first pending firing
        # No goal: one that is never reached.
        self._goal = goal_xy if goal_xy is not None else (math.inf, math.inf)
        self._goal_r2 = goal_radius_m * goal_radius_m
        self._footprint_m = footprint_radius_m
        self._inferences = 0
        # Collision test: no obstacle within `_safe_m` of `_checked` plus the footprint.
        x, y, _ = self._truth.pose
        self._checked = (x, y)
        problem = start_problem(world, (x, y), footprint_radius_m)
        if problem is not None:
            raise ParameterError(problem)
        self._safe_m = self._clearance(x, y) - footprint_radius_m

    def step(self) -> Outcome | None:
        """One control cycle; the outcome when the run ends here, else None."""
        t0 = self.steps * self.dt_s
        x, y, psi = self._estimate.pose
        return self.advance(self.commanded(t0, self._act(t0, x, y, psi)), t0, None)

    # The phases of a step, apart so a lockstep batch (`fuzzynav.sim.lockstep`) can run
    # each phase for all its robots: the controller's command, limited and logged
    # (`commanded`); the platform's cycle with the sonar firings due in it (`advance`;
    # a batch casts them together and hands them back with `queue_readings`); the readings
    # handed over and the outcome judged (`judge`). `step` is the three in a row.
    def commanded(self, t0: float, command: tuple[float, float, float]
                  ) -> tuple[float, float, float]:
        """The controller's ``command`` at ``t0`` within the preset limits (clipped and
        counted); an inference the controller ran since the last call is logged."""
        v_max, rate_max = self._v_max, self._rate_max
        if not (-v_max <= command[0] <= v_max and -rate_max <= command[2] <= rate_max):
            command = self._limited(t0, command)
        nav = self.controller
        if nav.inferences != self._inferences:
            self._inferences = nav.inferences
            self._log_inference(self.steps + 1, nav)
        return command

    def advance(self, command: tuple[float, float, float], t0: float,
                firings: list[tuple[float, int, tuple[float, float, float]]] | None
                ) -> Outcome | None:
        """The platform's cycle from ``t0`` under ``command``, the sonar fired; the outcome.
        With ``firings`` (a batch) the firings due, (time [s], group, true pose), are
        appended there to be cast together, and the outcome is left to `judge`."""
        start = self.firing_start()
        self._plant_step(*command)
        return self.advanced(command, t0, start, firings)

    def firing_start(self) -> tuple[float, float, float] | None:
        """The true pose now if a sonar group fires during the coming cycle, else None (a
        lockstep batch asks before it steps all the platforms at once)."""
        if self._next_firing_s < (self.steps + 1) * self.dt_s - _EPS_S:
            return self._truth.pose
        return None

    def advanced(self, command: tuple[float, float, float], t0: float,
                 start: tuple[float, float, float] | None,
                 firings: list[tuple[float, int, tuple[float, float, float]]] | None
                 ) -> Outcome | None:
        """The rest of `advance` once the platform has stepped under ``command``: the
        groups due fired from ``start`` (`firing_start`'s) on, the step counted."""
        steps = self.steps
        t1 = (steps + 1) * self.dt_s
        if start is not None:  # a group fires during this period
            if firings is None:
                self._fire(t0, t1, start)
            else:
                firings += self._firings(t0, t1, start)
        self.command = command
        self.steps = steps + 1
        return self.judge(t1) if firings is None else None

    def judge(self, t1: float) -> Outcome | None:
        """Readings back by ``t1`` to the controller; then the true pose judged: the goal,
        and a collision only when the platform may have moved out of the disc known to be
        clear (see _recheck)."""
        if self._next_ready_s <= t1 + _EPS_S:
            self._deliver(t1, self.steps)
        x, y, _ = self._truth.pose
        cx, cy = self._checked
        if math.hypot(x - cx, y - cy) >= self._safe_m and self._recheck(x, y):
            return Outcome.COLLISION
        gx, gy = self._goal
        if (x - gx) ** 2 + (y - gy) ** 2 <= self._goal_r2:
            return Outcome.GOAL_REACHED
        return None

    def _limited(self, t_s: float, command: tuple[float, float, float]
                 ) -> tuple[float, float, float]:
        """A command past the limits, clipped (and counted); NaN is the controller's bug."""
        if math.isnan(command[0]) or math.isnan(command[2]):
            raise ControllerError(f"controller '{self.controller_name}' at t = {t_s:.2f} s: "
                                  f"the command {command} has NaN",
                                  controller=self.controller_name)
        return self._clip(*command)

    def _deliver(self, t1: float, row: int) -> None:
        """Hand the navigator every firing whose echoes are back by ``t1``."""
        pending = self._pending
        while pending and pending[0][0] <= t1 + _EPS_S:
            _, group, ranges, t_fire, pose = pending.popleft()
            self._sense(self._groups[group], ranges)
            if self.trace is not None:
                self.trace.firings.append((t_fire, group, row, *pose, *ranges))
        self._next_ready_s = pending[0][0] if pending else math.inf

    def _recheck(self, x: float, y: float) -> bool:
        """Moved as far as the margin of the last check: measure again; True: collision."""
        self._checked = (x, y)
        self._safe_m = self._clearance(x, y) - self._footprint_m
        return self._safe_m <= 0.0

    def _fire(self, t0: float, t1: float, start: tuple[float, float, float]) -> None:
        """Fire every group due in [t0, t1) at the true pose of its firing time."""
        for t_fire, group, pose in self._firings(t0, t1, start):
            ranges = self._scan(self.world, pose, group, self.sonar_rng).tolist()
            self.queue_readings(t_fire, group, ranges, pose)

    def _firings(self, t0: float, t1: float, start: tuple[float, float, float]
                 ) -> list[tuple[float, int, tuple[float, float, float]]]:
        """The firings due in [t0, t1): (time [s], group, true pose at that time), the
        schedule moved past them (a lockstep batch casts them for many robots at once)."""
        end = self._truth.pose
        schedule = self._schedule
        due = []
        while self._next_firing_s < t1 - _EPS_S:
            t_fire = self._next_firing_s
            a = (t_fire - t0) / (t1 - t0)
            pose = (start[0] + a * (end[0] - start[0]), start[1] + a * (end[1] - start[1]),
                    start[2] + a * (end[2] - start[2]))
            due.append((t_fire, schedule.group_of(self._next_firing), pose))
            self._next_firing += 1
            self._next_firing_s = schedule.time_of(self._next_firing)
        return due

    def queue_readings(self, t_fire: float, group: int, ranges: list[float],
                       pose: tuple[float, float, float]) -> None:
        """A firing's readings (``ranges`` [m] of ``group``, fired at ``t_fire`` from the true
        ``pose``), on their way until its listening window ends."""
        self._pending.append((t_fire + self._schedule.period_s, group, ranges, t_fire, pose))
        self._next_ready_s = self._pending[0][0]

    def _clearance(self, x: float, y: float) -> float:
        return float(self.world.clearance(x, y))

    def log_inference(self, values: Sequence[float], outputs: dict[str, float],
                      no_rule_fired: set[str] | frozenset[str]) -> None:
        """An inference the controller took from outside its ``act`` (a lockstep batch's
        board batch): logged, and counted as logged, as `commanded` logs one."""
        self._inferences = self.controller.inferences
        if self.trace is not None:
            self.trace.inferences.add(self.steps + 1, values, outputs, no_rule_fired)

    def _log_inference(self, row: int, nav: SensingController) -> None:
        result = nav.last_result
        if self.trace is None or result is None:
            return
        self.trace.inferences.add(row, nav.last_inputs, result.outputs, result.no_rule_fired)
