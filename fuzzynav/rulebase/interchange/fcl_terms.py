"""FCL's names, both ways: operators and methods (IEC 61131-7 and fuzzylite's extensions),
and jFuzzyLogic's term kinds.

IEC names ``AND : MIN|PROD|BDIF``, ``OR : MAX|ASUM|BSUM`` (each the other's dual when only
one is given), ``ACT : MIN|PROD``, ``ACCU : MAX|BSUM|NSUM``; fuzzylite adds the rest of its
norms (``EPROD``, ``ESUM``, ``HPROD``...). ``METHOD``: COG (centroid), COA (bisector), MM,
LM, RM (mean, left-most, right-most maximum), COGS (singletons: a weighted average) and
fuzzylite's COGSS (a weighted sum).
jFuzzyLogic writes ``trian a b c``, ``trape a b c d``, ``gauss mean sigma``, ``gbell width
slope center``, ``sigm gain center``, ``dsigm gain1 center1 gain2 center2`` and singletons
as a bare number (``TERM cheap := 5;``, a Takagi-Sugeno constant).
"""

from __future__ import annotations

from typing import Any

from fuzzynav.fuzzy.model import Defuzzifier
from fuzzynav.fuzzy.operators import SNorm, TNorm

__all__ = ["DUALS", "FCL_METHODS", "FCL_NORMS", "JFUZZY", "fcl_method", "fcl_norm_name",
           "jfuzzy_term"]

FCL_NORMS: dict[str, TNorm | SNorm] = {
    "MIN": TNorm.MINIMUM, "PROD": TNorm.ALGEBRAIC_PRODUCT, "BDIF": TNorm.BOUNDED_DIFFERENCE,
    "DPROD": TNorm.DRASTIC_PRODUCT, "EPROD": TNorm.EINSTEIN_PRODUCT,
    "HPROD": TNorm.HAMACHER_PRODUCT, "NMIN": TNorm.NILPOTENT_MINIMUM,
    "MAX": SNorm.MAXIMUM, "ASUM": SNorm.ALGEBRAIC_SUM, "BSUM": SNorm.BOUNDED_SUM,
    "DSUM": SNorm.DRASTIC_SUM, "ESUM": SNorm.EINSTEIN_SUM, "HSUM": SNorm.HAMACHER_SUM,
    "NSUM": SNorm.NORMALIZED_SUM, "NMAX": SNorm.NILPOTENT_MAXIMUM, "SUM": SNorm.UNBOUNDED_SUM,
}
_NAMES = {v: k for k, v in FCL_NORMS.items()}
#: AND's dual OR (and back), which IEC implies when a block names only one of them
DUALS = {"MIN": "MAX", "PROD": "ASUM", "BDIF": "BSUM", "DPROD": "DSUM", "EPROD": "ESUM",
         "HPROD": "HSUM", "NMIN": "NMAX"}
DUALS.update({v: k for k, v in list(DUALS.items())})
FCL_METHODS: dict[str, Defuzzifier] = {
    "COG": Defuzzifier.CENTROID, "COA": Defuzzifier.BISECTOR,
    "MM": Defuzzifier.MEAN_OF_MAXIMUM, "LM": Defuzzifier.SMALLEST_OF_MAXIMUM,
    "RM": Defuzzifier.LARGEST_OF_MAXIMUM, "COGS": Defuzzifier.WEIGHTED_AVERAGE,
    "COGSS": Defuzzifier.WEIGHTED_SUM,
}
_METHOD_NAMES = {v: k for k, v in FCL_METHODS.items()}
#: jFuzzyLogic's kinds: (our kind, parameter count, our order from theirs)
JFUZZY: dict[str, tuple[str, int, tuple[int, ...]]] = {
    "TRIAN": ("triangle", 3, (0, 1, 2)), "TRAPE": ("trapezoid", 4, (0, 1, 2, 3)),
    "GAUSS": ("gaussian", 2, (0, 1)), "GBELL": ("bell", 3, (2, 0, 1)),
    "SIGM": ("sigmoid", 2, (1, 0)), "DSIGM": ("sigmoid_difference", 4, (1, 0, 2, 3)),
}


def fcl_norm_name(op: TNorm | SNorm) -> str:
    return _NAMES[op]


def fcl_method(d: Defuzzifier) -> str:
    return _METHOD_NAMES[d]


def jfuzzy_term(kind: str, params: list[float]) -> dict[str, Any] | str:
    """Our spec for jFuzzyLogic's ``kind p1 p2 ...``, or why not."""
    ours, n, order = JFUZZY[kind]
    if len(params) != n:
        return f"{kind.lower()}: expected {n} numbers, but got {len(params)}"
    return {ours: [params[k] for k in order]}
