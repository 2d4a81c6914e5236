"""Benchmark the fuzzy engine against scikit-fuzzy, measured in the same run (issue 2).

    python benchmarks/bench_fuzzy.py [--quick] [--skfuzzy-compile]

A 40-rule, 5-input, 2-output obstacle rule base with 64-element universes (board elements and
float resolution both 64): single ``infer`` calls, ``infer_batch`` on 100,000 rows, and the
compile of a 250-rule base. Medians of repeats on one core. Requirements (issue 2): single call
board <= 20 us, float <= 40 us (also with inputs out of range: clipping costs nothing extra);
batch board >= 3e6 rows/s, float >= 5e5 rows/s; compile of 250 rules <= 50 ms.
``--skfuzzy-compile`` also times scikit-fuzzy building the 250-rule base (tens of seconds).

Like with like: every timed call, ours and scikit-fuzzy's, gets inputs never used before in
the run (fresh random rows, no cycling through a list), and before every repetition of a
timed loop our engine's memos are emptied (`_cold`: the alive-mask index lists of the rule
plan, the float centroid rows made on first use), so no repetition finds them warm from
the one before; scikit-fuzzy runs with cache=False. The board's centroid code tables are
built once per engine before any timing (a one-time build, timed by bench_rulebase_load).

A second table times the same rule base with other operators (issue 13: <= 2x the max-min
float figures, i.e. <= 80 us a call and >= 250,000 rows/s) in turns with max-min float, so
that both meet the same load, and gives the time ratio's median and range over the turns.
A third table times pyfuzzylite and simpful on the same
rule base in the same run, fresh inputs for each (benchmarks/_others.py), with their worst
difference to fuzzynav's float mode.
"""

from __future__ import annotations

import argparse
import functools
import os
import statistics
import time
import warnings
from collections.abc import Callable, Iterator
from dataclasses import replace

import numpy as np
from _table import print_table  # the script's own folder is on sys.path

from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.membership import Trapezoid, Triangle
from fuzzynav.fuzzy.model import (
    And,
    BoardConfig,
    Consequent,
    InputVariable,
    Is,
    Operators,
    OutputVariable,
    Rule,
    RuleBase,
)
from fuzzynav.fuzzy.operators import SNorm, TNorm

SEED = 20260101
# 1990 chips, as many as the rules take (the 250-rule base of 8 inputs needs dozens)
BOARD = BoardConfig(elements=64, grade_bits=4, rules_per_chip=102, inputs_per_chip=4,
                    outputs_per_chip=2, chips=200)


def _partition(lo: float, hi: float, names: list[str]) -> dict[str, Trapezoid | Triangle]:
    """Shoulders at the ends, triangles between: a Ruspini partition of [lo, hi]."""
    peaks = np.linspace(lo, hi, len(names)).tolist()
    terms: dict[str, Trapezoid | Triangle] = {}
    for k, name in enumerate(names):
        left = peaks[max(k - 1, 0)]
        right = peaks[min(k + 1, len(names) - 1)]
        if k == 0:
            terms[name] = Trapezoid(lo, lo, peaks[0], right)
        elif k == len(names) - 1:
            terms[name] = Trapezoid(left, peaks[-1], hi, hi)
        else:
            terms[name] = Triangle(left, peaks[k], right)
    return terms


