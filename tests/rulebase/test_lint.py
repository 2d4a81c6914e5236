"""check's warnings and board fit, on rule bases built in Python (no positions)."""

from __future__ import annotations

from typing import Any

from fuzzynav.rulebase.lint import board_problems, rulebase_warnings
from fuzzynav.rulebase.loader import rulebase_from_dict


def _base(**changes: Any) -> dict[str, Any]:
    tri = {"triangle": [0, 0, 1]}
    data: dict[str, Any] = {
        "engine": {"mode": "float"},
        "inputs": {"x": {"range": [0, 1], "terms": {"lo": tri, "hi": {"triangle": [0, 1, 1]}}},
                   "z": {"range": [0, 1], "terms": {"lo": tri}}},
        "outputs": {"y": {"range": [0, 1], "default": 0, "terms": {"lo": tri}},
                    "w": {"range": [0, 1], "default": 0, "terms": {"lo": tri}}},
        "rules": ["if x is lo then y is lo"],
    }
    data.update(changes)
    return data


def test_unused_names_are_warned_about() -> None:
    rb = rulebase_from_dict(_base(), file="mem")
    assert [str(p) for p in rulebase_warnings(rb)] == [
        "mem: inputs.x.terms.hi: warning: term 'hi' of input 'x' is used by no rule",
        "mem: inputs.z: warning: input 'z' is tested by no rule",
        "mem: outputs.w: warning: output 'w' is set by no rule: it always takes its default",
    ]


def test_a_tidy_rulebase_has_no_warnings() -> None:
    rb = rulebase_from_dict(_base(rules=["if x is lo or z is lo then y is lo and w is lo",
                                         "if x is not hi then y is lo"]))
    assert rulebase_warnings(rb) == []
    assert board_problems(rb) == []


def _angle(relative_to: str | None, terms: dict[str, Any]) -> list[str]:
    out: dict[str, Any] = {"range": [-180, 180], "default": 0, "terms": terms}
    if relative_to:
        out["relative_to"] = relative_to
    x = {"range": [0, 1], "terms": {"lo": {"triangle": [0, 0, 1]}}}
    rb = rulebase_from_dict(_base(outputs={"a": out}, inputs={"x": x},
                                  rules=[f"if x is lo then a is {t}" for t in terms]))
    return [p.message for p in rulebase_warnings(rb)]


def test_wraparound_needs_terms_at_both_ends_and_no_relative_to() -> None:
    ends = {"ccw": {"trapezoid": [120, 170, 180, 180]}, "cw": {"triangle": [-180, -180, -120]}}
    assert len(_angle(None, ends)) == 1
    assert _angle(None, ends)[0].startswith("warning: output 'a' spans a full turn")
    assert _angle("x", ends) == []
    assert _angle(None, {"ccw": {"trapezoid": [120, 170, 180, 180]},
                         "mid": {"triangle": [-90, 0, 90]}}) == []


def test_board_misfit_in_float_mode_is_a_warning_at_the_rule() -> None:
    rb = rulebase_from_dict(_base(rules=["if x is lo and z is lo then y is lo"],
                                  board={"inputs_per_chip": 1}))
    problems = board_problems(rb)
    assert [p.key_path for p in problems] == ["rules[0]"]
    assert problems[0].message == (
        "warning: does not fit the fuzzy board: rule 0 tests 2 inputs, a chip has 1 input "
        "ports (1 too many): split the rule, or configure the chips 51 x 2 x 4 (rules x inputs "
        "x outputs, the same memory: board.rules_per_chip 51, inputs_per_chip 2, "
        "outputs_per_chip 4), which takes 1 chip (float mode only)")
    board = rulebase_from_dict(_base(rules=["if x is lo and z is lo then y is lo"],
                                     board={"inputs_per_chip": 1}, engine={"mode": "board"}))
    assert board_problems(board)[0].message.startswith("does not fit the fuzzy board: rule 0")


def test_a_rule_base_that_takes_more_chips_says_how_many_at_board_chips() -> None:
    rb = rulebase_from_dict(_base(rules=["if x is lo then y is lo and w is lo"],
                                  board={"outputs_per_chip": 1}, engine={"mode": "board"}))
    (problem,) = board_problems(rb)
    assert problem.key_path == "board.chips"
    assert problem.message == ("does not fit the fuzzy board: 2 rule slots on chips of 102 "
                               "rules, 4 input and 1 output ports take 2 chips, the board has "
                               "1: set board.chips to 2")
