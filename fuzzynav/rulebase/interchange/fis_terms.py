"""FIS membership functions, both ways: MATLAB's names and parameter orders, and fuzzylite's
own names for its other terms (what its FIS exporter writes: ``rectmf``, ``cosinemf``...,
their parameters in FLL order).

MATLAB orders parameters its own way: ``gaussmf [sigma mean]``, ``gbellmf [width slope
center]``, ``sigmf [slope inflection]``, ``dsigmf``/``psigmf [slope1 center1 slope2
center2]``, ``gauss2mf [sigma1 mean1 sigma2 mean2]``; Takagi-Sugeno outputs take
``constant [value]`` and ``linear [c1 ... cn k]`` (one coefficient per input, then the
constant). fuzzylite writes ``function [formula]`` for a function term.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from fuzzynav.fuzzy.membership import (
    Bell,
    Constant,
    Function,
    Gaussian,
    GaussianProduct,
    Sigmoid,
    SigmoidDifference,
    SigmoidProduct,
    Term,
)
from fuzzynav.rulebase.interchange._common import num
from fuzzynav.rulebase.interchange.fll_terms import FLL_KINDS, fll_term, term_spec

__all__ = ["fis_holds", "fis_mf", "fis_mf_text"]


def fis_holds(term: Term) -> bool:
    """Has FIS (MATLAB's, or fuzzylite 6's own) a membership function for ``term``?"""
    return term.kind not in ("arc", "semi_ellipse")

_Reorder = Callable[[list[float]], dict[str, Any]]
#: MATLAB's name -> (parameter count, our spec from its parameters)
_MATLAB: dict[str, tuple[int, _Reorder]] = {
    "trimf": (3, lambda p: {"triangle": p}),
    "trapmf": (4, lambda p: {"trapezoid": p}),
    "gaussmf": (2, lambda p: {"gaussian": {"mean": p[1], "sigma": p[0]}}),
    "gauss2mf": (4, lambda p: {"gaussian_product": [p[1], p[0], p[3], p[2]]}),
    "gbellmf": (3, lambda p: {"bell": [p[2], p[0], p[1]]}),
    "sigmf": (2, lambda p: {"sigmoid": [p[1], p[0]]}),
    "dsigmf": (4, lambda p: {"sigmoid_difference": [p[1], p[0], p[2], p[3]]}),
    "psigmf": (4, lambda p: {"sigmoid_product": [p[1], p[0], p[2], p[3]]}),
    "smf": (2, lambda p: {"s_shape": p}),
    "zmf": (2, lambda p: {"z_shape": p}),
    "pimf": (4, lambda p: {"pi_shape": p}),
    "constant": (1, lambda p: {"constant": p[0]}),
}
#: fuzzylite's FIS names of its other terms (parameters in FLL order)
_FUZZYLITE = {"rectmf": "Rectangle", "rampmf": "Ramp", "discretemf": "Discrete",
              "cosinemf": "Cosine", "concavemf": "Concave", "spikemf": "Spike",
              "binarymf": "Binary", "linear": "Linear", "function": "Function"}
_KNOWN = ", ".join([*_MATLAB, *_FUZZYLITE])


def _numbers(text: str) -> list[float] | None:
    try:
        values = [float(p) for p in text.replace(",", " ").split()]
    except ValueError:
        return None
    return values if all(math.isfinite(v) or math.isinf(v) for v in values) else None


def fis_mf(kind: str, params: str) -> dict[str, Any] | str:
    """Our spec for ``'kind',[params]``, or why it cannot be read."""
    if kind in _FUZZYLITE:
        raw = [params] if kind == "function" else params.replace(",", " ").split()
        return term_spec(_FUZZYLITE[kind], raw)
    if kind not in _MATLAB:
        return f"membership function '{kind}' is not supported (expected one of: {_KNOWN})"
    n, spec = _MATLAB[kind]
    values = _numbers(params)
    if values is None or len(values) != n or not all(map(math.isfinite, values)):
        return f"{kind}: expected {n} numbers, but got [{params}]"
    return spec(values)


def _params(term: Term) -> tuple[str, list[float]] | None:
    """MATLAB's name and parameter order for a term, or None (fuzzylite's own name)."""
    if isinstance(term, Gaussian):
        return "gaussmf", [term.sigma, term.mean]
    if isinstance(term, GaussianProduct):
        return "gauss2mf", [term.sigma_a, term.mean_a, term.sigma_b, term.mean_b]
    if isinstance(term, Bell):
        return "gbellmf", [term.width, term.slope, term.center]
    if isinstance(term, Sigmoid):
        return "sigmf", [term.slope, term.inflection]
    if isinstance(term, SigmoidDifference | SigmoidProduct):
        name = "dsigmf" if isinstance(term, SigmoidDifference) else "psigmf"
        return name, [term.rising, term.left, term.falling, term.right]
    if isinstance(term, Constant):
        return "constant", [term.value]
    simple = {"triangle": "trimf", "trapezoid": "trapmf", "s_shape": "smf", "z_shape": "zmf",
              "pi_shape": "pimf"}
    if term.kind in simple:
        return simple[term.kind], [float(v) for v in term.params()]
    return None


def fis_mf_text(name: str, term: Term, inputs: list[str]) -> str:
    """``'name':'kind',[params]`` for any of our terms (MATLAB's where it has the kind)."""
    matlab = _params(term)
    if matlab is not None:
        kind, values = matlab
        return f"'{name}':'{kind}',[{' '.join(num(v) for v in values)}]"
    if isinstance(term, Function):
        return f"'{name}':'function',[{term.formula}]"
    if term.kind in ("arc", "semi_ellipse"):
        raise ValueError(term.kind)      # callers check `fis_holds` first
    _, kind, *params = fll_term(name, term, inputs).split(" ")
    fis = {"Linear": "linear", **{v: k for k, v in _FUZZYLITE.items()}}[kind]
    assert kind in FLL_KINDS or kind in ("Discrete", "Linear")
    return f"'{name}':'{fis}',[{' '.join(params)}]"
