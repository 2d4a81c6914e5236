"""The compiled front of the float max-min batch (`fuzzynav.fuzzy.maxminrows`,
`_cfuzzy.front_batch`) against the numpy path it replaces, bit for bit (``==`` and the
sign bits), and single calls with and without the compiled centroid row: on random rule
bases (triangles, trapezoids with vertical edges, shoulders, gaussians and bells evaluated
by numpy, negated literals, weights, OR antecedents, rules with two consequents, output
terms no rule concludes), inputs at every break point, -0.0 and outside the range; the
whole `infer_batch` of the engine with and without the kernel; the guards of its
arguments. The kernel must be built (pip install builds it)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from fuzzynav.fuzzy import _cfuzzy
from fuzzynav.fuzzy.engine import Engine, _strongest
from fuzzynav.fuzzy.general import GeneralArithmetic
from fuzzynav.fuzzy.maxminrows import MaxMinRows
from fuzzynav.fuzzy.membership import Bell, Gaussian, Term, Trapezoid, Triangle
from fuzzynav.fuzzy.model import (
    And,
    Consequent,
    Expr,
    InputVariable,
    Integration,
    Is,
    Mode,
    Operators,
    Or,
    OutputVariable,
    Rule,
    RuleBase,
)
from fuzzynav.fuzzy.operators import TNorm


def _input_terms(rng: np.random.Generator, lo: float, hi: float, curves: bool
                 ) -> dict[str, Term]:
    p = np.sort(rng.uniform(lo, hi, 12)).round(2).tolist()
    terms: dict[str, Term] = {
        "low": Trapezoid(lo, lo, p[0], p[3]),               # a shoulder: a vertical rise
        "mid": Triangle(p[1], p[4], p[7]),
        "wide": Trapezoid(p[2], p[5], p[6], p[9]),
        "step": Trapezoid(p[3], p[3], p[8], p[8]),          # both edges vertical
        "high": Trapezoid(p[8], p[10], hi, hi),
        "zero": Triangle(0.0, 0.5, 1.0)}                    # x = -0.0: a grade of -0.0
    if curves:
        terms["bump"] = Gaussian(p[6], (hi - lo) / 7.0)
        terms["bell"] = Bell(p[5], (hi - lo) / 5.0, 2.0)
    return terms


def _rulebase(seed: int, *, curves: bool = True, ors: bool = True, negated: float = 0.25,
              integration: Integration = Integration.EXACT) -> RuleBase:
    rng = np.random.default_rng(seed)
    inputs = {f"x{i}": InputVariable(f"x{i}", -1.0 - i, 3.0 + i,
                                     _input_terms(rng, -1.0 - i, 3.0 + i, curves))
              for i in range(4)}
    out_terms = {f"o{k}": Triangle(-2.0 + k, -1.0 + k, k + 0.0) for k in range(5)}
    outputs = {"y": OutputVariable("y", -2.0, 4.0, dict(out_terms), default=0.5),
               "z": OutputVariable("z", -2.0, 4.0, dict(out_terms), default=-1.0)}
    rules = []
    for r in range(30):
        chosen = rng.choice(4, size=int(rng.integers(1, 5)), replace=False)
        lits: list[Expr] = []
        for i in chosen.tolist():
            names = list(inputs[f"x{i}"].terms)
            lits.append(Is(f"x{i}", names[int(rng.integers(len(names)))],
                           bool(rng.random() < negated)))
        ant: Expr = And(tuple(lits)) if len(lits) > 1 else lits[0]
        if ors and r % 5 == 4:
            ant = Or((ant, Is("x0", "mid", False)))
        terms = ["o0", "o1", "o2", "o3"]     # o4 is concluded by no rule
        cons = [Consequent("y", terms[int(rng.integers(4))])]
        if rng.random() < 0.4:
            cons.append(Consequent("z", terms[int(rng.integers(4))]))
        rules.append(Rule(ant, tuple(cons), [1.0, 1.0, 0.7, 0.35][r % 4]))
    return RuleBase(f"random{seed}", inputs, outputs, tuple(rules), mode=Mode.FLOAT,
                    resolution=40, integration=integration)


def _inputs(rb: RuleBase, rng: np.random.Generator, n: int) -> dict[str, np.ndarray]:
    """Random values, every term's break points, -0.0, the range ends and beyond."""
    cols = {}
    for name, v in rb.inputs.items():
        points = [b for mf in v.terms.values() for b in mf.breakpoints()]
        special = np.array([*points, -0.0, 0.0, v.lo, v.hi, v.lo - 1.0, v.hi + 2.0])
        col = rng.uniform(v.lo, v.hi, n)
        pick = rng.random(n) < 0.3
        col[pick] = rng.choice(special, int(pick.sum()))
        cols[name] = col
    return cols


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return bool((a == b).all() and (np.signbit(a) == np.signbit(b)).all())


