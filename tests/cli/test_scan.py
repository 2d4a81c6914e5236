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


def test_scan_one_pose_prints_the_ring_readings_with_noise_of_seed_0() -> None:
    result = CliRunner().invoke(main, ["scan", OFFICE, "--pose", "1.5,2.5,90"])
    assert result.exit_code == 0, result.output
    values = [float(v) for v in result.stdout.split()]
    pose = (1.5, 2.5, math.pi / 2)
    expected = SonarRing().scan(load_world(OFFICE), pose, np.random.default_rng(0))
    assert values == expected.tolist()  # repr round-trips exactly
    clean = SonarRing().scan(load_world(OFFICE), pose)
    assert np.all(np.abs(np.array(values) / clean - 1.0) <= 0.01)   # +-1 % of the reading
    assert values != clean.tolist()
    quiet = CliRunner().invoke(main, ["scan", OFFICE, "--pose", "1.5,2.5,90", "--no-noise"])
    assert [float(v) for v in quiet.stdout.split()] == clean.tolist()
    assert "--seed INTEGER" in (h := CliRunner().invoke(main, ["scan", "--help"]).stdout)
    assert "[default: 0]" in h


def test_scan_ideal_json() -> None:
    result = CliRunner().invoke(main, ["scan", OFFICE, "--pose", "1.5,2.5,90", "--ideal",
                                       "--json"])
    data = json.loads(result.stdout)
    assert data["pose"] == {"x_m": 1.5, "y_m": 2.5, "psi_deg": 90.0}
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
                                       "--output", str(out), "--no-noise"])
    assert result.exit_code == 0, result.output
    lines = out.read_text().splitlines()
    assert lines[0] == ",".join(f"sonar_{i:02d}_m" for i in range(24))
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


def test_poses_output_names_are_the_trace_columns_and_dash_is_stdout(tmp_path: Path) -> None:
    from fuzzynav.sim.navtrace import NavigationTrace
    from fuzzynav.sim.trace import TraceRecorder

    poses = tmp_path / "in.csv"
    poses.write_text("x,y,psi_deg\n1.5,2.5,90\n5,5,0\n")
    file_out = tmp_path / "out.csv"
    to_file = CliRunner().invoke(main, ["scan", OFFICE, "--poses", str(poses), "--output",
                                        str(file_out)])
    to_stdout = CliRunner().invoke(main, ["scan", OFFICE, "--poses", str(poses), "--output",
                                          "-"])
    assert to_file.exit_code == to_stdout.exit_code == 0
    assert to_stdout.stdout == file_out.read_text()          # same seed, same readings
    assert not (Path.cwd() / "-").exists()
    trace = NavigationTrace(TraceRecorder([], capacity=2), n_transducers=24,
                            groups=SonarRing().schedule.groups, input_names=(), capacity=2)
    assert tuple(to_stdout.stdout.splitlines()[0].split(",")) == trace.reading_columns


def test_a_pose_off_free_space_is_refused(tmp_path: Path) -> None:
    world = load_world(OFFICE)
    inside = next((x, y) for x in np.arange(0.5, 12, 0.25) for y in np.arange(0.5, 8, 0.25)
                  if world.clearance(x, y) < -0.05)
    cases = {f"{inside[0]},{inside[1]},0": "is inside an obstacle",
             "13,2,0": "(13, 2) is outside the bounds [0, 0, 12, 8]",
             "1.5,0.2,0": "a transducer of the ring (radius 0.3 m) lies inside a wall or "
                          "obstacle (clearance 0.100 m)"}  # the wall face at y = 0.1
    for pose, message in cases.items():
        r = CliRunner().invoke(main, ["scan", OFFICE, "--pose", pose])
        assert r.exit_code == 1 and f"Error: --pose {pose}: " in r.stderr, pose
        assert message in r.stderr and "Traceback" not in r.stderr
    poses = tmp_path / "in.csv"
    poses.write_text("x,y,psi_deg\n1.5,2.5,0\n13,2,0\n1.5,0.2,0\n")
    r = CliRunner().invoke(main, ["scan", OFFICE, "--poses", str(poses), "--output",
                                  str(tmp_path / "o.csv")])
    assert r.exit_code == 1 and not (tmp_path / "o.csv").exists()
    assert f"{poses}:3:1: x: (13, 2) is outside the bounds" in r.stderr
    assert f"{poses}:4:1: x: at (1.5, 0.2) a transducer" in r.stderr
