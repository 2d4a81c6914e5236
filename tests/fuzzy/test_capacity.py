"""Board capacity: what does not fit, by how much; chips' output sets combined by max."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzynav.errors import BoardCapacityError
from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.membership import Triangle
from fuzzynav.fuzzy.model import (
    And,
    BoardConfig,
    InputVariable,
    Is,
    Mode,
    Or,
    OutputVariable,
    RuleBase,
)
from tests.fuzzy.bases import rule
from tests.fuzzy.reference import board_reference

TERMS = {"lo": Triangle(0, 0, 1), "hi": Triangle(0, 1, 1)}


def _base(rules: tuple, board: BoardConfig, n_inputs: int = 6) -> RuleBase:  # type: ignore[type-arg]
    inputs = {f"x{i}": InputVariable(f"x{i}", 0.0, 1.0, TERMS) for i in range(n_inputs)}
    outputs = {f"y{o}": OutputVariable(f"y{o}", 0.0, 1.0, TERMS, default=0.0) for o in range(3)}
    return RuleBase("cap", inputs, outputs, rules, board=board)


def _wide(n_inputs: int) -> And:
    return And(tuple(Is(f"x{i}", "hi") for i in range(n_inputs)))


def test_too_many_inputs_in_a_rule() -> None:
    rules = (rule(Is("x0", "lo"), ("y0", "lo")),) * 7 + (rule(_wide(5), ("y0", "hi")),)
    rb = _base(rules, BoardConfig())
    why = ("rule 7 tests 5 inputs, a chip has 4 input ports (1 too many): split the rule, or "
           "configure the chips 51 x 8 x 4 (rules x inputs x outputs, the same memory: "
           "board.rules_per_chip 51, inputs_per_chip 8, outputs_per_chip 4), which takes 1 chip")
    with pytest.raises(BoardCapacityError, match=r"^rule base does not fit the fuzzy board: "
                                                 r"rule 7 tests 5 inputs, a chip has 4 input "
                                                 r"ports \(1 too many\): split the rule, .*"
                                                 r"which takes 1 chip$") as err:
        rb.engine("board")
    assert err.value.violations == (why,)
    assert rb.engine("float").mode is Mode.FLOAT           # float mode has no board limits


def test_same_input_twice_uses_one_slot_and_or_terms_count_separately() -> None:
    same = And((Is("x0", "hi"), Is("x0", "lo", negated=True), Is("x1", "hi"), Is("x2", "hi"),
                Is("x3", "hi")))
    assert _base((rule(same, ("y0", "hi")),), BoardConfig()).engine("board").chips_used == 1
    # (x0 or x4) and x1 and x2 and x3: each OR term tests 4 inputs: fits.
    split = And((Or((Is("x0", "hi"), Is("x4", "hi"))), Is("x1", "hi"), Is("x2", "hi"),
                 Is("x3", "hi")))
    eng = _base((rule(split, ("y0", "hi")),), BoardConfig(chips=2)).engine("board")
    assert eng.chip_layout == ((0,), (0,))       # together they use 5 inputs: two chips
    wide_or = Or((_wide(5), Is("x0", "lo")))
    with pytest.raises(BoardCapacityError, match=r"rule 0 \(or-term 1 of 2\) tests 5 inputs"):
        _base((rule(wide_or, ("y0", "hi")),), BoardConfig()).engine("board")


def test_more_consequents_than_output_ports_take_another_chip() -> None:
    r = rule(Is("x0", "hi"), ("y0", "hi"), ("y1", "hi"), ("y2", "lo"))
    with pytest.raises(BoardCapacityError, match=r"2 rule slots on chips of 102 rules, 4 input "
                                                 r"and 2 output ports take 2 chips, the board "
                                                 r"has 1: set board.chips to 2"):
        _base((r,), BoardConfig()).engine("board")
    assert _base((r,), BoardConfig(chips=2)).engine("board").chip_layout == ((0,), (0,))


def test_too_many_rules_after_expanding_or() -> None:
    either = rule(Or((Is("x0", "hi"), Is("x1", "hi"))), ("y0", "hi"))
    rules = (either,) * 65          # 130 chip rules
    with pytest.raises(BoardCapacityError, match=r"130 rule slots after expanding OR on chips "
                                                 r"of 102 rules, .* take 2 chips, the board "
                                                 r"has 1: set board.chips to 2"):
        _base(rules, BoardConfig()).engine("board")
    plain = (rule(Is("x0", "hi"), ("y0", "hi")),) * 13
    with pytest.raises(BoardCapacityError, match=r"^rule base does not fit the fuzzy board: 13 "
                                                 r"rule slots on chips of 4 rules, 4 input and "
                                                 r"2 output ports take 4 chips, the board has "
                                                 r"3: set board.chips to 4$"):
        _base(plain, BoardConfig(rules_per_chip=4, chips=3)).engine("board")


def test_every_violation_is_reported_at_once() -> None:
    rules = (rule(_wide(6), ("y0", "hi"), ("y1", "hi"), ("y2", "hi")),) * 3
    rules += (rule(Is("x0", "hi"), ("y0", "hi")),) * 3
    with pytest.raises(BoardCapacityError) as err:
        _base(rules, BoardConfig(rules_per_chip=2)).engine("board")
    assert len(err.value.violations) == 4                # 3 unplaceable rules, and the count
    assert err.value.violations[-1] == ("3 rule slots on chips of 2 rules, 4 input and 2 output "
                                        "ports take 2 chips, the board has 1: set board.chips "
                                        "to 2")


def test_chips_combine_by_max() -> None:
    rng = np.random.default_rng(11)
    rules = tuple(rule(And(tuple(Is(f"x{i}", str(rng.choice(["lo", "hi"])))
                                 for i in rng.choice(4, size=2, replace=False))),
                       (f"y{rng.integers(3)}", str(rng.choice(["lo", "hi"]))))
                  for _ in range(14))
    board = BoardConfig(rules_per_chip=5, chips=6, grade_bits=3, elements=17)
    rb = _base(rules, board, n_inputs=4)
    eng = Engine(rb, Mode.BOARD)
    assert eng.chips_used == len(eng.chip_layout) >= 3       # 14 rules, 5 a chip
    assert sorted(r for chip in eng.chip_layout for r in chip) == list(range(14))
    top, e = 7, 17
    grades = {t: np.floor(mf(np.linspace(0, 1, e)) * top + 0.5) for t, mf in TERMS.items()}
    for x in rng.uniform(-0.2, 1.2, (40, 4)):
        row = {f"x{i}": float(v) for i, v in enumerate(x)}
        firing = np.round(np.array(board_reference(rb, row).firing) * top)
        res = eng.infer(row)
        for o in range(3):
            # Each chip outputs the fuzzy set of its own rules; the cascade takes the max.
            chip_sets = [np.max([np.minimum(firing[r], grades[rules[r].consequents[0].term])
                                 if rules[r].consequents[0].variable == f"y{o}" else np.zeros(e)
                                 for r in chip], axis=0) for chip in eng.chip_layout]
            agg = np.max(chip_sets, axis=0)
            if agg.sum() == 0:
                assert f"y{o}" in res.no_rule_fired
            else:
                k = np.arange(e)
                expect = 0.0 + (1.0 / (e - 1)) * (float((k * agg).sum()) / float(agg.sum()))
                assert res.outputs[f"y{o}"] == expect
