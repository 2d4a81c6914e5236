"""ResultsStore: whatever order and repetition rows arrive in, the table has each run once."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pandas as pd
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.batch import ResultsStore, RunRecord


def _record(i: int, value: float) -> RunRecord:
    run_id = f"{i:020x}"
    return RunRecord(run_id, {"world": "w", "rulebase": "r", "mode": "board", "seed": i,
                              "x_m": value, "error": None, "wall_s": 0.0, "run_id": run_id})


@settings(deadline=None, max_examples=25)
@given(st.lists(st.tuples(st.integers(0, 9), st.floats(-1e3, 1e3)), max_size=30),
       st.permutations(range(10)))
def test_each_run_once_last_write_wins_in_grid_order(
        arrivals: list[tuple[int, float]], grid: list[int]) -> None:
    with tempfile.TemporaryDirectory() as tmp, ResultsStore(Path(tmp)) as store:
        last: dict[int, float] = {}
        for i, value in arrivals:
            store.add(_record(i, value))
            last[i] = value
        ids = [f"{i:020x}" for i in grid]
        rows = store.consolidate(ids, ["world", "rulebase", "mode", "seed"])
        assert rows == len(last)
        assert store.finished() == {f"{i:020x}" for i in last}
        assert not [p for p in Path(tmp).rglob("*.tmp")]
        if last:
            df = pd.read_parquet(store.results_path)
            expected = [i for i in grid if i in last]
            assert df["seed"].tolist() == expected
            assert df["x_m"].tolist() == [last[i] for i in expected]
            assert list(df.columns) == ["world", "rulebase", "mode", "seed", "x_m", "error",
                                        "wall_s", "run_id"]


def test_failed_runs_are_finished_unless_retried(tmp_path: Path) -> None:
    with ResultsStore(tmp_path) as store:
        store.add(_record(1, 0.5))
        bad = _record(2, 0.0)
        bad.row["error"] = "RuntimeError: no"
        store.add(bad)
        assert store.finished() == {f"{1:020x}", f"{2:020x}"}
        assert store.finished(include_failed=False) == {f"{1:020x}"}
        assert RunRecord(bad.run_id, bad.row).failed
