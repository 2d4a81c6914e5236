"""`fuzzynav replay`, `explain` and `plot RUN_DIR` on a run the CLI wrote; bad input exits 1."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner, Result

from fuzzynav.cli import main
from fuzzynav.rulebase import load_rulebase

ROOT = Path(__file__).resolve().parents[2]
AVOID = ROOT / "rulebases" / "avoid.yaml"


def _cli(*args: str) -> Result:
    return CliRunner().invoke(main, list(args))


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("cli") / "run"
    r = _cli("run", str(ROOT / "worlds" / "office.yaml"), "--rulebase", str(AVOID),
             "--duration", "6", "--seed", "3", "--out", str(out), "--quiet")
    assert r.exit_code == 0, r.output
    return out


def test_replay_writes_the_recorded_outputs_as_round_trip_csv(run_dir: Path,
                                                              tmp_path: Path) -> None:
    out = tmp_path / "rep.csv"
    r = _cli("replay", str(run_dir), "--output", str(out))
    assert r.exit_code == 0, r.output
    with out.open(encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    trace = pq.read_table(run_dir / "trace.parquet").to_pandas()
    flagged = trace[trace["inference"]]
    assert len(rows) == len(flagged) == json.loads((run_dir / "summary.json").read_text())[
        "inferences"]
    got = np.array([float(row["out_speed"]) for row in rows])
    assert got.tobytes() == flagged["out_speed"].to_numpy().tobytes()
    assert {row["no_rule_speed"] for row in rows} <= {"true", "false"}
    assert rows[0]["fired"].split()[0] == rows[0]["rule_1"]


def test_explain_prints_grades_rules_and_outputs_and_draws(run_dir: Path,
                                                           tmp_path: Path) -> None:
    r = _cli("explain", str(run_dir), "--time", "3.0", "--plot", str(tmp_path / "ex.png"))
    assert r.exit_code == 0, r.output
    rb = load_rulebase(AVOID)
    for name in (*rb.inputs, *rb.outputs):
        assert name in r.output
    assert "rules fired" in r.output and "note:" not in r.output
    assert (tmp_path / "ex.png").stat().st_size > 20_000
    js = _cli("explain", str(run_dir), "--time", "3.0", "--json")
    data = json.loads(js.output)
    assert abs(data["time_s"] - 3.0) <= 0.07 and data["matches_run"]
    trace = pq.read_table(run_dir / "trace.parquet").to_pandas()
    row = trace.iloc[data["row"]]
    assert row["inference"]
    assert data["fired"][0]["rule"] == row["rule_1"]
    assert {o["name"]: o["value"] for o in data["outputs"]}["speed"] == row["out_speed"]
    front = next(i for i in data["inputs"] if i["name"] == "front")
    mf = rb.inputs["front"].terms
    assert front["grades"] == {t: float(m(min(max(front["value"], 0.0), 4.0)))
                               for t, m in mf.items()}


def test_plot_a_run_directory_and_its_trace(run_dir: Path, tmp_path: Path) -> None:
    r = _cli("plot", str(run_dir), "--out", str(tmp_path / "p"))
    assert r.exit_code == 0, r.output
    for name in ("path.png", "errors.png", "timeline.png"):
        assert (tmp_path / "p" / name).stat().st_size > 10_000
    r = _cli("plot", str(run_dir / "trace.parquet"), "--out", str(tmp_path / "q"))
    assert r.exit_code == 0 and "UTF-8" not in r.output, r.output
    assert (tmp_path / "q" / "timeline.png").is_file()


def test_bad_input_names_what_is_missing_and_exits_1(run_dir: Path, tmp_path: Path) -> None:
    r = _cli("explain", str(run_dir), "--time", "99")
    assert r.exit_code == 1 and "--time 99 s is outside the run: it lasted 0 .. 6 s" in r.output
    r = _cli("explain", str(tmp_path), "--time", "1")
    assert r.exit_code == 1 and "is not a run directory" in r.output
    log = tmp_path / "robot.csv"
    log.write_text("time_s,sonar_00_m\n0,1\n", encoding="utf-8")
    r = _cli("replay", str(log), "--rulebase", str(AVOID), "--set", "goal=1,1",
             "--output", str(tmp_path / "o.csv"))
    assert r.exit_code == 1 and "missing column 'sonar_04_m'" in r.output
    assert "est_psi_rad" in r.output and "Traceback" not in r.output
    r = _cli("replay", str(log), "--set", "goal=1", "--output", str(tmp_path / "o.csv"))
    assert r.exit_code == 2 and "expected goal=X,Y" in r.output


def test_a_tracking_run_is_refused_with_a_pointer(tmp_path: Path) -> None:
    out = tmp_path / "track"
    r = _cli("track", "--text", "a", "--out", str(out))
    assert r.exit_code == 0, r.output
    for args in (["plot", str(out)], ["explain", str(out), "--time", "1"],
                 ["replay", str(out / "trace.parquet"), "--output", str(tmp_path / "x.csv")]):
        r = _cli(*args)
        assert r.exit_code == 1 and "a tracking run (fuzzynav track --plot draws it)" in \
            r.output, args


def test_explain_draws_the_aggregate_the_runs_engine_integrated(run_dir: Path) -> None:
    from fuzzynav import explain
    ex = explain(run_dir, 3.0)
    rb = load_rulebase(AVOID)
    assert ex.mode.value == "board"           # avoid.yaml runs on the board
    for out in ex.outputs:
        if out.no_rule:
            continue
        assert len(out.x) == rb.board.elements  # the chip's output elements, not 401 points
        centroid = float(np.sum(out.x * out.aggregate) / np.sum(out.aggregate))
        assert centroid == pytest.approx(out.value - out.offset, abs=1e-9)
