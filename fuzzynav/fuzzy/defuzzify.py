"""Centroid defuzzification of the max-min aggregate, tabulated at compile time.

For one output with term tables ``mu[t, k]`` (grades over the universe samples ``k``) and
activations ``a[t]``, the aggregate is ``agg[k] = max_t min(a[t], mu[t, k])`` and the centroid
``sum_k x[k] agg[k] / sum_k agg[k]``. Both sums are computed without building ``agg``:

* ``FloatCentroid`` (level sets). ``agg[k] = integral over l of [agg[k] >= l]``. Sorting the
  activations a(1) >= a(2) >= ..., the terms with ``a[t] >= l`` for l in (a(j+1), a(j)] are the
  top j, a set S, so ``sum_k agg[k] = sum_j G_S(a(j)) - G_S(a(j+1))`` with
  ``G_S(a) = sum_k min(a, M_S[k])`` and ``M_S = max over S of mu``. ``G_S`` is piecewise linear
  with breaks at the grade values; it is tabulated per subset S as ``D0 + a * D1`` between
  consecutive grade values (likewise the x-weighted sum). Exact up to float summation order.
* ``BoardCentroid`` (support groups). Integer grades are 0 beyond each term's support, so each
  element depends only on the few terms nonzero there. Elements are grouped by those terms; a
  group of n terms gets a table over all (2^bits)^n activation combinations holding its exact
  integer (sum agg, sum k agg), packed in one int64. A centroid is one lookup per group.

Both fall back to the direct definition when a table would be too large.
"""

from __future__ import annotations

from bisect import bisect_left
from collections.abc import Callable, Sequence
from operator import itemgetter
from typing import TYPE_CHECKING, Any, TypeAlias

import numpy as np
import numpy.typing as npt

from fuzzynav._types import FloatArray, IntArray

if TYPE_CHECKING:
    from fuzzynav.fuzzy.exact import ExactCentroid

_Array: TypeAlias = npt.NDArray[Any]

__all__ = ["BoardCentroid", "Centroid", "FloatCentroid", "centroid_direct"]

MAX_LEVEL_TABLE = 1 << 18     # float: subsets x breaks entries per output
MAX_GROUP_KEY_BITS = 12      # board: a merged support group's table has <= 2^12 entries ...
MAX_SINGLE_KEY_BITS = 16     # ... unless one element alone needs up to 2^16


def centroid_direct(acts: _Array, grades: _Array, xs: _Array) -> tuple[_Array, _Array]:
    """(sum agg, sum x agg) of the aggregate, by the definition; ``acts`` is (T,) or (N, T).

    Integer inputs give exact integer sums (the board); floats give float sums.
    """
    a = np.atleast_2d(acts)
    dtype = np.result_type(a, grades, xs)
    den = np.zeros(a.shape[0], dtype=dtype)
    num = np.zeros(a.shape[0], dtype=dtype)
    for start in range(0, a.shape[0], 2048):     # bounded memory: (chunk, T, K)
        blk = a[start:start + 2048]
        agg = np.minimum(blk[:, :, None], grades[None, :, :]).max(axis=1)
        den[start:start + 2048] = agg.sum(axis=1)
        num[start:start + 2048] = agg @ xs
    return den, num


def _envelopes(grades: FloatArray) -> FloatArray:
    """Row S (a bitmask of terms) = max over the terms in S of ``grades`` (row 0 = zeros)."""
    env = np.zeros((1, grades.shape[1]))
    for row in grades:
        env = np.concatenate([env, np.maximum(env, row)])
    return env