def obstacle_rulebase(n_rules: int, *, n_inputs: int = 5, n_outputs: int = 2, n_terms: int = 3,
                      n_out_terms: int = 5, seed: int = SEED) -> RuleBase:
    """A deterministic obstacle-like rule base: sonar sectors, goal bearing, speed, heading."""
    rng = np.random.default_rng(seed)
    names = ["front", "left", "right", "back", "goal_bearing", "front_left", "front_right",
             "goal_distance"][:n_inputs]
    inputs = {}
    for name in names:
        lo, hi = (-180.0, 180.0) if name == "goal_bearing" else (0.0, 4.0)
        inputs[name] = InputVariable(name, lo, hi,
                                     _partition(lo, hi, [f"t{t}" for t in range(n_terms)]))
    out_ranges = [("speed", 0.0, 0.5), ("heading", -90.0, 90.0), ("turn_rate", -30.0, 30.0)]
    outputs = {name: OutputVariable(name, lo, hi,
                                    _partition(lo, hi, [f"o{t}" for t in range(n_out_terms)]),
                                    default=0.0)
               for name, lo, hi in out_ranges[:n_outputs]}
    rules = []
    for _ in range(n_rules):
        k = int(rng.integers(2, 5))
        chosen = rng.choice(n_inputs, size=min(k, n_inputs), replace=False)
        ant = And(tuple(Is(names[i], f"t{rng.integers(n_terms)}", bool(rng.random() < 0.1))
                        for i in chosen))
        outs = rng.choice(n_outputs, size=int(rng.integers(1, 3)), replace=False)
        cons = tuple(Consequent(list(outputs)[o], f"o{rng.integers(n_out_terms)}") for o in outs)
        rules.append(Rule(ant, cons, 1.0 if rng.random() < 0.8 else 0.7))
    return RuleBase("bench", inputs, outputs, tuple(rules), resolution=64, board=BOARD)


def _median_time(fn: Callable[[], object], repeats: int, number: int,
                 before: Callable[[], None] | None = None) -> float:
    """Median over ``repeats`` of the mean time of ``number`` calls [s]; ``before`` runs
    (untimed) before every repetition."""
    times = []
    for _ in range(repeats):
        if before is not None:
            before()
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return statistics.median(times)


def _rows(rb: RuleBase, n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    return {name: rng.uniform(v.lo, v.hi, n) for name, v in rb.inputs.items()}


def _skfuzzy_system(rb: RuleBase):  # type: ignore[no-untyped-def]
    import skfuzzy.control as ctrl

    ants = {}
    for name, v in rb.inputs.items():
        ants[name] = ctrl.Antecedent(np.linspace(v.lo, v.hi, 64), name)
        for term, mf in v.terms.items():
            ants[name][term] = mf(ants[name].universe)
    cons = {}
    for name, o in rb.outputs.items():
        cons[name] = ctrl.Consequent(np.linspace(o.lo, o.hi, 64), name)
        for term, mf in o.terms.items():
            cons[name][term] = mf(cons[name].universe)
    rules = []
    for rule in rb.rules:
        assert isinstance(rule.antecedent, And)
        lits = [~ants[x.variable][x.term] if x.negated else ants[x.variable][x.term]
                for x in rule.antecedent.operands if isinstance(x, Is)]
        ant = lits[0]
        for lit in lits[1:]:
            ant = ant & lit
        rules.append(ctrl.Rule(ant, [cons[c.variable][c.term] % rule.weight
                                     for c in rule.consequents]))
    # cache=False: otherwise scikit-fuzzy returns remembered results for repeated inputs.
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)


def _cold(eng: Engine) -> None:
    """Empty the engine's memos (results never change; only their speed-ups go)."""
    eng._plan._by_mask.clear()
    row = getattr(eng._arith, "_row", None)      # the general engine's alive rules
    if row is not None:
        row.memo.clear()
    for centroid in getattr(eng._arith, "centroids", ()):
        rows = getattr(centroid, "_rows", None)  # float centroids; board ones keep none
        if rows is not None:
            rows.clear()


def _skfuzzy_single(rb: RuleBase, rows: list[dict[str, float]]) -> float:
    sim = _skfuzzy_system(rb)
    it = iter(rows)  # each row once: fresh inputs for every call

    def call() -> None:
        for name, x in next(it).items():
            sim.input[name] = x
        sim.compute()

    return _median_time(call, repeats=5, number=5)


def _skfuzzy_batch_rate(rb: RuleBase, batches: list[dict[str, np.ndarray]]) -> float:
    sim = _skfuzzy_system(rb)
    it = iter(batches)  # a fresh batch each repetition

    def call() -> None:
        for name, x in next(it).items():
            sim.input[name] = x
        sim.compute()

    n = int(next(iter(batches[0].values())).shape[0])
    return n / _median_time(call, repeats=len(batches), number=1)


_Row = tuple[str, str, float, float, str]


def _single_call_s(eng: Engine, rows: list[dict[str, float]], reps: int) -> float:
    """Median time [s] of one ``eng.infer`` call, each of ``rows`` used once (at least
    5 x reps x 400 of them), the engine's memos emptied before every repetition."""
    it = iter(rows)
    return _median_time(lambda: eng.infer(next(it)), 5 * reps, 400, before=lambda: _cold(eng))


