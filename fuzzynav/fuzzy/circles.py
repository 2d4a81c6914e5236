"""fuzzylite 8's circular terms: ``Arc`` (a quarter circle, a shoulder) and ``SemiEllipse``.

Arc(start, end): 0 at start rising along a quarter circle of radius |end - start| to 1 at
end, then 1 (falling when end < start; constant beyond both ends, monotonic: a Tsukamoto
consequent). SemiEllipse(start, end): the upper half of an ellipse over [start, end],
1 at the middle, 0 outside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.membership import Term, _check_finite

__all__ = ["Arc", "SemiEllipse"]


def _distinct(kind: str, start: float, end: float) -> None:
    _check_finite(kind, (start, end))
    if start == end:
        raise ParameterError(f"{kind}: expected start != end, but got {start} twice")


@dataclass(frozen=True)
class Arc(Term):
    """sqrt(r^2 - (x - end)^2) / |r| between start and end (r = end - start), 1 beyond end,
    0 beyond start."""

    start: float
    end: float
    kind: ClassVar[str] = "arc"

    def __post_init__(self) -> None:
        _distinct("arc", self.start, self.end)

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        r = self.end - self.start
        t = np.clip((xs - self.start) / r, 0.0, 1.0)      # 0 at start, 1 at end
        return np.asarray(np.sqrt(np.clip(1.0 - (1.0 - t) ** 2, 0.0, 1.0)))

    def scalar(self, x: float) -> float:
        t = min(max((x - self.start) / (self.end - self.start), 0.0), 1.0)
        return math.sqrt(max(0.0, 1.0 - (1.0 - t) ** 2))

    def breakpoints(self) -> tuple[float, ...]:
        return (min(self.start, self.end), max(self.start, self.end))

    def constant_on(self, lo: float, hi: float) -> float | None:
        a, b = self.breakpoints()
        if hi <= a:
            return 0.0 if self.end > self.start else 1.0
        if lo >= b:
            return 1.0 if self.end > self.start else 0.0
        return None

    def inverse(self, level: float) -> float:
        """The x where the grade is ``level`` (Tsukamoto)."""
        level = min(max(level, 0.0), 1.0)
        return self.end - (self.end - self.start) * math.sqrt(1.0 - level * level)

    @property
    def support(self) -> tuple[float, float]:
        return (self.start, math.inf) if self.end > self.start else (-math.inf, self.start)


@dataclass(frozen=True)
class SemiEllipse(Term):
    """sqrt(r^2 - (x - c)^2) / r on [start, end] (c its middle, r half its width), else 0."""

    start: float
    end: float
    kind: ClassVar[str] = "semi_ellipse"

    def __post_init__(self) -> None:
        _distinct("semi_ellipse", self.start, self.end)

    def __call__(self, x: ArrayLike) -> FloatArray:
        xs = np.asarray(x, dtype=np.float64)
        lo, hi = sorted((self.start, self.end))
        u = (xs - 0.5 * (lo + hi)) / (0.5 * (hi - lo))    # -1 .. 1 across the ellipse
        return np.asarray(np.where(np.abs(u) <= 1.0, np.sqrt(np.clip(1.0 - u * u, 0.0, 1.0)),
                                   0.0))

    def scalar(self, x: float) -> float:
        lo, hi = sorted((self.start, self.end))
        u = (x - 0.5 * (lo + hi)) / (0.5 * (hi - lo))
        return math.sqrt(max(0.0, 1.0 - u * u)) if abs(u) <= 1.0 else 0.0

    def breakpoints(self) -> tuple[float, ...]:
        lo, hi = sorted((self.start, self.end))
        return (lo, 0.5 * (lo + hi), hi)

    def constant_on(self, lo: float, hi: float) -> float | None:
        a, _, b = self.breakpoints()
        return 0.0 if hi <= a or lo >= b else None

    @property
    def support(self) -> tuple[float, float]:
        a, _, b = self.breakpoints()
        return (a, b)
