"""``fuzzynav run --watch``: reruns on edits, a bad edit keeps the loop alive, Ctrl-C."""

from __future__ import annotations

import functools
import importlib
import json
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest
import yaml
from click.testing import CliRunner, Result

from fuzzynav.cli import _watch, main
from fuzzynav.cli._watch import poll_changes
from fuzzynav.sim.loop import Outcome, Simulation
from fuzzynav.sim.shipped import shipped_rulebase
from tests.sim.navbases import cruise_dict

ROOT = Path(__file__).resolve().parents[2]
BOX = ("name: box\nbounds: [0, 0, 3, 3]\nobstacles: []\n"
       "start: {x: 1, y: 1.5, psi: 0}\ngoal: {x: 1, y: 2.4}\n")
SLOW = yaml.safe_dump(cruise_dict(0.1, 0.0))       # 0.5 m in 5 s: the wall stays 1.5 m off
FAST = yaml.safe_dump({**cruise_dict(0.4, 0.0), "name": "cruise-fast"})   # into the wall
# two problems at once: an unknown term and an unknown output
BROKEN = (SLOW.replace("then speed is set", "then speed is sett")
          .replace("then turn_rate is set", "then turn_rat is set"))


def _invoke(*args: str | Path) -> Result:
    result = CliRunner().invoke(main, [*map(str, args)])
    assert "Traceback" not in result.output + result.stderr
    return result


def _files(tmp_path: Path) -> tuple[Path, Path, Path]:
    world, rb = tmp_path / "box.yaml", tmp_path / "rb.yaml"
    world.write_text(BOX)
    rb.write_text(SLOW)
    return world, rb, tmp_path / "out"


def _edits(monkeypatch: pytest.MonkeyPatch, steps: Sequence[Any],
           max_runs: int | None = None) -> list[Sequence[Path]]:
    """Make ``run --watch`` see ``steps``: each is (path, new text) to write and report as
    a change, or an exception to raise while waiting; after them, the same change again
    and again (``max_runs`` must end the loop then). Returns the paths watched."""
    watched: list[Sequence[Path]] = []

    def source(paths: Sequence[Path]) -> Iterator[set[Path]]:
        watched.append(paths)              # when the watch begins, as poll_changes looks
        return changes(paths)

    def changes(paths: Sequence[Path]) -> Iterator[set[Path]]:
        last: set[Path] = set(paths)
        for step in steps:
            if isinstance(step, BaseException):
                raise step
            path, text = step
            path.write_text(text)
            last = {path}
            yield last
        while True:
            yield last

    monkeypatch.setattr(_watch, "poll_changes", source)
    if max_runs is not None:
        monkeypatch.setattr(_watch, "watch", functools.partial(_watch.watch, max_runs=max_runs))
    return watched


