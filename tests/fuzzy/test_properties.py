"""Hypothesis properties of the engine on random rule bases.

Board versus float: with output samples = board elements, both aggregates live on the same
points. Board errors per literal: input quantization moves x by at most h/2 (h the input
element step), so mu moves by at most L h / 2 for an L-Lipschitz membership function; grade
rounding adds 1/(2 max_grade). min and max are 1-Lipschitz in the sup norm, a weight w <= 1
scales that error and its rounding adds 1/(2 max_grade), output grades add 1/(2 max_grade) but
only inside the implication min: the aggregates differ by at most
``delta = max_lit(L h / 2) + 1/max_grade`` (weights) in the sup norm. With
``c = sum(x a) / sum(a)``: ``c1 - c2 = sum((x - c2)(a1 - a2)) / sum(a1)``, so
``|c1 - c2| <= span * delta / mean(a1)``; the bound uses the larger of the two means.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.membership import Gaussian, MembershipFunction, Points, Trapezoid, Triangle
from fuzzynav.fuzzy.model import BoardConfig, Mode, RuleBase
from tests.fuzzy.bases import obstacle, random_rulebase
from tests.fuzzy.reference import board_reference, float_reference

SEEDS = st.integers(0, 2**32 - 1)


def _lipschitz(mf: MembershipFunction) -> float:
    if isinstance(mf, Gaussian):
        return 1.0 / (mf.sigma * math.sqrt(math.e))
    if isinstance(mf, Triangle):
        mf = Trapezoid(mf.a, mf.b, mf.b, mf.c)
    if isinstance(mf, Trapezoid):
        widths = [w for w in (mf.b - mf.a, mf.d - mf.c) if w > 0]
        return 1.0 / min(widths) if widths else math.inf
    assert isinstance(mf, Points)
    slopes = [abs(m2 - m1) / (x2 - x1) if x2 > x1 else (math.inf if m2 != m1 else 0.0)
              for x1, x2, m1, m2 in zip(mf.xs, mf.xs[1:], mf.mus, mf.mus[1:], strict=False)]
    return max(slopes, default=0.0)


def _delta(rb: RuleBase) -> float:
    top = rb.board.max_grade
    lit = max(_lipschitz(mf) * (v.hi - v.lo) / (rb.board.elements - 1) / 2
              for v in rb.inputs.values() for mf in v.terms.values())
    return lit + 1.0 / top


def _rows(rb: RuleBase, rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    return {name: rng.uniform(v.lo - 1, v.hi + 1, n) for name, v in rb.inputs.items()}


@settings(deadline=None, max_examples=30)
@given(seed=SEEDS)
def test_board_and_float_agree_within_the_quantization_bound(seed: int) -> None:
    rng = np.random.default_rng(seed)
    elements = int(rng.integers(16, 200))
    board = BoardConfig(elements=elements, grade_bits=int(rng.integers(3, 9)),
                        rules_per_chip=1000, inputs_per_chip=3, outputs_per_chip=2)
    rb = random_rulebase(rng, n_inputs=3, n_rules=10, resolution=elements, board=board)
    delta = _delta(rb)
    rows = _rows(rb, rng, 15)
    board_out = Engine(rb, Mode.BOARD).infer_batch(rows)
    float_out = Engine(rb, Mode.FLOAT).infer_batch(rows)
    for i in range(15):
        row = {n: float(v[i]) for n, v in rows.items()}
        ref_b, ref_f = board_reference(rb, row), float_reference(rb, row)
        for name, out in rb.outputs.items():
            if name in ref_b.empty or name in ref_f.empty:
                continue                      # the default is a jump, not a centroid
            mean = max(ref_b.means[name], ref_f.means[name])
            bound = (out.hi - out.lo) * delta / mean + 1e-9
            assert abs(board_out[name][i] - float_out[name][i]) <= bound


def test_the_bound_is_informative_on_an_obstacle_base() -> None:
    rb = obstacle(resolution=64)                 # board default: 64 elements, 4-bit grades
    delta = _delta(rb)
    rng = np.random.default_rng(2)
    rows = _rows(rb, rng, 300)
    board_out = Engine(rb, Mode.BOARD).infer_batch(rows)
    float_out = Engine(rb, Mode.FLOAT).infer_batch(rows)
    ratios = []
    for i in range(300):
        row = {n: float(v[i]) for n, v in rows.items()}
        ref_b, ref_f = board_reference(rb, row), float_reference(rb, row)
        for name, out in rb.outputs.items():
            if name in ref_b.empty or name in ref_f.empty:
                continue
            bound = (out.hi - out.lo) * delta / max(ref_b.means[name], ref_f.means[name])
            assert abs(board_out[name][i] - float_out[name][i]) <= bound + 1e-9
            ratios.append(bound / (out.hi - out.lo))
    assert len(ratios) > 400 and np.median(ratios) < 0.5


@settings(deadline=None, max_examples=30)
@given(seed=SEEDS, mode=st.sampled_from([Mode.BOARD, Mode.FLOAT]))
def test_centroid_inside_the_output_range_and_single_equals_batch(seed: int, mode: Mode) -> None:
    rng = np.random.default_rng(seed)
    rb = random_rulebase(rng, n_inputs=int(rng.integers(1, 4)), n_rules=int(rng.integers(1, 12)),
                         resolution=int(rng.integers(2, 300)))
    eng = Engine(rb, mode)
    rows = _rows(rb, rng, 40)
    batch = eng.infer_batch(rows)
    for i in range(40):
        res = eng.infer({n: float(v[i]) for n, v in rows.items()})
        for name, out in rb.outputs.items():
            value = res.outputs[name]
            if name in res.no_rule_fired:
                assert value == out.default
            else:
                assert out.lo <= value <= out.hi
            assert bool(batch.no_rule_fired[name][i]) == (name in res.no_rule_fired)
            if mode is Mode.BOARD:
                assert batch[name][i] == value         # integer arithmetic: identical
            else:
                # math.exp and numpy.exp may differ in the last bit for gaussian terms
                assert abs(batch[name][i] - value) <= 1e-9 * (out.hi - out.lo)
        fired = res.fired_rules()
        assert batch.strongest_rule[i] == (fired[0][0] if fired else -1)
        assert all(0.0 <= f <= 1.0 for f in res.firing)
