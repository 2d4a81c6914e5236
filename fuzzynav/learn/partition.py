"""Data-driven partitions, and the arithmetic a learner shares with the engine.

A variable with ``terms: N`` gets N terms peaking at the centres of a one-dimensional
k-means of its training values (Lloyd's iterations from quantiles, so deterministic):
where the examples crowd, the terms are narrow. Centres are kept at least ``min_gap`` apart
(on the board, two elements, so that every term has its own peak after quantisation).
When the targets are classes (`fuzzynav.learn.loss`), an input's N - 1 crossovers are put
at the thresholds that best separate the classes along it instead (`class_thresholds`:
greedy binary splits by information gain, as a decision tree grows on one input), each
crossover ``min_gap`` wide: the terms start where the classes change.

`memberships` grades examples the way the chosen arithmetic does, by asking the engine
(in board mode the value is quantised to its element and the grade rounded to the chip's
levels).
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np

from fuzzynav._types import FloatArray, IntArray
from fuzzynav.fuzzy.model import BoardConfig, Consequent, Is, Mode, Rule, RuleBase

__all__ = ["class_thresholds", "kmeans_centres", "memberships", "min_gap", "spread"]

_ITERATIONS = 50


def min_gap(lo: float, hi: float, mode: Mode, board: BoardConfig) -> float:
    """The least distance between two centres: two board elements, or 1/200 of the range."""
    span = hi - lo
    return 2.0 * span / (board.elements - 1) if mode is Mode.BOARD else span / 200.0


def kmeans_centres(values: FloatArray, n: int, lo: float, hi: float, gap: float) -> list[float]:
    """n increasing centres in [lo, hi] for ``values`` (module docstring)."""
    x = np.sort(np.clip(np.asarray(values, dtype=np.float64), lo, hi))
    # started from quantiles of the distinct values: a few values repeated many times
    # (discrete targets) each get a centre of their own
    centres = np.quantile(np.unique(x), (np.arange(n) + 0.5) / n)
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


def memberships(x: FloatArray, name: str, rb: RuleBase) -> FloatArray:
    """(rows, terms) grades of input ``name`` of ``rb`` at the values ``x``, exactly as
    ``rb``'s engine grades them in its own arithmetic (on the board: quantised input,
    rounded grade): the firing strengths of a probe rule base of one rule per term."""
    var = rb.inputs[name]
    out = next(iter(rb.outputs.values()))
    then = (Consequent(out.name, next(iter(out.terms))),)
    probe = dataclasses.replace(
        rb, inputs={name: var}, rules=tuple(Rule(Is(name, t), then) for t in var.terms),
        outputs={out.name: dataclasses.replace(out, relative_to=None)}, blocks=())
    return probe.engine().firing_batch({name: np.asarray(x, dtype=np.float64)})


def class_thresholds(values: FloatArray, labels: IntArray, n: int, lo: float, hi: float, *,
                     candidates: int) -> list[float]:
    """n thresholds along one input by greedy information gain (module docstring).

    Candidates are the ``candidates`` - 1 midpoints of an even grid of the range (the
    board's elements); a split that gains nothing falls back to the median of the most
    populous segment, so n thresholds always come back (sorted).
    """
    x = np.clip(np.asarray(values, dtype=np.float64), lo, hi)
    grid = lo + (np.arange(candidates - 1) + 0.5) * (hi - lo) / (candidates - 1)
    bins = np.searchsorted(grid, x)                     # the grid cell of each value
    k = int(labels.max()) + 1
    counts = np.zeros((candidates, k))
    np.add.at(counts, (bins, labels), 1.0)
    chosen: list[int] = []
    for _ in range(n):
        cut = _best_cut(counts, chosen)
        chosen.append(cut)
    return sorted(float(grid[c]) for c in chosen)


def _best_cut(counts: FloatArray, chosen: list[int]) -> int:
    """The grid cut (cut c splits cells <= c from > c) of largest gain, given ``chosen``."""
    edges = [-1, *sorted(chosen), len(counts) - 1]
    best, best_gain, fallback, most = -1, 0.0, -1, -1.0
    for a, b in itertools.pairwise(edges):
        seg = counts[a + 1:b + 1]
        total = seg.sum()
        if total > most and b - a > 1:
            cum = np.cumsum(seg.sum(axis=1))
            fallback, most = a + 1 + int(np.searchsorted(cum, total / 2.0)), total
            fallback = min(fallback, b - 1)
        left = np.cumsum(seg, axis=0)[:-1]
        right = seg.sum(axis=0) - left
        gain = _entropy(seg.sum(axis=0)[None, :]) * total - _entropy(left) * left.sum(axis=1) \
            - _entropy(right) * right.sum(axis=1)
        for j in np.argsort(-gain, kind="stable")[:1]:
            if gain[j] > best_gain + 1e-9 and a + 1 + j not in chosen:
                best, best_gain = a + 1 + int(j), float(gain[j])
    if best >= 0:
        return best
    free = [c for c in range(len(counts) - 1) if c not in chosen]
    return fallback if fallback >= 0 and fallback not in chosen else free[len(free) // 2]


def _entropy(counts: FloatArray) -> FloatArray:
    total = counts.sum(axis=1, keepdims=True)
    p = np.divide(counts, total, out=np.zeros_like(counts), where=total > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(p > 0, -p * np.log2(p), 0.0)
    return np.asarray(terms.sum(axis=1))
