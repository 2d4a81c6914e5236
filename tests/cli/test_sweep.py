"""``fuzzynav sweep``: exit codes, messages, the table, resuming."""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import pandas as pd
import pytest
from click.testing import CliRunner

from fuzzynav.cli import main
from tests.batch.fakes import BatchSpy

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "tests" / "data" / "sweeps" / "small.yaml"


def _invoke(*args: str) -> object:
    return CliRunner().invoke(main, ["sweep", *args])


def test_sweep_writes_one_row_per_run_and_resumes(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = _invoke(str(SMALL), "--out", str(out), "--workers", "1")
    assert result.exit_code == 0, result.stderr
    assert result.stdout.splitlines()[0] == "small: 16 runs: 16 run now (0 failed), 0 done before"
    df = pd.read_parquet(out / "results.parquet")
    assert len(df) == 16
    assert list(df.columns[:5]) == ["world", "rulebase", "mode", "seed", "sonar.noise"]
    for field in ("outcome", "time_s", "steps", "path_length_m", "min_clearance_m",
                  "odometry_error_m", "final_true_pose", "final_estimated_pose", "error"):
        assert field in df.columns, field
    assert df["error"].isna().all()
    assert sorted(df["mode"].unique()) == ["board", "float"]
    again = _invoke(str(SMALL), "--out", str(out), "--workers", "1")
    assert again.exit_code == 0
    assert "16 runs: 0 run now (0 failed), 16 done before" in again.stdout
    assert not list((out / "traces").iterdir())
    # the outcome table at the end: one line per world and rule base, counts from the table
    table = again.stdout.splitlines()[-3:]
    assert table[0].split()[:7] == ["world", "rulebase", "runs", "goal", "collision",
                                    "time-out", "error"]
    for line in table[1:]:
        world, rulebase, runs, goal, collision, timeout, error = line.split()[:7]
        part = df[df["world"].str.endswith(world) & df["rulebase"].str.endswith(rulebase)]
        assert int(runs) == len(part) == 8
        assert int(goal) == (part["outcome"] == "goal_reached").sum()
        assert int(timeout) == (part["outcome"] == "time_limit").sum()
        assert int(collision) + int(error) == (part["outcome"] == "collision").sum()


def test_traces_flag(tmp_path: Path) -> None:
    sweep = tmp_path / "one.yaml"
    sweep.write_text(f"worlds: [{ROOT}/worlds/empty.yaml]\nrulebases: [{ROOT}/rulebases/"
                     "avoid.yaml]\nseeds: [0]\nduration: 1\n", encoding="utf-8")
    result = _invoke(str(sweep), "--out", str(tmp_path / "o"), "--workers", "1", "--traces")
    assert result.exit_code == 0, result.stderr
    (trace,) = (tmp_path / "o" / "traces").glob("*.parquet")
    frame = pd.read_parquet(trace)
    assert len(frame) == 101  # 1 s at 100 Hz, and the start
    assert {"time_s", "x_m", "est_x_m"} <= set(frame.columns)


def test_a_bad_sweep_file_lists_every_problem(tmp_path: Path) -> None:
    sweep = tmp_path / "bad.yaml"
    sweep.write_text("worlds: [nowhere.yaml]\nrulebases: []\nseeds: {count: 0}\nmodse: [board]\n",
                     encoding="utf-8")
    result = _invoke(str(sweep), "--out", str(tmp_path / "o"))
    assert result.exit_code == 1
    lines = result.stderr.splitlines()
    assert lines == [
        f"{sweep}:1:10: worlds[0]: no such file: 'nowhere.yaml' (looked for "
        f"{tmp_path / 'nowhere.yaml'})",
        f"{sweep}:2:12: rulebases: expected at least 1 items, but got 0",
        f"{sweep}:3:16: seeds.count: expected a number >= 1, but got 0",
        f"{sweep}:4:1: modse: unknown key 'modse'; expected one of: controllers, description, "
        "duration, modes, name, overrides, rulebases, seeds, worlds; did you mean 'modes'?",
        f"Error: 4 problems in {sweep}",
    ]
    assert "Traceback" not in result.output
    assert not (tmp_path / "o").exists()


def test_usage_errors_exit_2(tmp_path: Path) -> None:
    out = str(tmp_path / "o")
    assert _invoke(str(SMALL), "--out", out, "--workers", "0").exit_code == 2
    assert _invoke(str(SMALL)).exit_code == 2  # --out is required
    both = _invoke(str(SMALL), "--out", out, "--workers", "2", "--scheduler", "tcp://x:1")
    assert both.exit_code == 2
    assert "--workers is for the local pool" in both.stderr


def test_batch_size_option_of_sweep_bench_and_tune(tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """--batch-size reaches the batches (a spy counts them), gives the rows of --batch-size
    1, and a size below 1 is a usage error, the same on sweep, bench and tune."""
    sizes = BatchSpy(monkeypatch).sizes
    for size in ("1", "3"):
        result = _invoke(str(SMALL), "--out", str(tmp_path / size), "--workers", "1",
                         "--batch-size", size)
        assert result.exit_code == 0, result.stderr
    # 16 runs: 4 configs (mode x noise) of 4 runs (2 worlds x 2 seeds), in 3 and 1
    assert sizes == [3] * 4
    a, b = (pd.read_parquet(tmp_path / d / "results.parquet").drop(columns=["wall_s", "cpu_s"])
            for d in ("1", "3"))
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    for command in (["sweep", str(SMALL)], ["bench", "ci"],
                    ["tune", "rb.yaml", "--suite", "ci", "--holdout", "test"]):
        bad = CliRunner().invoke(main, [*command, "--out", str(tmp_path / "x"),
                                        "--batch-size", "0"])
        assert bad.exit_code == 2, command
        assert "Invalid value for '--batch-size': 0 is not in the range x>=1" in bad.stderr


def test_missing_sweep_file(tmp_path: Path) -> None:
    result = _invoke(str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "o"))
    assert result.exit_code == 1
    assert result.stderr.startswith(f"{tmp_path / 'nope.yaml'}: no such file")


def test_scheduler_without_dask_says_which_extra(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    # issue 12 item 11: Dask is the extra fuzzynav[dask]; without it, one clear line, exit 1
    monkeypatch.setitem(sys.modules, "distributed", None)  # `import distributed` fails
    result = CliRunner().invoke(main, ["sweep", str(SMALL), "--out", str(tmp_path / "o"),
                                       "--scheduler", "tcp://127.0.0.1:1"])
    assert result.exit_code == 1
    assert result.stderr == ("Error: --scheduler runs the sweep on a Dask cluster, and Dask is "
                             "not installed; it is an extra: pip install 'fuzzynav[dask]'\n")
    assert "Traceback" not in result.output
    assert not (tmp_path / "o").exists()       # nothing written


def test_the_core_install_leaves_dask_out() -> None:
    with (ROOT / "pyproject.toml").open("rb") as stream:
        project = tomllib.load(stream)["project"]
    assert not any(d.startswith("dask") for d in project["dependencies"])
    assert project["optional-dependencies"]["dask"] == ["dask[distributed]>=2024.1"]
    assert "dask[distributed]>=2024.1" in project["optional-dependencies"]["test"]
