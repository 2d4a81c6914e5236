"""The compiled float max-min kernel (`fuzzynav.fuzzy._cfuzzy`) against the numpy paths it
replaces, bit for bit (``==`` and the sign bits): `ExactCentroid.batch` on random outputs
(term counts 1 to 11, zero activations, ties, activations of exactly 1, above 1 and at the
break points), numpy's pairwise summation of the per-column differences (1 to 11 columns,
and up to 300 beside it), and the guards of its arguments. The kernel must be built (pip
install builds it; CI runs these tests)."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from fuzzynav.fuzzy import _cfuzzy
from fuzzynav.fuzzy.exact import ExactCentroid
from fuzzynav.fuzzy.membership import Gaussian, Term, Trapezoid, Triangle


def _terms(rng: np.random.Generator, n: int) -> list[Term]:
    """``n`` random terms over [0, 10]: up to 5, triangles, trapezoids (some with vertical
    edges or shoulders at the ends) and a gaussian (a curve: its knots are samples); more
    terms, a staggered row of triangles and vertical-edged trapezoids of random widths
    (few enough crossings to tabulate every subset)."""
    terms: list[Term] = []
    if n > 5:
        widths = rng.choice([1.5, 2.0, 3.0], n)
        for k, w in enumerate(widths.tolist()):
            x = 0.8 * k
            terms.append(Triangle(x, x + w / 2, x + w) if k % 2 else
                         Trapezoid(x, x, x + w / 2, x + w))
        return terms
    for k in range(n):
        p = np.sort(rng.uniform(0.0, 10.0, 4)).round(1).tolist()
        kind = k % 4
        if kind == 0:
            terms.append(Triangle(p[0], p[1], p[3]))
        elif kind == 1:
            terms.append(Trapezoid(p[0], p[0], p[2], p[3]))        # a vertical rise
        elif kind == 2:
            terms.append(Trapezoid(0.0, 0.0, p[1], p[2]) if k % 8 == 2 else
                         Trapezoid(p[0], p[1], p[2], p[3]))
        else:
            terms.append(Gaussian(p[1], 0.5 + p[0] / 10.0))
    return terms


def _activations(rng: np.random.Generator, c: ExactCentroid, n_terms: int, n_rows: int,
                 most_active: int) -> np.ndarray:
    """(T, N) activations with every hard case: random, 0, exactly 1, above 1, break
    points, ties between terms; at most ``most_active`` nonzero per row."""
    breaks = np.array(c._breaks)
    acts = rng.uniform(0.0, 1.0, (n_terms, n_rows))
    pick = rng.integers(0, 6, (n_terms, n_rows))
    acts[pick == 1] = 1.0
    acts[pick == 2] = rng.choice(breaks, int((pick == 2).sum()))
    acts[pick == 3] = 1.0 + rng.uniform(0.0, 1.0, int((pick == 3).sum()))
    acts[pick == 4] = np.round(acts[pick == 4], 1)                 # ties between terms
    if n_terms > 1:
        acts[1, ::7] = acts[0, ::7]
    for k in range(n_rows):     # zero all but `most_active` random terms (and some more)
        keep = rng.permutation(n_terms)[:rng.integers(0, most_active + 1)]
        row = np.zeros(n_terms)
        row[keep] = acts[keep, k]
        acts[:, k] = row
    return acts


@functools.cache
def _pair(n_terms: int) -> tuple[ExactCentroid, ExactCentroid]:
    """(compiled, numpy) centroids of ``n_terms`` random terms (made once: 2^11 subsets
    take seconds to tabulate)."""
    terms = _terms(np.random.default_rng(100 + n_terms), n_terms)
    return (ExactCentroid(terms, 0.0, 10.0, 24),
            ExactCentroid(terms, 0.0, 10.0, 24, compiled=False))


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return bool((a == b).all() and (np.signbit(a) == np.signbit(b)).all())


@pytest.mark.parametrize("n_terms", [1, 2, 3, 5, 9, 11])
def test_compiled_centroid_batch_is_numpy_s_bit_for_bit(n_terms: int) -> None:
    rng = np.random.default_rng(100 + n_terms)
    fast, slow = _pair(n_terms)
    assert fast.tabulated and fast.kernel is _cfuzzy and slow.kernel is None
    for most_active in sorted({0, 1, n_terms // 2, n_terms}):
        acts = _activations(rng, fast, n_terms, 3000, most_active)
        (den_f, num_f), (den_s, num_s) = fast.batch(acts), slow.batch(acts)
        assert _same(den_f, den_s) and _same(num_f, num_s)
        assert (den_f > 0).sum() > (0 if most_active else -1)
        # ... and from rows of a bigger array (the engine's slots), or column-major
        assert _same(fast.batch(np.concatenate([acts, acts[:1]])[:n_terms])[1], num_s)
        assert _same(fast.batch(np.asfortranarray(acts))[0], den_s)


def test_the_centroid_against_its_direct_integral() -> None:
    """The tables' sums are the integrals themselves (to rounding), not only numpy's bits."""
    rng = np.random.default_rng(5)
    terms = _terms(rng, 5)
    c = ExactCentroid(terms, 0.0, 10.0, 24)
    acts = _activations(rng, c, 5, 400, 5)
    den, num = c.batch(acts)
    den_d, num_d = c._direct(np.ascontiguousarray(np.minimum(acts, 1.0).T))
    assert np.allclose(den, den_d, rtol=1e-9, atol=1e-9)
    assert np.allclose(num, num_d, rtol=1e-9, atol=1e-8)


@pytest.mark.parametrize("n_cols", list(range(1, 12)))
def test_the_per_row_sums_are_numpy_s_pairwise_sums(n_cols: int) -> None:
    """11 terms, each row with ``n_cols`` of them active and the chunk's widest row with
    exactly n_cols: the compiled sum over the columns is numpy's (pairwise from 8 on)."""
    rng = np.random.default_rng(n_cols)
    terms = [Triangle(float(k), k + 1.5, k + 3.0) for k in range(11)]
    fast = ExactCentroid(terms, 0.0, 14.0, 24)
    slow = ExactCentroid(terms, 0.0, 14.0, 24, compiled=False)
    acts = np.zeros((11, 2000))
    for k in range(2000):
        on = rng.permutation(11)[:n_cols]
        acts[on, k] = rng.uniform(1e-3, 1.0, n_cols) * 10.0 ** rng.integers(-6, 1, n_cols)
    (den_f, num_f), (den_s, num_s) = fast.batch(acts), slow.batch(acts)
    assert _same(den_f, den_s) and _same(num_f, num_s)


