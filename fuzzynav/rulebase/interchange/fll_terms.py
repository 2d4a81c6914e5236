"""fuzzylite's term and operator names, both ways (FLL, and fuzzylite's FCL dialect).

fuzzylite names a term by its class (``Triangle``, ``SigmoidDifference``...) followed by its
parameters in the order our YAML lists them, and an optional trailing height (only 1 is
read: our terms have height 1). Operators are class names too (``AlgebraicProduct``), ours
in snake case (``algebraic_product``).
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Sequence
from typing import Any

from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.membership import TERM_KINDS, Constant, Function, Linear, Points, Term
from fuzzynav.fuzzy.model import Consequent
from fuzzynav.fuzzy.operators import SNorm, TNorm
from fuzzynav.rulebase.fmt import rule_text
from fuzzynav.rulebase.grammar import parse_rule
from fuzzynav.rulebase.interchange._common import num, points_or_shape

__all__ = ["FLL_KINDS", "fll_norm", "fll_norm_name", "fll_term", "fuzzylite_consequents",
           "term_spec"]

#: fuzzylite class -> our YAML kind (parameters in the same order).
FLL_KINDS: dict[str, str] = {
    "Triangle": "triangle", "Trapezoid": "trapezoid", "Rectangle": "rectangle",
    "Ramp": "ramp", "Gaussian": "gaussian", "Bell": "bell", "Sigmoid": "sigmoid",
    "SigmoidDifference": "sigmoid_difference", "SigmoidProduct": "sigmoid_product",
    "SShape": "s_shape", "ZShape": "z_shape", "PiShape": "pi_shape", "Cosine": "cosine",
    "Concave": "concave", "Spike": "spike", "GaussianProduct": "gaussian_product",
    "Binary": "binary", "Arc": "arc", "SemiEllipse": "semi_ellipse",
}
_OURS = {v: k for k, v in FLL_KINDS.items()}
_CAMEL = re.compile(r"(?<!^)(?=[A-Z])")


def fll_norm(name: str, kind: type[TNorm] | type[SNorm]) -> str | None:
    """Our name of a fuzzylite t-norm / s-norm class (``AlgebraicProduct`` ->
    ``algebraic_product``), or None when it is not one of ``kind``."""
    snake = _CAMEL.sub("_", name).lower()
    return snake if snake in {m.value for m in kind} else None


def fll_norm_name(op: TNorm | SNorm) -> str:
    """fuzzylite's class name of one of our operators."""
    return "".join(part.capitalize() for part in op.value.split("_"))


def _numbers(raw: Sequence[str | float]) -> list[float] | None:
    values = []
    for text in raw:
        try:
            value = float(text)
        except ValueError:
            return None
        if math.isnan(value):
            return None
        values.append(value)
    return values


def term_spec(kind: str, raw: Sequence[str | float]) -> dict[str, Any] | str:
    """Our spec for a fuzzylite term ``kind`` with parameter words ``raw``, or why not."""
    if kind == "Function":
        return {"function": " ".join(map(str, raw))} if raw else "Function: expected a formula"
    p = _numbers(raw)
    if p is None:
        return f"{kind}: expected numbers, but got '{' '.join(map(str, raw))}'"
    if kind == "Discrete":
        if len(p) < 2 or len(p) % 2:
            return f"Discrete: expected x y pairs, but got {len(p)} numbers"
        # fuzzylite keeps the end grades beyond the ends, as our points do: a shape is used
        # only where it is the same function everywhere (no shoulders made from end grades)
        return points_or_shape(p[0::2], p[1::2], -math.inf, math.inf)
    if kind == "Constant":
        return {"constant": p[0]} if len(p) == 1 else f"Constant: expected 1 value, got {len(p)}"
    if kind == "Linear":
        return {"linear": p}       # a coefficient per input (in order), then the constant
    if kind not in FLL_KINDS:
        return (f"{kind} terms are not supported (expected one of: "
                f"{', '.join([*FLL_KINDS, 'Discrete', 'Constant', 'Linear', 'Function'])})")
    ours = FLL_KINDS[kind]
    n = len(TERM_KINDS[ours][1])
    if len(p) not in (n, n + 1):
        return f"{kind}: expected {n} parameters (and an optional height), but got {len(p)}"
    if len(p) == n + 1 and p[-1] != 1.0:
        return f"{kind}: height {num(p[-1])} is not supported (our terms have height 1)"
    if ours == "binary" and math.isinf(p[1]):       # fuzzylite writes the direction +-inf
        p[1] = p[0] + (1.0 if p[1] > 0 else -1.0)
    return {ours: p[:n]}


def fll_term(name: str, term: Term, inputs: list[str]) -> str:
    """``NAME Kind PARAMETERS`` of one of our terms (Linear: coefficients in input order)."""
    if isinstance(term, Points):
        pairs = " ".join(f"{num(x)} {num(m)}" for x, m in zip(term.xs, term.mus, strict=True))
        return f"{name} Discrete {pairs}"
    if isinstance(term, Constant):
        return f"{name} Constant {num(term.value)}"
    if isinstance(term, Linear):
        coefficients = dict(term.coefficients)
        values = [coefficients.get(n, 0.0) for n in inputs] + [term.constant]
        return f"{name} Linear {' '.join(num(v) for v in values)}"
    if isinstance(term, Function):
        return f"{name} Function {term.formula}"
    kind = _OURS[term.kind]
    values = [float(v) for v in term.params()]
    if kind == "Binary":
        values[1] = math.inf if values[1] > values[0] else -math.inf
    return f"{name} {kind} {' '.join(num(v) if math.isfinite(v) else repr(v) for v in values)}"


def fuzzylite_consequents(text: str) -> str | None:
    """A rule as fuzzylite computes it when a consequent has hedges, or None (unchanged).

    fuzzylite applies a consequent's hedges to the rule's activation and keeps the result
    for the consequents after it (``then a is very x and b is y``: b gets very too); ours
    hedge their own consequent only, so the later ones are given the earlier hedges."""
    try:
        rule = parse_rule(text)
    except ParameterError:
        return None              # the loader says what is wrong, where
    carried: tuple[Any, ...] = ()
    out = []
    for c in rule.consequents:
        carried = (*c.hedges, *carried)
        out.append(Consequent(c.variable, c.term, carried))
    if all(c.hedges == o.hedges for c, o in zip(rule.consequents, out, strict=True)):
        return None
    return rule_text(dataclasses.replace(rule, consequents=tuple(out)))
