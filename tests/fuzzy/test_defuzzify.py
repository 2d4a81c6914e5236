"""The tabulated centroid kernels against the direct definition."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.fuzzy.defuzzify import BoardCentroid, FloatCentroid, centroid_direct


@settings(deadline=None, max_examples=40)
@given(seed=st.integers(0, 2**32 - 1))
def test_float_level_tables_equal_the_direct_sums(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n_terms, n_samples = int(rng.integers(1, 7)), int(rng.integers(2, 120))
    grades = rng.uniform(0, 1, (n_terms, n_samples)) * (rng.uniform(size=(n_terms, 1)) < 0.8)
    grades[rng.uniform(size=grades.shape) < 0.3] = 0.0
    grades[:, rng.integers(n_samples)] = 1.0
    xs = np.sort(rng.uniform(-5, 5, n_samples))
    kernel = FloatCentroid(grades, xs)
    assert kernel.tabulated
    acts = rng.uniform(0, 1, (50, n_terms))
    acts[rng.uniform(size=acts.shape) < 0.4] = 0.0
    acts[:5] = grades[:, 0]                   # activations equal to grade values (ties)
    den, num = centroid_direct(acts, grades, xs)
    bden, bnum = kernel.batch(acts.T)
    np.testing.assert_allclose(bden, den, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(bnum, num, rtol=1e-12, atol=1e-11)
    for row, d, n in zip(acts, den, num, strict=True):
        sd, sn = kernel.scalar(row.tolist())
        assert abs(sd - d) <= 1e-12 * max(1.0, d) and abs(sn - n) <= 1e-11 * max(1.0, abs(n))


@settings(deadline=None, max_examples=40)
@given(seed=st.integers(0, 2**32 - 1), bits=st.integers(1, 6))
def test_board_group_tables_are_exact(seed: int, bits: int) -> None:
    rng = np.random.default_rng(seed)
    top = 2**bits - 1
    n_terms, n_elements = int(rng.integers(1, 8)), int(rng.integers(2, 70))
    # Banded supports (each term nonzero on a stretch) so the group tables apply.
    grades = np.zeros((n_terms, n_elements), dtype=np.int64)
    for t in range(n_terms):
        start = int(rng.integers(n_elements))
        grades[t, start:start + int(rng.integers(1, 12))] = rng.integers(0, top + 1)
    kernel = BoardCentroid(grades, top)
    acts = rng.integers(0, top + 1, (60, n_terms))
    den, num = centroid_direct(acts, grades, np.arange(n_elements))
    bden, bnum = kernel.batch(acts.T.copy())
    np.testing.assert_array_equal(bden, den)
    np.testing.assert_array_equal(bnum, num)
    assert [kernel.scalar(a.tolist()) for a in acts] == list(zip(den, num, strict=True))


def test_board_falls_back_when_many_terms_overlap() -> None:
    grades = np.full((6, 10), 7, dtype=np.int64)        # every term nonzero everywhere
    kernel = BoardCentroid(grades, 15)
    assert not kernel.tabulated
    acts = np.array([[1, 2, 3, 4, 5, 6]])
    assert kernel.scalar([1, 2, 3, 4, 5, 6]) == (60, 60 * 4.5)
    np.testing.assert_array_equal(kernel.batch(acts.T)[0], [60])


@settings(deadline=None, max_examples=60)
@given(seed=st.integers(0, 2**32 - 1))
def test_bucket_search_is_searchsorted(seed: int) -> None:
    from fuzzynav.fuzzy.defuzzify import _BucketSearch

    rng = np.random.default_rng(seed)
    breaks = np.unique(np.concatenate([rng.uniform(0, 1, int(rng.integers(0, 300))) ** 3,
                                       [0.0, 1.0], rng.integers(0, 8, 5) / 7]))
    queries = np.concatenate([rng.uniform(0, 1, 500), breaks, np.nextafter(breaks, 2),
                              np.nextafter(breaks, -1).clip(0, 1), [0.0, 1.0]])
    search = _BucketSearch(breaks)
    np.testing.assert_array_equal(search.left(queries),
                                  np.searchsorted(breaks, queries, side="left"))