def test_numpy_sums_rows_pairwise_as_the_kernel_assumes() -> None:
    """The summation the kernel copies (`pairwise` in _cfuzzy.c), written here in Python,
    is what this numpy does along a contiguous axis, for 1 to 300 columns."""

    def pairwise(a: list[float]) -> float:
        n = len(a)
        if n < 8:
            res = 0.0
            for v in a:
                res += v
            return res
        if n <= 128:
            r = a[:8]
            i = 8
            while i < n - n % 8:
                r = [r[j] + a[i + j] for j in range(8)]
                i += 8
            res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
            return sum_rest(res, a[i:])
        n2 = n // 2
        n2 -= n2 % 8
        return pairwise(a[:n2]) + pairwise(a[n2:])

    def sum_rest(res: float, rest: list[float]) -> float:
        for v in rest:
            res += v
        return res

    rng = np.random.default_rng(3)
    for n in [*range(1, 40), 64, 127, 128, 129, 200, 300]:
        x = rng.standard_normal((20, n)) * 10.0 ** rng.integers(-8, 8, (20, n))
        assert x.sum(axis=1).tolist() == [pairwise(row) for row in x.tolist()], n


def test_nan_or_negative_activations_go_to_numpy() -> None:
    """The kernel refuses what the engine never makes (-1, nothing written); `batch` then
    gives numpy's answer."""
    terms = [Triangle(0.0, 1.0, 2.0), Triangle(1.0, 2.0, 3.0)]
    fast = ExactCentroid(terms, 0.0, 3.0, 24)
    slow = ExactCentroid(terms, 0.0, 3.0, 24, compiled=False)
    for bad in (np.nan, -0.5):
        acts = np.array([[0.5, bad, 0.2], [0.3, 0.1, 0.0]])
        den, num = np.full(3, 7.0), np.full(3, 7.0)
        assert _cfuzzy.centroid_batch(acts, 2, *fast._kernel_args[1:], den, num) == -1
        assert (den == 7.0).all() and (num == 7.0).all()
    # (numpy's bucket search fails on NaN, and reads a negative level from the wrong end:
    # neither reaches it from the engine; here the same numbers whatever they are.)
    (den_f, num_f), (den_s, num_s) = fast.batch(acts), slow.batch(acts)
    np.testing.assert_array_equal(den_f, den_s)
    np.testing.assert_array_equal(num_f, num_s)


