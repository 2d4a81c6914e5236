"""`fuzzynav bench` end to end on a tiny suite: table, results.parquet, resumption, --map."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from fuzzynav.bench import load_suite, run_bench
from fuzzynav.cli import main
from fuzzynav.control.subgoals import SubGoalNavigator
from tests.batch.fakes import BatchSpy

WORLDS = Path(__file__).resolve().parents[2] / "worlds"


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("suite")
    suite = folder / "tiny.yaml"
    suite.write_text(f"name: tiny\nduration: 25\nfamilies:\n"
                     f"  trap: {{count: 1, seed_start: 7, options: {{extras: 0}}}}\n"
                     f"worlds: [{WORLDS / 'empty.yaml'}]\n")
    return suite


def test_tiny_bench_end_to_end(tiny: Path, tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["bench", str(tiny), "--out", str(tmp_path),
                                       "--workers", "1"])
    assert result.exit_code == 0, result.output
    frame = pd.read_parquet(tmp_path / "results.parquet")
    assert len(frame) == 2 and frame["run_id"].is_unique
    assert list(frame["family"]) == ["trap", "file"]
    assert frame["world_seed"].iloc[0] == 7 and pd.isna(frame["world_seed"].iloc[1])
    empty = frame.iloc[1]
    assert empty["outcome"] == "goal_reached"          # empty.yaml: 19 s to the goal
    assert empty["shortest_path_m"] == pytest.approx(np.hypot(8.0, 6.0), abs=1e-9)
    assert empty["path_ratio"] == pytest.approx(empty["path_length_m"]
                                                / empty["shortest_path_m"])
    ideal = empty["shortest_path_m"] / 0.5
    assert empty["run_score"] == pytest.approx(ideal / max(empty["time_s"], ideal))
    trap = frame.iloc[0]
    assert trap["outcome"] in ("time_limit", "collision", "goal_reached")
    assert trap["run_score"] == (0.0 if trap["outcome"] != "goal_reached" else trap["run_score"])
    assert len(trap["path_xy_m"]) >= 25 * 100 // 25 // 2            # a thinned true path
    for key in ("narrowest_passage_m", "clutter", "straight_line_m", "time_s", "error"):
        assert key in frame.columns
    summary = json.loads((tmp_path / "bench.json").read_text())
    assert summary["score"] == pytest.approx(frame["run_score"].mean())
    rows = {r["family"]: r for r in summary["families"]}
    assert rows["file"]["goal"] == 1.0 and rows["all"]["runs"] == 2
    assert rows["all"]["goal"] == pytest.approx((frame["outcome"] == "goal_reached").mean())
    lines = result.output.splitlines()
    assert lines[0] == "tiny: 2 runs"
    assert lines[1].split() == ["family", "runs", "goal", "coll.", "t-out", "drift", "err",
                                "time[s]", "path/sp", "min", "cl[m]", "score"]
    assert lines[3].split()[:3] == ["file", "1", "100%"]
    assert f"score {summary['score']:.3f}" in result.output
    assert (tmp_path / "bench.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "worlds" / "trap-7.yaml").is_file()
    again = run_bench(tiny, tmp_path, workers=1)               # resumes: nothing to run
    assert again.sweep.skipped == 2 and again.sweep.ran == 0
    assert again.score == pytest.approx(summary["score"])


def test_map_aided_runs_are_other_runs(tiny: Path, tmp_path: Path) -> None:
    suite = load_suite(tiny)
    report = run_bench(suite, tmp_path, map_aided=True, workers=1)
    frame = pd.read_parquet(report.results_path)
    assert frame["map"].all() and report.map_aided
    via = np.array([list(p) for p in frame.iloc[0]["via_points_m"]])
    assert len(via) >= 2
    assert np.all(np.hypot(*np.diff(via, axis=0).T) >= 0.75 - 1e-9)   # thinned
    world = frame.iloc[0]["goal"]
    assert tuple(via[-1]) == pytest.approx((world["x_m"], world["y_m"]))
    assert [list(p) for p in frame.iloc[1]["via_points_m"]] == [[9.0, 7.0]]  # empty: the goal


class _FakeNavigator:
    def __init__(self) -> None:
        self.goal_xy = (0.0, 0.0)
        self.inferences = 0
        self.last_inputs: tuple[float, ...] = ()
        self.last_result = None
        self.seen: list[tuple[float, float]] = []

    def reset(self) -> None:
        pass

    def sense(self, indices: object, ranges_m: object) -> None:
        pass

    def act(self, t_s: float, x_m: float, y_m: float, psi_rad: float
            ) -> tuple[float, float, float]:
        self.seen.append(self.goal_xy)
        return (0.1, 0.0, 0.0)


def test_sub_goals_move_on_near_each_via_point_but_never_past_the_goal() -> None:
    fake = _FakeNavigator()
    nav = SubGoalNavigator(fake, [(1.0, 0.0), (2.0, 0.0), (3.0, 0.0)],  # type: ignore[arg-type]
                           switch_radius_m=0.5)
    nav.act(0.0, 0.0, 0.0, 0.0)
    nav.act(0.0, 0.6, 0.0, 0.0)     # 0.4 m from the first: on to the second
    nav.act(0.0, 1.9, 0.0, 0.0)     # near the second: on to the goal
    nav.act(0.0, 3.0, 0.0, 0.0)     # at the goal: it stays the goal
    assert fake.seen == [(1.0, 0.0), (2.0, 0.0), (3.0, 0.0), (3.0, 0.0)]
    nav.reset()
    assert fake.goal_xy == (1.0, 0.0) and nav.current == 0


def test_worlds_generated_on_a_pool_are_the_same_bytes(
        tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from fuzzynav.bench import runner

    suite = load_suite(tiny)
    serial = runner.suite_worlds(suite, tmp_path / "a")
    monkeypatch.setattr(runner, "_POOL_FROM", 1)
    pooled = runner.suite_worlds(suite, tmp_path / "b", workers=2)
    assert [w.item.text for w in pooled] == [w.item.text for w in serial]
    assert [w.item.sha256 for w in pooled] == [w.item.sha256 for w in serial]


def test_a_suite_s_controllers_are_benched_beside_the_rule_base(tmp_path: Path) -> None:
    suite = tmp_path / "two.yaml"
    suite.write_text(f"name: two\nduration: 30\nworlds: [{WORLDS / 'empty.yaml'}]\n"
                     "controllers: [fuzzynav.control.vfh:make_vfh]\n")
    assert load_suite(suite).controllers == ("fuzzynav.control.vfh:make_vfh",)
    result = CliRunner().invoke(main, ["bench", str(suite), "--out", str(tmp_path / "o"),
                                       "--workers", "1"])
    assert result.exit_code == 0, result.output
    frame = pd.read_parquet(tmp_path / "o" / "results.parquet")
    assert list(frame["rulebase"]) == ["navigator.yaml", "fuzzynav.control.vfh:make_vfh"]
    assert frame["mode"].iloc[0] == "board" and pd.isna(frame["mode"].iloc[1])
    assert (frame["outcome"] == "goal_reached").all()
    summary = json.loads((tmp_path / "o" / "bench.json").read_text())
    drivers = {d["rulebase"]: d for d in summary["drivers"]}
    vfh = frame.iloc[1]
    assert drivers["fuzzynav.control.vfh:make_vfh"]["score"] == pytest.approx(vfh["run_score"])
    assert summary["score"] == pytest.approx(frame.iloc[0]["run_score"])
    heads = [line for line in result.output.splitlines() if line.startswith("two")]
    assert heads == ["two with navigator.yaml: 1 runs",
                     "two with fuzzynav.control.vfh:make_vfh: 1 runs"]
    alone = run_bench(suite, tmp_path / "alone", controller="fuzzynav.control.vfh:make_vfh",
                      workers=1)
    assert [label for label, _, _ in alone.tables] == ["fuzzynav.control.vfh:make_vfh"]
    assert alone.score == pytest.approx(vfh["run_score"])      # the same run, another folder


def test_controllers_in_a_suite_are_checked_and_refused_with_the_map(tmp_path: Path) -> None:
    suite = tmp_path / "bad.yaml"
    suite.write_text(f"worlds: [{WORLDS / 'empty.yaml'}]\ncontrollers: [nomod_zz:make]\n")
    result = CliRunner().invoke(main, ["bench", str(suite), "--out", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert f"{suite}:2:15: controllers[0]: controller 'nomod_zz:make': module 'nomod_zz' " \
           "does not load" in result.output
    suite.write_text(f"worlds: [{WORLDS / 'empty.yaml'}]\n")
    result = CliRunner().invoke(main, ["bench", str(suite), "--out", str(tmp_path / "o"),
                                       "--controller", "fuzzynav.control.vfh:make_vfh", "--map"])
    assert result.exit_code == 1 and "a controller is benched mapless" in result.output


def test_a_bench_in_batches_gives_the_rows_of_single_runs(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Mapless runs step in lockstep batches (worlds of several families in one batch),
    and every row (the thinned path included) is the single run's, value by value;
    map-aided runs go one at a time, with the same rows either way."""
    suite = tmp_path / "mixed.yaml"
    suite.write_text(f"name: mixed\nduration: 25\nseeds: 2\nfamilies:\n"
                     f"  trap: {{count: 2, seed_start: 7, options: {{extras: 0}}}}\n"
                     f"  forest: {{count: 1, seed_start: 3}}\n"
                     f"worlds: [{WORLDS / 'empty.yaml'}]\n")
    sizes = BatchSpy(monkeypatch).sizes
    one = run_bench(suite, tmp_path / "one", workers=1, batch_size=1)
    five = run_bench(suite, tmp_path / "five", workers=1, batch_size=5)
    assert sizes == [5, 3]  # 4 worlds x 2 seeds, one duration: a batch of 5, then of 3
    a, b = (pd.read_parquet(r.results_path).drop(columns=["wall_s", "cpu_s"])
            for r in (one, five))
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    assert len(a) == 8 and a["path_xy_m"].map(len).min() >= 2
    assert five.score == one.score and five.rows == one.rows
    sizes.clear()
    tiny = tmp_path / "tiny.yaml"
    tiny.write_text(f"name: tiny\nduration: 25\nworlds: [{WORLDS / 'empty.yaml'}, "
                    f"{WORLDS / 'doorway.yaml'}]\n")
    m1 = run_bench(tiny, tmp_path / "m1", map_aided=True, workers=1, batch_size=1)
    m4 = run_bench(tiny, tmp_path / "m4", map_aided=True, workers=1, batch_size=4)
    assert sizes == []  # the sub-goal navigator is no batch robot
    pd.testing.assert_frame_equal(
        *(pd.read_parquet(r.results_path).drop(columns=["wall_s", "cpu_s"]) for r in (m1, m4)),
        check_exact=True)
