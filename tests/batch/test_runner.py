"""run_sweep: rows as runs finish, failures recorded, reruns skip, executors agree."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from fuzzynav.batch import ResultsStore, Serial, expand, load_sweep, run_sweep
from fuzzynav.batch.executors import LocalPool
from tests.batch.fakes import FAIL_SEED, fake_run

ROOT = Path(__file__).resolve().parents[2]
SMALL = ROOT / "tests" / "data" / "sweeps" / "small.yaml"


def _sweep_file(tmp_path: Path, seeds: str = "{count: 5}", extra: str = "") -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(f"name: t\nworlds: [{ROOT}/worlds/office.yaml, {ROOT}/worlds/empty.yaml]\n"
                    f"rulebases: [{ROOT}/rulebases/avoid.yaml]\nmodes: [board]\n"
                    f"seeds: {seeds}\nduration: 7\n{extra}", encoding="utf-8")
    return path


def _table(out: Path) -> pd.DataFrame:
    return pd.read_parquet(out / "results.parquet")


def test_rows_columns_and_the_failing_run(tmp_path: Path) -> None:
    sweep = _sweep_file(tmp_path, extra="overrides:\n  sonar.noise: [0.0, 0.5]\n")
    states = []
    report = run_sweep(sweep, tmp_path / "out", workers=1, run_fn=fake_run,
                       progress=states.append)
    df = _table(tmp_path / "out")
    assert (report.total, report.ran, report.failed, report.rows) == (20, 20, 4, 20)
    assert list(df.columns[:5]) == ["world", "rulebase", "mode", "seed", "sonar.noise"]
    assert list(df.columns[-4:]) == ["error", "wall_s", "cpu_s", "run_id"]
    assert (df["cpu_s"] >= 0).all() and (df["wall_s"] > 0).all()
    assert df["run_id"].is_unique
    # rows in grid order: world, then override value, then seed
    assert df["seed"].tolist() == [0, 1, 2, 3, 4] * 4
    assert df["sonar.noise"].tolist() == ([0.0] * 5 + [0.5] * 5) * 2
    failed = df[df["error"].notna()]
    assert failed["seed"].tolist() == [FAIL_SEED] * 4
    assert failed["error"].str.match(r"RuntimeError: seed 3 is cursed \(at fakes\.py:\d+\)").all()
    assert failed["outcome"].isna().all()
    good = df[df["error"].isna()]
    # the fake's summary, by an independent computation of its formula
    import numpy as np
    draws = np.array([np.random.default_rng(s).random() for s in good["seed"]])
    assert np.allclose(good["min_clearance_m"], draws + good["sonar.noise"])
    assert np.allclose(good["time_s"], np.round(7 * draws, 6))
    first_pose = good["final_true_pose"].iloc[0]  # a struct column: a dict a row
    assert first_pose == pytest.approx({"x_m": draws[0], "y_m": 2 * draws[0], "psi_deg": 0.0})
    assert (good["summary.world"] == "office").sum() == 8  # the world's own name, kept aside
    assert "summary.seed" not in df.columns                 # equal to the sweep's: dropped
    assert [s.done for s in states] == list(range(21))
    assert states[-1].left == 0 and states[-1].failed == 4


def test_rerun_skips_finished_runs_and_retry_failed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                    ) -> None:
    log = tmp_path / "calls.log"
    monkeypatch.setenv("FUZZYNAV_FAKE_LOG", str(log))
    sweep = _sweep_file(tmp_path)
    out = tmp_path / "out"
    run_sweep(sweep, out, workers=1, run_fn=fake_run)
    assert len(log.read_text().split()) == 8  # 10 runs, 2 raise before logging
    first = _table(out)
    again = run_sweep(sweep, out, workers=1, run_fn=fake_run)
    assert (again.skipped, again.ran) == (10, 0)
    assert len(log.read_text().split()) == 8
    pd.testing.assert_frame_equal(_table(out), first)
    retry = run_sweep(sweep, out, workers=1, run_fn=fake_run, retry_failed=True)
    assert (retry.skipped, retry.ran, retry.failed) == (8, 2, 2)
    # more seeds: only the new ones run, the table holds all of them once
    bigger = _sweep_file(tmp_path, seeds="{count: 7}")
    report = run_sweep(bigger, out, workers=1, run_fn=fake_run)
    assert (report.skipped, report.ran, report.rows) == (10, 4, 14)
    assert _table(out)["run_id"].is_unique


def test_traces_are_kept_per_run(tmp_path: Path) -> None:
    out = tmp_path / "out"
    run_sweep(_sweep_file(tmp_path, seeds="[0, 3]"), out, workers=1, run_fn=fake_run,
              traces=True)
    df = _table(out)
    ok = df[df["error"].isna()]["run_id"].tolist()
    assert sorted(p.stem for p in (out / "traces").glob("*.parquet")) == sorted(ok)
    assert pd.read_parquet(out / "traces" / f"{ok[0]}.parquet")["step"].tolist() == [0, 1, 2]


def test_local_pool_gives_the_serial_results(tmp_path: Path) -> None:
    sweep = _sweep_file(tmp_path, seeds="{count: 6}")
    run_sweep(sweep, tmp_path / "serial", executor=Serial(), run_fn=fake_run)
    pool = LocalPool(2)
    try:
        run_sweep(sweep, tmp_path / "pool", executor=pool, run_fn=fake_run)
    finally:
        pool.close()
    a, b = (_table(tmp_path / d).drop(columns=["wall_s", "cpu_s"]) for d in ("serial", "pool"))
    pd.testing.assert_frame_equal(a, b)


def test_real_runs_on_the_local_pool_match_serial(tmp_path: Path) -> None:
    """The default run function (run_navigation), in this process and in two workers."""
    run_sweep(SMALL, tmp_path / "serial", workers=1)
    run_sweep(SMALL, tmp_path / "pool", workers=2)
    a, b = (_table(tmp_path / d).drop(columns=["wall_s", "cpu_s"]) for d in ("serial", "pool"))
    assert a["error"].isna().all(), a["error"].dropna().tolist()
    assert set(a["outcome"]) <= {"goal_reached", "collision", "time_limit"}
    pd.testing.assert_frame_equal(a, b)


def test_store_files_are_whole_and_named_by_run(tmp_path: Path) -> None:
    out = tmp_path / "out"
    run_sweep(_sweep_file(tmp_path, seeds="{count: 3}"), out, workers=1, run_fn=fake_run)
    specs = expand(load_sweep(tmp_path / "sweep.yaml"))
    names = sorted(p.name for p in (out / "runs").iterdir())
    assert names == sorted(f"{s.run_id}.json" for s in specs)   # no temporary files left
    for spec in specs:
        row = json.loads((out / "runs" / f"{spec.run_id}.json").read_text())
        assert row["run_id"] == spec.run_id and row["seed"] == spec.seed
    manifest = json.loads((out / "sweep.json").read_text())
    assert manifest["runs"] == 6 and manifest["seeds"] == [0, 1, 2]


def test_stale_temporary_files_are_dropped_and_the_lock_is_exclusive(tmp_path: Path) -> None:
    out = tmp_path / "out"
    (out / "runs").mkdir(parents=True)
    stale = out / "runs" / ".abc.json.123.tmp"
    stale.write_text("{half a row")
    with ResultsStore(out) as store:
        assert not stale.exists()
        assert store.finished() == set()
        with pytest.raises(Exception, match=r"is in use by another sweep"):
            ResultsStore(out).open()
    with ResultsStore(out):  # released on close
        pass


def test_unwritable_output_is_a_clear_error(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(Exception, match=r"cannot create .*file/out"):
        run_sweep(_sweep_file(tmp_path), blocker / "out", workers=1, run_fn=fake_run)


def test_a_dying_worker_stops_the_sweep_and_keeps_what_finished(tmp_path: Path) -> None:
    from fuzzynav.errors import FuzzyNavError
    from tests.batch.fakes import crashing_run

    out = tmp_path / "out"
    with pytest.raises(FuzzyNavError, match=r"a worker process died under a run .*run the "
                                            r"same command again to go on"):
        run_sweep(_sweep_file(tmp_path, seeds="[0, 1, 2, 4]"), out, workers=2,
                  run_fn=crashing_run)
    df = _table(out)  # consolidated on the way out
    assert 2 not in df["seed"].tolist()
    assert df["run_id"].is_unique


def test_a_sweep_of_a_rule_base_and_a_controller_serial_and_pooled(tmp_path: Path) -> None:
    """The controller's runs name it in the rulebase column (mode null); workers on the
    spawned pool import it by name and give the serial rows."""
    sweep = _sweep_file(tmp_path, seeds="{count: 2}",
                        extra="controllers: [fuzzynav.control.vfh:make_vfh]\n")
    report = run_sweep(sweep, tmp_path / "serial", workers=1)
    assert (report.total, report.failed) == (8, 0)
    run_sweep(sweep, tmp_path / "pool", workers=2)
    a, b = (_table(tmp_path / d).drop(columns=["wall_s", "cpu_s"]) for d in ("serial", "pool"))
    pd.testing.assert_frame_equal(a, b)
    vfh = a[a["rulebase"] == "fuzzynav.control.vfh:make_vfh"]
    assert len(vfh) == 4 and vfh["mode"].isna().all() and vfh["rulebase_file"].isna().all()
    assert (a.loc[a["rulebase"].str.endswith("avoid.yaml"), "mode"] == "board").all()
    assert set(vfh["outcome"]) <= {"time_limit", "goal_reached"}      # 7 s: not there yet
    manifest = json.loads((tmp_path / "serial" / "sweep.json").read_text())
    assert manifest["controllers"] == ["fuzzynav.control.vfh:make_vfh"]
