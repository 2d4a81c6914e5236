"""``fuzzynav analyze``: report, JSON, plots, exit codes and messages."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner, Result

from fuzzynav.cli import main

ROOT = Path(__file__).resolve().parents[2]
TIPPING = ROOT / "rulebases" / "tipping.yaml"
AVOID = ROOT / "rulebases" / "avoid.yaml"
GAP = """\
name: gap
engine: {mode: float}
inputs:
  x:
    range: [0, 10]
    terms: {low: {triangle: [0, 0, 4]}, high: {trapezoid: [6, 10, 10, 10]}}
  y:
    range: [0, 1]
    terms: {any: {trapezoid: [0, 0, 1, 1]}}
outputs:
  a: {range: [0, 1], default: 0.5, terms: {lo: {triangle: [0, 0, 1]}, hi: {triangle: [0, 1, 1]}}}
rules:
  - if x is low then a is lo
  - if x is high then a is hi
  - if x is high and y is any then a is lo
  - if y is any and x is high then a is hi
"""


def _run(*args: str | Path) -> Result:
    result = CliRunner().invoke(main, ["analyze", *map(str, args)])
    assert "Traceback" not in result.output + result.stderr
    return result


def test_text_report_names_the_findings(tmp_path: Path) -> None:
    path = tmp_path / "gap.yaml"
    path.write_text(GAP)
    result = _run(path, "--grid", "11")
    assert result.exit_code == 0, result.stderr
    out = result.stdout
    assert "grid 11^2 = 121 points, float mode" in out
    assert "coverage: no rule fires on 27.3 % of the grid" in out
    assert "  e.g. x=4, y=0" in out
    assert "rules 2 and 3: same antecedent, a is lo / hi" in out
    assert "rule 3 (subsumed by rule 1): if y is any and x is high then a is hi" in out
    assert "board: fits; 4 chip rules, 1 chip needed of 1" in out
    assert "quantization (|board - float| over the grid):" in out


def test_json_output_and_plots(tmp_path: Path) -> None:
    result = _run(TIPPING, "--json", "--grid", "6", "--out", tmp_path / "an")
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["uncovered_fraction"] == 0.0
    assert data["conflicts"] == []
    assert data["unused_terms"] == []
    assert data["board"]["chips_needed"] == 1
    assert data["quantization"]["tip"]["max_error"] > 0.0
    assert data["quantization"]["tip"]["mean_error"] < data["quantization"]["tip"]["max_error"]
    files = sorted(p.name for p in (tmp_path / "an").iterdir())
    assert files == ["analysis.json", "coverage.png", "coverage_service_food.png"]
    assert json.loads((tmp_path / "an" / "analysis.json").read_text()) == data
    assert (tmp_path / "an" / "coverage.png").read_bytes()[:4] == b"\x89PNG"


def test_mode_and_pairs(tmp_path: Path) -> None:
    result = _run(AVOID, "--mode", "float", "--grid", "3", "--json", "--pair", "front,left",
                  "--out", tmp_path)
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["mode"] == "float"
    assert (tmp_path / "coverage_front_left.png").exists()
    assert not (tmp_path / "coverage_front_right.png").exists()


def test_errors_exit_codes() -> None:
    bad_pair = _run(TIPPING, "--pair", "service")
    assert bad_pair.exit_code == 2
    assert "expected two inputs as IN1,IN2, but got 'service'" in bad_pair.stderr
    unknown = _run(TIPPING, "--pair", "servce,food", "--grid", "3")
    assert unknown.exit_code == 1
    assert unknown.stderr.strip() == ("Error: coverage map: unknown input 'servce'; did you "
                                      "mean 'service'?")
    assert _run(TIPPING, "--grid", "1").exit_code == 2


def test_a_broken_file_lists_its_problems(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(GAP.replace("if x is low", "if x is lwo"))
    result = _run(path)
    assert result.exit_code == 1
    assert f"{path}:13:13: rules[0]: unknown term 'lwo' for input 'x'; did you mean 'low'?" \
        in result.stderr
