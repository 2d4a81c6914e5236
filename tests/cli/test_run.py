"""`fuzzynav run`: files written, exit codes, the default rule base, Ctrl-C."""

from __future__ import annotations

import importlib
import json
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
import pytest
import yaml
from click.testing import CliRunner

from fuzzynav.cli import main
from fuzzynav.sim.loop import Outcome, Simulation
from tests.sim.navbases import cruise_dict

ROOT = Path(__file__).resolve().parents[2]
WORLDS = ROOT / "worlds"
AVOID = str(ROOT / "rulebases" / "avoid.yaml")


def _run(*args: str) -> Any:
    return CliRunner().invoke(main, ["run", *args])


def test_a_run_writes_summary_trace_plot_and_gif(tmp_path: Path) -> None:
    out = tmp_path / "out"
    r = _run(str(WORLDS / "office.yaml"), "--rulebase", AVOID, "--duration", "3", "--seed",
             "4", "--out", str(out), "--plot", "--gif")
    assert r.exit_code == 0, r.output + r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "time_limit" and s["steps"] == 300 and s["seed"] == 4
    assert s["rulebase"] == "avoid-obstacles" and s["mode"] == "board"
    for key in ("time_s", "path_length_m", "min_clearance_m", "odometry_error_m",
                "final_true_pose", "final_estimated_pose", "world_file"):
        assert key in s
    table = pq.read_table(out / "trace.parquet")
    assert table.num_rows == 301
    names = table.column_names
    for col in ("time_s", "x_m", "est_x_m", "cmd_speed_m_s", "w1_rad_s", "sonar_00_m",
                "sonar_23_m", "rule_1", "in_front", "out_speed"):
        assert col in names
    assert (out / "path.png").read_bytes()[:4] == b"\x89PNG"
    assert (out / "run.gif").read_bytes()[:6] == b"GIF89a"
    assert "time_limit after 3.00 s simulated" in r.output


def test_a_collision_is_a_completed_run_exit_0(tmp_path: Path) -> None:
    world = tmp_path / "box.yaml"
    world.write_text("name: box\nbounds: [0, 0, 3, 3]\nobstacles: []\n"
                     "start: {x: 1, y: 1.5, psi: 0}\ngoal: {x: 1, y: 2.4}\n")
    rb = tmp_path / "forward.yaml"
    rb.write_text(yaml.safe_dump(cruise_dict(0.4, 0.0)))
    r = _run(str(world), "--rulebase", str(rb), "--out", str(tmp_path / "o"), "--quiet")
    assert r.exit_code == 0, r.stderr
    assert r.output == ""
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["outcome"] == "collision"


def test_the_default_rule_base_is_the_shipped_navigator(tmp_path: Path) -> None:
    r = _run(str(WORLDS / "empty.yaml"), "--duration", "1", "--out", str(tmp_path), "--quiet")
    assert r.exit_code == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert Path(s["rulebase_file"]).name == "navigator.yaml"


def test_overrides_and_float_mode_reach_the_run(tmp_path: Path) -> None:
    r = _run(str(WORLDS / "empty.yaml"), "--rulebase", AVOID, "--mode", "float",
             "--duration", "1", "--set", "platform.kind=lateral", "--set", "sonar.noise=0",
             "--out", str(tmp_path), "--quiet")
    assert r.exit_code == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert (s["mode"], s["assembly"]) == ("float", "lateral")


@pytest.mark.parametrize(("args", "message"), [
    (["nowhere.yaml"], "nowhere.yaml: no such file"),
    ([str(WORLDS / "empty.yaml"), "--rulebase", "missing.yaml"], "missing.yaml"),
    ([str(WORLDS / "empty.yaml"), "--rulebase", AVOID, "--set", "sonar.nosie=0"],
     "unknown run parameter 'sonar.nosie'; did you mean 'sonar.noise'"),
    ([str(WORLDS / "empty.yaml"), "--rulebase", AVOID, "--set", "platform.kind=diagonal"],
     "expected one of lateral, longitudinal, but got 'diagonal'"),
    ([str(WORLDS / "empty.yaml"), "--rulebase", str(ROOT / "rulebases" / "tipping.yaml")],
     "missing outputs 'speed', 'heading', 'turn_rate'"),
])
def test_user_errors_exit_1_without_traceback(tmp_path: Path, args: list[str],
                                              message: str) -> None:
    r = _run(*args, "--out", str(tmp_path), "--quiet")
    assert r.exit_code == 1, r.output + r.stderr
    assert message in r.stderr
    assert "Traceback" not in r.stderr + r.output


def test_usage_errors_exit_2(tmp_path: Path) -> None:
    r = _run(str(WORLDS / "empty.yaml"), "--mode", "fixed")
    assert r.exit_code == 2 and "'fixed' is not one of 'board', 'float'" in r.stderr
    r = _run(str(WORLDS / "empty.yaml"), "--duration", "0")
    assert r.exit_code == 2
    r = _run(str(WORLDS / "empty.yaml"), "--set", "novalue")
    assert r.exit_code == 2 and "expected KEY=VALUE" in r.stderr