@pytest.mark.parametrize(("seed", "negated", "curves"),
                         [(1, 0.25, True), (2, 0.25, True), (3, 0.0, False)])
def test_the_front_is_numpy_s_literals_strengths_and_activations(seed: int, negated: float,
                                                                 curves: bool) -> None:
    rb = _rulebase(seed, negated=negated, curves=curves)
    eng = Engine(rb, "float")
    arith, plan = eng._arith, eng._plan
    front = arith.front     # type: ignore[union-attr]
    assert isinstance(front, MaxMinRows)
    assert bool(front._given) == curves         # gaussians, bells: numpy evaluates them
    assert len(eng.compiled.chip_rules) > len(rb.rules)         # ORs expanded
    cols = _inputs(rb, np.random.default_rng(seed), 5000)
    xs = [np.clip(cols[n], v.lo, v.hi) for n, v in rb.inputs.items()]
    strengths = arith.strengths_batch(xs)
    acts_ref = plan.activations_batch(strengths)
    strongest_ref = _strongest(plan.rule_firing_batch(strengths))
    got = front.batch(xs)
    assert got is not None
    assert _same(got[0], acts_ref)
    assert (got[1] == strongest_ref).all()
    assert (acts_ref[4] == 0).all() and (acts_ref[:4] > 0).any(axis=1).all()
    assert (strongest_ref >= 0).mean() > 0.5
    # (a negation or a curve nearly always fires something)
    assert (strongest_ref == -1).any() == (negated == 0.0)


@pytest.mark.parametrize("seed", [4, 5])
@pytest.mark.parametrize("integration", [Integration.EXACT, Integration.MIDPOINT])
def test_infer_batch_with_the_kernel_is_without_it(seed: int,
                                                   integration: Integration) -> None:
    """The whole batch (chunks of 4096 rows: 9000 rows make three)."""
    rb = _rulebase(seed, integration=integration, ors=seed == 4, curves=seed == 5)
    fast, slow = Engine(rb, "float"), Engine(rb, "float", compiled=False)
    assert fast._arith.front is not None and slow._arith.front is None  # type: ignore[union-attr]
    cols = _inputs(rb, np.random.default_rng(seed), 9000)
    a, b = fast.infer_batch(cols), slow.infer_batch(cols)
    for name in rb.outputs:
        assert _same(a[name], b[name])
        assert (a.no_rule_fired[name] == b.no_rule_fired[name]).all()
    assert (a.strongest_rule == b.strongest_rule).all()
    # ... and each row is the single call's (its own code: the same values to rounding),
    # whose compiled centroid (`centroid_row`) gives the Python row's bits
    for k in range(0, 9000, 90):
        row = {n: float(c[k]) for n, c in cols.items()}
        one = fast.infer(row)
        assert one.outputs == slow.infer(row).outputs
        for name in rb.outputs:
            assert one.outputs[name] == pytest.approx(float(a[name][k]), abs=1e-12)


def test_trapezoid_literals_are_the_membership_functions_bits() -> None:
    """One literal per rule, each rule an output term of its own: each activation is the
    literal's grade, so the kernel's trapezoid is `Trapezoid.__call__` to the bit:
    shoulders, vertical edges, negations, and the -0.0 that x = -0.0 gives on a rise from
    0 (numpy's clip keeps it)."""
    rng = np.random.default_rng(9)
    terms = _input_terms(rng, 0.0, 4.0, curves=False)
    terms["zero"] = Triangle(0.0, 1.0, 2.0)
    names = list(terms)
    inputs = {"x": InputVariable("x", 0.0, 4.0, terms)}
    out = {f"o{k}": Triangle(k, k + 1.0, k + 2.0) for k in range(2 * len(names))}
    rules = [Rule(Is("x", t, neg), (Consequent("y", f"o{2 * k + neg}"),))
             for k, t in enumerate(names) for neg in (False, True)]
    rb = RuleBase("lits", inputs, {"y": OutputVariable("y", 0.0, 13.0, out, default=0.0)},
                  tuple(rules), mode=Mode.FLOAT)
    eng = Engine(rb, "float")
    x = np.concatenate([rng.uniform(0.0, 4.0, 3000),
                        [b for mf in terms.values() for b in mf.breakpoints()], [-0.0]])
    got = eng._arith.front.batch([x])      # type: ignore[union-attr]
    assert got is not None
    for k, t in enumerate(names):
        mu = terms[t](x)
        assert _same(got[0][2 * k], mu)
        assert _same(got[0][2 * k + 1], 1.0 - mu)
    assert np.signbit(got[0][2 * names.index("zero")][-1])


