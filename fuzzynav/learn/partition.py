"""Data-driven partitions, and the arithmetic a learner shares with the engine.

A variable with ``terms: N`` gets N terms peaking at the centres of a one-dimensional
k-means of its training values (Lloyd's iterations from the quantiles, so deterministic):
where the examples crowd, the terms are narrow. Centres are kept at least ``min_gap`` apart
(on the board, two elements, so that every term has its own peak after quantisation).

`memberships` grades examples the way the chosen arithmetic does: in board mode the value
is quantised to its element and the grade rounded to the chip's levels, as
`fuzzynav.fuzzy.board` does (its formulas are imported, not re-typed).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.fuzzy.arithmetic import round_half_up
from fuzzynav.fuzzy.membership import MembershipFunction
from fuzzynav.fuzzy.model import BoardConfig, Mode

__all__ = ["kmeans_centres", "memberships", "min_gap", "spread"]

_ITERATIONS = 50


def min_gap(lo: float, hi: float, mode: Mode, board: BoardConfig) -> float:
    """The least distance between two centres: two board elements, or 1/200 of the range."""
    span = hi - lo
    return 2.0 * span / (board.elements - 1) if mode is Mode.BOARD else span / 200.0


def kmeans_centres(values: FloatArray, n: int, lo: float, hi: float, gap: float) -> list[float]:
    """n increasing centres in [lo, hi] for ``values`` (module docstring)."""
    x = np.sort(np.clip(np.asarray(values, dtype=np.float64), lo, hi))
    centres = np.quantile(x, (np.arange(n) + 0.5) / n)
    for _ in range(_ITERATIONS):
        edges = (centres[1:] + centres[:-1]) / 2.0
        groups = np.searchsorted(edges, x)
        sums = np.bincount(groups, weights=x, minlength=n)
        counts = np.bincount(groups, minlength=n)
        moved = np.where(counts > 0, sums / np.maximum(counts, 1), centres)
        if np.allclose(moved, centres, rtol=0.0, atol=1e-12):
            break
        centres = moved
    return spread(list(centres), lo, hi, gap)


def spread(centres: list[float], lo: float, hi: float, gap: float) -> list[float]:
    """``centres`` sorted and pushed apart to at least ``gap``, inside [lo, hi]."""
    c = sorted(float(v) for v in centres)
    gap = min(gap, (hi - lo) / max(len(c) - 1, 1))
    for k in range(len(c)):                         # forward: at least gap above the last
        c[k] = max(c[k], lo + k * gap, c[k - 1] + gap if k else lo)
    for k in range(len(c) - 1, -1, -1):             # backward: room for those above
        top = hi - (len(c) - 1 - k) * gap
        c[k] = min(c[k], top, c[k + 1] - gap if k + 1 < len(c) else hi)
    return c


def memberships(x: FloatArray, lo: float, hi: float, terms: Mapping[str, MembershipFunction],
                *, mode: Mode, board: BoardConfig) -> FloatArray:
    """(rows, terms) grades of the values ``x`` in ``terms``, in ``mode``'s arithmetic."""
    xc = np.clip(np.asarray(x, dtype=np.float64), lo, hi)
    if mode is not Mode.BOARD:
        return np.column_stack([mf(xc) for mf in terms.values()])
    last = board.elements - 1
    k = np.floor((xc - lo) * last / (hi - lo) + 0.5)
    xq = np.linspace(lo, hi, board.elements)[np.clip(k, 0, last).astype(np.int64)]
    top = board.max_grade
    return np.column_stack([round_half_up(mf(xq) * top) / top for mf in terms.values()])
