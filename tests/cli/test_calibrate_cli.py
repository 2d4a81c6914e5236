"""``fuzzynav calibrate`` and ``--calibration`` on track and run: refusals and wiring."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner, Result

from fuzzynav.calibfile import calibration_yaml
from fuzzynav.cli import main
from fuzzynav.robot.calibration import Calibration
from fuzzynav.robot.params import AssemblyKind, PlatformGeometry

SQUARE = str(Path(__file__).resolve().parents[2] / "worlds" / "trajectories" / "square.yaml")


def _run(*args: str) -> Result:
    return CliRunner().invoke(main, list(args))


def _cal_file(tmp_path: Path, kind: AssemblyKind, radius_m: float = 0.1) -> Path:
    file = tmp_path / f"{kind.value}.yaml"
    cal = Calibration(kind, PlatformGeometry(wheel_radius_m=radius_m))
    file.write_text(calibration_yaml(cal))
    return file


def test_calibrate_refuses_non_platform_keys_and_a_world_without_room(tmp_path: Path) -> None:
    result = _run("calibrate", "--out", str(tmp_path / "c.yaml"), "--set", "sonar.noise=0")
    assert result.exit_code == 1
    assert "--set: expected platform keys" in result.output and "sonar.noise" in result.output
    small = tmp_path / "small.yaml"
    small.write_text("name: small\nbounds: [0, 0, 3.5, 3.5]\nobstacles: []\n")
    result = _run("calibrate", "--world", str(small), "--out", str(tmp_path / "c.yaml"))
    assert result.exit_code == 1
    assert "needs a free straight strip 4.10 m long and 1.10 m wide" in result.output
    result = _run("calibrate", "--out", str(tmp_path / "c.yaml"), "--set",
                  "platform.true.wheel_radius_m=0.1,0.1")
    assert result.exit_code == 1 and "expected 3 values" in result.output
    assert not (tmp_path / "c.yaml").exists()


def test_check_knows_calibration_files(tmp_path: Path) -> None:
    good = _cal_file(tmp_path, AssemblyKind.LATERAL)
    assert _run("check", str(good)).output == f"{good}: ok\n"
    bad = tmp_path / "bad.yaml"
    bad.write_text("calibration: {assembly: lateral, wheel_radius_m: [0.1, 0.1, 0.1]}\n")
    result = _run("check", str(bad))
    assert result.exit_code == 1
    assert "bad.yaml:1:14: calibration: missing required key 'centre_distance_m'" in \
        result.output


def test_track_uses_the_calibration_and_refuses_the_other_kind(tmp_path: Path) -> None:
    lateral = _cal_file(tmp_path, AssemblyKind.LATERAL, radius_m=0.101)
    out = tmp_path / "t"
    result = _run("track", SQUARE, "--assembly", "longitudinal", "--calibration", str(lateral),
                  "--out", str(out))
    assert result.exit_code == 1
    assert "calibration.assembly: expected a calibration for the longitudinal platform" in \
        result.output
    plain = _run("track", SQUARE, "--assembly", "lateral", "--out", str(out))
    base = json.loads((out / "summary.json").read_text())["odometry_error_m"]
    assert plain.exit_code == 0
    # a 1 % larger radius: the dead reckoning now misjudges the square by about 1 %
    result = _run("track", SQUARE, "--assembly", "lateral", "--calibration", str(lateral),
                  "--out", str(out))
    assert result.exit_code == 0, result.output
    odometry = json.loads((out / "summary.json").read_text())["odometry_error_m"]
    assert odometry > base + 0.005


def test_run_takes_the_calibration_and_true_keys(tmp_path: Path) -> None:
    longitudinal = _cal_file(tmp_path, AssemblyKind.LONGITUDINAL)
    world = Path(__file__).resolve().parents[2] / "worlds" / "empty.yaml"
    result = _run("run", str(world), "--duration", "0.5", "--quiet", "--calibration",
                  str(longitudinal), "--set", "platform.true.wheel_radius_m=0.1002,0.0998,0.1001",
                  "--out", str(tmp_path / "r"))
    assert result.exit_code == 0, result.output
    result = _run("run", str(world), "--duration", "0.5", "--quiet", "--calibration",
                  str(longitudinal), "--set", "platform.kind=lateral", "--out",
                  str(tmp_path / "r"))
    assert result.exit_code == 1 and "for the lateral platform being run" in result.output


def test_a_file_of_another_kind_is_told_apart(tmp_path: Path) -> None:
    world = str(Path(__file__).resolve().parents[2] / "worlds" / "lab.yaml")
    result = _run("track", SQUARE, "--calibration", world, "--out", str(tmp_path / "t"))
    assert result.exit_code == 1
    assert "this is a world" in result.output and "not a calibration" in result.output
    cal = _cal_file(tmp_path, AssemblyKind.LATERAL)
    result = _run("track", str(cal), "--out", str(tmp_path / "t"))
    assert result.exit_code == 1
    assert "this is a calibration" in result.output and "--calibration" in result.output


def test_schema_calibration_validates_a_written_file(tmp_path: Path) -> None:
    import jsonschema

    from fuzzynav.yamlsource import load_document

    result = _run("schema", "calibration")
    assert result.exit_code == 0
    schema = json.loads(result.output)
    doc = load_document(_cal_file(tmp_path, AssemblyKind.LATERAL))
    jsonschema.validate(doc.data, schema)  # type: ignore[union-attr]
    with_bad = {"calibration": {"assembly": "diagonal"}}
    assert list(jsonschema.Draft7Validator(schema).iter_errors(with_bad))
