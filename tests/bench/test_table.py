"""The bench's derived columns and family rows, computed by hand on a small frame."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from fuzzynav.bench.table import derived_columns, family_table


def _run(family: str, outcome: str | None, est: tuple[float, float] | None,
         time_s: float = 60.0) -> dict[str, object]:
    return {"family": family, "world_seed": 1, "outcome": outcome,
            "error": None if outcome else "boom", "shortest_path_m": 10.0,
            "path_length_m": 12.0, "time_s": time_s, "goal_radius_m": 0.25,
            "min_clearance_m": 0.1, "goal": {"x_m": 5.0, "y_m": 5.0},
            "final_estimated_pose": None if est is None else
            {"x_m": est[0], "y_m": est[1], "psi_deg": 0.0}}


def test_drift_is_a_time_out_whose_estimate_ended_at_the_goal() -> None:
    frame = derived_columns(pd.DataFrame([
        _run("rooms", "time_limit", (5.1, 5.2)),      # 0.224 m from the goal: drift
        _run("rooms", "time_limit", (5.2, 5.2)),      # 0.283 m: lost, not drift
        _run("rooms", "goal_reached", (5.0, 5.1), time_s=25.0),
        _run("maze", "collision", (5.0, 5.0)),        # at the goal, but it collided
        _run("maze", None, None),                     # raised: no pose
    ]))
    assert list(frame["drift"]) == [True, False, False, False, False]
    rows = {r.family: r for r in family_table(frame)}
    assert rows["rooms"].drift == pytest.approx(1 / 3)
    assert rows["rooms"].time_out == pytest.approx(2 / 3)
    assert rows["maze"].drift == 0.0 and rows["all"].drift == pytest.approx(1 / 5)
    # the goal run: ideal 20 s, taken 25 s
    assert frame["run_score"].iloc[2] == pytest.approx(20.0 / 25.0)
    assert rows["rooms"].score == pytest.approx(0.8 / 3)
    assert math.isnan(rows["maze"].mean_time_s)
