"""The objective of ``fuzzynav tune``: collisions far above time-outs, then time to goal.

Per run of a bench (a row of results.parquet, `fuzzynav.bench.table.derived_columns`):

    cost = collision x [the run collided, or raised]
         + time_out  x [the run ended otherwise without the goal (time limit)]
         + time      x time_ratio   (goals only: time taken / (shortest path / v_max))

and the objective is the mean cost over the runs (lower is better). The defaults, collision
1000, time_out 100, time 1, make one collision outweigh ten time-outs and a time-out outweigh
any time to goal a bench budget allows (the budget is at most 4 x the ideal time, or 120 s).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

__all__ = ["ObjectiveWeights", "bench_figures", "objective_value", "run_costs"]


@dataclass(frozen=True)
class ObjectiveWeights:
    """Weights of the objective (module docstring)."""

    collision: float = 1000.0
    time_out: float = 100.0
    time: float = 1.0

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def run_costs(frame: Any, weights: ObjectiveWeights) -> Any:
    """Each run's cost (a numpy array in the frame's order)."""
    raised = frame["error"].notna().to_numpy()
    outcome = frame["outcome"].to_numpy()
    goal = (outcome == "goal_reached") & ~raised
    collided = (outcome == "collision") | raised
    other = ~goal & ~collided
    ratio = np.where(goal, frame["time_ratio"].to_numpy(dtype=float, na_value=np.nan), 0.0)
    return (weights.collision * collided + weights.time_out * other
            + weights.time * np.nan_to_num(ratio))


def objective_value(frame: Any, weights: ObjectiveWeights) -> float:
    """The mean cost of the runs of ``frame``."""
    return float(np.mean(run_costs(frame, weights))) if len(frame) else math.inf


def bench_figures(frame: Any, weights: ObjectiveWeights) -> dict[str, float]:
    """The figures a tune reports for one bench: runs, goals, collisions, time-outs,
    errors, mean time to goal [s], mean time ratio, objective."""
    raised = frame["error"].notna()
    goal = (frame["outcome"] == "goal_reached") & ~raised
    reached = frame[goal]
    return {"runs": len(frame), "goals": int(goal.sum()),
            "collisions": int(((frame["outcome"] == "collision") & ~raised).sum()),
            "time_outs": int(((frame["outcome"] == "time_limit") & ~raised).sum()),
            "errors": int(raised.sum()),
            "mean_time_s": float(reached["time_s"].mean()) if len(reached) else math.nan,
            "mean_time_ratio": (float(reached["time_ratio"].mean()) if len(reached)
                                else math.nan),
            "objective": objective_value(frame, weights)}