def test_an_edit_reruns_a_bad_edit_is_reported_and_a_fix_runs_again(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    world, rb, out = _files(tmp_path)
    summaries: list[dict[str, Any]] = []
    wrote = _watch_recorder(monkeypatch, out, summaries)
    _edits(monkeypatch, [(rb, BROKEN), (rb, FAST)], max_runs=3)
    result = _invoke("run", world, "--rulebase", rb, "--duration", "5", "--out", out, "--watch")
    assert len(wrote) == 2
    assert result.exit_code == 0, result.stderr
    # two completed runs, one line each; the broken edit in between wrote nothing
    assert [(s["rulebase"], s["outcome"]) for s in summaries] == [
        ("cruise", "time_limit"), ("cruise-fast", "collision")]
    assert summaries[0]["path_length_m"] == pytest.approx(0.5, abs=0.06)
    assert summaries[1]["path_length_m"] > 1.4
    lines = result.stdout.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("box: time_limit after 5.00 s simulated (500 steps, ")
    assert lines[1].startswith("box: collision after ")
    on_disk = json.loads((out / "summary.json").read_text())
    assert (on_disk["rulebase"], on_disk["outcome"]) == ("cruise-fast", "collision")
    # the bad edit: every problem, as `fuzzynav check` prints them
    rb.write_text(BROKEN)
    check = _invoke("check", rb)
    problems = [line for line in check.stderr.splitlines() if not line.startswith("Error:")]
    assert len(problems) == 2
    assert "unknown term 'sett' for output 'speed'; did you mean 'set'?" in problems[0]
    assert "did you mean 'turn_rate'?" in problems[1]
    err = result.stderr.splitlines()
    start = err.index(problems[0])
    assert err[start:start + 3] == [*problems, f"Error: 2 problems in {rb}"]
    assert [line for line in err if line.startswith("--- watching")] == [
        "--- watching (exit status 0); Ctrl-C to stop",
        "--- watching (exit status 1); Ctrl-C to stop",
        "--- watching (exit status 0); Ctrl-C to stop"]
    assert err.count(f"--- changed: {rb}") == 2


def _watch_recorder(monkeypatch: pytest.MonkeyPatch, out: Path,
                    summaries: list[dict[str, Any]]) -> list[bool]:
    """Record each summary.json as it is written (the same file is overwritten)."""
    import fuzzynav.cli._navrun as navrun

    wrote: list[bool] = []
    real = navrun.write_run

    def write_run(where: Path, summary: Any, trace: Any, draw: Any = None) -> None:
        real(where, summary, trace, draw)
        assert where == out
        summaries.append(json.loads((where / "summary.json").read_text()))
        wrote.append(True)

    monkeypatch.setattr(navrun, "write_run", write_run)
    return wrote


def test_a_yaml_error_keeps_watching_and_ctrl_c_while_waiting_keeps_the_last_status(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    world, rb, out = _files(tmp_path)
    _edits(monkeypatch, [(rb, "name: x\ninputs: [1, 2\n"), KeyboardInterrupt()])
    result = _invoke("run", world, "--rulebase", rb, "--duration", "1", "--out", out,
                     "--watch")
    assert result.exit_code == 1                  # the last run was the broken file
    assert f"{rb}:3:1: " in result.stderr
    assert f"Error: 1 problem in {rb}" in result.stderr
    assert result.stderr.count("--- watching") == 2
    assert json.loads((out / "summary.json").read_text())["rulebase"] == "cruise"


def test_ctrl_c_during_a_run_writes_its_files_and_ends_the_loop_with_130(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    class CtrlC:
        def start(self, sim: Simulation) -> None: ...

        def after_step(self, sim: Simulation) -> None:
            if sim.steps == 40:
                raise KeyboardInterrupt

        def finish(self, sim: Simulation, outcome: Outcome) -> None: ...

    world, rb, out = _files(tmp_path)
    runs: list[bool] = []

    def observers(*args: Any, **kwargs: Any) -> list[CtrlC]:
        runs.append(True)
        return [CtrlC()] if len(runs) == 2 else []

    monkeypatch.setattr(importlib.import_module("fuzzynav.cli.run"), "progress_observers",
                        observers)
    _edits(monkeypatch, [(rb, FAST)], max_runs=5)
    result = _invoke("run", world, "--rulebase", rb, "--duration", "1", "--out", out,
                     "--watch")
    assert result.exit_code == 130
    assert len(runs) == 2                         # no third run after the Ctrl-C
    assert "interrupted: wrote what was simulated" in result.stderr
    assert result.stderr.count("--- watching") == 1
    s = json.loads((out / "summary.json").read_text())
    assert (s["rulebase"], s["outcome"], s["steps"]) == ("cruise-fast", "interrupted", 40)


def test_the_default_rule_base_is_watched_with_no_progress_bar(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    world = ROOT / "worlds" / "empty.yaml"
    watched = _edits(monkeypatch, [], max_runs=1)
    bars: list[bool] = []              # quiet= of each progress-bar request: off under --watch

    def observers(total_s: float, desc: str, *, quiet: bool) -> list[object]:
        bars.append(quiet)
        return []

    monkeypatch.setattr(importlib.import_module("fuzzynav.cli.run"), "progress_observers",
                        observers)
    quiet = _invoke("run", world, "--duration", "0.5", "--out", tmp_path, "--watch", "--quiet")
    assert quiet.exit_code == 0, quiet.stderr
    assert quiet.stdout == ""
    assert quiet.stderr == "--- watching (exit status 0); Ctrl-C to stop\n"
    assert json.loads((tmp_path / "summary.json").read_text())["rulebase"] == "navigator"
    loud = _invoke("run", world, "--duration", "0.5", "--out", tmp_path, "--watch")
    assert loud.stdout.startswith("empty: time_limit after 0.50 s simulated (50 steps, ")
    assert loud.stdout.count("\n") == 1
    assert bars == [True, True]
    assert watched == [[world, shipped_rulebase()]] * 2


def test_bad_flags_fail_before_watching(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    world, rb, _ = _files(tmp_path)
    watched = _edits(monkeypatch, [], max_runs=2)
    bad_value = _invoke("run", world, "--rulebase", rb, "--set", "sonar.nosie=0", "--watch")
    assert bad_value.exit_code == 1
    assert "unknown run parameter 'sonar.nosie'; did you mean 'sonar.noise'" in bad_value.stderr
    assert _invoke("run", world, "--set", "novalue", "--watch").exit_code == 2
    assert watched == []
    assert "--- watching" not in bad_value.stderr


def test_poll_changes_sees_an_edit_made_during_the_first_run(tmp_path: Path) -> None:
    path = tmp_path / "rb.yaml"
    path.write_text(SLOW)
    changes = poll_changes([path], interval_s=0.0, sleep=lambda _s: None)
    path.write_text(FAST)          # after the watch began, before the first look for changes
    assert next(changes) == {path}
