"""A straightforward inference by the definitions of SPEC section 5, written apart from the
engine (tree walk, full aggregate arrays, no tables, no DNF) to test it against."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fuzzynav.fuzzy.membership import MembershipFunction
from fuzzynav.fuzzy.model import And, Expr, Is, RuleBase


@dataclass
class RefResult:
    outputs: dict[str, float]
    empty: set[str]
    firing: list[float]               # in [0, 1]
    means: dict[str, float]           # mean of the aggregate over the samples (0 if empty)


def _tree(expr: Expr, mu: dict[tuple[str, str], float], top: float) -> float:
    if isinstance(expr, Is):
        m = mu[(expr.variable, expr.term)]
        return top - m if expr.negated else m
    vals = [_tree(op, mu, top) for op in expr.operands]
    return min(vals) if isinstance(expr, And) else max(vals)


def _finish(rb: RuleBase, raw: dict[str, float], firing: list[float], *,
            out_grades: dict[str, tuple[np.ndarray, dict[str, np.ndarray]]],
            top: float, integer: bool) -> RefResult:
    outputs, empty, means = {}, set(), {}
    for name, out in rb.outputs.items():
        xs, grades = out_grades[name]
        agg = np.zeros(xs.size, dtype=np.int64 if integer else np.float64)
        for f, rule in zip(firing, rb.rules, strict=True):
            for c in rule.consequents:
                if c.variable == name:
                    agg = np.maximum(agg, np.minimum(f, grades[c.term]))
        means[name] = float(agg.sum()) / xs.size / top
        if agg.sum() == 0:
            value = out.default
            empty.add(name)
        elif integer:
            k = np.arange(xs.size)
            step = (out.hi - out.lo) / (xs.size - 1)
            value = out.lo + step * (int((k * agg).sum()) / int(agg.sum()))
        else:
            value = float((xs * agg).sum() / agg.sum())
        if out.relative_to is not None:
            value += raw[out.relative_to]
        outputs[name] = value
    return RefResult(outputs, empty, [f / top for f in firing], means)


FINE = 100_000     # midpoints of the fine grid standing in for the exact integral


def _curve(mf: MembershipFunction, lo: float, hi: float, n: int) -> np.ndarray:
    """The output term as float mode defines it, on the fine grid: exact where piecewise
    linear, else its interpolant through n even samples and its break points."""
    x = lo + (np.arange(FINE) + 0.5) * (hi - lo) / FINE
    if mf.linear:
        return np.clip(mf(x), 0.0, 1.0)
    own = np.array(sorted({lo, hi, *np.linspace(lo, hi, n).tolist(),
                           *(b for b in mf.breakpoints() if lo < b < hi)}))
    return np.interp(x, own, np.clip(mf(own), 0.0, 1.0))


def float_reference(rb: RuleBase, raw: dict[str, float], resolution: int | None = None
                    ) -> RefResult:
    """Float mode by the definition: the centroid as the integral of the aggregate (a fine
    midpoint grid, good to ~1e-9 of the span), not the engine's level-set tables."""
    mu = {}
    for name, var in rb.inputs.items():
        x = min(max(raw[name], var.lo), var.hi)
        for term, mf in var.terms.items():
            mu[(name, term)] = float(mf(np.array([x]))[0])
    firing = [_tree(r.antecedent, mu, 1.0) * r.weight for r in rb.rules]
    n = resolution or rb.resolution
    grades = {name: (o.lo + (np.arange(FINE) + 0.5) * (o.hi - o.lo) / FINE,
                     {t: _curve(mf, o.lo, o.hi, n) for t, mf in o.terms.items()})
              for name, o in rb.outputs.items()}
    return _finish(rb, raw, firing, out_grades=grades, top=1.0, integer=False)


def board_reference(rb: RuleBase, raw: dict[str, float]) -> RefResult:
    e, top = rb.board.elements, 2**rb.board.grade_bits - 1

    def grade(values: np.ndarray) -> np.ndarray:
        return np.floor(values * top + 0.5).astype(np.int64)

    mu = {}
    for name, var in rb.inputs.items():
        x = min(max(raw[name], var.lo), var.hi)
        k = math.floor((x - var.lo) * (e - 1) / (var.hi - var.lo) + 0.5)
        xs = np.linspace(var.lo, var.hi, e)
        for term, mf in var.terms.items():
            mu[(name, term)] = int(grade(mf(xs))[k])
    firing = [math.floor(_tree(r.antecedent, mu, top) * r.weight + 0.5) for r in rb.rules]
    grades = {name: (np.linspace(o.lo, o.hi, e),
                     {t: grade(mf(np.linspace(o.lo, o.hi, e))) for t, mf in o.terms.items()})
              for name, o in rb.outputs.items()}
    return _finish(rb, raw, firing, out_grades=grades, top=float(top), integer=True)