def test_ctrl_c_writes_what_was_simulated_and_exits_130(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    class CtrlC:
        def start(self, sim: Simulation) -> None: ...

        def after_step(self, sim: Simulation) -> None:
            if sim.steps == 250:
                raise KeyboardInterrupt

        def finish(self, sim: Simulation, outcome: Outcome) -> None: ...

    # (the package attribute `fuzzynav.cli.run` is the command; the module is in sys.modules)
    run_module = importlib.import_module("fuzzynav.cli.run")
    monkeypatch.setattr(run_module, "progress_observers", lambda *a, **k: [CtrlC()])
    r = _run(str(WORLDS / "office.yaml"), "--rulebase", AVOID, "--out", str(tmp_path),
             "--plot")
    assert r.exit_code == 130
    assert "interrupted: wrote what was simulated" in r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["outcome"] == "interrupted" and s["steps"] == 250
    assert pq.read_table(tmp_path / "trace.parquet").num_rows == 251
    assert (tmp_path / "path.png").exists()


def test_the_progress_bar_shows_on_a_terminal_only(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    from fuzzynav.cli._navrun import progress_observers
    from fuzzynav.rulebase import load_rulebase
    from fuzzynav.sim.navigation import RunConfig, run_navigation
    from fuzzynav.world import load_world

    assert progress_observers(10.0, "x", quiet=False) == []       # pytest's stderr: no tty
    monkeypatch.setattr("sys.stderr.isatty", lambda: True)
    assert progress_observers(10.0, "x", quiet=True) == []
    bars = progress_observers(3.0, "office", quiet=False)
    assert len(bars) == 1
    run_navigation(load_world(WORLDS / "office.yaml"), load_rulebase(AVOID),
                   RunConfig(duration_s=3.0), seed=0, observers=bars)
    err = capsys.readouterr().err
    assert "office:" in err and "/3.0 s simulated" in err
    assert bars[0]._bar.n == pytest.approx(3.0)    # type: ignore[attr-defined]


@pytest.mark.parametrize(("kernel", "noted"), [("c", False), ("numpy", True)])
def test_a_run_on_the_numpy_ray_caster_says_so(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                               kernel: str, noted: bool) -> None:
    # An install without a C compiler still runs, 8 times slower: the user is told why.
    monkeypatch.setattr("fuzzynav.sensors.RAY_CASTER", kernel)
    monkeypatch.setattr("fuzzynav.sim.navigation.RAY_CASTER", kernel)  # as imported there
    r = _run(str(WORLDS / "empty.yaml"), "--duration", "0.5", "--out", str(tmp_path / "o"))
    assert r.exit_code == 0, r.output
    assert ("the compiled ray caster is not built" in r.stderr) is noted
    quiet = _run(str(WORLDS / "empty.yaml"), "--duration", "0.5", "--quiet", "--out",
                 str(tmp_path / "q"))
    assert quiet.exit_code == 0 and "ray caster" not in quiet.stderr
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["ray_caster"] == kernel


def test_a_duration_beyond_a_day_is_a_user_error(tmp_path: Path) -> None:
    # 1e12 s once tried to allocate petabytes for the trace (a traceback, not an error).
    r = _run(str(WORLDS / "empty.yaml"), "--duration", "1e12", "--out", str(tmp_path / "o"))
    assert r.exit_code == 1 and "Traceback" not in r.output + r.stderr
    assert "duration_s: expected at most 86400 s (a day), but got 1000000000000.0" in r.stderr


def test_run_with_a_controller_by_name(tmp_path: Path) -> None:
    out = tmp_path / "out"
    r = _run(str(WORLDS / "empty.yaml"), "--controller", "fuzzynav.control.vfh:make_vfh",
             "--out", str(out), "--plot")
    assert r.exit_code == 0, r.output
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "goal_reached" and s["rulebase"] == "fuzzynav.control.vfh:make_vfh"
    assert s["mode"] is None and s["clipped_commands"] == 0
    assert (out / "path.png").read_bytes()[:4] == b"\x89PNG"


def test_the_fuzzy_navigator_by_name_is_the_default_run(tmp_path: Path) -> None:
    a, b = tmp_path / "a", tmp_path / "b"
    assert _run(str(WORLDS / "office.yaml"), "--duration", "4", "--out", str(a)).exit_code == 0
    r = _run(str(WORLDS / "office.yaml"), "--duration", "4", "--out", str(b),
             "--controller", "fuzzynav.sim.controllers:make_navigator")
    assert r.exit_code == 0, r.output
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    assert sa["final_true_pose"] == sb["final_true_pose"] and sa["steps"] == sb["steps"] == 400


@pytest.mark.parametrize(("spec", "message"), [
    ("fuzzynav.control.nope:make", "Error: --controller: controller 'fuzzynav.control.nope:make'"
                                   ": module 'fuzzynav.control.nope' does not load"),
    ("fuzzynav.control.vfh:mak_vfh", "has no attribute 'mak_vfh'; did you mean 'make_vfh'?"),
    ("fuzzynav.control.vfh:math.pi", "expected a factory (goal_xy, config, rng) -> "
                                     "controller, but 'math.pi' is a float"),
])
def test_a_controller_that_does_not_load_exits_1(tmp_path: Path, spec: str,
                                                 message: str) -> None:
    r = _run(str(WORLDS / "empty.yaml"), "--controller", spec, "--out", str(tmp_path / "o"))
    assert r.exit_code == 1 and message in r.output and "Traceback" not in r.output


def test_controller_with_a_rule_base_is_a_usage_error(tmp_path: Path) -> None:
    r = _run(str(WORLDS / "empty.yaml"), "--controller", "a:b", "--rulebase", AVOID,
             "--out", str(tmp_path / "o"))
    assert r.exit_code == 2 and "without --rulebase, --mode and --map" in r.output
