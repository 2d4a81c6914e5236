"""Load a 250-rule YAML rule base: parse, validate + build, compile; against plain YAML.

    python benchmarks/bench_rulebase_load.py [--repeats N]

Issue 2 asks load and compile of a 250-rule base <= 50 ms. The anchor, measured in the
same run, is the least any loader with this YAML library pays: ruamel.yaml's safe load
of the same text into plain data (no positions, no checks). Medians of repeats, one core.
Also timed, outside the requirement but paid once by whoever infers single rows: the first
`infer` of a fresh board engine, which builds the centroid tables keyed by lane codes
(batch-only use never builds them).
"""

from __future__ import annotations

import argparse
import itertools
import os
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

INPUTS = ("front", "left", "right", "back", "goal")
TERMS = ("near", "medium", "far")


def rulebase_text(n_rules: int = 250) -> str:
    """A board-sized file: 5 inputs x 3 terms, 2 outputs, ``n_rules`` 4-input rules."""
    lines = ["name: bench-250", "engine: {mode: board}",
             "board: {rules_per_chip: 102, chips: 200}", "inputs:"]
    for name in INPUTS:
        lines += [f"  {name}:", "    range: [0.0, 4.0]", "    terms:",
                  "      near: {trapezoid: [0.0, 0.0, 0.4, 1.0]}",
                  "      medium: {triangle: [0.5, 1.25, 2.0]}",
                  "      far: {trapezoid: [1.5, 2.5, 4.0, 4.0]}"]
    lines.append("outputs:")
    for name in ("speed", "turn"):
        lines += [f"  {name}:", "    range: [-1.0, 1.0]", "    default: 0.0", "    terms:",
                  "      neg: {triangle: [-1.0, -1.0, 0.0]}",
                  "      zero: {triangle: [-0.5, 0.0, 0.5]}",
                  "      pos: {triangle: [0.0, 1.0, 1.0]}"]
    lines.append("rules:")
    combos = itertools.product(range(len(INPUTS)), itertools.product(TERMS, repeat=4))
    for k, (skip, terms) in enumerate(itertools.islice(combos, n_rules)):
        used = [n for i, n in enumerate(INPUTS) if i != skip]
        ant = " and ".join(f"{n} is {t}" for n, t in zip(used, terms, strict=False))
        lines.append(f"  - if {ant} then speed is {('neg', 'zero', 'pos')[k % 3]} "
                     f"and turn is {('pos', 'neg', 'zero')[k % 3]}")
    return "\n".join(lines) + "\n"


def first_infer_s(rb: object, repeats: int) -> float:
    """Median time of the first single-row `infer` of a freshly compiled board engine."""
    row = {name: 1.3 for name in INPUTS}
    times = []
    for _ in range(repeats):
        engine = rb.engine("board")  # type: ignore[attr-defined]
        start = time.perf_counter()
        engine.infer(row)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def median_s(fn: Callable[[], object], repeats: int) -> float:
    fn()   # warm up imports and caches
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=9)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})

    from ruamel.yaml import YAML

    from fuzzynav.rulebase.loader import load_rulebase, rulebase_from_document
    from fuzzynav.yamlsource import load_document

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.yaml"
        text = rulebase_text()
        path.write_text(text, encoding="utf-8")
        doc = load_document(path)
        assert not isinstance(doc, list)
        rb = load_rulebase(path)
        lines = text.splitlines()
        anchor = median_s(lambda: YAML(typ="safe", pure=True).load(text), args.repeats)
        rows = [
            ("YAML with positions (yamlsource)", median_s(lambda: load_document(path),
                                                          args.repeats)),
            ("validate + build (loader)", median_s(
                lambda: rulebase_from_document(doc, lines=lines), args.repeats)),
            ("compile (board engine)", median_s(lambda: rb.engine("board"), args.repeats)),
            ("load + compile, total", median_s(lambda: load_rulebase(path).engine("board"),
                                               args.repeats)),
            ("first infer (its centroid tables)", first_infer_s(rb, args.repeats)),
        ]
    print(f"250-rule base, {len(text.splitlines())} lines; medians of {args.repeats}; "
          "requirement: load + compile <= 50 ms")
    print(f"{'step':<36}{'ours [ms]':>12}{'anchor [ms]':>14}{'ratio':>9}")
    for name, seconds in rows:
        print(f"{name:<36}{seconds * 1e3:>12.1f}{anchor * 1e3:>14.1f}"
              f"{seconds / anchor:>9.2f}")
    print("anchor: ruamel.yaml safe load of the same text (plain data, no positions, no checks)")


if __name__ == "__main__":
    main()
