"""The exact float centroid of a max-min aggregate of piecewise-linear terms.

The aggregate is ``agg(x) = max_t min(a_t, mu_t(x))``. As in `defuzzify.FloatCentroid`
(level sets), with the activations sorted a(1) >= a(2) >= ... and S_j the top j terms,

    integral agg = sum_j G_{S_j}(a(j)) - G_{S_j}(a(j+1)),  G_S(a) = integral min(a, M_S(x)) dx

(likewise H_S for the x-moment), M_S = max over S of mu. Here the integrals are exact: the
terms are taken piecewise linear between *knots* (their break points, both range ends, the
crossings of every pair of terms, and for a curve ``resolution`` samples: the one
approximation), so every envelope M_S is linear between knots and, on each interval between
consecutive grade values, G_S is a quadratic and H_S a cubic in a. Those polynomials are
tabulated per subset S at compile time (from exact values at 4 levels of each interval), so
one row costs what the sampled centroid costs. A vertical edge (a trapezoid's a == b, a
rectangle, points with one x twice) is a zero-width step between its two limits.
"""

from __future__ import annotations

from bisect import bisect_left
from collections.abc import Sequence
from types import ModuleType
from typing import Any

import numpy as np

from fuzzynav._types import FloatArray, IntArray
from fuzzynav.fuzzy.defuzzify import MAX_LEVEL_TABLE, _BucketSearch, _envelopes

try:
    from fuzzynav.fuzzy import _cfuzzy as cfuzzy
except ImportError:  # a source tree without its build step: the numpy batch
    cfuzzy = None  # type: ignore[assignment]

__all__ = ["ExactCentroid", "curve_knots", "knots", "level_integrals"]

# Fit a cubic in t in [0, 1] through its values at t = 0, 1/3, 2/3, 1.
_NODES = np.array([0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0])
_FIT = np.linalg.inv(np.vander(_NODES, 4, increasing=True))


def curve_knots(mf: Any, lo: float, hi: float, resolution: int) -> FloatArray:
    """Where a term is taken linear in between: its break points inside [lo, hi] and the
    ends, and for a curve also ``resolution`` even samples (its interpolant's points)."""
    pts = {lo, hi, *(b for b in mf.breakpoints() if lo < b < hi)}
    if not mf.linear:
        pts.update(np.linspace(lo, hi, resolution).tolist())
    return np.array(sorted(pts))


def _values(mf: Any, xs: FloatArray, own: FloatArray) -> FloatArray:
    """Grades at ``xs``: exact for a piecewise-linear term, else its interpolant through
    its own knots ``own`` (so a curve's shape never depends on the other terms)."""
    if mf.linear:
        return np.asarray(np.clip(mf(xs), 0.0, 1.0), dtype=np.float64)
    return np.asarray(np.interp(xs, own, np.clip(mf(own), 0.0, 1.0)), dtype=np.float64)


def knots(terms: Sequence[Any], lo: float, hi: float, resolution: int
          ) -> tuple[FloatArray, FloatArray]:
    """(xs, grades[t, k]): knots over [lo, hi] between which every term is linear."""
    own = [curve_knots(mf, lo, hi, resolution) for mf in terms]
    xs = np.unique(np.concatenate(own))
    left = np.nextafter(xs, -np.inf)
    right = np.nextafter(xs, np.inf)
    rows_l = np.stack([_values(mf, left, k) for mf, k in zip(terms, own, strict=True)])
    rows_r = np.stack([_values(mf, right, k) for mf, k in zip(terms, own, strict=True)])
    rows_c = np.stack([_values(mf, xs, k) for mf, k in zip(terms, own, strict=True)])
    # A jump (left and right limits apart) becomes two knots at one x.
    jump = np.asarray((np.abs(rows_l - rows_r) > 1e-9).any(axis=0), dtype=bool)
    jump[[0, -1]] = False
    out_x, out_g = [], []
    for k, x in enumerate(xs):
        if jump[k]:
            out_x += [x, x]
            out_g += [np.where(np.abs(rows_l[:, k] - rows_c[:, k]) < 1e-9, rows_c[:, k],
                               rows_l[:, k]),
                      np.where(np.abs(rows_r[:, k] - rows_c[:, k]) < 1e-9, rows_c[:, k],
                               rows_r[:, k])]
        else:
            out_x.append(x)
            out_g.append(rows_c[:, k])
    return _with_crossings(np.array(out_x), np.array(out_g).T)


