"""Observers that stand around the loop: a time limit and a progress callback.

(The trace recorder is in `fuzzynav.sim.trace`.) Observers never print: `Progress` calls
a function the caller gives it (the CLI passes a tqdm bar's ``update``).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from fuzzynav.errors import ParameterError
from fuzzynav.sim.loop import Outcome, Simulation

__all__ = ["Progress", "TimeLimit"]


class TimeLimit:
    """Truncate the run once ``limit_s`` of simulated time has passed."""

    def __init__(self, limit_s: float) -> None:
        if not (math.isfinite(limit_s) and limit_s > 0.0):
            raise ParameterError(f"limit_s: expected a finite time > 0 s, but got {limit_s}")
        self.limit_s = limit_s
        self._max_steps = 0

    def start(self, sim: Simulation) -> None:
        # In whole steps, so the limit does not depend on float rounding of the time.
        self._max_steps = sim.steps + math.ceil(self.limit_s / sim.dt_s - 1e-9)

    def after_step(self, sim: Simulation) -> Outcome | None:
        return Outcome.TIME_LIMIT if sim.steps >= self._max_steps else None

    def finish(self, sim: Simulation, outcome: Outcome) -> None:
        """Nothing to release."""


class Progress:
    """Report progress every ``every_steps`` steps as ``update(steps_since_last_call)``."""

    def __init__(self, update: Callable[[int], object], every_steps: int = 100) -> None:
        if every_steps < 1:
            raise ParameterError(f"every_steps: expected >= 1, but got {every_steps}")
        self.update = update
        self.every_steps = every_steps
        self._reported = 0

    def start(self, sim: Simulation) -> None:
        self._reported = sim.steps

    def after_step(self, sim: Simulation) -> Outcome | None:
        if sim.steps - self._reported >= self.every_steps:
            self.update(sim.steps - self._reported)
            self._reported = sim.steps
        return None

    def finish(self, sim: Simulation, outcome: Outcome) -> None:
        if sim.steps > self._reported:
            self.update(sim.steps - self._reported)
            self._reported = sim.steps
