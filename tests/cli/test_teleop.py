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
    script.write_text("t,vx,vy,psidot_deg\n0.5,0.2,0.1,0\n1.5,0,0,30\n2.5,0,0,0\n")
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
    script.write_text("t,vx,vy,psidot\n0,0,-0.3,0\n")   # straight to the wall at y = 0
    r = _teleop(EMPTY, "--script", str(script), "--duration", "20", "--out", str(tmp_path),
                "--quiet")
    assert r.exit_code == 0, r.stderr
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["outcome"] == "collision"
    y_m = s["final_true_pose"]["y_m"]
    assert y_m <= 0.45 < y_m + 0.3 * 0.01 + 1e-9


def test_a_bad_script_exits_1_with_its_line_and_a_missing_one_2(tmp_path: Path) -> None:
    script = tmp_path / "joy.csv"
    script.write_text("t,vx,vy,psidot\n0,0.1,0,0\n1,fast,0,0\n")
    r = _teleop(EMPTY, "--script", str(script), "--out", str(tmp_path))
    assert r.exit_code == 1
    assert f"{script}:3:3: vx: expected a number, but got 'fast'" in r.stderr
    assert "Traceback" not in r.stderr
    r = _teleop(EMPTY, "--out", str(tmp_path))
    assert r.exit_code == 2 and "--script" in r.stderr
