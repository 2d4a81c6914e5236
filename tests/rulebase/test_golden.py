"""The shipped rule bases, pinned by golden tables and cross-checked against scikit-fuzzy."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

from fuzzynav.fuzzy.membership import Gaussian, MembershipFunction, Points, Trapezoid, Triangle
from fuzzynav.fuzzy.model import And, Expr, Is, Mode, Or, RuleBase
from tests.rulebase import golden

TABLES = sorted(golden.GRIDS)


@pytest.mark.parametrize("name", TABLES)
def test_golden_table_is_reproduced(name: str) -> None:
    header, rows = golden.read(name)
    now_header, now_rows = golden.compute(name)
    assert header == now_header
    assert len(rows) == len(now_rows)
    rb = golden.rulebase(name)
    spans = {f"{o}.{m}": v.hi - v.lo for o, v in rb.outputs.items() for m in ("board", "float")}
    for row, now in zip(rows, now_rows, strict=True):
        for col, want, got in zip(header, row, now, strict=True):
            if col in spans:
                # Same engine, same data: only a change of summation order may move a bit.
                assert float(got) == pytest.approx(float(want), abs=1e-12 * spans[col]), col
            else:
                assert got == want, col


@pytest.mark.parametrize("name", TABLES)
def test_golden_table_holds_every_grid_point(name: str) -> None:
    _, rows = golden.read(name)
    grid = golden.GRIDS[name]
    n = int(np.prod([len(v) for v in grid.values()]))
    assert len(rows) == n
    seen = {tuple(float(x) for x in r[:len(grid)]) for r in rows}
    assert len(seen) == n


# ---------------------------------------------------------------- scikit-fuzzy oracle

FINE = 2001  # samples per universe for both implementations


def _skfuzzy_mf(universe: np.ndarray, mf: MembershipFunction) -> np.ndarray:
    import skfuzzy as fuzz

    if isinstance(mf, Triangle):
        return np.asarray(fuzz.trimf(universe, [mf.a, mf.b, mf.c]))
    if isinstance(mf, Trapezoid):
        return np.asarray(fuzz.trapmf(universe, [mf.a, mf.b, mf.c, mf.d]))
    if isinstance(mf, Gaussian):
        return np.asarray(fuzz.gaussmf(universe, mf.mean, mf.sigma))
    assert isinstance(mf, Points)
    return np.interp(universe, mf.xs, mf.mus)


def _skfuzzy_system(rb: RuleBase):  # type: ignore[no-untyped-def]
    """A scikit-fuzzy ControlSystem built from the rule base's description only."""
    from skfuzzy import control as ctrl

    variables = {}
    for kind, specs in ((ctrl.Antecedent, rb.inputs), (ctrl.Consequent, rb.outputs)):
        for name, var in specs.items():
            universe = np.linspace(var.lo, var.hi, FINE)
            v = kind(universe, name) if kind is ctrl.Antecedent else kind(
                universe, name, defuzzify_method="centroid")
            for term, mf in var.terms.items():
                v[term] = _skfuzzy_mf(universe, mf)
            variables[name] = v

    def tree(expr: Expr):  # type: ignore[no-untyped-def]
        if isinstance(expr, Is):
            term = variables[expr.variable][expr.term]
            return ~term if expr.negated else term
        ops = [tree(op) for op in expr.operands]
        acc = ops[0]
        for op in ops[1:]:
            acc = (acc & op) if isinstance(expr, And) else (acc | op)
        return acc

    rules = []
    for rule in rb.rules:
        assert isinstance(rule.antecedent, Is | And | Or)
        consequents = [variables[c.variable][c.term] % rule.weight for c in rule.consequents]
        rules.append(ctrl.Rule(tree(rule.antecedent), consequents))
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))


@pytest.mark.parametrize("name", TABLES)
def test_float_mode_agrees_with_scikit_fuzzy(name: str) -> None:
    rb = dataclasses.replace(golden.rulebase(name), resolution=FINE)
    cols = golden.grid_columns(name)
    # Inside the universes: scikit-fuzzy refuses what our engine clips.
    cols = {n: np.clip(c, rb.inputs[n].lo, rb.inputs[n].hi) for n, c in cols.items()}
    ours = rb.engine(Mode.FLOAT).infer_batch(cols)
    fired = np.ones(len(next(iter(cols.values()))), dtype=bool)
    for flags in ours.no_rule_fired.values():
        fired &= ~flags   # scikit-fuzzy has no answer where no rule fired
    assert fired.mean() > 0.9
    sim = _skfuzzy_system(rb)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for n, c in cols.items():
            sim.input[n] = c[fired]
        sim.compute()
    for out, var in rb.outputs.items():
        theirs = np.asarray(sim.output[out])
        mine = ours.outputs[out][fired]
        if var.relative_to is not None:   # we report input + centroid; they the centroid
            mine = mine - cols[var.relative_to][fired]
        error = np.max(np.abs(mine - theirs)) / (var.hi - var.lo)
        assert error < 1e-3, f"{out}: worst disagreement {error:.2e} of the span"


@pytest.mark.parametrize("name", TABLES)
def test_board_and_float_columns_stay_close(name: str) -> None:
    """Quantization moves the centroid by a few elements at most (64-element universes)."""
    header, rows = golden.read(name)
    rb = golden.rulebase(name)
    for out, var in rb.outputs.items():
        b, f = header.index(f"{out}.board"), header.index(f"{out}.float")
        gap = max(abs(float(r[b]) - float(r[f])) for r in rows) / (var.hi - var.lo)
        assert gap < 0.1, f"{out}: board and float differ by {gap:.3f} of the span"
