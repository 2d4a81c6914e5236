"""Rules placed onto chips by ports; chips' output sets combined by max equal flat evaluation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzynav.errors import BoardCapacityError
from fuzzynav.fuzzy.compile import CompiledRuleBase, compile_rulebase
from fuzzynav.fuzzy.membership import Triangle
from fuzzynav.fuzzy.model import (
    And,
    BoardConfig,
    Consequent,
    InputVariable,
    Is,
    Or,
    OutputVariable,
    Rule,
    RuleBase,
)
from fuzzynav.fuzzy.placement import Placement, place_rules
from fuzzynav.rulebase.loader import load_rulebase

ROOT = Path(__file__).resolve().parents[2]
TERMS = {"lo": Triangle(0, 0, 1), "mid": Triangle(0, 0.5, 1), "hi": Triangle(0, 1, 1)}
N_IN, N_OUT = 8, 4


def _random_base(seed: int, n_rules: int, board: BoardConfig) -> RuleBase:
    rng = np.random.default_rng(seed)
    inputs = {f"x{i}": InputVariable(f"x{i}", 0.0, 1.0, TERMS) for i in range(N_IN)}
    outputs = {f"y{o}": OutputVariable(f"y{o}", 0.0, 1.0, TERMS, default=0.25)
               for o in range(N_OUT)}
    pool = rng.choice(N_IN, size=5, replace=False)     # clustered inputs: packing matters
    rules = []
    for _ in range(n_rules):
        tested = rng.choice(pool if rng.random() < 0.7 else N_IN,
                            size=int(rng.integers(1, 4)), replace=False)
        lits: list[Is | And | Or] = [Is(f"x{i}", str(rng.choice(list(TERMS))),
                                        negated=bool(rng.random() < 0.2)) for i in tested]
        if rng.random() < 0.2:   # an OR: two chip rules, which may sit on different chips
            lits[0] = Or((lits[0], Is(f"x{rng.integers(N_IN)}", "mid")))
        outs = rng.choice(N_OUT, size=int(rng.integers(1, 4)), replace=False)
        rules.append(Rule(And(tuple(lits)) if len(lits) > 1 else lits[0],
                          tuple(Consequent(f"y{o}", str(rng.choice(list(TERMS)))) for o in outs),
                          weight=float(rng.choice([1.0, 1.0, 0.6]))))
    return RuleBase("random", inputs, outputs, tuple(rules), board=board)


def _assert_valid(p: Placement, compiled: CompiledRuleBase, board: BoardConfig) -> None:
    placed: dict[tuple[int, int], int] = {}
    for chip in p.chips:
        assert len(chip.rules) <= board.rules_per_chip
        assert len(chip.inputs) <= board.inputs_per_chip
        assert len(chip.outputs) <= board.outputs_per_chip
        for slot in chip.rules:
            ins = {compiled.literal_input[lit] for lit in compiled.chip_rules[slot.chip_rule]}
            assert ins <= set(chip.inputs) and set(slot.outputs) <= set(chip.outputs)
            for o in slot.outputs:
                placed[slot.chip_rule, o] = placed.get((slot.chip_rule, o), 0) + 1
    # every (chip rule, output it sets) sits on exactly one chip
    wanted = {(c, o) for c, r in enumerate(compiled.chip_rule_owner)
              for o, _ in compiled.rule_consequents[r]}
    assert set(placed) == wanted and set(placed.values()) == {1}


def _chip_rulebase(rb: RuleBase, compiled: CompiledRuleBase, chip_index: int, p: Placement
                   ) -> RuleBase:
    """What one chip holds: its input and output ports only, its rule slots as plain rules."""
    chip = p.chips[chip_index]
    names_in = [compiled.input_names[i] for i in chip.inputs]
    names_out = [compiled.output_names[o] for o in chip.outputs]
    rules = []
    for slot in chip.rules:
        lits = tuple(Is(compiled.input_names[compiled.literal_input[lit]],
                        compiled.input_terms[compiled.literal_input[lit]][
                            compiled.literal_term[lit]],
                        compiled.literal_negated[lit])
                     for lit in compiled.chip_rules[slot.chip_rule])
        cons = tuple(Consequent(compiled.output_names[o], compiled.output_terms[o][t])
                     for o, t in compiled.rule_consequents[slot.rule] if o in slot.outputs)
        rules.append(Rule(And(lits) if len(lits) > 1 else lits[0], cons,
                          compiled.rule_weights[slot.rule]))
    board = BoardConfig(elements=rb.board.elements, grade_bits=rb.board.grade_bits,
                        rules_per_chip=10_000, inputs_per_chip=N_IN, outputs_per_chip=N_OUT)
    return RuleBase(f"chip{chip_index}", {n: rb.inputs[n] for n in names_in},
                    {n: rb.outputs[n] for n in names_out}, tuple(rules), board=board)


def _host(rb: RuleBase, chips: list[RuleBase], row: dict[str, float]
          ) -> dict[str, float | None]:
    """Each chip's output sets, combined by max on the host, then the host's centroid."""
    top, n = rb.board.max_grade, rb.board.elements
    aggregate = {o: np.zeros(n) for o in rb.outputs}
    for chip in chips:
        res = chip.engine("board").infer({k: row[k] for k in chip.inputs})
        for o, acts in res.activation.items():
            out = rb.outputs[o]
            for term, a in acts.items():
                grades = np.floor(out.terms[term](np.linspace(out.lo, out.hi, n)) * top + 0.5)
                aggregate[o] = np.maximum(aggregate[o], np.minimum(round(a * top), grades))
    k = np.arange(n)
    return {o: None if agg.sum() == 0 else
            out.lo + (out.hi - out.lo) / (n - 1) * float((k * agg).sum()) / float(agg.sum())
            for (o, agg), out in zip(aggregate.items(), rb.outputs.values(), strict=True)}


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_placed_chips_combined_by_max_equal_flat_evaluation(seed: int) -> None:
    board = BoardConfig(rules_per_chip=6, inputs_per_chip=4, outputs_per_chip=2, chips=40,
                        elements=33, grade_bits=4)
    rb = _random_base(seed, 30, board)
    flat = rb.engine("board")
    compiled = compile_rulebase(rb)
    p = flat.placement
    _assert_valid(p, compiled, board)
    assert p.lower_bound <= p.chips_needed == flat.chips_used
    assert p.chips_needed >= 4                  # really spread over chips
    chips = [_chip_rulebase(rb, compiled, c, p) for c in range(len(p.chips))]
    rng = np.random.default_rng(seed)
    for x in rng.uniform(-0.1, 1.1, (25, N_IN)):
        row = {f"x{i}": float(v) for i, v in enumerate(x)}
        res = flat.infer(row)
        for o, value in _host(rb, chips, row).items():
            if value is None:
                assert o in res.no_rule_fired
            else:
                assert res.outputs[o] == pytest.approx(value, abs=1e-12)


def test_placement_is_deterministic_and_keeps_file_order_on_a_chip() -> None:
    board = BoardConfig(rules_per_chip=6, inputs_per_chip=4, outputs_per_chip=2, chips=40)
    rb = _random_base(5, 30, board)
    a, b = place_rules(compile_rulebase(rb), board), place_rules(compile_rulebase(rb), board)
    assert a == b
    for chip in a.chips:
        assert [s.chip_rule for s in chip.rules] == sorted(s.chip_rule for s in chip.rules)


def test_a_rule_with_more_outputs_than_ports_is_split_between_chips() -> None:
    rb = _random_base(0, 0, BoardConfig())
    rule = Rule(Is("x0", "hi"), tuple(Consequent(f"y{o}", "lo") for o in range(3)))
    rb = RuleBase("split", rb.inputs, rb.outputs, (rule,), board=BoardConfig(chips=2))
    p = rb.engine("board").placement
    assert [(c.inputs, c.outputs, [s.outputs for s in c.rules]) for c in p.chips] == [
        ((0,), (0, 1), [(0, 1)]), ((0,), (2,), [(2,)])]
    with pytest.raises(BoardCapacityError, match=r"take 2 chips.*the board has 1: set "
                                                 r"board.chips to 2"):
        RuleBase("split", rb.inputs, rb.outputs, (rule,)).engine("board")


def test_what_cannot_be_placed_and_how_many_chips_it_takes() -> None:
    rb = _random_base(0, 0, BoardConfig())
    wide = Rule(And(tuple(Is(f"x{i}", "hi") for i in range(5))), (Consequent("y0", "lo"),))
    spread = tuple(Rule(And((Is(f"x{2 * k}", "lo"), Is(f"x{2 * k + 1}", "lo"))),
                        (Consequent(f"y{k}", "hi"),)) for k in range(4))
    with pytest.raises(BoardCapacityError) as err:
        RuleBase("w", rb.inputs, rb.outputs, (wide, *spread)).engine("board")
    assert err.value.violations == (
        "rule 0 tests 5 inputs, a chip has 4 input ports (1 too many): split the rule, or "
        "configure the chips 51 x 8 x 4 (rules x inputs x outputs, the same memory: "
        "board.rules_per_chip 51, inputs_per_chip 8, outputs_per_chip 4), which takes 1 chip",
        "4 rule slots on chips of 102 rules, 4 input and 2 output ports take 2 chips, the "
        "board has 1: set board.chips to 2")
    eng = RuleBase("w", rb.inputs, rb.outputs, spread, board=BoardConfig(chips=2)).engine("board")
    assert eng.chip_layout == ((0, 1), (2, 3))
    assert [c.inputs for c in eng.placement.chips] == [(0, 1, 2, 3), (4, 5, 6, 7)]


def test_the_shipped_navigator_is_placed_onto_the_chips_it_declares() -> None:
    rb = load_rulebase(ROOT / "rulebases" / "navigator.yaml")
    eng = rb.engine("board")
    compiled = compile_rulebase(rb)
    _assert_valid(eng.placement, compiled, rb.board)
    assert (rb.board.inputs_per_chip, rb.board.outputs_per_chip) == (4, 2)
    assert eng.chips_used == rb.board.chips == eng.placement.chips_needed
    assert eng.placement.lower_bound <= rb.board.chips
