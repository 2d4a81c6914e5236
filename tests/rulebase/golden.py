"""Golden tables of the shipped rule bases: an input grid -> outputs in board and float mode.

Regenerate (after a deliberate change of a shipped rule base or of the arithmetic, and say
why in the commit) with::

    python -m tests.rulebase.golden

Columns: the inputs, then ``<output>.board`` and ``<output>.float`` for every output, then
``no_rule_fired.board`` / ``no_rule_fired.float`` (space-separated output names). Numbers
are Python reprs, so they read back exactly.
"""

from __future__ import annotations

import csv
import itertools
from pathlib import Path

import numpy as np

from fuzzynav.fuzzy.model import Mode, RuleBase
from fuzzynav.rulebase.loader import load_rulebase

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "data" / "golden"

#: The grid of every table: values per input, crossed (out-of-range values test clipping).
GRIDS: dict[str, dict[str, list[float]]] = {
    "tipping": {
        "service": [-1.0, *map(float, range(11)), 12.5],
        "food": [*map(float, range(11)), 11.0],
    },
    "avoid": {
        "front": [0.2, 0.7, 1.25, 2.0, 3.5, 5.0],
        "left": [0.3, 1.0, 3.0],
        "right": [0.3, 1.0, 3.0],
        "back": [0.3, 2.0],
        "goal_bearing": [-150.0, -20.0, 0.0, 12.5, 45.0, 170.0],
    },
}


def rulebase(name: str) -> RuleBase:
    return load_rulebase(ROOT / "rulebases" / f"{name}.yaml")


def grid_columns(name: str) -> dict[str, np.ndarray]:
    """The crossed grid as input columns, in the rule base's input order."""
    grid = GRIDS[name]
    rows = list(itertools.product(*grid.values()))
    return {n: np.array([r[k] for r in rows]) for k, n in enumerate(grid)}


def compute(name: str) -> tuple[list[str], list[list[str]]]:
    """(header, rows as text) of the golden table, from the engine."""
    rb = rulebase(name)
    cols = grid_columns(name)
    results = {mode: rb.engine(mode).infer_batch(cols) for mode in (Mode.BOARD, Mode.FLOAT)}
    header = [*cols]
    for out in rb.outputs:
        header += [f"{out}.board", f"{out}.float"]
    header += ["no_rule_fired.board", "no_rule_fired.float"]
    n = len(next(iter(cols.values())))
    rows = []
    for i in range(n):
        row = [repr(float(cols[c][i])) for c in cols]
        for out in rb.outputs:
            row += [repr(float(results[m].outputs[out][i])) for m in (Mode.BOARD, Mode.FLOAT)]
        row += [" ".join(o for o in rb.outputs if results[m].no_rule_fired[o][i])
                for m in (Mode.BOARD, Mode.FLOAT)]
        rows.append(row)
    return header, rows


def read(name: str) -> tuple[list[str], list[list[str]]]:
    with (GOLDEN / f"{name}.csv").open(newline="", encoding="utf-8") as handle:
        table = list(csv.reader(handle))
    return table[0], table[1:]


def write(name: str) -> Path:
    header, rows = compute(name)
    path = GOLDEN / f"{name}.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(rows)
    return path


if __name__ == "__main__":
    for table in GRIDS:
        print(f"wrote {write(table)}")
