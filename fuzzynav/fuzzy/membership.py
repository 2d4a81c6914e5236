"""Membership functions: immutable parameters, a vectorised and a scalar evaluation.

Shapes follow scikit-fuzzy's ``trimf``/``trapmf``/``gaussmf`` (cross-checked in the tests);
shoulders come from repeated points (``trapezoid: [0, 0, 0.4, 1]`` is 1 from 0 to 0.4).
``Points`` is piecewise linear with numpy.interp semantics: constant beyond the end points,
which is what the chip's membership memory holds.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray
from fuzzynav.errors import ParameterError

__all__ = ["Gaussian", "MembershipFunction", "Points", "Trapezoid", "Triangle"]

_SIGMA_MIN, _SIGMA_MAX = 1e-150, 1e150  # gaussian sigma: see Gaussian.__post_init__


def _check_finite(kind: str, values: tuple[float, ...]) -> None:
    if not all(math.isfinite(v) for v in values):
        raise ParameterError(f"{kind}: expected finite numbers, but got {list(values)}")


def _check_ordered(kind: str, values: tuple[float, ...]) -> None:
    _check_finite(kind, values)
    if any(b < a for a, b in itertools.pairwise(values)):
        raise ParameterError(f"{kind}: expected non-decreasing points, but got {list(values)}")


@dataclass(frozen=True)
class Trapezoid:
    """0 below a, rising to 1 at b, 1 up to c, falling to 0 at d (a <= b <= c <= d)."""

    a: float
    b: float
    c: float
    d: float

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
class Triangle:
    """0 below a, rising to 1 at b, falling to 0 at c (a <= b <= c)."""

    a: float
    b: float
    c: float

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
class Gaussian:
    """exp(-(x - mean)^2 / (2 sigma^2)), sigma > 0."""

    mean: float
    sigma: float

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

    @property
    def support(self) -> tuple[float, float]:
        return (-math.inf, math.inf)


@dataclass(frozen=True)
class Points:
    """Piecewise linear through (xs[k], mus[k]); constant beyond the end points."""

    xs: tuple[float, ...]
    mus: tuple[float, ...]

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


MembershipFunction = Triangle | Trapezoid | Gaussian | Points
