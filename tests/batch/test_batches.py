"""Sweeps in lockstep batches: the rows of single runs, value by value, whatever happens."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

from fuzzynav.batch import LocalPool, expand, load_sweep, run_sweep
from fuzzynav.batch.batches import DEFAULT_BATCH_SIZE, Lockstep, batches
from fuzzynav.batch.runner import run_specs
from fuzzynav.errors import ControllerError, ParameterError
from fuzzynav.sim.lockstep import NavigationBatch
from fuzzynav.sim.navsim import NavigationSimulation
from tests.batch.fakes import BatchSpy, FakeResult, fake_run, logged_finish

ROOT = Path(__file__).resolve().parents[2]
# goal_seek for 20 s: collisions at two different steps (corridor, u_trap), a goal
# (doorway) and time-outs (tests/sim/test_lockstep.py): runs leave a batch at other steps
MIXED = ("corridor", "u_trap", "doorway", "empty", "cluttered")


def _sweep(tmp_path: Path, worlds: list[str], *, modes: str = "[board, float]",
           seeds: int = 2, extra: str = "") -> Path:
    path = tmp_path / "sweep.yaml"
    listed = ", ".join(worlds)
    path.write_text(f"name: b\nworlds: [{listed}]\nrulebases: [{ROOT}/rulebases/"
                    f"goal_seek.yaml]\nmodes: {modes}\nseeds: {{count: {seeds}}}\n"
                    f"duration: 20\n{extra}", encoding="utf-8")
    return path


def _mixed(tmp_path: Path, **kw: Any) -> Path:
    return _sweep(tmp_path, [f"{ROOT}/worlds/{n}.yaml" for n in MIXED], **kw)


def _rows(out: Path) -> pd.DataFrame:
    return pd.read_parquet(out / "results.parquet").drop(columns=["wall_s", "cpu_s"])


def _same(a: pd.DataFrame, b: pd.DataFrame) -> None:
    """Equal value by value (floats with ==), columns in the same order."""
    pd.testing.assert_frame_equal(a, b, check_exact=True)


def test_a_batched_sweep_gives_the_rows_of_single_runs(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    sweep = _mixed(tmp_path)
    run_sweep(sweep, tmp_path / "one", workers=1, batch_size=1)
    spy = BatchSpy(monkeypatch)
    report = run_sweep(sweep, tmp_path / "three", workers=1, batch_size=3)
    assert (report.ran, report.failed) == (20, 0)
    # 10 runs a mode (5 worlds x 2 seeds) in batches of 3, worlds mixed in a batch; the
    # last run of each mode is a batch of one: a single run
    assert spy.sizes == [3] * 6
    one, three = _rows(tmp_path / "one"), _rows(tmp_path / "three")
    _same(one, three)
    assert set(one["outcome"]) == {"collision", "goal_reached", "time_limit"}
    assert one["steps"].nunique() >= 4  # runs left their batches at different steps
    table = pd.read_parquet(tmp_path / "three" / "results.parquet")
    assert (table["wall_s"] > 0).all() and (table["cpu_s"] >= 0).all()


def test_traces_of_a_batch_are_the_single_runs_traces(tmp_path: Path) -> None:
    sweep = _mixed(tmp_path, modes="[board]", seeds=1)
    run_sweep(sweep, tmp_path / "one", workers=1, batch_size=1, traces=True)
    run_sweep(sweep, tmp_path / "five", workers=1, batch_size=5, traces=True)
    _same(_rows(tmp_path / "one"), _rows(tmp_path / "five"))
    names = sorted(p.name for p in (tmp_path / "one" / "traces").iterdir())
    assert len(names) == 5
    for name in names:
        a, b = (pd.read_parquet(tmp_path / d / "traces" / name) for d in ("one", "five"))
        assert len(a) > 200
        _same(a, b)


def test_grouping_keeps_configs_and_controllers_apart(tmp_path: Path) -> None:
    sweep = _mixed(tmp_path, modes="[board, float]", seeds=2,
                   extra="overrides:\n  sonar.noise: [0.0, 0.02]\n"
                         "controllers: [fuzzynav.control.vfh:make_vfh]\n")
    specs = expand(load_sweep(sweep))
    groups = batches(specs, 4, Lockstep())
    assert sorted(s.run_id for g in groups for s in g) == sorted(s.run_id for s in specs)
    for group in groups:
        keys = {(s.rulebase, s.mode, s.duration_s, s.overrides, s.controller) for s in group}
        assert len(keys) == 1  # one config a batch; worlds and seeds may differ
    alone = [g for g in groups if g[0].controller is not None]
    assert len(alone) == 20 and all(len(g) == 1 for g in alone)  # 5 worlds x 2 noises x 2
    assert sorted(len(g) for g in groups if g[0].controller is None) == [2] * 4 + [4] * 8
    assert batches(specs, 1, Lockstep()) == [(s,) for s in specs]
    assert batches(specs, 4, None) == [(s,) for s in specs]


def test_a_controller_and_a_run_function_of_ones_own_run_one_at_a_time(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    sweep = _sweep(tmp_path, [f"{ROOT}/worlds/{n}.yaml" for n in ("doorway", "corridor")],
                   modes="[board]", extra="controllers: [fuzzynav.control.vfh:make_vfh]\n")
    run_sweep(sweep, tmp_path / "one", workers=1, batch_size=1)
    spy = BatchSpy(monkeypatch)
    run_sweep(sweep, tmp_path / "four", workers=1, batch_size=4)
    assert spy.sizes == [4]  # the rule base's four runs; the controller's alone
    _same(_rows(tmp_path / "one"), _rows(tmp_path / "four"))
    run_sweep(sweep, tmp_path / "fake", workers=1, batch_size=4, run_fn=fake_run)
    assert spy.sizes == [4]  # a run function of one's own: no batch
    assert len(_rows(tmp_path / "fake")) == 8


def _no_goal_world(tmp_path: Path) -> Path:
    path = tmp_path / "nogoal.yaml"
    text = (ROOT / "worlds" / "empty.yaml").read_text(encoding="utf-8")
    path.write_text(text.replace("name: empty", "name: nogoal").replace(
        "goal: {x: 9, y: 7}\n", ""), encoding="utf-8")
    return path


def test_a_run_that_cannot_start_does_not_sink_its_batch(tmp_path: Path,
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    worlds = [f"{ROOT}/worlds/doorway.yaml", str(_no_goal_world(tmp_path)),
              f"{ROOT}/worlds/corridor.yaml"]
    sweep = _sweep(tmp_path, worlds, modes="[board]")
    run_sweep(sweep, tmp_path / "one", workers=1, batch_size=1)
    spy = BatchSpy(monkeypatch)
    report = run_sweep(sweep, tmp_path / "six", workers=1, batch_size=6)
    assert report.failed == 2 and spy.sizes == [4]  # the other four stepped together
    one, six = _rows(tmp_path / "one"), _rows(tmp_path / "six")
    _same(one, six)
    bad = six[six["error"].notna()]
    assert bad["world"].str.endswith("nogoal.yaml").all() and len(bad) == 2
    assert bad["error"].str.startswith("ParameterError: world 'nogoal' has no goal").all()


def test_a_navigator_that_raises_mid_run_keeps_its_partial_row_and_the_others(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A NaN command (the loop's ControllerError) in one robot, at t = 1 s: the single
    run's row with the part that ran; the batch's other runs their own rows."""
    real = NavigationSimulation.commanded

    def commanded(self: NavigationSimulation, t0: float, command: Any) -> Any:
        if self.world.name == "empty" and t0 >= 1.0:  # what the limiter says of a NaN
            raise ControllerError(f"controller '{self.controller_name}' at t = {t0:.2f} s: "
                                  "the command has NaN", controller=self.controller_name)
        return real(self, t0, command)

    monkeypatch.setattr(NavigationSimulation, "commanded", commanded)
    sweep = _mixed(tmp_path, modes="[board]")
    run_sweep(sweep, tmp_path / "one", workers=1, batch_size=1)
    run_sweep(sweep, tmp_path / "ten", workers=1, batch_size=10)
    one, ten = _rows(tmp_path / "one"), _rows(tmp_path / "ten")
    _same(one, ten)
    bad = ten[ten["error"].notna()]
    assert len(bad) == 2 and set(bad["outcome"]) == {"interrupted"}
    assert bad["error"].str.contains("at t = 1.00 s: the command has NaN").all()
    assert (bad["steps"] == 100).all()  # the part that ran, as the single run keeps it
    assert ten["error"].isna().sum() == 8


