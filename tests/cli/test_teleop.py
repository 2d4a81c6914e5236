"""`fuzzynav teleop`: a scripted joystick in the navigation loop."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow.parquet as pq
from click.testing import CliRunner

from fuzzynav.cli import main

ROOT = Path(__file__).resolve().parents[2]
EMPTY = str(ROOT / "worlds" / "empty.yaml")   # 10 m x 8 m, start (1, 1), facing +x


def _teleop(*args: str) -> Any:
    return CliRunner().invoke(main, ["teleop", *args])


def test_the_script_is_held_between_readings_and_recorded(tmp_path: Path) -> None:
    script = tmp_path / "joy.csv"
    script.write_text("t,vx,vy,psidot_deg_s\n0.5,0.2,0.1,0\n1.5,0,0,30\n2.5,0,0,0\n")
    out = tmp_path / "out"
    r = _teleop(EMPTY, "--script", str(script), "--out", str(out), "--plot")
    assert r.exit_code == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["outcome"] == "time_limit" and s["mode"] == "teleop"
    assert s["steps"] == 450     # the last reading at 2.5 s, plus 2 s
    t = pq.read_table(out / "trace.parquet").to_pandas()
    # the command applied over the step that ends at row k was read at (k - 1) h
    read_at = t["time_s"].to_numpy() - 0.01
    speed, theta = t["cmd_speed_m_s"].to_numpy(), t["cmd_theta_rad"].to_numpy()
    rate = t["cmd_psidot_rad_s"].to_numpy()
    first = (read_at >= 0.5 - 1e-9) & (read_at < 1.5 - 1e-9)
    assert np.allclose(speed[first], math.hypot(0.2, 0.1))
    assert np.allclose(theta[first], math.atan2(0.1, 0.2))
    assert np.all(speed[1:][read_at[1:] < 0.5 - 1e-9] == 0.0)
    turning = (read_at >= 1.5 - 1e-9) & (read_at < 2.5 - 1e-9)
    assert np.allclose(rate[turning], math.radians(30)) and np.all(speed[turning] == 0.0)
    assert t["sonar_05_m"].notna().iloc[-1]
    assert (out / "path.png").exists()
    # the true pose moved the way the script says (about 0.2 m/s x 1 s along +x)
    assert 1.1 < t["x_m"].iloc[-1] < 1.3


def test_driving_into_a_wall_collides(tmp_path: Path) -> None:
    script = tmp_path / "joy.csv"
    script.write_text("t,vx,vy,psidot_rad_s\n0,0,-0.3,0\n")   # straight to the wall at y = 0
    r = _teleop(EMPTY, "--script", str(script), "--duration", "20", "--out", str(tmp_path),
                "--quiet")
    assert r.exit_code == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["outcome"] == "collision"
    y_m = s["final_true_pose"]["y_m"]
    assert y_m <= 0.45 < y_m + 0.3 * 0.01 + 1e-9


def test_a_bad_script_exits_1_with_its_line_and_a_missing_one_2(tmp_path: Path) -> None:
    script = tmp_path / "joy.csv"
    script.write_text("t,vx,vy,psidot_rad_s\n0,0.1,0,0\n1,fast,0,0\n")
    r = _teleop(EMPTY, "--script", str(script), "--out", str(tmp_path))
    assert r.exit_code == 1
    assert f"{script}:3:3: vx: expected a number, but got 'fast'" in r.stderr
    assert "Traceback" not in r.stderr
    r = _teleop(EMPTY, "--out", str(tmp_path))
    assert r.exit_code == 2 and "--script" in r.stderr


def test_a_script_beyond_v_max_goes_at_most_v_max_clipped_and_flagged(tmp_path: Path) -> None:
    """Regression: vx = 5 m/s once drove the platform at 1.13 m/s (V_max is 0.5)."""
    script = tmp_path / "joy.csv"
    script.write_text("t,vx,vy,psidot_rad_s\n0,5,0,0\n3,0,0,3\n4,0,0,0\n")
    out = tmp_path / "out"
    r = _teleop(EMPTY, "--script", str(script), "--out", str(out))
    assert r.exit_code == 0, r.stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["command_limits"] == {"v_max_m_s": 0.5, "psidot_max_rad_s": 1.0}
    # summary.json rounds to 6 decimals (fuzzynav.cli._numbers)
    assert s["clipped_commands"] == 400 and s["clipped_fraction"] == round(400 / 600, 6)
    assert r.stderr.count("note: 400 of 600 commands (66.7 %) asked for more than the "
                          "preset limits (v_max_m_s 0.5 m/s, psidot_max_rad_s 1 rad/s)") == 1
    t = pq.read_table(out / "trace.parquet").to_pandas()
    assert t["cmd_speed_m_s"].max() == 0.5 and t["cmd_psidot_rad_s"].max() == 1.0
    step_m = np.hypot(np.diff(t["x_m"]), np.diff(t["y_m"]))[:300]
    assert step_m.max() <= 0.5 * 0.01 * (1 + 1e-9)          # never faster than V_max
    assert 1.45 < np.sum(step_m) <= 1.5                      # 3 s at 0.5 m/s, less tau's lag
    spin = t["psi_rad"].iloc[-1] - t["psi_rad"].iloc[300]
    assert 0.95 < spin < 1.0                                 # 1 s at 1 rad/s, not 3
    r = _teleop(EMPTY, "--script", str(script), "--out", str(out), "--quiet")
    assert r.exit_code == 0 and r.stderr == "" and r.stdout == ""


def test_the_old_rate_column_reads_the_same_with_a_note(tmp_path: Path) -> None:
    runs = {}
    for column in ("psidot_rad_s", "psidot"):
        script = tmp_path / f"{column}.csv"
        script.write_text(f"t,vx,vy,{column}\n0,0.1,0,0.4\n1,0,0,0\n")
        r = _teleop(EMPTY, "--script", str(script), "--out", str(tmp_path / column))
        assert r.exit_code == 0, r.stderr
        runs[column] = (r.stderr, pq.read_table(tmp_path / column / "trace.parquet"))
    assert "deprecated" not in runs["psidot_rad_s"][0]
    assert "note: " in runs["psidot"][0] and "column 'psidot' is deprecated: name it " \
        "'psidot_rad_s' (same unit)" in runs["psidot"][0]
    assert runs["psidot"][1].to_pandas().equals(runs["psidot_rad_s"][1].to_pandas())