def _batch_s(eng: Engine, batches: list[dict[str, np.ndarray]]) -> float:
    """Median time [s] of one ``eng.infer_batch``, a fresh batch and cold memos each time."""
    it = iter(batches)
    return _median_time(lambda: eng.infer_batch(next(it)), len(batches), 1,
                        before=lambda: _cold(eng))


def _measure_calls(rb: RuleBase, reps: int) -> list[_Row]:
    """Single calls and 100,000-row batches in both modes, against scikit-fuzzy."""
    rng = np.random.default_rng(SEED)
    n_single = 5 * reps * 400

    def singles(n: int) -> list[dict[str, float]]:
        probe = _rows(rb, n, rng)
        return [{k: float(probe[k][i]) for k in rb.inputs} for i in range(n)]

    def outside(n: int) -> list[dict[str, float]]:
        # Every input outside its range half of the time (as sonar inputs are when
        # nothing echoes within the universe): clipping must cost nothing extra.
        wide = {name: rng.uniform(v.lo - (v.hi - v.lo), v.hi + (v.hi - v.lo), n)
                for name, v in rb.inputs.items()}
        return [{k: float(wide[k][i]) for k in rb.inputs} for i in range(n)]

    sk_single = _skfuzzy_single(rb, singles(25))
    sk_rows = _skfuzzy_batch_rate(rb, [_rows(rb, 300, rng) for _ in range(3)])
    table: list[_Row] = []
    for mode, need_us, need_rows in (("board", 20.0, 3e6), ("float", 40.0, 5e5)):
        eng = Engine(rb, mode)
        eng.infer(singles(1)[0])  # the one-time build of the board's centroid code tables
        for label, make in (("", singles), (", inputs out of range", outside)):
            t = _single_call_s(eng, make(n_single), reps)
            table.append((f"infer ({mode}){label} [us]", f"<= {need_us:g}", t * 1e6,
                          sk_single * 1e6, f"{sk_single / t:,.0f}x faster"))
        tb = _batch_s(eng, [_rows(rb, 100_000, rng) for _ in range(reps)])
        table.append((f"infer_batch ({mode}) [rows/s]", f">= {need_rows:,.0f}", 1e5 / tb,
                      sk_rows, f"{1e5 / tb / sk_rows:,.0f}x faster"))
    return table


#: Operator sets beyond max-min (the general float engine), each timed like max-min float.
OTHER_OPERATORS = {
    "product/prob. sum": Operators(conjunction=TNorm.ALGEBRAIC_PRODUCT,
                                   disjunction=SNorm.ALGEBRAIC_SUM,
                                   implication=TNorm.ALGEBRAIC_PRODUCT,
                                   aggregation=SNorm.ALGEBRAIC_SUM),
    "einstein/bounded sum": Operators(conjunction=TNorm.EINSTEIN_PRODUCT,
                                      disjunction=SNorm.EINSTEIN_SUM,
                                      implication=TNorm.MINIMUM,
                                      aggregation=SNorm.BOUNDED_SUM),
}


def _turns(engines: tuple[Engine, Engine], work: Callable[[Engine], None], turns: int
           ) -> tuple[list[float], list[float]]:
    """Times [s] of ``work`` on each engine, the two taking turns ``turns`` times (cold memos
    each time), so both meet the same load: under load the ratio is what can be read."""
    times: tuple[list[float], list[float]] = ([], [])
    for _ in range(turns):
        for k, eng in enumerate(engines):
            _cold(eng)
            t0 = time.perf_counter()
            work(eng)
            times[k].append(time.perf_counter() - t0)
    return times


