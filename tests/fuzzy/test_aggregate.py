"""`output_set` rebuilds the set each engine integrates: its centroid is the engine's output."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from fuzzynav import shipped_rulebase
from fuzzynav.fuzzy.aggregate import output_set
from fuzzynav.fuzzy.model import Mode, RuleBase
from fuzzynav.rulebase import load_rulebase, rulebase_from_dict


def _tipping(**engine: Any) -> RuleBase:
    return rulebase_from_dict({
        "name": "tip", "engine": {"mode": "float", "resolution": 101, **engine},
        "inputs": {
            "service": {"range": [0, 10], "terms": {"poor": {"triangle": [0, 0, 5]},
                                                     "good": {"triangle": [5, 10, 10]}}},
            "food": {"range": [0, 10], "terms": {"rancid": {"trapezoid": [0, 0, 1, 3]}}}},
        "outputs": {"tip": {"range": [0, 25], "default": 15, "terms": {
            "low": {"triangle": [0, 5, 10]}, "medium": {"gaussian": [15, 3]},
            "high": {"triangle": [20, 25, 25]}}}},
        "rules": ["if service is poor or food is rancid then tip is low",
                  "if service is good then tip is high",
                  "if service is not poor and food is not rancid then tip is medium"]})


def _centroid_of_set(rb: RuleBase, mode: Mode, xy: dict[str, float]) -> tuple[float, float]:
    result = rb.engine(mode).infer(xy)
    x, y = output_set(rb, mode, "tip", result.activation["tip"])
    return float(np.sum(x * y) / np.sum(y)), result.outputs["tip"]


def _inputs(seed: int) -> list[dict[str, float]]:
    rng = np.random.default_rng(seed)
    return [{"service": float(s), "food": float(f)} for s, f in rng.uniform(0, 10, (40, 2))]


def test_the_board_set_is_the_chips_and_its_centroid_the_boards_output() -> None:
    rb = _tipping()
    for xy in _inputs(1):
        mine, board = _centroid_of_set(rb, Mode.BOARD, xy)
        assert mine == pytest.approx(board, abs=1e-9)
    x, y = output_set(rb, Mode.BOARD, "tip", {"low": 1.0})
    assert len(x) == rb.board.elements
    assert set(np.round(y * rb.board.max_grade, 9)) <= set(range(rb.board.max_grade + 1))


@pytest.mark.parametrize("engine", [
    {"implication": "algebraic_product", "aggregation": "algebraic_sum"},
    {"conjunction": "algebraic_product", "implication": "algebraic_product"},
    {"integration": "midpoint"},
    {"integration": "samples"},
])
def test_the_float_set_is_what_the_float_engine_samples(engine: dict[str, str]) -> None:
    rb = _tipping(**engine)
    for xy in _inputs(2):
        mine, ours = _centroid_of_set(rb, Mode.FLOAT, xy)
        assert mine == pytest.approx(ours, abs=1e-9)


def test_the_exact_centroids_set_is_drawn_densely_and_agrees_to_the_drawing() -> None:
    rb = load_rulebase(shipped_rulebase("tipping.yaml"))
    for xy in _inputs(3):
        result = rb.engine(Mode.FLOAT).infer(xy)
        x, y = output_set(rb, Mode.FLOAT, "tip", result.activation["tip"], samples=4001)
        drawn = float(np.trapezoid(x * y, x) / np.trapezoid(y, x))
        assert drawn == pytest.approx(result.outputs["tip"], abs=1e-4 * 25)


def test_a_takagi_sugeno_output_has_no_set() -> None:
    rb = rulebase_from_dict({
        "name": "ts", "engine": {"mode": "float"},
        "inputs": {"x": {"range": [0, 1], "terms": {"lo": {"triangle": [0, 0, 1]}}}},
        "outputs": {"y": {"range": [0, 1], "default": 0, "defuzzifier": "weighted_average",
                          "terms": {"c": {"constant": 0.5}}}},
        "rules": ["if x is lo then y is c"]})
    x, y = output_set(rb, Mode.FLOAT, "y", {"c": 1.0})
    assert x.size == 0 and y.size == 0
