"""analyze(): answers known by construction, and cross-checks against the engine itself."""

from __future__ import annotations

import dataclasses
import json
from typing import Any

import numpy as np
import pytest

from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.model import Mode, RuleBase
from fuzzynav.rulebase.analysis import analyze, default_grid
from fuzzynav.rulebase.analysis_grid import FloatGrid, grid_values
from fuzzynav.rulebase.loader import rulebase_from_dict
from tests.fuzzy.bases import obstacle, random_rulebase


def _gap(**changes: Any) -> RuleBase:
    """x in [0, 10]: 'low' is 0 from 4 on, 'high' is 0 up to 6: no rule fires on [4, 6]."""
    data: dict[str, Any] = {
        "name": "gap", "engine": {"mode": "float"},
        "inputs": {
            "x": {"range": [0, 10], "terms": {"low": {"triangle": [0, 0, 4]},
                                              "high": {"trapezoid": [6, 10, 10, 10]},
                                              "mid": {"triangle": [3, 5, 7]}}},
            "y": {"range": [0, 1], "terms": {"any": {"trapezoid": [0, 0, 1, 1]}}}},
        "outputs": {
            "a": {"range": [0, 1], "default": 0.5, "terms": {"lo": {"triangle": [0, 0, 1]},
                                                             "hi": {"triangle": [0, 1, 1]},
                                                             "never": {"triangle": [0, .5, 1]}}},
            "b": {"range": [0, 1], "default": 0, "terms": {"on": {"triangle": [0, 1, 1]}}}},
        "rules": ["if x is low then a is lo", "if x is high then a is hi and b is on"],
    }
    data.update(changes)
    return rulebase_from_dict(data, file="gap")


def test_uncovered_fraction_of_a_known_gap() -> None:
    # Grid x = 0, 1, ..., 10: rules miss x = 4, 5, 6 (3 of 11 columns), whatever y is.
    result = analyze(_gap(), grid=11, pairs=[("x", "y")])
    assert result.points == 121
    assert result.uncovered_fraction == pytest.approx(3 / 11, abs=1e-15)
    assert result.uncovered_by_output == pytest.approx({"a": 3 / 11, "b": 7 / 11}, abs=1e-15)
    assert {p["x"] for p in result.uncovered_examples} <= {4.0, 5.0, 6.0}
    cmap = result.coverage_maps[0]
    assert cmap.uncovered.shape == (11, 11)
    expected = np.where(np.isin(np.arange(11.0), [4.0, 5.0, 6.0]), 1.0, 0.0)
    np.testing.assert_array_equal(cmap.uncovered, np.tile(expected, (11, 1)))


def test_unused_terms_and_inputs() -> None:
    result = analyze(_gap(), grid=3)
    assert result.unused.input_terms == (("x", "mid"), ("y", "any"))
    assert result.unused.inputs == ("y",)
    assert result.unused.output_terms == (("a", "never"),)
    data = result.to_dict()
    assert {"role": "output", "variable": "a", "term": "never"} in data["unused_terms"]


def test_conflicts_redundancy_by_construction() -> None:
    rules = ["if x is low and y is any then a is lo",
             "if x is high then a is hi",
             "if y is any and x is low then a is hi",            # conflicts with 0
             "if x is high then a is hi with 0.5",                # dominated by 1
             "if x is high and y is any then a is hi and b is on",  # b not dominated
             "if x is high and y is any then a is hi",           # subsumed by 1
             "if x is high then a is hi"]                        # duplicate of 1
    result = analyze(_gap(rules=rules), grid=5)
    assert result.to_dict()["conflicts"] == [[0, 2]]
    assert [(r.rule, r.by, r.reason) for r in result.redundant] == [
        (3, (1,), "duplicate"), (5, (1,), "subsumed"), (6, (1,), "duplicate")]


