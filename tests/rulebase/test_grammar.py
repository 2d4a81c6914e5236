"""The rule grammar: trees, precedence, flattening, weights, errors with columns."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.fuzzy.model import And, Consequent, Expr, Is, Or
from fuzzynav.rulebase.grammar import (
    KEYWORDS,
    RuleSyntaxError,
    parse_rule,
    parse_rule_located,
    tokenize,
)


def _ant(text: str) -> Expr:
    return parse_rule(f"if {text} then y is t").antecedent


def test_simple_rule() -> None:
    rule = parse_rule("if front is near then speed is slow")
    assert rule.antecedent == Is("front", "near")
    assert rule.consequents == (Consequent("speed", "slow"),)
    assert rule.weight == 1.0
    assert rule.text == "if front is near then speed is slow"


def test_and_binds_tighter_than_or() -> None:
    assert _ant("a is x or b is x and c is x") == Or(
        (Is("a", "x"), And((Is("b", "x"), Is("c", "x")))))
    assert _ant("a is x and b is x or c is x") == Or(
        (And((Is("a", "x"), Is("b", "x"))), Is("c", "x")))


def test_parentheses_override_precedence() -> None:
    assert _ant("(a is x or b is x) and c is x") == And(
        (Or((Is("a", "x"), Is("b", "x"))), Is("c", "x")))
    assert _ant("((a is x))") == Is("a", "x")


def test_chains_flatten_into_one_node() -> None:
    three = And((Is("a", "x"), Is("b", "x"), Is("c", "x")))
    assert _ant("a is x and b is x and c is x") == three
    assert _ant("(a is x and b is x) and c is x") == three
    assert _ant("a is x or (b is x or c is x)") == Or((Is("a", "x"), Is("b", "x"), Is("c", "x")))


def test_not_negates_one_test() -> None:
    assert _ant("a is not x and b is x") == And((Is("a", "x", negated=True), Is("b", "x")))


def test_several_consequents_and_weight() -> None:
    rule = parse_rule("if a is x then s is slow and h is left with 0.25")
    assert rule.consequents == (Consequent("s", "slow"), Consequent("h", "left"))
    assert rule.weight == 0.25
    assert parse_rule("if a is x then s is t with 1").weight == 1.0
    assert parse_rule("if a is x then s is t with .5").weight == 0.5
    assert parse_rule("if a is x then s is t with 5e-1").weight == 0.5


def test_whitespace_is_free() -> None:
    rule = parse_rule("if  (a is x)and b is y   then s is t")
    assert rule.antecedent == And((Is("a", "x"), Is("b", "y")))
    assert rule.text == "if  (a is x)and b is y   then s is t"


def test_located_references_point_at_names() -> None:
    text = "if front is near and left is not far then speed is slow with 0.5"
    located = parse_rule_located(text)
    refs = [(r.variable, text[r.variable_col - 1:r.variable_col - 1 + len(r.variable)],
             r.term, text[r.term_col - 1:r.term_col - 1 + len(r.term)], r.in_consequent)
            for r in located.references]
    assert refs == [("front", "front", "near", "near", False),
                    ("left", "left", "far", "far", False),
                    ("speed", "speed", "slow", "slow", True)]
    assert located.weight_col is not None
    assert text[located.weight_col - 1:] == "0.5"


@pytest.mark.parametrize(("text", "col", "message"), [
    ("front is near then s is t", 1, "expected 'if' at the start of the rule, but got 'front'"),
    ("if front near then s is t", 10, "expected 'is' after 'front', but got 'near'"),
    ("if front is then s is t", 13, "expected a name of a term, but got 'then' "
                                    r"\(a keyword, which cannot be a name\)"),
    ("if front is near", 17, "expected 'and', 'or' or 'then', but got the end of the rule"),
    ("if front is near then", 22, "expected a name of an output, but got the end"),
    ("if (front is near then s is t", 19, r"expected '\)' to close the '\(' at column 4, "
                                          "but got 'then'"),
    ("if front is near) then s is t", 17, r"expected 'and', 'or' or 'then', but got '\)'"),
    ("if front is near then s is not t", 28, "'not' is not allowed in a consequent"),
    ("if front is near then s is t with", 34, r"expected a weight \(a number in \(0, 1\]\), "
                                              "but got the end of the rule"),
    ("if front is near then s is t with x", 35, "expected a weight"),
    ("if front is near then s is t or u is v", 30, "expected 'and', 'with' or the end"),
    ("if front is near then s is t with 0.5 and", 39, "expected 'and', 'with' or the end"),
    ("if front is near & left is far then s is t", 18, "unexpected character '&'"),
    ("if or is near then s is t", 4, r"expected a name or '\(', but got 'or' \(a keyword"),
    ("", 1, "expected 'if' at the start of the rule, but got the end of the rule"),
])
def test_errors_give_the_column(text: str, col: int, message: str) -> None:
    with pytest.raises(RuleSyntaxError, match=message) as info:
        parse_rule(text)
    assert info.value.col == col
    assert str(info.value).startswith(f"column {col}: ")


def test_tokens_carry_columns() -> None:
    tokens = tokenize("if a is b")
    assert [(t.kind, t.text, t.col) for t in tokens] == [
        ("if", "if", 1), ("name", "a", 4), ("is", "is", 6), ("name", "b", 9), ("end", "", 10)]


# ---------------------------------------------------------------- round trip property

_NAMES = st.from_regex(r"[a-z_][a-z0-9_]{0,6}", fullmatch=True).filter(
    lambda s: s not in KEYWORDS)


def _leaf() -> st.SearchStrategy[Expr]:
    return st.builds(Is, _NAMES, _NAMES, st.booleans())


_EXPR: st.SearchStrategy[Expr] = st.recursive(
    _leaf(),
    lambda inner: st.one_of(
        st.lists(inner, min_size=2, max_size=3).map(lambda ops: And(tuple(ops))),
        st.lists(inner, min_size=2, max_size=3).map(lambda ops: Or(tuple(ops)))),
    max_leaves=8)


def _write(expr: Expr) -> str:
    """Fully parenthesised text of a tree (an independent printer)."""
    if isinstance(expr, Is):
        return f"{expr.variable} is {'not ' if expr.negated else ''}{expr.term}"
    word = " and " if isinstance(expr, And) else " or "
    return "(" + word.join(_write(op) for op in expr.operands) + ")"


def _normal(expr: Expr) -> Expr:
    """The same tree with nested nodes of one kind merged, as the parser builds it."""
    if isinstance(expr, Is):
        return expr
    ops: list[Expr] = []
    for op in (_normal(o) for o in expr.operands):
        ops.extend(op.operands if type(op) is type(expr) else (op,))  # type: ignore[union-attr]
    return type(expr)(tuple(ops))


@settings(deadline=None, max_examples=150)
@given(_EXPR)
def test_printed_trees_parse_back(expr: Expr) -> None:
    assert _ant(_write(expr)) == _normal(expr)


@settings(deadline=None, max_examples=200)
@given(st.lists(st.sampled_from(["if", "x", "is", "not", "T_1", "and", "or", "then", "(", ")",
                                 "0.5", "with", " ", "\t", "-", "é"]), max_size=12))
def test_the_fast_tokenizer_agrees_with_the_regex_one(words: list[str]) -> None:
    from fuzzynav.rulebase.grammar import _plain_tokens, _regex_tokens

    text = " ".join(words)
    fast = _plain_tokens(text)
    if fast is not None:
        assert fast == _regex_tokens(text)
