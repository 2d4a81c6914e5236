"""Membership functions: immutable parameters, a vectorised and a scalar evaluation.

Shapes follow scikit-fuzzy's ``trimf``/``trapmf``/``gaussmf`` (cross-checked in the tests);
shoulders come from repeated points (``trapezoid: [0, 0, 0.4, 1]`` is 1 from 0 to 0.4).
``Points`` is piecewise linear with numpy.interp semantics: constant beyond the end points,
which is what the chip's membership memory holds.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import astuple, dataclass, fields
from typing import Any, ClassVar, TypeAlias

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray
from fuzzynav.errors import ParameterError

__all__ = ["MONOTONIC", "TERM_KINDS", "Arc", "Bell", "Binary", "Concave", "Constant", "Cosine",
           "Function", "Gaussian", "GaussianProduct", "Linear", "MembershipFunction",
           "OutputTerm", "PiShape", "Points", "Ramp", "Rectangle", "SShape", "SemiEllipse",
           "Sigmoid", "SigmoidDifference", "SigmoidProduct", "Spike", "SugenoTerm", "Term",
           "Trapezoid", "Triangle", "ZShape"]

_SIGMA_MIN, _SIGMA_MAX = 1e-150, 1e150  # gaussian sigma: see Gaussian.__post_init__


def _check_finite(kind: str, values: tuple[float, ...]) -> None:
    if not all(math.isfinite(v) for v in values):
        raise ParameterError(f"{kind}: expected finite numbers, but got {list(values)}")


def _check_ordered(kind: str, values: tuple[float, ...]) -> None:
    _check_finite(kind, values)
    if any(b < a for a, b in itertools.pairwise(values)):
        raise ParameterError(f"{kind}: expected non-decreasing points, but got {list(values)}")


class Term:
    """What every term shares (a mixin of frozen dataclasses; see the module docstring)."""

    kind: ClassVar[str] = ""
    linear: ClassVar[bool] = False        # linear between consecutive break points

    def params(self) -> list[Any]:
        """The parameters as the YAML file lists them."""
        return list(astuple(self))  # type: ignore[call-overload]

    def breakpoints(self) -> tuple[float, ...]:
        return ()

    def constant_on(self, lo: float, hi: float) -> float | None:
        """The value on the open interval (lo, hi) when it is provably constant there."""
        return None

    @property
    def support(self) -> tuple[float, float]:
        return (-math.inf, math.inf)


@dataclass(frozen=True)
class Trapezoid(Term):
    """0 below a, rising to 1 at b, 1 up to c, falling to 0 at d (a <= b <= c <= d)."""

    a: float
    b: float
    c: float
    d: float
    kind: ClassVar[str] = "trapezoid"
    linear: ClassVar[bool] = True

    def breakpoints(self) -> tuple[float, ...]:
        return (self.a, self.b, self.c, self.d)

    def __post_init__(self) -> None:
        _check_ordered("trapezoid", (self.a, self.b, self.c, self.d))

    def __call__(self, x: ArrayLike) -> FloatArray:
        # clip(min(rise, fall), 0, 1) picks exactly the branch `scalar` computes (off the
        # plateau the other ratio is >= 1), so both give the same bits; a vertical edge
        # (a == b or c == d) is a step: +inf on its inside, -inf outside. (The engine never
        # passes NaN; here it gives 0 like `scalar`.)
        xs = np.asarray(x, dtype=np.float64)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):   # far ratios
            if self.b > self.a:
                rise = (xs - self.a) / (self.b - self.a)
            else:
                rise = np.where(xs >= self.a, np.inf, -np.inf)
            if self.d > self.c:
                fall = (self.d - xs) / (self.d - self.c)
            else:
                fall = np.where(xs <= self.d, np.inf, -np.inf)
        mu = np.asarray(np.clip(np.minimum(rise, fall), 0.0, 1.0), dtype=np.float64)
        return np.nan_to_num(mu, copy=False, nan=0.0)       # NaN -> 0, as `scalar` says

    def scalar(self, x: float) -> float:
        if x < self.b:
            return (x - self.a) / (self.b - self.a) if x > self.a else 0.0
        if x <= self.c:
            return 1.0
        return (self.d - x) / (self.d - self.c) if x < self.d else 0.0

    @property
    def support(self) -> tuple[float, float]:
        return (self.a, self.d)


@dataclass(frozen=True)
class Triangle(Term):
    """0 below a, rising to 1 at b, falling to 0 at c (a <= b <= c)."""

    a: float
    b: float
    c: float
    kind: ClassVar[str] = "triangle"
    linear: ClassVar[bool] = True

    def breakpoints(self) -> tuple[float, ...]:
        return (self.a, self.b, self.c)

    def __post_init__(self) -> None:
        _check_ordered("triangle", (self.a, self.b, self.c))

    def _as_trapezoid(self) -> Trapezoid:
        return Trapezoid(self.a, self.b, self.b, self.c)

    def __call__(self, x: ArrayLike) -> FloatArray:
        return self._as_trapezoid()(x)

    def scalar(self, x: float) -> float:
        if x < self.b:
            return (x - self.a) / (self.b - self.a) if x > self.a else 0.0
        if x == self.b:
            return 1.0
        return (self.c - x) / (self.c - self.b) if x < self.c else 0.0

    @property
    def support(self) -> tuple[float, float]:
        return (self.a, self.c)


@dataclass(frozen=True)
class Gaussian(Term):
    """exp(-(x - mean)^2 / (2 sigma^2)), sigma > 0."""

    mean: float
    sigma: float
    kind: ClassVar[str] = "gaussian"

    def breakpoints(self) -> tuple[float, ...]:
        return (self.mean,)

    def __post_init__(self) -> None:
        _check_finite("gaussian", (self.mean, self.sigma))
        # 2 sigma^2 must be a normal float: a smaller sigma gives 0/0 at the mean, a
        # larger one overflows to inf (a grade of 1 everywhere in disguise).
        if not _SIGMA_MIN <= self.sigma <= _SIGMA_MAX:
            raise ParameterError(f"gaussian: expected {_SIGMA_MIN:g} <= sigma <= "
                                 f"{_SIGMA_MAX:g}, but got {self.sigma}")

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        return np.asarray(np.exp(-((xs - self.mean) ** 2) / (2.0 * self.sigma**2)))

    def scalar(self, x: float) -> float:
        return math.exp(-((x - self.mean) ** 2) / (2.0 * self.sigma**2))


@dataclass(frozen=True)
class Points(Term):
    """Piecewise linear through (xs[k], mus[k]); constant beyond the end points."""

    xs: tuple[float, ...]
    mus: tuple[float, ...]
    kind: ClassVar[str] = "points"
    linear: ClassVar[bool] = True

    def params(self) -> list[Any]:
        return [[x, m] for x, m in zip(self.xs, self.mus, strict=True)]

    def breakpoints(self) -> tuple[float, ...]:
        return self.xs

    def __post_init__(self) -> None:
        if len(self.xs) != len(self.mus) or len(self.xs) < 1:
            raise ParameterError(
                f"points: expected at least one [x, mu] pair, but got {len(self.xs)} x and "
                f"{len(self.mus)} mu values")
        _check_ordered("points (x values)", self.xs)
        _check_finite("points (mu values)", self.mus)
        if any(m < 0.0 or m > 1.0 for m in self.mus):
            raise ParameterError(f"points: expected mu values in [0, 1], but got {list(self.mus)}")

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        # np.interp can round past both neighbours across a tiny, steep interval (a
        # -1e-16 grade between points 1e-27 apart): clip back to the unit interval.
        return np.clip(np.interp(xs, self.xs, self.mus), 0.0, 1.0)

    def scalar(self, x: float) -> float:
        return min(max(float(np.interp(x, self.xs, self.mus)), 0.0), 1.0)

    @property
    def support(self) -> tuple[float, float]:
        return (self.xs[0], self.xs[-1])


@dataclass(frozen=True)
class Rectangle(Term):
    """1 on [start, end], 0 elsewhere (fuzzylite's Rectangle)."""

    start: float
    end: float
    kind: ClassVar[str] = "rectangle"
    linear: ClassVar[bool] = True

    def __post_init__(self) -> None:
        _check_ordered("rectangle", (self.start, self.end))

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        return ((xs >= self.start) & (xs <= self.end)).astype(np.float64)

    def scalar(self, x: float) -> float:
        return 1.0 if self.start <= x <= self.end else 0.0

    def breakpoints(self) -> tuple[float, ...]:
        return (self.start, self.end)

    @property
    def support(self) -> tuple[float, float]:
        return (self.start, self.end)


@dataclass(frozen=True)
class Ramp(Term):
    """0 at start, rising (or falling, when end < start) linearly to 1 at end, then 1."""

    start: float
    end: float
    kind: ClassVar[str] = "ramp"
    linear: ClassVar[bool] = True

    def __post_init__(self) -> None:
        _check_finite("ramp", (self.start, self.end))
        if self.start == self.end:
            raise ParameterError(f"ramp: expected start != end, but got {self.start} twice")

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        mu = np.clip((xs - self.start) / (self.end - self.start), 0.0, 1.0)
        return np.nan_to_num(mu, copy=False, nan=0.0)

    def scalar(self, x: float) -> float:
        return min(max((x - self.start) / (self.end - self.start), 0.0), 1.0)

    def breakpoints(self) -> tuple[float, ...]:
        return (min(self.start, self.end), max(self.start, self.end))

    def inverse(self, level: float) -> float:
        """The x where the grade is ``level`` (Tsukamoto)."""
        return self.start + level * (self.end - self.start)

    @property
    def support(self) -> tuple[float, float]:
        return (self.start, math.inf) if self.end > self.start else (-math.inf, self.start)


@dataclass(frozen=True)
class Binary(Term):
    """1 from start on in the direction of ``direction`` (toward +inf when direction >
    start, toward -inf when below), 0 elsewhere (fuzzylite's Binary)."""

    start: float
    direction: float
    kind: ClassVar[str] = "binary"
    linear: ClassVar[bool] = True

    def __post_init__(self) -> None:
        if not math.isfinite(self.start) or math.isnan(self.direction):
            raise ParameterError(f"binary: expected a finite start and a direction, but got "
                                 f"{[self.start, self.direction]}")
        if self.direction == self.start:
            raise ParameterError("binary: expected a direction other than the start")

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        on = xs >= self.start if self.direction > self.start else xs <= self.start
        return np.asarray(on, dtype=np.float64)

    def scalar(self, x: float) -> float:
        if self.direction > self.start:
            return 1.0 if x >= self.start else 0.0
        return 1.0 if x <= self.start else 0.0

    def breakpoints(self) -> tuple[float, ...]:
        return (self.start,)

    @property
    def support(self) -> tuple[float, float]:
        return (self.start, math.inf) if self.direction > self.start else (-math.inf, self.start)


# The smooth shapes and the Takagi-Sugeno consequents import the helpers above.
from fuzzynav.fuzzy.circles import Arc, SemiEllipse  # noqa: E402
from fuzzynav.fuzzy.consequents import Constant, Function, Linear  # noqa: E402
from fuzzynav.fuzzy.shapes import Concave, Cosine, GaussianProduct, Spike  # noqa: E402
from fuzzynav.fuzzy.smooth import (  # noqa: E402
    Bell,
    PiShape,
    Sigmoid,
    SigmoidDifference,
    SigmoidProduct,
    SShape,
    ZShape,
)

MembershipFunction: TypeAlias = (
    Triangle | Trapezoid | Gaussian | Points | Rectangle | Ramp | Binary | Bell | Sigmoid
    | SigmoidDifference | SigmoidProduct | SShape | ZShape | PiShape | Cosine | Concave
    | Spike | GaussianProduct | Arc | SemiEllipse | Function | Constant | Linear)
#: A consequent term of a Takagi-Sugeno output (weighted average / sum defuzzifiers).
SugenoTerm: TypeAlias = Constant | Linear | Function
OutputTerm: TypeAlias = MembershipFunction
#: Terms that are monotonic, with ``inverse(level)``: Tsukamoto consequents.
MONOTONIC = (Ramp, Sigmoid, SShape, ZShape, Concave, Arc)

#: YAML key -> (class, parameter names), in the order the file lists them.
TERM_KINDS: dict[str, tuple[type[Term], tuple[str, ...]]] = {
    cls.kind: (cls, tuple(f.name for f in fields(cls)))
    for cls in (Triangle, Trapezoid, Gaussian, Points, Rectangle, Ramp, Binary, Bell, Sigmoid,
                SigmoidDifference, SigmoidProduct, SShape, ZShape, PiShape, Cosine, Concave,
                Spike, GaussianProduct, Arc, SemiEllipse, Constant, Linear, Function)
}