def test_ctrl_c_in_a_batch_keeps_its_finished_runs_and_a_rerun_completes(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    sweep = _mixed(tmp_path, modes="[board]")
    run_sweep(sweep, tmp_path / "one", workers=1, batch_size=1)
    one = _rows(tmp_path / "one")
    real, calls = NavigationBatch.step, [0]

    def step(self: NavigationBatch, commands: Any = None) -> list[int]:
        calls[0] += 1
        if calls[0] == 1000:
            raise KeyboardInterrupt
        return real(self, commands)

    monkeypatch.setattr(NavigationBatch, "step", step)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(sweep, tmp_path / "out", workers=1, batch_size=10)
    kept = _rows(tmp_path / "out")
    # the collisions in the corridor (~275 steps) ended before step 1,000: kept, as run
    assert sorted(kept["world"].str.rsplit("/", n=1).str[-1]) == ["corridor.yaml"] * 2
    _same(kept.reset_index(drop=True),
          one[one["run_id"].isin(kept["run_id"])].reset_index(drop=True))
    monkeypatch.setattr(NavigationBatch, "step", real)
    again = run_sweep(sweep, tmp_path / "out", workers=1, batch_size=10)
    assert (again.skipped, again.ran) == (2, 8)
    _same(_rows(tmp_path / "out"), one)


def _interrupted_at_seed_1(world: Any, engine: Any, config: Any, *, seed: int) -> FakeResult:
    """What run_navigation gives when Ctrl-C ends it (`fuzzynav.sim.loop.run`), at seed 1."""
    result = fake_run(world, engine, config, seed=seed)
    if seed == 1:
        result.summary["outcome"] = "interrupted"
    return result


def test_a_single_run_cut_short_by_ctrl_c_is_no_row_and_stops_the_sweep(
        tmp_path: Path) -> None:
    sweep = _sweep(tmp_path, [f"{ROOT}/worlds/empty.yaml"], modes="[board]", seeds=4)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(sweep, tmp_path / "out", workers=1, run_fn=_interrupted_at_seed_1)
    assert _rows(tmp_path / "out")["seed"].tolist() == [0]


def test_batches_on_a_local_pool_give_the_serial_single_rows(tmp_path: Path) -> None:
    sweep = _mixed(tmp_path, modes="[board]")
    run_sweep(sweep, tmp_path / "one", workers=1, batch_size=1)
    pool = LocalPool(2)
    try:
        report = run_sweep(sweep, tmp_path / "pool", executor=pool, batch_size=4)
    finally:
        pool.close()
    assert report.ran == 10
    _same(_rows(tmp_path / "one"), _rows(tmp_path / "pool"))


def _ctrl_c_once_logged(log: Path) -> threading.Thread:
    """A thread that sends this process SIGINT (as Ctrl-C does) once a worker has logged a
    finished run."""
    def watch() -> None:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (log.is_file() and log.read_text()):
            time.sleep(0.002)
        os.kill(os.getpid(), signal.SIGINT)

    return threading.Thread(target=watch, daemon=True)


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="POSIX signals")
def test_ctrl_c_on_a_pool_keeps_the_finished_runs_of_the_batches_in_flight(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Two batches of 5 on two workers; Ctrl-C in the parent at the first finished run
    (a corridor collision, ~275 steps; the time-outs take 2,000): every run a worker had
    finished is stored, none other, and a rerun completes the table of single runs."""
    sweep = _mixed(tmp_path, modes="[board]")
    run_sweep(sweep, tmp_path / "one", workers=1, batch_size=1)
    one = _rows(tmp_path / "one")
    log = tmp_path / "finished.log"
    monkeypatch.setenv("FUZZYNAV_FAKE_LOG", str(log))  # the spawned workers inherit it
    monkeypatch.setenv("FUZZYNAV_FAKE_PAUSE_S", "0.3")  # the later runs wait: still in flight
    plan = load_sweep(sweep)
    specs = expand(plan)
    kw: dict[str, Any] = dict(manifest={}, leading=["world", "rulebase", "mode", "seed"],
                              batch_size=5, lockstep=Lockstep(finish=logged_finish))
    pool = LocalPool(2)
    try:
        # the workers ignore SIGINT (a terminal sends it to them too): the parent stops them
        assert list(pool.imap_unordered(signal.getsignal, [signal.SIGINT] * 2)) == \
            [signal.SIG_IGN] * 2
        watcher = _ctrl_c_once_logged(log)
        watcher.start()
        with pytest.raises(KeyboardInterrupt):
            run_specs("b", specs, tmp_path / "out", executor=pool, **kw)
        watcher.join()
        kept = _rows(tmp_path / "out")
        finished = log.read_text().split()
        assert 0 < len(kept) == len(finished) < len(specs)
        assert sorted(kept["seed"].astype(str)) == sorted(finished)
        # neither batch had returned whole: the rows kept are those of runs in flight
        groups = [{s.run_id for s in g} for g in batches(specs, 5, Lockstep())]
        assert any(0 < len(g & set(kept["run_id"])) < len(g) for g in groups)
        _same(kept.reset_index(drop=True),
              one[one["run_id"].isin(kept["run_id"])].reset_index(drop=True))
        again = run_specs("b", specs, tmp_path / "out", executor=pool, **kw)
    finally:
        pool.close()
    assert (again.skipped, again.ran) == (len(kept), len(specs) - len(kept))
    _same(_rows(tmp_path / "out"), one)


@pytest.mark.parametrize("size", [0, -1, 2.5, True])
def test_a_bad_batch_size_is_refused(tmp_path: Path, size: Any) -> None:
    sweep = _sweep(tmp_path, [f"{ROOT}/worlds/empty.yaml"])
    with pytest.raises(ParameterError, match=r"batch_size: expected a whole number >= 1, "
                                             rf"but got {size!r}"):
        run_sweep(sweep, tmp_path / "out", workers=1, batch_size=size)


def test_the_cli_default_is_the_library_s() -> None:
    from fuzzynav.cli._options import BATCH_SIZE_DEFAULT

    assert BATCH_SIZE_DEFAULT == DEFAULT_BATCH_SIZE
