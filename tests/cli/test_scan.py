"""``fuzzynav scan``: one pose, a CSV of poses, and bad input."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from click.testing import CliRunner

from fuzzynav.cli import main
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.world.io import load_world

OFFICE = str(Path(__file__).resolve().parents[2] / "worlds" / "office.yaml")


def test_scan_one_pose_prints_the_ring_readings() -> None:
    result = CliRunner().invoke(main, ["scan", OFFICE, "--pose", "1.5,2.5,90"])
    assert result.exit_code == 0, result.output
    values = [float(v) for v in result.stdout.split()]
    expected = SonarRing().scan(load_world(OFFICE), (1.5, 2.5, math.pi / 2))
    assert values == expected.tolist()  # repr round-trips exactly


def test_scan_ideal_json() -> None:
    result = CliRunner().invoke(main, ["scan", OFFICE, "--pose", "1.5,2.5,90", "--ideal",
                                       "--json"])
    data = json.loads(result.stdout)
    assert data["pose"] == {"x": 1.5, "y": 2.5, "psi_deg": 90.0}
    # Transducer 0 faces +y: the wall y = 4 (face at 3.95) less the ring radius.
    assert abs(data["readings_m"][0] - (3.95 - 2.5 - 0.3)) < 1e-12


def test_scan_seed_adds_noise_reproducibly() -> None:
    runner = CliRunner()
    args = ["scan", OFFICE, "--pose", "1.5,2.5,90", "--seed", "3"]
    a, b = runner.invoke(main, args).stdout, runner.invoke(main, args).stdout
    assert a == b
    assert a != runner.invoke(main, ["scan", OFFICE, "--pose", "1.5,2.5,90"]).stdout


def test_scan_csv_in_row_order(tmp_path: Path) -> None:
    poses = tmp_path / "in.csv"
    poses.write_text("psi_deg,x,y\n90,1.5,2.5\n0,5,5\n-45,10,5\n")
    out = tmp_path / "out.csv"
    result = CliRunner().invoke(main, ["scan", OFFICE, "--poses", str(poses),
                                       "--output", str(out)])
    assert result.exit_code == 0, result.output
    lines = out.read_text().splitlines()
    assert lines[0] == ",".join(f"r{i}" for i in range(24))
    table = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    world = load_world(OFFICE)
    ring = SonarRing()
    for row, (x, y, deg) in zip(table, [(1.5, 2.5, 90), (5, 5, 0), (10, 5, -45)], strict=True):
        expected = ring.scan(world, (x, y, math.radians(deg)))
        assert np.abs(row - expected).max() <= 1e-12  # the batch kernel, same readings


def test_bad_csv_names_rows_and_columns(tmp_path: Path) -> None:
    poses = tmp_path / "bad.csv"
    poses.write_text("x,y,psi_deg\n1,2,3\n1,abc,3\n4,5\n")
    result = CliRunner().invoke(main, ["scan", OFFICE, "--poses", str(poses),
                                       "--output", str(tmp_path / "o.csv")])
    assert result.exit_code == 1
    assert f"{poses}:3:3: y: expected a number, but got 'abc'" in result.stderr
    assert f"{poses}:4:4: expected 3 cells, but got 2" in result.stderr
    assert "Traceback" not in result.output
    header = tmp_path / "h.csv"
    header.write_text("x,y,psi\n1,2,3\n")
    result = CliRunner().invoke(main, ["scan", OFFICE, "--poses", str(header),
                                       "--output", str(tmp_path / "o.csv")])
    assert result.exit_code == 1
    assert "unknown column 'psi'; expected x, y, psi_deg; did you mean 'psi_deg'?" \
        in result.stderr


def test_usage_errors_exit_2(tmp_path: Path) -> None:
    runner = CliRunner()
    assert runner.invoke(main, ["scan", OFFICE]).exit_code == 2
    bad = runner.invoke(main, ["scan", OFFICE, "--pose", "1,2,x"])
    assert bad.exit_code == 2
    assert "expected X,Y,PSI_DEG as three numbers, but got '1,2,x'" in bad.stderr
    missing = runner.invoke(main, ["scan", str(tmp_path / "none.yaml"), "--pose", "1,2,3"])
    assert missing.exit_code == 1
    assert "no such file" in missing.stderr