def test_redundant_rules_really_change_nothing() -> None:
    rng = np.random.default_rng(7)
    rb = obstacle()
    extra = (*rb.rules, dataclasses.replace(rb.rules[1], weight=0.5),
             dataclasses.replace(rb.rules[0], weight=0.3))
    bigger = dataclasses.replace(rb, rules=extra)
    result = analyze(bigger, grid=3)
    redundant = {r.rule for r in result.redundant}
    assert {len(rb.rules), len(rb.rules) + 1} <= redundant
    kept = tuple(r for k, r in enumerate(extra) if k not in redundant)
    rows = {n: rng.uniform(v.lo, v.hi, 5000) for n, v in rb.inputs.items()}
    for mode in ("float", "board"):
        full = bigger.engine(mode).infer_batch(rows)
        pruned = dataclasses.replace(bigger, rules=kept).engine(mode).infer_batch(rows)
        for out in rb.outputs:
            np.testing.assert_array_equal(full.outputs[out], pruned.outputs[out])


def test_rules_that_can_never_fire() -> None:
    terms = {"low": {"triangle": [0, 0, 4]}, "high": {"trapezoid": [6, 10, 10, 10]},
             "crisp": {"trapezoid": [0, 0, 5, 5]},
             "sliver": {"triangle": [5.0, 5.01, 5.02]}}        # between two board elements
    inputs = {"x": {"range": [0, 10], "terms": terms},
              "y": {"range": [0, 1], "terms": {"any": {"trapezoid": [0, 0, 1, 1]}}}}
    rules = ["if x is low and x is high then a is lo",        # disjoint supports
             "if x is crisp and x is not crisp then a is lo",  # a crisp set and its complement
             "if x is low and x is not low then a is lo",      # fuzzy: fires (0.5 at x = 2)
             "if x is sliver then a is hi",                    # only between board elements
             "if x is low then a is hi and b is on"]
    result = analyze(_gap(inputs=inputs, rules=rules), grid=5)
    dead = {d.rule: d for d in result.dead_rules}
    assert set(dead) == {0, 1, 3}
    assert dead[0].modes == ("float", "board")
    assert dead[0].reason == "x is low and x is high is 0 everywhere"
    assert dead[1].modes == ("float", "board")
    assert dead[3].modes == ("board",)
    assert dead[3].reason == "x is sliver is 0 everywhere after board quantization"


def test_quantization_equals_an_independent_grid_computation() -> None:
    rb = obstacle()
    n = 9
    result = analyze(rb, grid=n)
    axes = np.meshgrid(*grid_values(rb, n), indexing="ij")
    rows = {name: a.ravel() for name, a in zip(rb.inputs, axes, strict=True)}
    board = rb.engine("board").infer_batch(rows)
    floats = rb.engine("float").infer_batch(rows)
    assert result.quantization is not None
    for out in rb.outputs:
        err = np.abs(board.outputs[out] - floats.outputs[out])
        q = result.quantization[out]
        assert q.max_error == err.max()
        assert q.mean_error == pytest.approx(err.mean(), rel=1e-12)
        k = int(np.argmax(err))
        assert q.where == {name: rows[name][k] for name in rb.inputs}
        assert (q.board_value, q.float_value) == (board.outputs[out][k], floats.outputs[out][k])
    none = board.strongest_rule < 0
    assert result.uncovered_fraction == none.mean()


def test_float_grid_is_the_engine() -> None:
    rng = np.random.default_rng(3)
    rb = random_rulebase(rng, n_inputs=3, n_rules=10)
    values = grid_values(rb, 6)
    index = np.array(np.unravel_index(np.arange(6 ** 3), (6,) * 3))
    grid = FloatGrid(rb, values)
    assert (grid.inner_size, grid.outer_size) == (36, 6)
    got, empty, _ = grid.infer(0, 6, index)
    want = rb.engine("float").infer_batch({n: values[i][index[i]]
                                           for i, n in enumerate(rb.inputs)})
    for o, out in enumerate(rb.outputs):
        np.testing.assert_array_equal(got[o], want.outputs[out])
        np.testing.assert_array_equal(empty[o], want.no_rule_fired[out])
    part, _, _ = grid.infer(2, 4, index[:, 72:144])          # a block in the middle
    np.testing.assert_array_equal(part[0], want.outputs["y0"][72:144])
    small = FloatGrid(rb, values, chunk_rows=5)              # no inner table: all outer
    assert (small.inner_size, small.outer_size) == (1, 216)
    np.testing.assert_array_equal(small.infer(0, 216, index)[0][1], want.outputs["y1"])


