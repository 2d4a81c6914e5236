"""A gradient-free coordinate search that never leaves its feasible set.

The board's arithmetic is a step function of every breakpoint (inputs quantised to
elements, grades to 16 levels), so gradients are zero almost everywhere: a pattern search
fits it where a gradient method stalls. Each pass visits every coordinate in an order drawn
from the seed, tries one step up and one down, and keeps a move that lowers the loss and
keeps the vector feasible; a pass that moves nothing halves every step, until each step is
below its floor or the budget of evaluations is spent (Hooke & Jeeves' exploratory move,
without the pattern step).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fuzzynav._types import FloatArray

__all__ = ["SearchResult", "coordinate_search"]


@dataclass(frozen=True)
class SearchResult:
    theta: FloatArray
    loss: float
    initial_loss: float
    evaluations: int
    passes: int


def coordinate_search(loss: Callable[[FloatArray], float], theta0: FloatArray,
                      feasible: Callable[[FloatArray], bool], *, steps: FloatArray,
                      floors: FloatArray, rng: np.random.Generator,
                      max_evaluations: int = 2000,
                      progress: Callable[[int, int], None] | None = None) -> SearchResult:
    """Minimise ``loss`` from the feasible ``theta0`` (module docstring).

    ``progress(done, total)`` is called after each evaluation (total: the budget).
    """
    theta = np.array(theta0, dtype=np.float64)
    step = np.array(steps, dtype=np.float64)
    best = first = float(loss(theta))
    used, passes = 1, 0
    while used < max_evaluations and np.any(step >= floors):
        passes += 1
        moved = False
        for i in rng.permutation(len(theta)):
            if step[i] < floors[i]:
                continue
            for sign in (1.0, -1.0):
                trial = theta.copy()
                trial[i] += sign * step[i]
                if not feasible(trial):
                    continue
                value = float(loss(trial))
                used += 1
                if progress is not None:
                    progress(used, max_evaluations)
                if value < best - 1e-12:
                    theta, best, moved = trial, value, True
                    break
            if used >= max_evaluations:
                break
        if not moved:
            step = step / 2.0
    return SearchResult(theta, best, first, used, passes)
