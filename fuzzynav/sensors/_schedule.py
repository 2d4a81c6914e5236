"""The ring's firing schedule and its small enumerations (used by `SonarRing`)."""

from __future__ import annotations

import enum
import math
from collections.abc import Iterator
from dataclasses import dataclass

__all__ = ["Blanking", "ConeModel", "Firing", "FiringSchedule"]


class ConeModel(enum.Enum):
    """How a transducer's cone is read."""

    RAYS = "rays"    # rays_per_beam rays across the cone, the nearest first hit
    WEDGE = "wedge"  # the exact wedge: the nearest echo source inside it (Polaroid physics)


class Blanking(enum.Enum):
    """What an echo nearer than the minimum range reads."""

    CLAMP = "clamp"  # the minimum range
    LOST = "lost"    # nothing: that ray gives no echo


@dataclass(frozen=True)
class Firing:
    """One ping of a group: its running number, time [s] and group index."""

    index: int
    time_s: float
    group: int


@dataclass(frozen=True)
class FiringSchedule:
    """Groups fire in turn, one every ``period_s``, the first at ``t0_s``."""

    groups: tuple[tuple[int, ...], ...]
    period_s: float
    t0_s: float = 0.0

    @property
    def cycle_s(self) -> float:
        """Time for the whole ring to fire once [s]."""
        return self.period_s * len(self.groups)

    def group_of(self, index: int) -> int:
        """The group that fires at running number ``index``."""
        return index % len(self.groups)

    def time_of(self, index: int) -> float:
        """The firing time [s] of running number ``index``."""
        return self.t0_s + index * self.period_s

    def firings(self, t_from_s: float, t_to_s: float) -> Iterator[Firing]:
        """Every firing with t_from_s <= time < t_to_s, in time order."""
        first = max(0, math.ceil((t_from_s - self.t0_s) / self.period_s - 1e-9))
        index = first
        while (t := self.time_of(index)) < t_to_s:
            yield Firing(index, t, self.group_of(index))
            index += 1
