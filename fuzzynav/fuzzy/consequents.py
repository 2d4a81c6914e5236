"""Takagi-Sugeno consequents (``constant``, ``linear``) and ``function`` terms.

A Sugeno output's terms give a crisp value per rule, not a shape (as membership functions
``Constant`` and ``Linear`` are 0 everywhere; the engine never integrates them):
``Constant(value)``, ``Linear`` (a weighted sum of the crisp inputs plus a constant) or
``Function`` (an expression of the inputs); the weighted average / sum defuzzifiers combine
them with the rules' activations. A ``Function`` on an input is a membership function of
``x`` (the input value), its grade clipped to [0, 1].
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.expression import Expression, parse_expression
from fuzzynav.fuzzy.membership import Term, _check_finite

__all__ = ["Constant", "Function", "Linear"]


@dataclass(frozen=True)
class Constant(Term):
    """A Sugeno consequent of one value."""

    value: float
    kind: ClassVar[str] = "constant"

    def __post_init__(self) -> None:
        _check_finite("constant", (self.value,))

    def params(self) -> Any:
        return self.value

    def __call__(self, x: ArrayLike) -> FloatArray:
        return np.zeros_like(np.asarray(x, dtype=np.float64))

    def scalar(self, x: float) -> float:
        return 0.0

    def evaluate(self, inputs: Mapping[str, Any]) -> Any:
        return self.value


@dataclass(frozen=True)
class Linear(Term):
    """sum of coefficient * input + constant; ``coefficients`` pairs input names and factors."""

    coefficients: tuple[tuple[str, float], ...]
    constant: float = 0.0
    kind: ClassVar[str] = "linear"

    def __post_init__(self) -> None:
        _check_finite("linear", (*(c for _, c in self.coefficients), self.constant))

    def params(self) -> Any:
        return {"coefficients": dict(self.coefficients), "constant": self.constant}

    @property
    def names(self) -> frozenset[str]:
        return frozenset(n for n, _ in self.coefficients)

    def __call__(self, x: ArrayLike) -> FloatArray:
        return np.zeros_like(np.asarray(x, dtype=np.float64))

    def scalar(self, x: float) -> float:
        return 0.0

    def evaluate(self, inputs: Mapping[str, Any]) -> Any:
        total: Any = self.constant
        for name, c in self.coefficients:
            total = total + c * inputs[name]
        return total


@dataclass(frozen=True)
class Function(Term):
    """An arithmetic expression (see `fuzzynav.fuzzy.expression`): of ``x`` on an input
    (a membership function, clipped to [0, 1]), of the inputs on a Sugeno output."""

    formula: str
    expression: Expression = field(init=False, repr=False, compare=False)
    kind: ClassVar[str] = "function"

    def __post_init__(self) -> None:
        object.__setattr__(self, "expression", parse_expression(self.formula))

    def params(self) -> Any:
        return self.formula

    @property
    def names(self) -> frozenset[str]:
        return self.expression.names

    def evaluate(self, inputs: Mapping[str, Any]) -> Any:
        return self.expression(inputs)

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        mu = np.broadcast_to(np.asarray(self.expression({"x": xs}), dtype=np.float64), xs.shape)
        return np.clip(np.nan_to_num(mu, nan=0.0), 0.0, 1.0)

    def scalar(self, x: float) -> float:
        value = float(self.expression({"x": x}))
        return 0.0 if math.isnan(value) else min(max(value, 0.0), 1.0)


def check_membership_function(term: Function) -> None:
    """A function used as a membership function may only read ``x``."""
    extra = sorted(term.names - {"x"})
    if extra:
        raise ParameterError(f"function: a membership function reads only 'x', but "
                             f"'{term.formula}' reads {', '.join(extra)}")
