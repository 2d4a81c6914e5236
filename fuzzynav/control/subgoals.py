"""Sub-goals for the sonar navigator: a sequence of via points it seeks one after another.

The map-aided mode (``fuzzynav bench --map``): a global planner, which knows the world,
gives via points; the fuzzy navigator steers to each in turn and avoids what it meets with
its rule base as ever. `SubGoalNavigator` wraps a `Navigator` and moves its goal on to the
next via point once the dead-reckoned estimate is within ``switch_radius_m`` of the current
one (the last is the real goal, never passed). Only the goal the rule base sees changes:
every steering decision stays in the rule base.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from fuzzynav.control.navigator import Command, Navigator
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.engine import InferenceResult

__all__ = ["SubGoalNavigator"]


class SubGoalNavigator:
    """A `Navigator` fed the via points ``goals`` (the last one the goal) as sub-goals."""

    def __init__(self, navigator: Navigator, goals: Sequence[tuple[float, float]], *,
                 switch_radius_m: float = 0.75) -> None:
        if not goals:
            raise ParameterError("goals: expected at least one via point (the goal)")
        if not (math.isfinite(switch_radius_m) and switch_radius_m > 0.0):
            raise ParameterError(f"switch_radius_m: expected > 0, but got {switch_radius_m}")
        self.navigator = navigator
        self.goals = tuple((float(x), float(y)) for x, y in goals)
        self.switch_radius_m = float(switch_radius_m)
        self.outcome: None = None
        self.reset()

    def reset(self) -> None:
        """Back to the first via point, readings forgotten."""
        self.navigator.reset()
        self.current = 0
        self.navigator.goal_xy = self.goals[0]

    # what the navigation loop reads of a sensing controller: the navigator's own
    @property
    def inferences(self) -> int:
        return self.navigator.inferences

    @inferences.setter
    def inferences(self, value: int) -> None:
        self.navigator.inferences = value

    @property
    def last_inputs(self) -> tuple[float, ...]:
        return self.navigator.last_inputs

    @last_inputs.setter
    def last_inputs(self, value: tuple[float, ...]) -> None:
        self.navigator.last_inputs = value

    @property
    def last_result(self) -> InferenceResult | None:
        return self.navigator.last_result

    @last_result.setter
    def last_result(self, value: InferenceResult | None) -> None:
        self.navigator.last_result = value

    def sense(self, indices: Sequence[int], ranges_m: Sequence[float]) -> None:
        self.navigator.sense(indices, ranges_m)

    def act(self, t_s: float, x_m: float, y_m: float, psi_rad: float) -> Command:
        """Move on to the next via point when near the current one, then steer to it."""
        last = len(self.goals) - 1
        while self.current < last:
            gx, gy = self.goals[self.current]
            if math.hypot(gx - x_m, gy - y_m) > self.switch_radius_m:
                break
            self.current += 1
            self.navigator.goal_xy = self.goals[self.current]
        return self.navigator.act(t_s, x_m, y_m, psi_rad)
