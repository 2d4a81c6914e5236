"""Canonical form: key order, rule text from the tree, comments kept, idempotent."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.errors import RuleBaseError
from fuzzynav.fuzzy.model import And, Consequent, Expr, Is, Or, Rule
from fuzzynav.rulebase.fmt import format_text, rule_text
from fuzzynav.rulebase.grammar import parse_rule
from fuzzynav.rulebase.loader import rulebase_from_document
from fuzzynav.yamlsource import parse_document

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "rulebases").glob("*.yaml"))

MESSY = """\
# top comment
rules:
  # first rule
  - if   service is poor or food is rancid   then tip is low   # cheap
  - if (service is average) then tip is medium with 1.0
  - "if service is good or (food is delicious and service is not poor) then tip is high with 0.50"
outputs:
  tip:
    terms:
      low:       {triangle: [0, 5, 10]}
      medium:
        triangle: [10, 15, 20]
      high:      {triangle: [20, 25, 25]}
    default: 15             # when no rule fires
    range: [0, 25]          # [% of the bill]
inputs:
  service: {range: [0, 10], terms: {poor: {triangle: [0, 0, 5]}, average: {triangle: [0, 5, 10]},
            good: {triangle: [5, 10, 10]}}}
  food:
    terms:
      rancid:    {trapezoid: [0, 0, 1, 3]}   # smells
      delicious: {trapezoid: [7, 9, 10, 10]}
    range: [0, 10.0]
# before name
name: tipping
engine:
  mode: float
"""

CANONICAL = """\
# top comment
# before name
name: tipping
engine: {mode: float}
inputs:
  service:
    range: [0, 10]
    terms:
      poor: {triangle: [0, 0, 5]}
      average: {triangle: [0, 5, 10]}
      good: {triangle: [5, 10, 10]}
  food:
    range: [0, 10.0]
    terms:
      rancid: {trapezoid: [0, 0, 1, 3]}      # smells
      delicious: {trapezoid: [7, 9, 10, 10]}
outputs:
  tip:
    range: [0, 25]          # [% of the bill]
    default: 15             # when no rule fires
    terms:
      low: {triangle: [0, 5, 10]}
      medium: {triangle: [10, 15, 20]}
      high: {triangle: [20, 25, 25]}
rules:
  # first rule
  - if service is poor or food is rancid then tip is low       # cheap
  - if service is average then tip is medium
  - if service is good or food is delicious and service is not poor then tip is high with 0.5
"""


def _rulebase(text: str):  # type: ignore[no-untyped-def]
    doc = parse_document(text, "t.yaml")
    assert not isinstance(doc, list)
    return rulebase_from_document(doc)


def test_canonical_form_of_a_messy_file() -> None:
    assert format_text(MESSY, "t.yaml") == CANONICAL


def test_formatting_keeps_meaning_comments_and_is_idempotent() -> None:
    out = format_text(MESSY, "t.yaml")
    assert format_text(out, "t.yaml") == out
    comments = {c.strip() for c in re.findall(r"#[^\n]*", MESSY)}
    assert comments <= {c.strip() for c in re.findall(r"#[^\n]*", out)}
    before, after = _rulebase(MESSY), _rulebase(out)
    assert [r.antecedent for r in before.rules] == [r.antecedent for r in after.rules]
    assert [(r.consequents, r.weight) for r in before.rules] == \
        [(r.consequents, r.weight) for r in after.rules]
    assert before.inputs == after.inputs and before.outputs == after.outputs


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_rulebases_keep_their_meaning(path: Path) -> None:
    text = path.read_text()
    out = format_text(text, str(path))
    assert format_text(out, str(path)) == out
    a, b = _rulebase(text), _rulebase(out)
    assert (a.inputs, a.outputs, a.board, a.mode) == (b.inputs, b.outputs, b.board, b.mode)
    assert [r.antecedent for r in a.rules] == [r.antecedent for r in b.rules]
    assert text.splitlines()[0] == out.splitlines()[0]       # the schema modeline stays


def test_a_broken_file_is_not_formatted() -> None:
    with pytest.raises(RuleBaseError, match=r"t.yaml:4:\d+: rules\[0\]: unknown term 'pooor'"):
        format_text(MESSY.replace("service is poor or", "service is pooor or"), "t.yaml")


_names = st.sampled_from(["a", "b", "front", "x_1"])


def _exprs() -> st.SearchStrategy[Expr]:
    leaf = st.builds(Is, _names, _names, st.booleans())
    return st.recursive(leaf, lambda inner: st.one_of(
        st.builds(lambda ops: And(tuple(ops)), st.lists(inner, min_size=2, max_size=3)),
        st.builds(lambda ops: Or(tuple(ops)), st.lists(inner, min_size=2, max_size=3))),
        max_leaves=8)


def _flat(expr: Expr) -> Expr:
    """The grammar's normal form: nested And in And (Or in Or) flattened."""
    if isinstance(expr, Is):
        return expr
    kind = type(expr)
    ops: list[Expr] = []
    for op in (_flat(o) for o in expr.operands):
        ops.extend(op.operands if isinstance(op, kind) else (op,))
    return kind(tuple(ops))


@settings(deadline=None, max_examples=80)
@given(_exprs(), st.sampled_from([1.0, 0.5, 0.125, 0.3]))
def test_rule_text_parses_back_to_the_same_tree(expr: Expr, weight: float) -> None:
    rule = Rule(expr, (Consequent("out", "t"), Consequent("y", "u")), weight)
    parsed = parse_rule(rule_text(rule))
    assert parsed.antecedent == _flat(expr)
    assert (parsed.consequents, parsed.weight) == (rule.consequents, weight)


def test_rule_text_spelling() -> None:
    rule = parse_rule("if (a is b or c is not d) and e is f then y is z with 0.25")
    assert rule_text(rule) == "if (a is b or c is not d) and e is f then y is z with 0.25"
    upper = {w: w.upper() for w in ("if", "then", "and", "or", "is", "not", "with")}
    assert rule_text(rule, upper) == \
        "IF (a IS b OR c IS NOT d) AND e IS f THEN y IS z WITH 0.25"
