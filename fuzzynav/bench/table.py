"""A bench's numbers: derived columns of results.parquet, the table by family, the score.

Per run: ``success`` (goal reached), ``path_ratio`` = path length / shortest path (goals
only), ``ideal_time_s`` = shortest path / v_max, ``time_ratio`` = time taken / ideal time
(goals only), and ``run_score`` = success x ideal time / max(time taken, ideal time) (1 for
the goal reached along the shortest path at full speed, 0 for a failure); ``drift``: a
time-out whose dead-reckoned estimate ended within the goal radius of the goal (the
navigator believed it had arrived: its odometry error exceeded the goal radius, a failure
of dead reckoning rather than of steering; the table's ``drift`` column counts them among
the time-outs).

The **score** of a bench is the mean ``run_score`` over its runs (a run that raised counts
0): success weighted by how close to the ideal time the goal was reached (an SPL-like
figure: Anderson et al., "On Evaluation of Embodied Navigation Agents", 2018, weight time
instead of path length).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from fuzzynav.sim.runconfig import RunConfig

__all__ = ["FamilyRow", "derived_columns", "family_table", "score"]


def derived_columns(frame: Any) -> Any:
    """``frame`` (results.parquet) with the per-run columns of the module docstring."""
    v_max = RunConfig().platform.v_max_m_s
    out = frame.copy()
    out["world_seed"] = out["world_seed"].astype("Int64")  # NaN for file worlds
    ok = out["error"].isna()
    outcome = out.get("outcome")
    out["success"] = ok & (outcome == "goal_reached") if outcome is not None else False
    out["ideal_time_s"] = out["shortest_path_m"] / v_max
    goal = out["success"]
    out["path_ratio"] = np.where(goal, out.get("path_length_m", np.nan) / out["shortest_path_m"],
                                 np.nan)
    out["time_ratio"] = np.where(goal, out.get("time_s", np.nan) / out["ideal_time_s"], np.nan)
    taken = np.maximum(out.get("time_s", np.inf), out["ideal_time_s"])
    out["run_score"] = np.where(goal, out["ideal_time_s"] / taken, 0.0)
    out["drift"] = (outcome == "time_limit") & (_estimated_goal_distance_m(out)
                                                <= out.get("goal_radius_m", np.nan))
    return out


def _estimated_goal_distance_m(frame: Any) -> Any:
    """Per run the distance of the final estimated pose to the goal [m] (NaN without)."""
    def xy(column: str, axis: str) -> Any:
        if column not in frame:
            return np.full(len(frame), np.nan)
        return np.array([p[axis] if isinstance(p, dict) and p.get(axis) is not None
                         else np.nan for p in frame[column]], dtype=np.float64)

    return np.hypot(xy("final_estimated_pose", "x_m") - xy("goal", "x_m"),
                    xy("final_estimated_pose", "y_m") - xy("goal", "y_m"))


@dataclass(frozen=True)
class FamilyRow:
    """One line of the bench table (rates are shares of the runs, 0..1)."""

    family: str
    runs: int
    goal: float
    collision: float
    time_out: float
    drift: float                # time-outs at the estimated goal (module docstring)
    errors: int
    mean_time_s: float          # of the runs that reached the goal (NaN if none)
    path_ratio: float           # mean path / shortest path, goals only
    min_clearance_m: float      # smallest over the runs
    score: float

    def as_dict(self) -> dict[str, Any]:
        return {k: (None if isinstance(v, float) and math.isnan(v) else v)
                for k, v in asdict(self).items()}


def _row(name: str, part: Any) -> FamilyRow:
    n = len(part)
    outcome = part.get("outcome")

    def share(value: str) -> float:
        return float((outcome == value).sum() / n) if n and outcome is not None else 0.0

    goals = part[part["success"]]
    clearance = part.get("min_clearance_m")
    return FamilyRow(
        family=name, runs=n, goal=share("goal_reached"), collision=share("collision"),
        time_out=share("time_limit"), drift=float(part["drift"].mean()) if n else 0.0,
        errors=int(part["error"].notna().sum()),
        mean_time_s=float(goals["time_s"].mean()) if len(goals) else math.nan,
        path_ratio=float(goals["path_ratio"].mean()) if len(goals) else math.nan,
        min_clearance_m=float(clearance.min()) if clearance is not None and n else math.nan,
        score=float(part["run_score"].mean()) if n else 0.0)


def family_table(frame: Any) -> list[FamilyRow]:
    """One row a family (in order of first appearance), then ``all``."""
    names = list(dict.fromkeys(frame["family"]))
    return [*(_row(f, frame[frame["family"] == f]) for f in names), _row("all", frame)]


def score(frame: Any) -> float:
    """The bench score (module docstring)."""
    return float(frame["run_score"].mean()) if len(frame) else 0.0