def test_the_kernel_checks_its_arguments() -> None:
    terms = [Triangle(0.0, 1.0, 2.0), Triangle(1.0, 2.0, 3.0)]
    c = ExactCentroid(terms, 0.0, 3.0, 24)
    n_terms, coef, below, padded, lower, inv, scale, depth = c._kernel_args
    acts, out = np.full((2, 4), 0.5), np.empty(4)
    assert _cfuzzy.centroid_batch(acts, *c._kernel_args, out, np.empty(4)) == 2
    with pytest.raises(ValueError, match="acts: expected 8 items"):
        _cfuzzy.centroid_batch(acts[:, :3].copy(), *c._kernel_args, out, np.empty(4))
    with pytest.raises(ValueError, match="num: expected 4 items"):
        _cfuzzy.centroid_batch(acts, *c._kernel_args, out, np.empty(3))
    with pytest.raises(ValueError, match="coef: expected"):
        _cfuzzy.centroid_batch(acts, n_terms, coef[:-1], below, padded, lower, inv, scale,
                               depth, out, np.empty(4))
    with pytest.raises(ValueError, match="n_terms: expected 1 to 30"):
        _cfuzzy.centroid_batch(acts, 0, coef, below, padded, lower, inv, scale, depth, out,
                               np.empty(4))
    with pytest.raises(ValueError, match="below: expected bucket counts"):
        _cfuzzy.centroid_batch(acts, n_terms, coef, below + 99, padded, lower, inv, scale,
                               depth, out, np.empty(4))
    with pytest.raises(ValueError, match="padded: expected the breaks up to 1"):
        _cfuzzy.centroid_batch(acts, n_terms, coef, below, padded[:-depth - 1], lower, inv,
                               scale, depth, out, np.empty(4))
    with pytest.raises(ValueError, match="not C-contiguous"):
        _cfuzzy.centroid_batch(np.full((4, 2), 0.5).T, *c._kernel_args, out, np.empty(4))


@pytest.mark.parametrize("n_terms", [1, 2, 3, 5, 9, 11])
def test_compiled_centroid_row_is_the_python_row_s_bits(n_terms: int) -> None:
    """`scalar` (its own order: terms by (activation, term) down, ties the higher term
    first, the subset's coefficient differences summed one term after another)."""
    rng = np.random.default_rng(200 + n_terms)
    fast, slow = _pair(n_terms)
    assert fast._row_table is not None and slow._row_table is None
    acts = _activations(rng, fast, n_terms, 2000, n_terms)
    for k in range(2000):
        row = acts[:, k].tolist()
        got, want = fast.scalar(row), slow.scalar(row)
        assert got == want and np.signbit(got).tolist() == np.signbit(want).tolist(), row
        assert fast.scalar(tuple(row)) == want


def test_compiled_centroid_row_checks_its_arguments() -> None:
    c = ExactCentroid([Triangle(0.0, 1.0, 2.0), Triangle(1.0, 2.0, 3.0)], 0.0, 3.0, 24)
    assert c.scalar([0.0, 0.0]) == (0.0, 0.0)
    with pytest.raises(ValueError, match="acts: expected 2 activations, got 3"):
        c.scalar([0.5, 0.5, 0.5])
    with pytest.raises(TypeError, match="must be real number"):
        c.scalar([0.5, "x"])      # type: ignore[list-item]
    with pytest.raises(ValueError, match="PyCapsule_GetPointer called with invalid"):
        _cfuzzy.centroid_row(object(), [0.5, 0.5])
