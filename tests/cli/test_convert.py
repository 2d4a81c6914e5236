"""``fuzzynav convert``: formats by extension, warnings, refusals, exit codes, no traceback."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner, Result

from fuzzynav.cli import main
from fuzzynav.rulebase.interchange import read_any
from fuzzynav.rulebase.loader import load_rulebase

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "interchange"
TIPPING = ROOT / "rulebases" / "tipping.yaml"


def _run(*args: str | Path) -> Result:
    result = CliRunner().invoke(main, ["convert", *map(str, args)])
    assert "Traceback" not in result.output + result.stderr
    return result


def test_fll_to_yaml_then_check_and_fmt(tmp_path: Path) -> None:
    out = tmp_path / "tipper.yaml"
    result = _run(DATA / "tipper.fll", out)
    assert result.exit_code == 0, result.stderr
    assert result.stdout == f"wrote {out}\n"
    assert result.stderr == (f"warning: {DATA / 'tipper.fll'}:27: output 'tip': default nan "
                             "(fuzzylite's no-rule value): where no rule fires, no_rule_fired "
                             "says so and the value is the middle of the range, 15\n")
    assert out.read_text().startswith("# converted from tipper.fll by fuzzynav convert\n"
                                      "name: tipper\n")
    runner = CliRunner()
    assert runner.invoke(main, ["check", str(out)]).exit_code == 0
    assert runner.invoke(main, ["fmt", "--check", str(out)]).exit_code == 0
    a, _ = read_any(DATA / "tipper.fll")
    b = load_rulebase(out)
    rows = {"service": np.linspace(0, 10, 57), "food": np.linspace(10, 0, 57)}
    np.testing.assert_array_equal(a.engine("float").infer_batch(rows).outputs["tip"],
                                  b.engine("float").infer_batch(rows).outputs["tip"])


def test_every_pair_of_formats(tmp_path: Path) -> None:
    src = DATA / "tipper.fis"
    for ext in ("fll", "yaml", "fis"):
        dst = tmp_path / f"t.{ext}"
        assert _run(src, dst).exit_code == 0
        # Each format keeps its own centroid rule (FIS: MATLAB's samples, FLL: fuzzylite's
        # midpoints), so values move by that difference only: within 1e-3 of the range.
        assert read_any(dst)[0].engine("float").infer({"service": 1, "food": 2}).outputs[
            "tip"] == pytest.approx(read_any(src)[0].engine("float").infer(
                {"service": 1, "food": 2}).outputs["tip"], abs=1e-3 * 30)
        src = dst
    fcl = _run(DATA / "tipper.fis", tmp_path / "t.fcl")     # gaussians: no FCL counterpart
    assert fcl.exit_code == 1
    assert fcl.stderr.startswith("Error: FCL cannot hold this rule base:\n  - input 'service', "
                                 "term 'poor': a gaussian is not piecewise linear")
    assert not (tmp_path / "t.fcl").exists()


def test_refusals_and_usage_errors(tmp_path: Path) -> None:
    fis = _run(TIPPING, tmp_path / "t.fis")
    assert fis.exit_code == 1
    assert "output 'tip' has default 15: FIS has no default" in fis.stderr
    highest = tmp_path / "highest.fll"
    highest.write_text((DATA / "obstacle_avoidance.fll").read_text().replace(
        "activation: General", "activation: Highest"))
    product = _run(highest, tmp_path / "o.yaml")
    assert product.exit_code == 1
    assert f"{highest}:25:15: activation Highest is not supported" in product.stderr
    assert product.stderr.splitlines()[-1].startswith("Error: 1 problem in ")
    unknown = _run(TIPPING, tmp_path / "t.txt")
    assert unknown.exit_code == 2
    assert "unknown rule-base format '.txt'; expected one of: .yaml, .yml, .fll, .fis, .fcl" \
        in unknown.stderr
    same = _run(TIPPING, TIPPING)
    assert same.exit_code == 2 and "OUT is IN" in same.stderr
    missing = _run(tmp_path / "none.fll", tmp_path / "x.yaml")
    assert missing.exit_code == 1
    assert "none.fll" in missing.stderr
