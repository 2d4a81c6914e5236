"""``fuzzynav track``: outputs, exit codes, messages on stderr, Ctrl-C."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner, Result

from fuzzynav.cli import main

TRAJECTORIES = Path(__file__).resolve().parents[2] / "worlds" / "trajectories"
SQUARE = str(TRAJECTORIES / "square.yaml")


def _run(*args: str) -> Result:
    return CliRunner().invoke(main, ["track", *args])


def test_track_writes_summary_and_trace(tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = _run(SQUARE, "--seed", "4", "--out", str(out))
    assert result.exit_code == 0, result.stderr
    assert "square: path_finished" in result.stdout
    summary = json.loads((out / "summary.json").read_text())
    for key in ("path_length_m", "duration_s", "end_error_m", "odometry_error_m",
                "max_tracking_error_m", "rotation_commanded_deg", "rotation_error_deg"):
        assert isinstance(summary[key], float), key
    assert summary["seed"] == 4 and summary["assembly"] == "lateral"   # the file's assembly
    assert summary["summary_version"] == 4 and set(summary["final_true_pose"]) == {
        "x_m", "y_m", "psi_deg"}
    trace = pd.read_parquet(out / "trace.parquet")
    assert len(trace) == summary["steps"] + 1
    last = trace.iloc[-1]
    # summary.json to 1 µm (fuzzynav.cli._numbers), the trace in full
    assert summary["end_error_m"] == pytest.approx(math.hypot(last["x_m"], last["y_m"]), abs=5e-7)
    assert summary["duration_s"] == pytest.approx(last["time_s"])
    assert not (out / "path.png").exists()


def test_assembly_option_overrides_the_file(tmp_path: Path) -> None:
    result = _run(SQUARE, "--assembly", "longitudinal", "--out", str(tmp_path))
    assert result.exit_code == 0, result.stderr
    assert json.loads((tmp_path / "summary.json").read_text())["assembly"] == "longitudinal"


def test_same_seed_same_trace_through_the_cli(tmp_path: Path) -> None:
    for name in ("a", "b"):
        assert _run(SQUARE, "--seed", "9", "--out", str(tmp_path / name)).exit_code == 0
    a = pd.read_parquet(tmp_path / "a" / "trace.parquet")
    b = pd.read_parquet(tmp_path / "b" / "trace.parquet")
    pd.testing.assert_frame_equal(a, b, check_exact=True)


def test_plot_and_gif(tmp_path: Path) -> None:
    path = tmp_path / "line.csv"
    path.write_text("x,y,psi_deg\n0,0,0\n0.3,0,90\n", encoding="utf-8")
    result = _run(str(path), "--plot", "--gif", "--out", str(tmp_path / "o"))
    assert result.exit_code == 0, result.stderr
    for name in ("path.png", "errors.png", "track.gif"):
        data = (tmp_path / "o" / name).read_bytes()
        assert data[:4] in (b"\x89PNG", b"GIF8"), name


def test_text_path_is_the_framed_note(tmp_path: Path) -> None:
    result = _run("--text", "no", "--ideal", "--out", str(tmp_path))
    assert result.exit_code == 0, result.stderr
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["path_length_m"] == pytest.approx(6.0, rel=0.02)
    assert summary["via_points_reached"] == summary["via_points"]
    assert summary["via_points"] > 150                      # ~6 m at ~3 cm a point
    trace = pd.read_parquet(tmp_path / "trace.parquet")
    targets = trace.groupby("target_index")[["target_x_m", "target_y_m"]].first().to_numpy()
    spacing = np.hypot(*np.diff(targets, axis=0).T)
    assert spacing.max() <= 0.03 + 1e-9
    assert np.median(spacing) > 0.02
    assert np.hypot(*targets[-1]) < 1e-9                    # closed back to the start
    assert summary["end_error_m"] < 0.02


def test_path_xor_text_is_a_usage_error(tmp_path: Path) -> None:
    neither = _run("--out", str(tmp_path))
    assert neither.exit_code == 2
    assert "give either PATH or --text STRING" in neither.stderr
    both = _run(SQUARE, "--text", "a", "--out", str(tmp_path))
    assert both.exit_code == 2
    assert "not both" in both.stderr


def test_bad_file_exits_1_with_every_problem(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("via_points:\n  - [0, 0]\n  - [1, zero, 0]\nlimit: {}\n", encoding="utf-8")
    result = _run(str(bad), "--out", str(tmp_path / "o"))
    assert result.exit_code == 1
    assert f"{bad}:2:5: via_points[0]: expected at least 3 items, but got 2" in result.stderr
    assert f"{bad}:3:9: via_points[1][1]: expected a number, but got text 'zero'" in result.stderr
    assert "unknown key 'limit'" in result.stderr and "did you mean 'limits'?" in result.stderr
    assert "Error: 3 problems in" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "o").exists()


def test_missing_file_and_empty_text(tmp_path: Path) -> None:
    result = _run(str(tmp_path / "nope.yaml"))
    assert result.exit_code == 1
    assert "nope.yaml: no such file" in result.stderr
    result = _run("--text", "   ", "--out", str(tmp_path))
    assert result.exit_code == 1
    assert "Error: text '   ' draws nothing" in result.stderr


def test_unwritable_output_is_a_user_error(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x", encoding="utf-8")
    result = _run(SQUARE, "--out", str(blocker / "sub"))
    assert result.exit_code == 1
    assert "Error: cannot write to" in result.stderr


def test_ctrl_c_keeps_what_was_simulated(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from fuzzynav.sim import observers

    def interrupt_at_one_second(self: observers.TimeLimit, sim: object) -> None:
        if sim.steps == 100:  # type: ignore[attr-defined]
            raise KeyboardInterrupt

    monkeypatch.setattr(observers.TimeLimit, "after_step", interrupt_at_one_second)
    result = _run(SQUARE, "--out", str(tmp_path))
    assert result.exit_code == 130
    assert "interrupted: wrote what was simulated" in result.stderr
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["outcome"] == "interrupted"
    assert summary["steps"] == 100
    assert len(pd.read_parquet(tmp_path / "trace.parquet")) == 101
