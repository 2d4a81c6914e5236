"""The single-row path: ``infer_row`` (positional) against ``infer``, clipping at no cost."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.errors import InferenceInputError
from fuzzynav.fuzzy.model import Mode
from tests.fuzzy.bases import obstacle, random_rulebase

MODES = [Mode.BOARD, Mode.FLOAT]
ENGINES = {mode: obstacle().engine(mode) for mode in MODES}
# Each input drawn well beyond its range on both sides, so rows mix in- and out-of-range.
WIDE = st.floats(-1000.0, 1000.0, allow_nan=False)


@pytest.mark.parametrize("mode", MODES)
@settings(deadline=None, max_examples=60)
@given(values=st.lists(WIDE, min_size=4, max_size=4))
def test_infer_row_is_infer_and_clipping_is_the_clipped_row(mode: Mode,
                                                            values: list[float]) -> None:
    eng = ENGINES[mode]
    rb = eng.rulebase
    names = eng.input_names
    by_name = eng.infer(dict(zip(names, values, strict=True)))
    positional = eng.infer_row(values)
    assert positional.outputs == by_name.outputs
    assert positional.firing == by_name.firing
    lo = [rb.inputs[n].lo for n in names]
    hi = [rb.inputs[n].hi for n in names]
    outside = {n for n, v, a, b in zip(names, values, lo, hi, strict=True) if not a <= v <= b}
    assert positional.clipped == by_name.clipped == outside
    # the result of a clipped row is that of the row clipped beforehand (outputs relative to
    # an input add the input as given, so compare them less the given value)
    inside = [min(max(v, a), b) for v, a, b in zip(values, lo, hi, strict=True)]
    pre = eng.infer_row(inside)
    assert pre.clipped == frozenset() and pre.firing == positional.firing
    rel = eng.compiled.relative_to
    for k, name in enumerate(eng.output_names):
        r = rel[k]
        if r is None:
            assert positional.outputs[name] == pre.outputs[name]
        else:
            assert positional.outputs[name] - values[r] == pytest.approx(
                pre.outputs[name] - inside[r], abs=1e-9)


@pytest.mark.parametrize("mode", MODES)
def test_random_rule_bases_agree_positionally_with_infer(mode: Mode) -> None:
    rng = np.random.default_rng(11)
    for _ in range(5):
        eng = random_rulebase(rng).engine(mode)
        for _ in range(20):
            values = [float(v) for v in rng.uniform(-8.0, 8.0, len(eng.input_names))]
            a = eng.infer_row(values)
            b = eng.infer(dict(zip(eng.input_names, values, strict=True)))
            assert a.outputs == b.outputs and a.clipped == b.clipped
            assert a.no_rule_fired == b.no_rule_fired


@pytest.mark.parametrize("mode", MODES)
def test_huge_finite_inputs_are_clipped_not_refused(mode: Mode) -> None:
    # Finite however large (their sum would overflow): clipped, never taken for infinite.
    eng = ENGINES[mode]
    res = eng.infer_row([1e308, 1e308, 1e308, 0.0])
    assert res.clipped == {"front", "left", "right"}
    assert res.outputs == eng.infer_row([4.0, 4.0, 4.0, 0.0]).outputs


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_positional_inputs_name_the_input(mode: Mode, bad: float) -> None:
    with pytest.raises(InferenceInputError, match=r"input 'right' is (nan|inf|-inf): "
                                                  r"expected a finite number in \[0.0, 4.0\]"):
        ENGINES[mode].infer_row([1.0, 1.0, bad, 0.0])


def test_positional_rows_of_the_wrong_length_or_type_are_refused() -> None:
    eng = ENGINES[Mode.BOARD]
    with pytest.raises(InferenceInputError, match=r"inputs: expected 4 values \(front, left, "
                                                  r"right, goal_bearing\), but got 3"):
        eng.infer_row([1.0, 1.0, 1.0])
    with pytest.raises(InferenceInputError, match=r"input 'left': expected a number, but "
                                                  r"got 'x'"):
        eng.infer_row([1.0, "x", 1.0, 0.0])  # type: ignore[list-item]
