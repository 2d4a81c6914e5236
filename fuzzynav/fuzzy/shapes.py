"""More membership shapes of fuzzylite 7: cosine, concave, spike, gaussian product.

As in `fuzzynav.fuzzy.smooth`: exact scalar forms (``math``) beside vectorised ones (numpy),
tested against scikit-fuzzy (``gauss2mf``) and fuzzylite's formulas written out independently.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.membership import Term, _check_finite
from fuzzynav.fuzzy.smooth import _positive

__all__ = ["Concave", "Cosine", "GaussianProduct", "Spike"]


@dataclass(frozen=True)
class Cosine(Term):
    """0.5 (1 + cos(2 pi (x - center) / width)) on center +- width / 2, else 0."""

    center: float
    width: float
    kind: ClassVar[str] = "cosine"

    def __post_init__(self) -> None:
        _check_finite("cosine", (self.center, self.width))
        _positive("cosine", "width", self.width)

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        inside = np.abs(xs - self.center) <= 0.5 * self.width
        mu = 0.5 * (1.0 + np.cos(2.0 * math.pi * (xs - self.center) / self.width))
        return np.asarray(np.where(inside, mu, 0.0))

    def scalar(self, x: float) -> float:
        if abs(x - self.center) > 0.5 * self.width:
            return 0.0
        return 0.5 * (1.0 + math.cos(2.0 * math.pi * (x - self.center) / self.width))

    def breakpoints(self) -> tuple[float, ...]:
        half = 0.5 * self.width
        return (self.center - half, self.center, self.center + half)

    def constant_on(self, lo: float, hi: float) -> float | None:
        half = 0.5 * self.width
        return 0.0 if hi <= self.center - half or lo >= self.center + half else None

    @property
    def support(self) -> tuple[float, float]:
        return (self.center - 0.5 * self.width, self.center + 0.5 * self.width)


@dataclass(frozen=True)
class Concave(Term):
    """fuzzylite's Concave: 0.5 at ``inflection``, 1 from ``end`` on (increasing when
    inflection < end: (end - inflection) / (2 end - inflection - x); mirrored otherwise)."""

    inflection: float
    end: float
    kind: ClassVar[str] = "concave"

    def __post_init__(self) -> None:
        _check_finite("concave", (self.inflection, self.end))
        if self.inflection == self.end:
            raise ParameterError("concave: expected an inflection other than the end")

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        i, e = self.inflection, self.end
        with np.errstate(divide="ignore", invalid="ignore"):
            if i < e:
                mu = np.where(xs < e, (e - i) / (2.0 * e - i - xs), 1.0)
            else:
                mu = np.where(xs > e, (i - e) / (i - 2.0 * e + xs), 1.0)
        out: FloatArray = np.clip(np.nan_to_num(np.asarray(mu), nan=0.0), 0.0, 1.0)
        return out

    def scalar(self, x: float) -> float:
        i, e = self.inflection, self.end
        if i < e:
            return min((e - i) / (2.0 * e - i - x), 1.0) if x < e else 1.0
        return min((i - e) / (i - 2.0 * e + x), 1.0) if x > e else 1.0

    def breakpoints(self) -> tuple[float, ...]:
        return (self.end,)

    def constant_on(self, lo: float, hi: float) -> float | None:
        if self.inflection < self.end:
            return 1.0 if lo >= self.end else None
        return 1.0 if hi <= self.end else None

    def inverse(self, level: float) -> float:
        i, e = self.inflection, self.end
        level = max(level, 1e-300)
        return 2.0 * e - i - (e - i) / level if i < e else (i - e) / level - i + 2.0 * e


@dataclass(frozen=True)
class Spike(Term):
    """exp(-|10 (x - center) / width|) (fuzzylite's Spike)."""

    center: float
    width: float
    kind: ClassVar[str] = "spike"

    def __post_init__(self) -> None:
        _check_finite("spike", (self.center, self.width))
        _positive("spike", "width", self.width)

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        return np.asarray(np.exp(-np.abs(10.0 * (xs - self.center) / self.width)))

    def scalar(self, x: float) -> float:
        return math.exp(-abs(10.0 * (x - self.center) / self.width))

    def breakpoints(self) -> tuple[float, ...]:
        return (self.center,)


@dataclass(frozen=True)
class GaussianProduct(Term):
    """Gaussian (mean_a, sigma_a) left of mean_a, 1 between, gaussian (mean_b, sigma_b) right
    of mean_b (fuzzylite's GaussianProduct; skfuzzy.gauss2mf when mean_a <= mean_b)."""

    mean_a: float
    sigma_a: float
    mean_b: float
    sigma_b: float
    kind: ClassVar[str] = "gaussian_product"

    def __post_init__(self) -> None:
        _check_finite("gaussian_product", (self.mean_a, self.sigma_a, self.mean_b, self.sigma_b))
        for name, value in (("sigma_a", self.sigma_a), ("sigma_b", self.sigma_b)):
            if not 1e-150 <= value <= 1e150:
                raise ParameterError(f"gaussian_product: expected 1e-150 <= {name} <= 1e150, "
                                     f"but got {value}")

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        a = np.where(xs < self.mean_a,
                     np.exp(-((xs - self.mean_a) ** 2) / (2.0 * self.sigma_a**2)), 1.0)
        b = np.where(xs > self.mean_b,
                     np.exp(-((xs - self.mean_b) ** 2) / (2.0 * self.sigma_b**2)), 1.0)
        out: FloatArray = np.asarray(a * b, dtype=np.float64)
        return out

    def scalar(self, x: float) -> float:
        a = math.exp(-((x - self.mean_a) ** 2) / (2.0 * self.sigma_a**2)) \
            if x < self.mean_a else 1.0
        b = math.exp(-((x - self.mean_b) ** 2) / (2.0 * self.sigma_b**2)) \
            if x > self.mean_b else 1.0
        return a * b

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(sorted((self.mean_a, self.mean_b)))

    def constant_on(self, lo: float, hi: float) -> float | None:
        return 1.0 if self.mean_a <= lo and hi <= self.mean_b else None
