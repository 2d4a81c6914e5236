"""Tables over a sweep's results: outcomes per world and rule base (for the end of a sweep)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["OUTCOME_COLUMNS", "outcome_table"]

#: The outcome columns of `outcome_table`, in order (``error``: the run raised).
OUTCOME_COLUMNS = ("goal_reached", "collision", "time_limit", "interrupted", "error")


def outcome_table(results: str | Path) -> list[dict[str, Any]]:
    """Per (world, rule base) of a results.parquet: runs, the count of each outcome, and
    the mean simulated time [s] of the runs that reached the goal (None when none did)."""
    import pandas as pd

    frame = pd.read_parquet(results)
    if frame.empty:
        return []
    failed = frame["error"].notna() if "error" in frame else pd.Series(False, frame.index)
    outcome = frame["outcome"].where(~failed, "error") if "outcome" in frame else \
        pd.Series("error", frame.index)
    rows = []
    for (world, rulebase), part in frame.groupby(["world", "rulebase"], sort=True):
        kinds = outcome[part.index]
        goal = part.loc[kinds == "goal_reached", "time_s"] if "time_s" in part else \
            pd.Series([], dtype=float)
        rows.append({"world": world, "rulebase": rulebase, "runs": len(part),
                     **{k: int((kinds == k).sum()) for k in OUTCOME_COLUMNS},
                     "mean_goal_time_s": float(goal.astype(float).mean()) if len(goal)
                     else None})
    return rows
