"""CI's bench (issue 14): the shipped `ci` suite (30 held-out worlds) with the sub-goal
navigator, end to end. It holds what the navigator achieves as a floor, not the issue's
target: no collision in any run (a designed property), and at least 70 % of the goals (the
navigator reaches 73 %; the issue asks for >= 90 %, not met, README "Benchmarks")."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from fuzzynav.bench import run_bench
from fuzzynav.sim.shipped import shipped_rulebase, shipped_suite


def test_the_ci_suite_has_no_collision_and_most_goals(tmp_path: Path) -> None:
    report = run_bench(shipped_suite("ci"), tmp_path,
                       rulebase=shipped_rulebase("navigator_deliberate.yaml"), workers=1)
    frame = pd.read_parquet(report.results_path)
    assert len(frame) == 30 and frame["error"].isna().all()
    assert set(frame["family"]) == {"forest", "rooms", "maze", "field", "trap", "clutter"}
    assert (frame["outcome"] == "collision").sum() == 0
    assert (frame["min_clearance_m"] > 0.0).all()          # the footprint never touched
    goals = int((frame["outcome"] == "goal_reached").sum())
    assert goals >= 21, f"{goals} of 30 goals"
    assert report.overall.goal == goals / 30
