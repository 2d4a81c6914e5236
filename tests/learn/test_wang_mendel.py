"""Wang-Mendel on a table small enough to compute by hand, through the public function."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzynav import learn_rulebase, load_rulebase
from fuzzynav.learn.wangmendel import wang_mendel

TEMPLATE = """\
name: tiny
engine: {mode: float}
inputs:
  a:
    range: [0, 1]
    terms: {lo: {trapezoid: [0, 0, 0, 1]}, hi: {trapezoid: [0, 1, 1, 1]}}
  b:
    range: [0, 1]
    terms: {lo: {trapezoid: [0, 0, 0, 1]}, hi: {trapezoid: [0, 1, 1, 1]}}
outputs:
  y:
    range: [0, 1]
    default: 0.5
    terms: {small: {triangle: [0, 0, 1]}, big: {triangle: [0, 1, 1]}}
rules: []
"""
# a, b, y; by hand (lo = 1 - x, hi = x; small = 1 - y, big = y):
#   row 1: a lo .8, b lo .9, y small .9: degree .648 -> cell (lo, lo) votes small
#   row 2: a lo .7, b lo .6, y big .8:   degree .336 -> cell (lo, lo) votes big (conflict)
#   row 3: a hi .9, b lo .8, y big .7:   degree .504 -> cell (hi, lo) big
#   row 4: a hi .6, b hi .7, y small .6: degree .252 -> cell (hi, hi) small
#   row 5: a hi .8, b hi .9, y small .7: degree .504 -> cell (hi, hi) small
#   cell (lo, lo): small .648 against big .336: small, weight .648 / .984 = 0.6585 -> 0.66
#   cell (lo, hi): no example, no rule
EXAMPLES = "a,b,y\n0.2,0.1,0.1\n0.3,0.4,0.8\n0.9,0.2,0.7\n0.6,0.7,0.4\n0.8,0.9,0.3\n"
GOLDEN_RULES = [
    "if a is lo and b is lo then y is small with 0.66",
    "if a is hi and b is lo then y is big",
    "if a is hi and b is hi then y is small",
]


@pytest.fixture
def files(tmp_path: Path) -> tuple[Path, Path]:
    (tmp_path / "tpl.yaml").write_text(TEMPLATE, encoding="utf-8")
    (tmp_path / "ex.csv").write_text(EXAMPLES, encoding="utf-8")
    return tmp_path / "ex.csv", tmp_path / "tpl.yaml"


def test_golden_rules_from_the_hand_computed_table(files: tuple[Path, Path],
                                                   tmp_path: Path) -> None:
    result = learn_rulebase(*files, method="wang-mendel")
    out = tmp_path / "rb.yaml"
    result.write(out)
    rules = [line.strip()[2:] for line in out.read_text(encoding="utf-8").splitlines()
             if line.strip().startswith("- if")]
    assert rules == GOLDEN_RULES
    assert result.generated is not None
    assert result.generated.supported_cells == 3
    assert result.generated.conflicts == (
        "if a is lo and b is lo: y small 0.648, big 0.336 -> small",)
    assert len(load_rulebase(out).rules) == 3        # an ordinary rule base


def test_kernel_supports_and_counts() -> None:
    a = np.array([0.2, 0.3, 0.9, 0.6, 0.8])
    b = np.array([0.1, 0.4, 0.2, 0.7, 0.9])
    y = np.array([0.1, 0.8, 0.7, 0.4, 0.3])
    grades = [np.column_stack([1 - v, v]) for v in (a, b)]
    rules, conflicts = wang_mendel(grades, [np.column_stack([1 - y, y])])
    assert [(r.antecedent, r.consequent, r.examples) for r in rules] == [
        ((0, 0), (0,), 2), ((1, 0), (1,), 1), ((1, 1), (0,), 2)]
    assert [r.support for r in rules] == pytest.approx([0.984, 0.504, 0.756])
    assert rules[0].weight == pytest.approx(0.648 / 0.984)
    assert [c.antecedent for c in conflicts] == [(0, 0)]
    assert conflicts[0].votes[0] == pytest.approx((0.648, 0.336))


def test_rules_do_not_depend_on_row_order() -> None:
    rng = np.random.default_rng(5)
    x = rng.uniform(0, 1, (200, 2))
    y = (x[:, 0] > x[:, 1]).astype(float)
    grades = [np.column_stack([1 - x[:, k], x[:, k]]) for k in range(2)]
    out = [np.column_stack([1 - y, y])]
    order = rng.permutation(200)
    first, _ = wang_mendel(grades, out)
    again, _ = wang_mendel([g[order] for g in grades], [out[0][order]])
    assert [(r.antecedent, r.consequent) for r in first] == \
        [(r.antecedent, r.consequent) for r in again]
    assert [r.support for r in first] == pytest.approx([r.support for r in again])


def test_least_supported_rules_make_way_on_a_small_board(tmp_path: Path) -> None:
    tpl = tmp_path / "tpl.yaml"
    tpl.write_text(TEMPLATE.replace("engine: {mode: float}", "engine: {mode: board}\n"
                                    "board: {rules_per_chip: 2, chips: 1}"), encoding="utf-8")
    (tmp_path / "ex.csv").write_text(EXAMPLES, encoding="utf-8")
    result = learn_rulebase(tmp_path / "ex.csv", tpl, method="wang-mendel")
    assert result.generated is not None
    # supports about .98, .50 and .76 (board grades): the (hi, lo) rule goes
    assert result.generated.dropped == ("if a is hi and b is lo then y is big",)
    rules = [line.strip()[2:] for line in result.text.splitlines()
             if line.strip().startswith("- if")]
    assert [r.split(" with ")[0] for r in rules] == [
        "if a is lo and b is lo then y is small", "if a is hi and b is hi then y is small"]
    assert "Dropped to fit the board (least supported): 1." in result.text
