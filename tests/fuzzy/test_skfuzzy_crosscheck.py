"""Float mode at fine resolution against scikit-fuzzy's ControlSystem (continuous centroid).

scikit-fuzzy integrates the piecewise-linear aggregate exactly; float mode sums it at
``resolution`` samples. At 20,001 samples both agree to about 1e-3 of the output span.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import skfuzzy.control as ctrl

from fuzzynav.fuzzy.model import And, Expr, Is, Or, RuleBase
from tests.fuzzy.bases import obstacle, tipping

# scikit-fuzzy 0.5 calls np.maximum(a, b, out) positionally, deprecated in numpy 2.
pytestmark = pytest.mark.filterwarnings("ignore:Passing more than 2 positional:DeprecationWarning")

FINE = 20_001
UNIVERSE_POINTS = {"quality": 1001, "service": 1001, "tip": 2501, "front": 4001,
                   "left": 4001, "right": 4001, "goal_bearing": 3601, "speed": 5001,
                   "heading": 18001}


def _variable(kind: type, name: str, lo: float, hi: float, terms: dict[str, Any]) -> Any:
    var = kind(np.linspace(lo, hi, UNIVERSE_POINTS[name]), name)
    for term, mf in terms.items():
        var[term] = mf(var.universe)
    return var


def _antecedent(expr: Expr, ants: dict[str, Any]) -> Any:
    if isinstance(expr, Is):
        term = ants[expr.variable][expr.term]
        return ~term if expr.negated else term
    parts = [_antecedent(op, ants) for op in expr.operands]
    out = parts[0]
    for part in parts[1:]:
        out = (out & part) if isinstance(expr, And) else (out | part)
    assert isinstance(expr, And | Or)
    return out


def _skfuzzy(rb: RuleBase) -> Any:
    ants = {n: _variable(ctrl.Antecedent, n, v.lo, v.hi, dict(v.terms))
            for n, v in rb.inputs.items()}
    cons = {n: _variable(ctrl.Consequent, n, o.lo, o.hi, dict(o.terms))
            for n, o in rb.outputs.items()}
    rules = [ctrl.Rule(_antecedent(r.antecedent, ants),
                       [cons[c.variable][c.term] % r.weight for c in r.consequents])
             for r in rb.rules]
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)


def _compare(rb: RuleBase, rows: list[dict[str, float]]) -> int:
    sim = _skfuzzy(rb)
    eng = rb.engine("float")
    compared = 0
    for row in rows:
        res = eng.infer(row)
        if res.no_rule_fired:
            continue                   # scikit-fuzzy raises or drops the output there
        for name, value in row.items():
            sim.input[name] = value
        sim.compute()
        for name, out in rb.outputs.items():
            ours = res.outputs[name] - (row[out.relative_to] if out.relative_to else 0.0)
            assert ours == pytest.approx(sim.output[name], abs=1e-3 * (out.hi - out.lo)), row
        compared += 1
    return compared


def test_tipping_agrees_with_skfuzzy() -> None:
    rng = np.random.default_rng(5)
    rows = [{"quality": float(q), "service": float(s)}
            for q, s in rng.uniform(0, 10, (25, 2))] + [{"quality": 6.5, "service": 9.8}]
    assert _compare(tipping(resolution=FINE), rows) == len(rows)


def test_obstacle_avoidance_agrees_with_skfuzzy() -> None:
    # and/or/not, weights, gaussian and point-list output terms, a relative output.
    rng = np.random.default_rng(6)
    rows = [{"front": float(f), "left": float(le), "right": float(r), "goal_bearing": float(b)}
            for f, le, r, b in zip(rng.uniform(0, 4, 20), rng.uniform(0, 4, 20),
                                   rng.uniform(0, 4, 20), rng.uniform(-180, 180, 20),
                                   strict=True)]
    assert _compare(obstacle(resolution=FINE), rows) >= 15