def _measure_operators(rb: RuleBase, reps: int) -> list[_Row]:
    """The same rule base with other operators (float mode): issue 13 asks <= 2x the
    max-min float figures (its targets: <= 80 us a call, >= 250,000 rows/s), here timed in
    turns with max-min float (fresh rows for every call, cold memos for every turn), with
    the time ratio to max-min and its range over turns beside (information: max-min runs
    compiled, these sets on numpy)."""
    rng = np.random.default_rng(SEED + 1)
    max_min = Engine(rb, "float")
    table: list[_Row] = []
    for name, ops in OTHER_OPERATORS.items():
        engines = (max_min, Engine(replace(rb, operators=ops), "float"))
        probe = _rows(rb, 2 * 5 * reps * 400, rng)
        it = iter([{k: float(probe[k][i]) for k in rb.inputs} for i in range(10 * reps * 400)])

        def calls(eng: Engine, it: Iterator[dict[str, float]] = it) -> None:
            for _ in range(400):
                eng.infer(next(it))

        base, other = _turns(engines, calls, 5 * reps)
        ratios = [b / a for a, b in zip(base, other, strict=True)]
        table.append((f"infer (float, {name}) [us]", "<= 80 (2x 40)",
                      statistics.median(other) / 400 * 1e6,
                      statistics.median(base) / 400 * 1e6, _ratio(ratios)))
        batches = iter([_rows(rb, 100_000, rng) for _ in range(2 * reps)])

        def batch(eng: Engine, batches: Iterator[dict[str, np.ndarray]] = batches) -> None:
            eng.infer_batch(next(batches))

        base, other = _turns(engines, batch, reps)
        ratios = [b / a for a, b in zip(base, other, strict=True)]
        table.append((f"infer_batch (float, {name}) [rows/s]", ">= 250,000 (500,000 / 2)",
                      1e5 / statistics.median(other), 1e5 / statistics.median(base),
                      _ratio(ratios)))
    return table


def _ratio(ratios: list[float]) -> str:
    return (f"{statistics.median(ratios):.2f}x max-min "
            f"({min(ratios):.2f}-{max(ratios):.2f})")


def _measure_compile(reps: int, with_skfuzzy: bool) -> list[_Row]:
    """Compiling a 250-rule base (8 inputs x 5 terms, 3 outputs x 7 terms)."""
    big = obstacle_rulebase(250, n_inputs=8, n_outputs=3, n_terms=5, n_out_terms=7)
    sk_t = float("nan")
    if with_skfuzzy:          # build + first compute, as a user pays it
        t0 = time.perf_counter()
        sim = _skfuzzy_system(big)
        for name, v in big.inputs.items():
            sim.input[name] = (v.lo + v.hi) / 2
        sim.compute()
        sk_t = time.perf_counter() - t0
    table: list[_Row] = []
    for mode in ("board", "float"):
        tc = _median_time(functools.partial(Engine, big, mode), reps, 1)
        ratio = f"{sk_t / tc:,.0f}x faster" if with_skfuzzy else "-"
        table.append((f"compile 250 rules ({mode}) [ms]", "<= 50", tc * 1e3, sk_t * 1e3, ratio))
    return table


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    parser.add_argument("--skfuzzy-compile", action="store_true",
                        help="also time scikit-fuzzy building the 250-rule base (slow)")
    args = parser.parse_args()
    # scikit-fuzzy 0.5 calls np.maximum(a, b, out) positionally (deprecated in numpy 2).
    warnings.filterwarnings("ignore", category=DeprecationWarning, module="skfuzzy")
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    reps = 3 if args.quick else 7
    table = _measure_calls(obstacle_rulebase(40), reps)
    table += _measure_compile(reps, args.skfuzzy_compile)
    _print(table)
    print()
    print_table(("other operators, same rule base", "required", "fuzzynav",
                 "max-min float, in turns", "time ratio (range over turns)"),
                [(a, b, f"{c:,.1f}", f"{d:,.1f}", e)
                 for a, b, c, d, e in _measure_operators(obstacle_rulebase(40), reps)])
    _print_others(obstacle_rulebase(40), reps)


def _print(table: list[_Row]) -> None:
    print_table(("measure", "required", "fuzzynav", "scikit-fuzzy", "ratio"),
                [(a, b, f"{c:,.1f}", f"{d:,.1f}", e) for a, b, c, d, e in table])


def _print_others(rb: RuleBase, reps: int) -> None:
    from _others import measure_others

    print()
    print_table(("other libraries, same rule base", "one row [us]", "many rows",
                 "worst diff to fuzzynav float / range"), measure_others(rb, reps, SEED + 1))


if __name__ == "__main__":
    main()
