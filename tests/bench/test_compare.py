"""benchmarks/bench_compare.py: runs paired by (family, world seed, run seed), flips counted."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from benchmarks.bench_compare import paired, summary


def _bench(folder: Path, outcomes: list[tuple[str, int, int, str]]) -> Path:
    folder.mkdir()
    pd.DataFrame(outcomes, columns=["family", "world_seed", "seed", "outcome"]).to_parquet(
        folder / "results.parquet")
    return folder


def test_flips_and_the_sign_test_by_hand(tmp_path: Path) -> None:
    goal, out, hit = "goal_reached", "time_limit", "collision"
    base = [*[("rooms", w, s, out) for w in range(3) for s in (0, 1)],
            ("maze", 0, 0, goal), ("maze", 1, 0, goal)]
    new = [*[("rooms", w, s, goal) for w in range(3) for s in (0, 1)][:5],
           ("rooms", 2, 1, hit), ("maze", 0, 0, out), ("maze", 9, 0, goal)]  # maze 9: new only
    runs = paired(_bench(tmp_path / "a", base), _bench(tmp_path / "b", new))
    assert len(runs) == 7                       # maze 1 and maze 9 are in one bench only
    table = summary(runs)
    rooms, maze, every = table.loc["rooms"], table.loc["maze"], table.loc["all"]
    assert (rooms["goals base"], rooms["goals new"], rooms["gained"], rooms["lost"]) == (0, 5, 5, 0)
    assert rooms["coll. new"] == 1 and rooms["coll. base"] == 0
    # two-sided sign test: 5 of 5 one way, p = 2 * 0.5 ** 5
    assert rooms["sign test p"] == pytest.approx(round(2 * 0.5 ** 5, 3))
    assert (maze["gained"], maze["lost"], maze["sign test p"]) == (0, 1, 1.0)
    # 5 gained, 1 lost: p = 2 * (C(6,0) + C(6,1)) / 2 ** 6 = 14 / 64
    assert (every["runs"], every["gained"], every["lost"]) == (7, 5, 1)
    assert every["sign test p"] == pytest.approx(round(14 / 64, 3))
