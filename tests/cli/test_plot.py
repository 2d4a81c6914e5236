"""``fuzzynav plot``: a PNG of membership functions and a control surface."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner, Result

from fuzzynav.cli import main
from fuzzynav.errors import ParameterError
from fuzzynav.rulebase.loader import load_rulebase
from fuzzynav.viz.rulebase import surface_grid

ROOT = Path(__file__).resolve().parents[2]
TIPPING = ROOT / "rulebases" / "tipping.yaml"
AVOID = ROOT / "rulebases" / "avoid.yaml"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _run(*args: str | Path) -> Result:
    result = CliRunner().invoke(main, ["plot", *map(str, args)])
    assert "Traceback" not in result.output + result.stderr
    return result


@pytest.mark.parametrize("args", [[TIPPING], [AVOID, "--surface", "front,goal_bearing",
                                              "--output", "heading", "--mode", "float"]])
def test_writes_a_png(tmp_path: Path, args: list[str | Path]) -> None:
    out = tmp_path / "rb.png"
    result = _run(*args, "--out", out)
    assert result.exit_code == 0, result.stderr
    assert out.read_bytes()[:8] == PNG_MAGIC
    assert out.stat().st_size > 20_000


@pytest.mark.parametrize(("args", "code", "message"), [
    (["--surface", "service,fod"], 1, "Error: surface: unknown input 'fod'; did you mean 'food'?"),
    (["--surface", "service"], 2, "expected two inputs as IN1,IN2, but got 'service'"),
    (["--output", "tips"], 1, "unknown output 'tips'; did you mean 'tip'?"),
    (["--surface", "food,food"], 1, "expected two different inputs"),
])
def test_bad_options(tmp_path: Path, args: list[str], code: int, message: str) -> None:
    result = _run(TIPPING, "--out", tmp_path / "x.png", *args)
    assert result.exit_code == code
    assert message in result.stderr


def test_out_is_required() -> None:
    result = _run(TIPPING)
    assert result.exit_code == 2
    assert "Missing option '--out'" in result.stderr


def test_surface_is_the_engine_on_a_grid() -> None:
    rb = load_rulebase(AVOID)
    X, Y, Z = surface_grid(rb, "front", "left", "speed", mode="float", points=7)
    engine = rb.engine("float")
    for i, j in [(0, 0), (3, 5), (6, 6)]:
        row = {n: 0.5 * (v.lo + v.hi) for n, v in rb.inputs.items()}
        row.update(front=float(X[i, j]), left=float(Y[i, j]))
        assert Z[i, j] == engine.infer(row).outputs["speed"]
    assert np.all((Z >= 0) & (Z <= 0.5))
    with pytest.raises(ParameterError, match="surface: unknown output 'sped'; did you mean"):
        surface_grid(rb, "front", "left", "sped")


def test_a_via_point_file_is_not_plotted_but_pointed_to_track(tmp_path: Path) -> None:
    square = Path(__file__).resolve().parents[2] / "worlds" / "trajectories" / "square.yaml"
    result = CliRunner().invoke(main, ["plot", str(square), "--out", str(tmp_path / "x.png")])
    assert result.exit_code == 1
    assert "square.yaml:7:1: via_points: plot draws rule bases and worlds, but this is a " \
           "via-point list (keys via_points); see fuzzynav track PATH --plot" in result.stderr


def test_a_joystick_script_is_not_plotted_but_pointed_to_teleop(tmp_path: Path) -> None:
    joy = tmp_path / "joy.csv"
    joy.write_text("# a script\nt,vx,vy,psidot\n0,0.1,0,0\n")
    result = CliRunner().invoke(main, ["plot", str(joy), "--out", str(tmp_path / "x.png")])
    assert result.exit_code == 1
    assert result.stderr.splitlines()[0] == (
        f"{joy}:2:1: plot draws rule bases and worlds, but this is a joystick script (columns "
        "vx, vy, psidot); see fuzzynav teleop WORLD --script FILE --plot")
