"""Membership functions: edges, shoulders, bad parameters, and scikit-fuzzy's shapes."""

from __future__ import annotations

import math

import numpy as np
import pytest
import skfuzzy
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.membership import Gaussian, MembershipFunction, Points, Trapezoid, Triangle

GRID = np.linspace(-3.0, 13.0, 1601)


@pytest.mark.parametrize("abc", [(0, 5, 10), (0, 0, 5), (5, 10, 10), (2, 2, 2), (1, 3, 9)])
def test_triangle_matches_skfuzzy_trimf(abc: tuple[float, float, float]) -> None:
    mf = Triangle(*map(float, abc))
    np.testing.assert_allclose(mf(GRID), skfuzzy.trimf(GRID, list(abc)), atol=1e-12)
    np.testing.assert_array_equal([mf.scalar(x) for x in GRID], mf(GRID))


@pytest.mark.parametrize("abcd", [(0, 2, 4, 8), (0, 0, 4, 8), (0, 2, 8, 8), (0, 0, 0.4, 1),
                                  (3, 3, 3, 3), (1, 4, 4, 9)])
def test_trapezoid_matches_skfuzzy_trapmf(abcd: tuple[float, ...]) -> None:
    mf = Trapezoid(*map(float, abcd))
    np.testing.assert_allclose(mf(GRID), skfuzzy.trapmf(GRID, list(abcd)), atol=1e-12)
    np.testing.assert_array_equal([mf.scalar(x) for x in GRID], mf(GRID))


@pytest.mark.parametrize(("mean", "sigma"), [(0.0, 1.0), (5.0, 0.3), (12.0, 7.0)])
def test_gaussian_matches_skfuzzy_gaussmf(mean: float, sigma: float) -> None:
    mf = Gaussian(mean, sigma)
    np.testing.assert_allclose(mf(GRID), skfuzzy.gaussmf(GRID, mean, sigma), rtol=1e-14)
    np.testing.assert_allclose([mf.scalar(x) for x in GRID], mf(GRID), rtol=1e-15)


@pytest.mark.parametrize("mf", [Triangle(0, 1, 2), Trapezoid(0, 0, 1, 2), Trapezoid(0, 1, 2, 2)])
def test_non_finite_x_agrees_between_scalar_and_vector(mf: MembershipFunction) -> None:
    xs = np.array([math.nan, math.inf, -math.inf, 1.0])
    np.testing.assert_array_equal(mf(xs), [mf.scalar(x) for x in xs])
    np.testing.assert_array_equal(mf(xs)[:3], [0.0, 0.0, 0.0])


def test_points_is_numpy_interp_constant_beyond_the_ends() -> None:
    mf = Points((1.0, 2.0, 4.0), (0.2, 1.0, 0.0))
    np.testing.assert_array_equal(mf(GRID), np.interp(GRID, [1, 2, 4], [0.2, 1.0, 0.0]))
    assert mf.scalar(-100.0) == 0.2 and mf.scalar(100.0) == 0.0
    assert mf.scalar(3.0) == 0.5


def test_edges_and_shoulders() -> None:
    near = Trapezoid(0.0, 0.0, 0.4, 1.0)       # left shoulder: 1 from 0 to 0.4
    assert near.scalar(0.0) == 1.0 and near.scalar(0.4) == 1.0
    assert near.scalar(0.7) == pytest.approx(0.5) and near.scalar(1.0) == 0.0
    assert near.scalar(-0.1) == 0.0             # below a shoulder at the range edge: 0
    tri = Triangle(0.5, 1.25, 2.0)
    assert tri.scalar(0.5) == 0.0 and tri.scalar(1.25) == 1.0 and tri.scalar(2.0) == 0.0
    spike = Triangle(1.0, 1.0, 1.0)
    assert spike.scalar(1.0) == 1.0 and spike.scalar(1.0 + 1e-12) == 0.0


@pytest.mark.parametrize(("make", "match"), [
    (lambda: Triangle(0, 2, 1), "non-decreasing"),
    (lambda: Trapezoid(0, 1, math.nan, 2), "finite"),
    (lambda: Trapezoid(0, 1, 2, math.inf), "finite"),
    (lambda: Gaussian(0, 0), r"1e-150 <= sigma <= 1e\+150, but got 0"),
    (lambda: Gaussian(0, 1e-320), "but got 1e-320"),  # sigma^2 = 0: 0/0 at the mean
    (lambda: Gaussian(0, 1e308), "but got 1e[+]308"),  # sigma^2 overflows
    (lambda: Gaussian(math.nan, 1), "finite"),
    (lambda: Points((0.0, 1.0), (0.0, 1.5)), r"mu values in \[0, 1\]"),
    (lambda: Points((0.0, 1.0), (0.0,)), "at least one"),
    (lambda: Points((1.0, 0.0), (0.0, 1.0)), "non-decreasing"),
])
def test_bad_parameters_are_refused(make, match: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ParameterError, match=match):
        make()


_finite = st.floats(-1e3, 1e3, allow_nan=False)


@st.composite
def _mfs(draw: st.DrawFn) -> MembershipFunction:
    kind = draw(st.sampled_from(["tri", "trap", "gauss", "points"]))
    pts = sorted(draw(st.lists(_finite, min_size=4, max_size=4)))
    if kind == "tri":
        return Triangle(*pts[:3])
    if kind == "trap":
        return Trapezoid(*pts)
    if kind == "gauss":
        return Gaussian(pts[0], draw(st.floats(1e-3, 1e3)))
    mus = draw(st.lists(st.floats(0, 1), min_size=4, max_size=4))
    return Points(tuple(pts), tuple(mus))


@settings(deadline=None, max_examples=200)
@given(mf=_mfs(), xs=st.lists(st.floats(-2e3, 2e3, allow_nan=False), min_size=1, max_size=20))
def test_mu_is_in_the_unit_interval(mf: MembershipFunction, xs: list[float]) -> None:
    values = mf(np.array(xs))
    assert np.all((values >= 0.0) & (values <= 1.0))
    assert all(0.0 <= mf.scalar(x) <= 1.0 for x in xs)


def test_points_across_a_tiny_steep_interval_stay_in_the_unit_interval() -> None:
    # Found by hypothesis: np.interp gives -1.1e-16 at x = 0 between these two points.
    mf = Points(xs=(-1.0, -6.698394490846855e-28, 4.736605457757104e-159, 1.0),
                mus=(0.0, 0.953125, 0.0, 0.0))
    assert float(np.interp(0.0, mf.xs, mf.mus)) < 0.0  # what the clip is there for
    assert mf(np.array([0.0]))[0] == 0.0
    assert mf.scalar(0.0) == 0.0
    assert mf(np.array([-6.698394490846855e-28]))[0] == 0.953125
