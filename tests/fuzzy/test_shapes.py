"""The shapes beyond triangle/trapezoid: scikit-fuzzy where it agrees, fuzzylite's formulas
(written out here from its documentation, independently of the code), scalar == vector."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
import skfuzzy

from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy import membership as m

GRID = np.linspace(-3.0, 13.0, 1601)

SKFUZZY: list[tuple[m.Term, Callable[[np.ndarray], np.ndarray]]] = [
    (m.Bell(5, 2, 3), lambda x: skfuzzy.gbellmf(x, 2, 3, 5)),
    (m.Bell(1, 0.5, 1), lambda x: skfuzzy.gbellmf(x, 0.5, 1, 1)),
    (m.Sigmoid(5, 2), lambda x: skfuzzy.sigmf(x, 5, 2)),
    (m.Sigmoid(2, -1.5), lambda x: skfuzzy.sigmf(x, 2, -1.5)),
    (m.SShape(1, 7), lambda x: skfuzzy.smf(x, 1, 7)),
    (m.ZShape(1, 7), lambda x: skfuzzy.zmf(x, 1, 7)),
    (m.PiShape(1, 3, 6, 9), lambda x: skfuzzy.pimf(x, 1, 3, 6, 9)),
    (m.GaussianProduct(2, 1, 6, 2), lambda x: skfuzzy.gauss2mf(x, 2, 1, 6, 2)),
    (m.SigmoidProduct(2, 3, -2, 8), lambda x: skfuzzy.psigmf(x, 2, 3, 8, -2)),
    (m.SigmoidDifference(2, 3, 3, 8), lambda x: skfuzzy.dsigmf(x, 2, 3, 8, 3)),
]


@pytest.mark.parametrize(("mf", "reference"), SKFUZZY, ids=lambda v: getattr(v, "kind", ""))
def test_shapes_match_skfuzzy(mf: m.Term, reference: Callable[[np.ndarray], np.ndarray]
                              ) -> None:
    np.testing.assert_allclose(mf(GRID), reference(GRID), atol=1e-15)  # type: ignore[operator]
    np.testing.assert_allclose([mf.scalar(x) for x in GRID], mf(GRID),  # type: ignore[attr-defined, operator]
                               atol=1e-15)


def _fl_concave(x: float, i: float, e: float) -> float:
    if i <= e:
        return (e - i) / (2 * e - i - x) if x < e else 1.0
    return (i - e) / (-2 * e + i + x) if x > e else 1.0


FUZZYLITE: list[tuple[m.Term, Callable[[float], float]]] = [
    (m.Cosine(4, 6), lambda x: 0.0 if x < 1 or x > 7 else
     0.5 * (1 + math.cos(2.0 / 6 * math.pi * (x - 4)))),
    (m.Concave(3, 6), lambda x: _fl_concave(x, 3, 6)),
    (m.Concave(6, 3), lambda x: _fl_concave(x, 6, 3)),
    (m.Spike(5, 4), lambda x: math.exp(-abs(10.0 / 4 * (x - 5)))),
    (m.Ramp(2, 8), lambda x: 0.0 if x <= 2 else 1.0 if x >= 8 else (x - 2) / 6),
    (m.Ramp(8, 2), lambda x: 0.0 if x >= 8 else 1.0 if x <= 2 else (8 - x) / 6),
    (m.Rectangle(2, 8), lambda x: 1.0 if 2 <= x <= 8 else 0.0),
    (m.Binary(4, math.inf), lambda x: 1.0 if x >= 4 else 0.0),
    (m.Binary(4, -math.inf), lambda x: 1.0 if x <= 4 else 0.0),
    (m.Bell(5, 2, 3), lambda x: 1 / (1 + abs((x - 5) / 2) ** 6)),
    (m.GaussianProduct(6, 2, 2, 1), lambda x: (math.exp(-(x - 6) ** 2 / 8) if x < 6 else 1)
     * (math.exp(-(x - 2) ** 2 / 2) if x > 2 else 1)),
    (m.SigmoidDifference(2, 3, 3, 8), lambda x: abs(1 / (1 + math.exp(-3 * (x - 2)))
                                                   - 1 / (1 + math.exp(-3 * (x - 8))))),
]


@pytest.mark.parametrize(("mf", "formula"), FUZZYLITE, ids=lambda v: getattr(v, "kind", ""))
def test_shapes_match_fuzzylite_formulas(mf: m.Term, formula: Callable[[float], float]) -> None:
    expected = [formula(float(x)) for x in GRID]
    np.testing.assert_allclose(mf(GRID), expected, atol=1e-14)  # type: ignore[operator]
    np.testing.assert_allclose([mf.scalar(x) for x in GRID], expected,  # type: ignore[attr-defined]
                               atol=1e-14)


@pytest.mark.parametrize("mf", [m.Ramp(2, 8), m.Ramp(8, 2), m.Sigmoid(5, 2), m.SShape(1, 7),
                                m.ZShape(1, 7), m.Concave(3, 6), m.Concave(6, 3)],
                         ids=lambda v: v.kind)
def test_monotonic_inverse_is_the_level_crossing(mf: m.Term) -> None:
    for level in (0.1, 0.25, 0.5, 0.75, 0.9):
        x = mf.inverse(level)  # type: ignore[attr-defined]
        assert mf.scalar(x) == pytest.approx(level, abs=1e-12)  # type: ignore[attr-defined]


def test_constant_on_is_provable() -> None:
    assert m.SShape(1, 7).constant_on(-5, 1) == 0.0
    assert m.SShape(1, 7).constant_on(7, 9) == 1.0
    assert m.SShape(1, 7).constant_on(0, 2) is None
    assert m.Cosine(4, 6).constant_on(7, 20) == 0.0
    assert m.Gaussian(0, 1).constant_on(5, 50) is None      # tiny, never provably zero


def test_function_terms_parse_safely() -> None:
    f = m.Function("x^2 / 100 + 0 * sin(pi * x)")
    np.testing.assert_allclose(f(np.array([1.0, 5.0, 20.0])), [0.01, 0.25, 1.0])  # clipped
    assert f.scalar(5.0) == 0.25
    assert m.Function("2 * a + b").evaluate({"a": 1.0, "b": 3.0}) == 5.0
    assert m.Function("a > 1 and b <= 3").evaluate({"a": 2.0, "b": 3.0}) == 1.0
    for bad, message in [("__import__('os')", "unknown function '__import__'"),
                         ("x.real", "not allowed"), ("x[0]", "not allowed"),
                         ("(lambda: 1)()", "unknown function"), ("sin(x, 2)", "takes 1"),
                         ("'a'", "expected a number"), ("1 +", "expected an arithmetic")]:
        with pytest.raises(ParameterError, match=message):
            m.Function(bad)


def test_linear_and_constant_consequents() -> None:
    lin = m.Linear((("a", 2.0), ("b", -1.0)), 0.5)
    assert lin.evaluate({"a": 3.0, "b": 1.0}) == 5.5
    assert m.Constant(4.0).evaluate({}) == 4.0


@pytest.mark.parametrize(("cls", "args", "message"), [
    (m.Bell, (0, 0, 1), "width > 0"), (m.Sigmoid, (0, 0), "slope other than 0"),
    (m.SShape, (3, 3), "start < end"), (m.Ramp, (1, 1), "start != end"),
    (m.Cosine, (0, -1), "width > 0"), (m.Concave, (2, 2), "inflection other"),
    (m.PiShape, (1, 1, 2, 3), "bottom_left < top_left"), (m.Rectangle, (3, 1), "non-decr"),
])
def test_bad_parameters_are_refused(cls: type, args: tuple[float, ...], message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        cls(*args)


def test_term_kinds_cover_every_yaml_key_with_parameter_names() -> None:
    assert m.TERM_KINDS["bell"] == (m.Bell, ("center", "width", "slope"))
    assert m.TERM_KINDS["pi_shape"][1] == ("bottom_left", "top_left", "top_right",
                                           "bottom_right")
    assert m.TERM_KINDS["arc"] == (m.Arc, ("start", "end"))
    assert len(m.TERM_KINDS) == 23


def test_arc_and_semi_ellipse_are_circles() -> None:
    """fuzzylite 8's terms by their geometry: x^2 + y^2 = r^2 around their centres."""
    xs = np.linspace(-1, 5, 601)
    up, down = m.Arc(1.0, 3.0), m.Arc(3.0, 1.0)
    inside = (xs >= 1) & (xs <= 3)
    np.testing.assert_allclose(up(xs)[inside], np.sqrt(4 - (xs[inside] - 3) ** 2) / 2,
                               atol=1e-12)
    np.testing.assert_allclose(down(xs)[inside], np.sqrt(4 - (xs[inside] - 1) ** 2) / 2,
                               atol=1e-12)
    assert (up(xs)[xs > 3] == 1).all() and (up(xs)[xs < 1] == 0).all()
    assert [up.inverse(g) for g in (0.0, 1.0)] == [1.0, 3.0]
    assert up.scalar(up.inverse(0.6)) == pytest.approx(0.6, abs=1e-12)
    half = m.SemiEllipse(1.0, 3.0)
    np.testing.assert_allclose(half(xs)[inside], np.sqrt(1 - (xs[inside] - 2) ** 2),
                               atol=1e-12)
    assert (half(xs)[~inside] == 0).all()
    assert [half.scalar(float(x)) for x in xs[::50]] == pytest.approx(list(half(xs[::50])))