def test_chunking_does_not_change_the_analysis() -> None:
    rb = obstacle()
    whole, chunked = analyze(rb, grid=5), analyze(rb, grid=5, chunk_rows=7)
    assert whole.uncovered_fraction == chunked.uncovered_fraction
    assert whole.quantization is not None and chunked.quantization is not None
    for out, q in whole.quantization.items():
        assert q.max_error == chunked.quantization[out].max_error
        assert q.mean_error == pytest.approx(chunked.quantization[out].mean_error, rel=1e-12)


def test_board_fit_and_what_does_not_fit() -> None:
    board = {"rules_per_chip": 2, "chips": 2, "inputs_per_chip": 4, "outputs_per_chip": 2,
             "elements": 64, "grade_bits": 4}
    rules = ["if x is low then a is lo", "if x is high then a is hi",
             "if x is mid or y is any then a is lo", "if x is mid then b is on"]
    result = analyze(_gap(board=board, rules=rules, engine={"mode": "board"}), grid=4)
    fit = result.board
    assert (fit.chip_rules, fit.chips_needed, fit.per_chip) == (5, 3, (2, 2, 1))
    assert not fit.fits
    assert fit.problems == ("5 rule slots after expanding OR on chips of 2 rules, 4 input and 2 "
                            "output ports take 3 chips, the board has 2: set board.chips to 3",)
    assert len(fit.overflow_rules) == 1
    data = result.to_dict()["placement"]
    assert [len(c["rules"]) for c in data] == [2, 2, 1]
    assert sorted(s["rule"] for c in data for s in c["rules"]) == [0, 1, 2, 2, 3]
    assert all(set(c["inputs"]) <= {"x", "y"} for c in data)
    assert result.quantization is None
    assert result.mode is Mode.FLOAT
    assert "coverage is computed in float mode" in result.notes


def test_json_has_the_promised_keys() -> None:
    data = json.loads(json.dumps(analyze(obstacle(), grid=4).to_dict(), allow_nan=False))
    assert {"uncovered_fraction", "conflicts", "unused_terms", "board", "quantization"} <= set(data)
    assert data["board"]["chips_needed"] == 1
    assert set(data["quantization"]["speed"]) >= {"max_error", "mean_error", "where"}


def test_default_grid_and_bad_grids() -> None:
    assert default_grid(5) == 20
    assert default_grid(2) == 101
    assert default_grid(8) == 6            # 6^8 = 1.7 million, 7^8 = 5.8 million
    with pytest.raises(ParameterError, match="at least 2 points per input, but got 1"):
        analyze(_gap(), grid=1)
    with pytest.raises(ParameterError, match=r"is 100,000,000 points, more than 50,000,000"):
        analyze(random_rulebase(np.random.default_rng(0), n_inputs=4), grid=100)
    with pytest.raises(ParameterError, match="unknown input 'xx'; did you mean 'x'"):
        analyze(_gap(), grid=3, pairs=[("xx", "y")])


@pytest.mark.parametrize("seed", range(3))
def test_random_rule_bases_match_the_engine_on_the_grid(seed: int) -> None:
    rb = random_rulebase(np.random.default_rng(seed), n_inputs=3, n_rules=8)
    n = 7
    result = analyze(rb, grid=n, mode="board", chunk_rows=50)
    axes = np.meshgrid(*grid_values(rb, n), indexing="ij")
    rows = {name: a.ravel() for name, a in zip(rb.inputs, axes, strict=True)}
    board = rb.engine("board").infer_batch(rows)
    floats = rb.engine("float").infer_batch(rows)
    assert result.uncovered_fraction == (board.strongest_rule < 0).mean()
    assert result.quantization is not None
    for out in rb.outputs:
        assert result.uncovered_by_output[out] == board.no_rule_fired[out].mean()
        err = np.abs(board.outputs[out] - floats.outputs[out])
        assert result.quantization[out].max_error == err.max()
        flags = (board.no_rule_fired[out] != floats.no_rule_fired[out]).sum()
        assert result.quantization[out].default_disagreements == flags
