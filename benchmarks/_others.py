"""pyfuzzylite and simpful beside fuzzynav (and scikit-fuzzy) on the same rule base, in the
same run, fresh inputs for every library (issue 13 item 6). Used by bench_fuzzy.py.

The rule base goes to fuzzylite through fuzzynav's own FLL writer (so the benchmark also
checks the conversion) and to simpful through its rule strings (one consequent a rule: a
rule that sets two outputs is two rules, the same under max aggregation; ``WEIGHT w``).
Each library's answers are compared with fuzzynav's float mode on the timed rows, so the
table says that the three compute the same thing, and to what agreement. pyfuzzylite
(GPL) and simpful are run, never copied; both are optional (``pip install --no-deps
pyfuzzylite==8.0.6 simpful==2.12.0``): a missing one gets a row saying so.
"""

from __future__ import annotations

import importlib.util
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from fuzzynav.fuzzy.membership import Trapezoid, Triangle
from fuzzynav.fuzzy.model import And, Expr, Is, Or, RuleBase
from fuzzynav.rulebase.interchange import write_fll

__all__ = ["measure_others"]

_Row = tuple[str, str, str, str]


def _fuzzylite(rb: RuleBase) -> Any:
    import fuzzylite as fl

    text, _ = write_fll(rb)
    return fl.FllImporter().from_string(text)


def _simpful_expr(expr: Expr) -> str:
    """simpful's rule syntax: binary operators, right-nested; a NOT wrapped once more (its
    parser reads a text that starts with '(NOT' as one negation)."""
    if isinstance(expr, Is):
        lit = f"({expr.variable} IS {expr.term})"
        return f"((NOT {lit}))" if expr.negated else lit
    word = " AND " if isinstance(expr, And) else " OR "
    assert isinstance(expr, And | Or)
    head = _simpful_expr(expr.operands[0])
    if len(expr.operands) == 1:
        return head
    rest = _simpful_expr(type(expr)(expr.operands[1:]))
    return f"{head}{word}({rest})" if len(expr.operands) > 2 else f"{head}{word}{rest}"


def _simpful(rb: RuleBase) -> Any:
    import simpful as sf

    fs = sf.FuzzySystem(show_banner=False, verbose=False)
    for name, v in {**rb.inputs, **rb.outputs}.items():
        sets = []
        for term, mf in v.terms.items():
            if isinstance(mf, Triangle):
                fn = sf.Triangular_MF(mf.a, mf.b, mf.c)
            else:
                assert isinstance(mf, Trapezoid)
                fn = sf.Trapezoidal_MF(mf.a, mf.b, mf.c, mf.d)
            sets.append(sf.FuzzySet(function=fn, term=term))
        fs.add_linguistic_variable(name, sf.LinguisticVariable(
            sets, universe_of_discourse=[v.lo, v.hi]), verbose=False)
    rules = []
    for rule in rb.rules:
        ant = _simpful_expr(rule.antecedent)
        weight = f" WEIGHT {rule.weight}" if rule.weight != 1.0 else ""
        rules += [f"IF {ant} THEN ({c.variable} IS {c.term}){weight}" for c in rule.consequents]
    fs.add_rules(rules, verbose=False)
    return fs


def _median_per_call(fn: Callable[[int], object], calls: int, repeats: int) -> float:
    """Median over ``repeats`` of the mean time of ``calls`` calls fn(i), i never repeated."""
    times, i = [], 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn(i)
            i += 1
        times.append((time.perf_counter() - t0) / calls)
    return statistics.median(times)


def _agreement(rb: RuleBase, rows: dict[str, np.ndarray], theirs: dict[str, np.ndarray]
               ) -> float:
    """Worst |theirs - fuzzynav float| over the rows, as a fraction of the output range
    (rows where fuzzynav says no rule fired are left out: the libraries differ there)."""
    ours = rb.engine("float").infer_batch(rows)
    worst = 0.0
    for out, var in rb.outputs.items():
        fired = ~np.asarray(ours.no_rule_fired[out])
        diff = np.abs(np.asarray(theirs[out]) - np.asarray(ours.outputs[out]))[fired]
        worst = max(worst, float(np.max(diff, initial=0.0)) / (var.hi - var.lo))
    return worst


def _fresh(rb: RuleBase, n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    return {name: rng.uniform(v.lo, v.hi, n) for name, v in rb.inputs.items()}


def _fuzzylite_rows(rb: RuleBase, rng: np.random.Generator, reps: int) -> list[_Row]:
    engine = _fuzzylite(rb)
    names, outs = list(rb.inputs), list(rb.outputs)
    singles = _fresh(rb, 30 * reps, rng)

    def one(i: int) -> None:
        for name in names:
            engine.input_variable(name).value = float(singles[name][i])
        engine.process()

    single = _median_per_call(one, 30, reps)
    batches = [_fresh(rb, 20_000, rng) for _ in range(reps)]

    def many(i: int) -> None:
        for name in names:
            engine.input_variable(name).value = batches[i][name]
        engine.process()

    rate = 20_000 / _median_per_call(many, 1, reps)
    check = _fresh(rb, 2_000, rng)
    for name in names:
        engine.input_variable(name).value = check[name]
    engine.process()
    agree = _agreement(rb, check, {o: engine.output_variable(o).value for o in outs})
    return [("pyfuzzylite: infer one row [us]", f"{single * 1e6:,.1f}",
             f"{rate:,.0f} rows/s (numpy arrays)", f"{agree:.1e}")]


def _simpful_rows(rb: RuleBase, rng: np.random.Generator, reps: int, resolution: int
                  ) -> list[_Row]:
    fs = _simpful(rb)
    names, outs = list(rb.inputs), list(rb.outputs)
    singles = _fresh(rb, 10 * reps, rng)

    def one(i: int) -> dict[str, float]:
        for name in names:
            fs.set_variable(name, float(singles[name][i]), verbose=False)
        return dict(fs.Mamdani_inference(outs, subdivisions=resolution, ignore_warnings=True,
                                         verbose=False))

    single = _median_per_call(one, 10, reps)
    check = _fresh(rb, 200, rng)
    got: dict[str, list[float]] = {o: [] for o in outs}
    for i in range(200):
        for name in names:
            fs.set_variable(name, float(check[name][i]), verbose=False)
        answer = fs.Mamdani_inference(outs, subdivisions=resolution, ignore_warnings=True,
                                      verbose=False)
        for o in outs:
            got[o].append(float(answer[o]))
    agree = _agreement(rb, check, {o: np.array(v) for o, v in got.items()})
    return [("simpful: infer one row [us]", f"{single * 1e6:,.1f}",
             f"{1 / single:,.0f} rows/s (one by one)", f"{agree:.1e}")]


def measure_others(rb: RuleBase, reps: int, seed: int) -> list[_Row]:
    """(measure, one row, many rows, worst difference to fuzzynav float / range) per
    library; a library that is not installed gets a row saying so."""
    rng = np.random.default_rng(seed)
    rows: list[_Row] = []
    for module, measure in (("fuzzylite", lambda: _fuzzylite_rows(rb, rng, reps)),
                            ("simpful", lambda: _simpful_rows(rb, rng, reps, rb.resolution))):
        if importlib.util.find_spec(module) is None:
            rows.append((f"{module}: not installed", "-", "-", "-"))
        else:
            rows += measure()
    return rows