def _with_crossings(xs: FloatArray, grades: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Add a knot wherever two terms cross between knots (values by linear interpolation,
    exact there since both are linear)."""
    new_x: list[float] = []
    n_terms = grades.shape[0]
    for i in range(n_terms):
        for j in range(i + 1, n_terms):
            d = grades[i] - grades[j]
            cross = np.flatnonzero(d[:-1] * d[1:] < 0.0)
            frac = d[cross] / (d[cross] - d[cross + 1])
            new_x += (xs[cross] + frac * (xs[cross + 1] - xs[cross])).tolist()
    if not new_x:
        return xs, grades
    seg = np.searchsorted(xs, new_x, side="right") - 1
    seg = np.clip(seg, 0, xs.size - 2)
    width = xs[seg + 1] - xs[seg]
    frac = np.where(width > 0, (np.asarray(new_x) - xs[seg]) / np.where(width > 0, width, 1),
                    0.0)
    extra = grades[:, seg] + frac * (grades[:, seg + 1] - grades[:, seg])
    all_x = np.concatenate([xs, new_x])
    all_g = np.concatenate([grades, extra], axis=1)
    order = np.argsort(all_x, kind="stable")
    return all_x[order], np.clip(all_g[:, order], 0.0, 1.0)


def level_integrals(env: FloatArray, xs: FloatArray, a: FloatArray
                    ) -> tuple[FloatArray, FloatArray]:
    """Exact (integral min(a, M), integral x min(a, M)) for a piecewise-linear M given by
    ``env`` at knots ``xs``, for every level in ``a`` (A,): two (A,) arrays. ``env`` may
    also be (A, K): one envelope per level."""
    rows = np.atleast_2d(env)
    p, q = rows[:, :-1], rows[:, 1:]
    u, v = xs[:-1][None, :], xs[1:][None, :]
    w = v - u
    lvl = a[:, None]
    low, high = np.minimum(p, q), np.maximum(p, q)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(high > low, w / np.where(high > low, high - low, 1.0), 0.0)
    below, above = lvl <= low, lvl >= high
    g_mid = -0.5 * s * lvl**2 + (w + s * low) * lvl - 0.5 * s * low**2
    g = np.where(below, lvl * w, np.where(above, 0.5 * w * (p + q), g_mid))
    h_below = 0.5 * lvl * (v**2 - u**2)
    h_above = w / 6.0 * (u * (2 * p + q) + v * (p + 2 * q))
    xa_up = u + s * (lvl - p)                     # rising: M < a on [u, xa]
    h_up = (xa_up - u) / 6.0 * (u * (2 * p + lvl) + xa_up * (p + 2 * lvl)) \
        + 0.5 * lvl * (v**2 - xa_up**2)
    xa_dn = v - s * (lvl - q)                     # falling: M < a on [xa, v]
    h_dn = 0.5 * lvl * (xa_dn**2 - u**2) \
        + (v - xa_dn) / 6.0 * (xa_dn * (2 * lvl + q) + v * (lvl + 2 * q))
    h = np.where(below, h_below, np.where(above, h_above, np.where(p < q, h_up, h_dn)))
    return g.sum(axis=1), h.sum(axis=1)


class ExactCentroid:
    """(sum agg, sum x agg) as exact integrals; the interface of `FloatCentroid`.

    ``compiled``: `batch` and `scalar` run the compiled kernel (`fuzzynav.fuzzy._cfuzzy`,
    where it was built and the subsets are tabulated): the bits of the numpy batch (without
    its temporaries) and of the Python row.
    """

    def __init__(self, terms: Sequence[Any], lo: float, hi: float, resolution: int, *,
                 compiled: bool = True) -> None:
        self.xs, self.grades = knots(terms, lo, hi, resolution)
        self.lo, self.hi = lo, hi
        n_terms = self.grades.shape[0]
        breaks = np.unique(np.concatenate([self.grades.ravel(), [0.0, 1.0]]))
        self.tabulated = (1 << n_terms) * breaks.size * 8 <= MAX_LEVEL_TABLE * 4
        self._n_terms = n_terms
        #: The compiled batch (None: numpy's), and its arguments after the activations.
        self.kernel: ModuleType | None = None
        self._row_table: object = None      # `scalar`'s tables in the kernel
        if not self.tabulated:      # `_direct` computes the same integrals row by row
            return
        self._breaks = breaks.tolist()
        width = np.diff(breaks)
        levels = (breaks[:-1, None] + width[:, None] * _NODES[None, :]).ravel()
        env = _envelopes(self.grades)
        # coef[S, i, 0:4] of G, [4:8] of H, cubic in t = (a - breaks[i-1]) / width.
        coef = np.zeros((env.shape[0], breaks.size, 8))
        # Every subset at every level in one call, in chunks of ~1e6 segment values.
        per = max(1, 1_000_000 // max(1, levels.size * self.xs.size))
        for first in range(1, env.shape[0], per):
            chunk = env[first:first + per]
            g, h = level_integrals(np.repeat(chunk, levels.size, axis=0), self.xs,
                                   np.tile(levels, chunk.shape[0]))
            shape = (chunk.shape[0], breaks.size - 1, 4)
            coef[first:first + per, 1:, :4] = g.reshape(shape) @ _FIT.T
            coef[first:first + per, 1:, 4:] = h.reshape(shape) @ _FIT.T
        self._coef = coef
        coef[..., 3] = 0.0      # G is quadratic on each interval: drop the cubic's fit noise
        self._tables = list(np.ascontiguousarray(coef.reshape(-1, 8).T))   # flat, per coef
        self._search = _BucketSearch(breaks)
        self._lower = np.concatenate([[0.0], breaks[:-1]])
        self._inv = np.concatenate([[1.0], np.where(width > 0, 1.0 / width, 0.0)])
        self._rows: dict[int, list[tuple[float, ...]]] = {}
        if compiled and cfuzzy is not None and 1 <= n_terms <= 30:
            self.kernel = cfuzzy
            search = self._search
            self._kernel_args = (n_terms, np.ascontiguousarray(coef.reshape(-1, 8)),
                                 search._below.astype(np.int64), search._padded,
                                 self._lower, self._inv, search._scale, search.depth)
            self._row_table = cfuzzy.row_table(n_terms, self._kernel_args[1], breaks,
                                               self._lower, self._inv)

    def _row(self, subset: int, term: int) -> list[tuple[float, ...]]:
        """Per break interval: (lower, 1/width, G and H coefficients of S + t minus S)."""
        diff = self._coef[subset | 1 << term] - self._coef[subset]
        # G is a quadratic in a (its cubic coefficient is fit noise): 3 coefficients.
        row = [(lo, inv, c[0], c[1], c[2], *c[4:])
               for lo, inv, c in zip(self._lower.tolist(), self._inv.tolist(), diff.tolist(),
                                     strict=True)]
        self._rows[subset * self._n_terms + term] = row
        return row

    def scalar(self, acts: Sequence[float]) -> tuple[float, float]:
        """(integral agg, integral x agg) for one row of activations."""
        if self._row_table is not None:      # the same operations in C (the same bits)
            return cfuzzy.centroid_row(self._row_table, acts)
        if not self.tabulated:
            den_a, num_a = self._direct(np.asarray([acts], dtype=np.float64))
            return float(den_a[0]), float(num_a[0])
        active = [(a, t) for t, a in enumerate(acts) if a > 0.0]
        if not active:
            return 0.0, 0.0
        active.sort(reverse=True)
        breaks, rows, n_terms = self._breaks, self._rows, self._n_terms
        den = num = 0.0
        subset = 0
        for act, t in active:
            a = min(act, 1.0)
            key = subset * n_terms + t
            lo, inv, g0, g1, g2, h0, h1, h2, h3 = (
                rows.get(key) or self._row(subset, t))[bisect_left(breaks, a)]
            x = (a - lo) * inv
            den += g0 + x * (g1 + x * g2)
            num += h0 + x * (h1 + x * (h2 + x * h3))
            subset |= 1 << t
        return den, num

    def batch(self, acts_tn: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(integral agg, integral x agg) per column of ``acts_tn`` (T terms, N rows)."""
        if self.kernel is not None:
            den, num = np.empty(acts_tn.shape[1]), np.empty(acts_tn.shape[1])
            if self.kernel.centroid_batch(np.ascontiguousarray(acts_tn, dtype=np.float64),
                                          *self._kernel_args, den, num) >= 0:
                return den, num     # (-1: a NaN or negative activation; numpy decides)
        acts = np.minimum(np.ascontiguousarray(acts_tn.T), 1.0)
        if not self.tabulated:
            return self._direct(acts)
        order = np.argsort(-acts, axis=1, kind="stable")
        n_active = int((acts > 0.0).sum(axis=1).max(initial=0))
        order = order[:, :max(n_active, 1)]
        a_cur = np.take_along_axis(acts, order, axis=1)
        a_nxt = np.zeros_like(a_cur)
        a_nxt[:, :-1] = a_cur[:, 1:]
        base = np.cumsum(np.left_shift(1, order), axis=1) * len(self._breaks)
        den_c, num_c = self._levels(base, a_cur)
        den_n, num_n = self._levels(base, a_nxt)
        return (den_c - den_n).sum(axis=1), (num_c - num_n).sum(axis=1)

    def _levels(self, base: IntArray, a: FloatArray) -> tuple[FloatArray, FloatArray]:
        """G and H of the subsets ``base // breaks`` at levels ``a`` (a = 0 gives 0: the
        coefficients of interval 0 are zero)."""
        i = self._search.left(a)
        x = (a - np.take(self._lower, i)) * np.take(self._inv, i)
        flat = base + i
        t = [np.take(table, flat) for table in self._tables]
        g = t[0] + x * (t[1] + x * t[2])
        h = t[4] + x * (t[5] + x * (t[6] + x * t[7]))
        return g, h

    def _direct(self, acts: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The telescoped level sums without tables: the envelope of the top j terms grows
        row by row (for outputs with too many terms to tabulate every subset)."""
        acts = np.minimum(acts, 1.0)
        order = np.argsort(-acts, axis=1, kind="stable")
        a_sorted = np.take_along_axis(acts, order, axis=1)
        env = np.zeros((acts.shape[0], self.xs.size))
        den, num = np.zeros(acts.shape[0]), np.zeros(acts.shape[0])
        for j in range(acts.shape[1]):
            if not (a_sorted[:, j] > 0.0).any():
                break
            env = np.maximum(env, self.grades[order[:, j]])
            nxt = a_sorted[:, j + 1] if j + 1 < acts.shape[1] else np.zeros(acts.shape[0])
            g1, h1 = level_integrals(env, self.xs, a_sorted[:, j])
            g0, h0 = level_integrals(env, self.xs, nxt)
            den += g1 - g0
            num += h1 - h0
        return den, num
