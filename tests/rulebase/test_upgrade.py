"""``fmt --upgrade``: per-rule limits become ports per chip, comments kept, chips raised."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from fuzzynav.cli import main
from fuzzynav.errors import RuleBaseError
from fuzzynav.rulebase.loader import load_rulebase
from fuzzynav.rulebase.upgrade import upgrade_text

OLD = """\
# an old file
name: old
board: {elements: 64, inputs_per_rule: 4,   # four a rule
        outputs_per_rule: 1, chips: 1}
inputs:
  x: {range: [0, 1], terms: {lo: {triangle: [0, 0, 1]}}}   # the only input
outputs:
  y: {range: [0, 1], default: 0, terms: {lo: {triangle: [0, 0, 1]}}}
  w: {range: [0, 1], default: 0, terms: {lo: {triangle: [0, 0, 1]}}}
rules:
  # both outputs
  - if x is lo then y is lo and w is lo
"""


def test_old_keys_are_renamed_comments_kept_and_chips_raised() -> None:
    text, notes = upgrade_text(OLD, "old.yaml")
    assert notes == ["board.inputs_per_rule: 4 -> board.inputs_per_chip: 4 (ports per chip)",
                     "board.outputs_per_rule: 1 -> board.outputs_per_chip: 1 (ports per chip)",
                     "board.chips: 1 -> 2 (the rules placed onto chips of 4 input and 1 output "
                     "ports take 2)"]
    assert "per_rule" not in text
    for comment in ("# an old file", "# the only input", "# both outputs"):
        assert comment in text
    assert "inputs_per_chip: 4" in text and "outputs_per_chip: 1" in text
    assert "chips: 2" in text
    again, more = upgrade_text(text, "old.yaml")            # idempotent, nothing to say
    assert (again, more) == (text, [])


def test_cli_upgrade_rewrites_the_file_and_plain_fmt_refuses_it(tmp_path: Path) -> None:
    path = tmp_path / "old.yaml"
    path.write_text(OLD, encoding="utf-8")
    plain = CliRunner().invoke(main, ["fmt", str(path)])
    assert plain.exit_code == 1 and "fmt --upgrade" in plain.output + plain.stderr
    result = CliRunner().invoke(main, ["fmt", "--upgrade", str(path)])
    assert result.exit_code == 0, result.output
    assert "board.chips: 1 -> 2" in result.output and "reformatted" in result.output
    rb = load_rulebase(path)
    assert (rb.board.inputs_per_chip, rb.board.outputs_per_chip, rb.board.chips) == (4, 1, 2)
    assert rb.engine("board").chips_used == 2


def test_other_problems_are_still_reported() -> None:
    with pytest.raises(RuleBaseError, match="unknown term 'hi'"):
        upgrade_text(OLD.replace("then y is lo", "then y is hi"), "old.yaml")