class FloatCentroid:
    """Centroid over float samples ``xs`` of terms ``grades[t, k]`` in [0, 1]."""

    def __init__(self, grades: FloatArray, xs: FloatArray) -> None:
        self.grades = np.ascontiguousarray(grades, dtype=np.float64)
        self.xs = np.ascontiguousarray(xs, dtype=np.float64)
        self.lo, self.hi = float(self.xs[0]), float(self.xs[-1])     # the output's range
        n_terms, n_samples = self.grades.shape
        breaks = np.unique(np.concatenate([self.grades.ravel(), [0.0, 1.0]]))
        self.tabulated = (1 << n_terms) * (breaks.size + 1) <= MAX_LEVEL_TABLE
        if not self.tabulated:
            return
        env = _envelopes(self.grades)
        order = np.argsort(env, axis=1, kind="stable")
        m_sorted = np.take_along_axis(env, order, axis=1)
        x_sorted = self.xs[order]
        zero = np.zeros((env.shape[0], 1))
        cum_m = np.hstack([zero, np.cumsum(m_sorted, axis=1)])
        cum_xm = np.hstack([zero, np.cumsum(x_sorted * m_sorted, axis=1)])
        cum_x = np.hstack([zero, np.cumsum(x_sorted, axis=1)])
        idx = np.stack([np.searchsorted(m_sorted[s], breaks, side="left")
                        for s in range(env.shape[0])])
        rows = np.arange(env.shape[0])[:, None]
        # For a in (breaks[i-1], breaks[i]]: G(a) = d0 + a d1, H(a) = n0 + a n1.
        self._d0 = cum_m[rows, idx]
        self._d1 = (n_samples - idx).astype(np.float64)
        self._n0 = cum_xm[rows, idx]
        self._n1 = cum_x[:, -1:] - cum_x[rows, idx]
        self._breaks = breaks
        self._search = _BucketSearch(breaks)
        self._breaks_list = breaks.tolist()
        self._rows: dict[int, list[tuple[float, float, float, float]]] = {}
        self._n_terms = n_terms

    def scalar(self, acts: Sequence[float]) -> tuple[float, float]:
        """(sum agg, sum x agg) for one row of activations (one per term)."""
        if not self.tabulated:
            d, n = centroid_direct(np.asarray(acts, dtype=np.float64), self.grades, self.xs)
            return float(d[0]), float(n[0])
        active = [(a, t) for t, a in enumerate(acts) if a > 0.0]
        if not active:
            return 0.0, 0.0
        active.sort(reverse=True)
        # Telescoped: sum over j of G_{S_j}(a_j) - G_{S_(j-1)}(a_j), S_0 = {} (G = 0).
        breaks, rows, n_terms = self._breaks_list, self._rows, self._n_terms
        den = num = 0.0
        subset = 0
        for a, t in active:
            key = subset * n_terms + t
            d0, d1, n0, n1 = (rows.get(key) or self._row(subset, t))[bisect_left(breaks, a)]
            den += d0 + a * d1
            num += n0 + a * n1
            subset |= 1 << t
        return den, num

    def _row(self, subset: int, term: int) -> list[tuple[float, float, float, float]]:
        """Per break, (d0, d1, n0, n1) of G_{S + t} - G_S as Python floats (on first use)."""
        bigger = subset | 1 << term
        cols = [(table[bigger] - table[subset]).tolist()
                for table in (self._d0, self._d1, self._n0, self._n1)]
        row = list(zip(*cols, strict=True))
        self._rows[subset * self._n_terms + term] = row
        return row

    def batch(self, acts_tn: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(sum agg, sum x agg) per column of ``acts_tn`` (T terms, N rows)."""
        acts = np.ascontiguousarray(acts_tn.T)
        if not self.tabulated:
            return centroid_direct(acts, self.grades, self.xs)
        order = np.argsort(-acts, axis=1, kind="stable")
        # Columns beyond the most terms active in any row are all zero: drop them.
        n_active = int((acts > 0.0).sum(axis=1).max(initial=0))
        order = order[:, :max(n_active, 1)]
        a_cur = np.take_along_axis(acts, order, axis=1)
        subset = np.cumsum(np.left_shift(1, order), axis=1)
        i_cur = self._search.left(a_cur)
        a_nxt = np.zeros_like(a_cur)
        a_nxt[:, :-1] = a_cur[:, 1:]
        i_nxt = np.zeros_like(i_cur)
        i_nxt[:, :-1] = i_cur[:, 1:]
        width = self._breaks.size
        cur = subset * width + i_cur
        nxt = subset * width + i_nxt
        d0, d1, n0, n1 = (t.ravel() for t in (self._d0, self._d1, self._n0, self._n1))
        den = (d0[cur] + a_cur * d1[cur]) - (d0[nxt] + a_nxt * d1[nxt])
        num = (n0[cur] + a_cur * n1[cur]) - (n0[nxt] + a_nxt * n1[nxt])
        return den.sum(axis=1), num.sum(axis=1)


class _BucketSearch:
    """``searchsorted(breaks, a, "left")`` for many a in [0, 1], without binary search.

    numpy's searchsorted costs ~35 ns per unsorted query (branch misses); here [0, 1] is cut
    into 2^m buckets (exact: a * 2^m is exact), each bucket knows how many breaks lie below it,
    and at most ``depth`` comparisons finish the count.
    """

    def __init__(self, breaks: FloatArray) -> None:
        n_buckets = 1 << max(4, int(4 * breaks.size - 1).bit_length())
        self._scale = float(n_buckets)
        edges = np.arange(n_buckets + 2, dtype=np.float64) / n_buckets
        self._below = np.searchsorted(breaks, edges, side="left")    # breaks < bucket start
        self.depth = int(np.max(np.diff(self._below)))
        self._padded = np.concatenate([breaks, np.full(self.depth + 1, np.inf)])

    def left(self, a: FloatArray) -> IntArray:
        idx = self._below[(a * self._scale).astype(np.intp)]
        out = idx.copy()
        for m in range(self.depth):
            out += self._padded[idx + m] < a
        return out


class BoardCentroid:
    """Centroid over element indices of integer term grades ``grades[t, k]`` in 0..max_grade.

    ``scalar``/``batch`` return (sum agg, sum k agg) as exact integers; the caller maps the
    element index to the universe (x = lo + k step).
    """

    def __init__(self, grades: IntArray, max_grade: int) -> None:
        self.grades = np.ascontiguousarray(grades, dtype=np.int64)
        self.bits = max(1, max_grade.bit_length())
        n_elements = self.grades.shape[1]
        self._den_bits = int(n_elements * max_grade).bit_length() + 1
        self._den_mask = (1 << self._den_bits) - 1
        groups = _support_groups(self.grades, max(1, MAX_GROUP_KEY_BITS // self.bits),
                                 MAX_SINGLE_KEY_BITS // self.bits)
        self.tabulated = groups is not None
        self._groups: list[tuple[tuple[int, ...], IntArray]] = []
        if groups is not None:
            self._groups = [(terms, self._group_table(terms, elems)) for terms, elems in groups]
        self._group_lists = [(terms, table.tolist()) for terms, table in self._groups]

    def _group_table(self, terms: tuple[int, ...], elements: list[int]) -> IntArray:
        levels = 1 << self.bits
        combos = np.indices((levels,) * len(terms)).reshape(len(terms), -1)  # [t, key] ...
        # ... key = sum a_t << (bits * position): the first term is the least significant.
        combos = combos[::-1]
        g = self.grades[np.ix_(terms, elements)]                    # (n, m)
        agg = np.minimum(combos[:, :, None], g[:, None, :]).max(axis=0)   # (keys, m)
        den = agg.sum(axis=1)
        num = agg @ np.asarray(elements, dtype=np.int64)
        return np.asarray((num << self._den_bits) | den, dtype=np.int64)

    @property
    def unpack_params(self) -> tuple[int, int]:
        """(mask, shift): a sum of table entries t holds (t & mask, t >> shift)."""
        return self._den_mask, self._den_bits

    def code_tables(self, term_lanes: Sequence[int], codes: Sequence[int]
                    ) -> list[tuple[Callable[[Sequence[int]], Any], dict[Any, int]]]:
        """The group tables keyed by activation *codes* read straight from a lane view:
        ``sum(table[getter(view)])`` is the packed (sum agg, sum k agg). ``term_lanes[t]`` is
        the view index holding term t's code; ``codes[g]`` the code of grade g."""
        code_of = np.asarray(codes, dtype=np.uint64)
        levels = 1 << self.bits
        out: list[tuple[Callable[[Sequence[int]], Any], dict[Any, int]]] = []
        for terms, table in self._groups:
            combos = np.indices((levels,) * len(terms)).reshape(len(terms), -1)[::-1]
            valid = (combos < len(codes)).all(axis=0)     # grades beyond max never occur
            keys = [code_of[row[valid]].tolist() for row in combos]
            lanes = [term_lanes[t] for t in terms]
            if len(terms) == 1:
                keys, lanes = keys * 2, lanes * 2            # itemgetter of one is no tuple
            out.append((itemgetter(*lanes), dict(zip(zip(*keys, strict=True), table[valid].tolist(),
                                                        strict=True))))
        return out

    def scalar(self, acts: Sequence[int]) -> tuple[int, int]:
        if not self.tabulated:
            den, num = self._direct(np.asarray([acts], dtype=np.int64))
            return int(den[0]), int(num[0])
        bits = self.bits
        total = 0
        for terms, table in self._group_lists:
            key = 0
            for shift, t in enumerate(terms):
                key |= acts[t] << (bits * shift)
            total += table[key]
        return total & self._den_mask, total >> self._den_bits

    def batch(self, acts: IntArray) -> tuple[IntArray, IntArray]:
        """Exact integer (sum agg, sum k agg) per column of ``acts`` (T terms, N rows)."""
        if not self.tabulated:
            return self._direct(np.ascontiguousarray(acts.T))
        total = np.zeros(acts.shape[1], dtype=np.int64)
        for terms, table in self._groups:
            key = acts[terms[0]].astype(np.intp)
            for shift, t in enumerate(terms[1:], start=1):
                key |= acts[t].astype(np.intp) << (self.bits * shift)
            total += table[key]
        return total & self._den_mask, total >> self._den_bits

    def _direct(self, acts: IntArray) -> tuple[IntArray, IntArray]:
        elements = np.arange(self.grades.shape[1], dtype=np.int64)
        return centroid_direct(acts.astype(np.int64), self.grades, elements)


Centroid: TypeAlias = "FloatCentroid | BoardCentroid | ExactCentroid | None"


def _support_groups(grades: IntArray, merge_terms: int, single_terms: int
                    ) -> list[tuple[tuple[int, ...], list[int]]] | None:
    """Merge elements by the terms nonzero there into groups of few terms (None: too many).

    Groups are merged while their union has at most ``merge_terms`` terms; an element whose
    own support has more (up to ``single_terms``) keeps a group of its own.
    """
    supports: dict[frozenset[int], list[int]] = {}
    for k in range(grades.shape[1]):
        terms = frozenset(np.flatnonzero(grades[:, k]).tolist())
        if terms:
            supports.setdefault(terms, []).append(k)
    if any(len(s) > single_terms for s in supports):
        return None
    merged: list[tuple[set[int], list[int]]] = []
    for terms in sorted(supports, key=lambda s: (-len(s), sorted(s))):
        fits = [g for g in merged if len(g[0] | terms) <= max(merge_terms, len(g[0]))]
        if fits:
            best = min(fits, key=lambda g: len(g[0] | terms))
            best[0].update(terms)
            best[1].extend(supports[terms])
        else:
            merged.append((set(terms), list(supports[terms])))
    return [(tuple(sorted(t)), sorted(e)) for t, e in merged]