def test_a_nan_grade_from_numpy_goes_back_to_numpy() -> None:
    """A term numpy evaluates and that gives NaN (none of ours does; a stand-in here):
    the kernel returns -1 and the engine runs the numpy path."""

    class NanGaussian(Gaussian):
        def __call__(self, x: object) -> np.ndarray:      # type: ignore[override]
            return np.full(np.shape(x), np.nan)

    rb = _rulebase(6)
    x0 = dict(rb.inputs["x0"].terms)
    x0["bump"] = NanGaussian(1.0, 0.5)
    inputs = dict(rb.inputs)
    inputs["x0"] = InputVariable("x0", rb.inputs["x0"].lo, rb.inputs["x0"].hi, x0)
    extra = Rule(Is("x0", "bump"), (Consequent("y", "o1"),))
    rb = RuleBase(rb.name, inputs, rb.outputs, (*rb.rules, extra), mode=Mode.FLOAT,
                  resolution=40)
    fast = Engine(rb, "float")
    cols = _inputs(rb, np.random.default_rng(6), 100)
    assert fast._arith.front.batch(list(cols.values())) is None    # type: ignore[union-attr]
    a, b = fast.infer_batch(cols), Engine(rb, "float", compiled=False).infer_batch(cols)
    assert _same(a["y"], b["y"]) and (a.strongest_rule == b.strongest_rule).all()


def test_the_front_checks_its_arguments() -> None:
    eng = Engine(_rulebase(7), "float")
    f = eng._arith.front     # type: ignore[union-attr]
    assert f is not None
    n = 8
    cols = np.zeros((4, n))
    given = np.zeros((len(f._given), n))
    acts, best = np.empty((f.n_slots, n)), np.empty(n, dtype=np.int64)

    def call(**change: object) -> int:
        args = dict(xs=cols, kind=f._kind, input=f._input, row=f._row, par=f._par,
                    given=given, chip_lit=f._chip_lit, weight=f._weight,
                    rule_start=f._rules[0], rule_chip=f._rules[1], slot_start=f._slots[0],
                    slot_chip=f._slots[1], acts=acts, strongest=best)
        args.update(change)
        return int(_cfuzzy.front_batch(*args.values()))

    assert call() == 0
    with pytest.raises(ValueError, match="chip_lit: expected indices in"):
        call(chip_lit=f._chip_lit + 1000)
    with pytest.raises(ValueError, match="slot_chip: expected indices in"):
        call(slot_chip=f._slots[1] + 1000)
    with pytest.raises(ValueError, match="rule_start: expected rising offsets"):
        call(rule_start=f._rules[0][::-1].copy())
    with pytest.raises(ValueError, match="input: expected indices in"):
        call(input=f._input + 4)
    with pytest.raises(ValueError, match="kind, row: expected"):
        call(kind=np.full_like(f._kind, 3))
    with pytest.raises(ValueError, match="acts: expected"):
        call(acts=np.empty((f.n_slots, n + 1)))
    with pytest.raises(ValueError, match="xs, given, chip_lit"):
        call(xs=np.zeros(4 * n + 1))


def test_the_general_engine_s_level_centroid_with_and_without_the_kernel() -> None:
    """A product conjunction makes the engine general; min implication and max aggregation
    keep its exact level-set centroid (`ExactCentroid`), whose compiled batch and row give
    the same bits."""
    rb = replace(_rulebase(8), operators=Operators(conjunction=TNorm.ALGEBRAIC_PRODUCT))
    fast, slow = Engine(rb, "float"), Engine(rb, "float", compiled=False)
    assert isinstance(fast._arith, GeneralArithmetic)
    kinds = [plan[0] for plan in fast._arith._plans]
    assert kinds == ["level", "level"]
    assert fast._arith._plans[0][1].kernel is _cfuzzy
    assert slow._arith._plans[0][1].kernel is None
    cols = _inputs(rb, np.random.default_rng(8), 5000)
    a, b = fast.infer_batch(cols), slow.infer_batch(cols)
    for name in rb.outputs:
        assert _same(a[name], b[name])
    assert (a.strongest_rule == b.strongest_rule).all()
    for k in range(0, 5000, 100):
        row = {n: float(c[k]) for n, c in cols.items()}
        assert fast.infer(row).outputs == slow.infer(row).outputs
