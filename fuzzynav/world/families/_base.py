"""What a world family is (`Family`), and the pieces families share."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import shapely
from numpy.random import Generator
from shapely.geometry.base import BaseGeometry

from fuzzynav.world._layout import Layout
from fuzzynav.world.families._options import Option
from fuzzynav.world.planning import reachable_piece

__all__ = ["Draw", "Family", "Refusals", "connected", "keeps_clear"]

#: (rng, size (W, H) [m], options, footprint radius [m]) -> a drawn layout.
Draw = Callable[[Generator, tuple[float, float], Mapping[str, Any], float], Layout]
#: (size, options, footprint radius) -> why these parameters cannot give a solvable world.
Refusals = Callable[[tuple[float, float], Mapping[str, Any], float], list[str]]


def _no_refusals(size_m: tuple[float, float], options: Mapping[str, Any],
                 radius_m: float) -> list[str]:
    return []


@dataclass(frozen=True)
class Family:
    """A kind of world: its options, default size, how to draw one and what it refuses.

    ``draw`` may return a layout without a path (the generator draws again, up to a limit);
    ``refusals`` names the parameters that can never give one, before any drawing.
    """

    name: str
    summary: str
    default_size_m: tuple[float, float]
    options: tuple[Option, ...]
    draw: Draw
    refusals: Refusals = _no_refusals
    hint: str = ""   # what to change when no drawn layout had a path

    def option(self, name: str) -> Option:
        return next(o for o in self.options if o.name == name)


def keeps_clear(layout: Layout, geom: BaseGeometry, distance_m: float) -> bool:
    """Whether ``geom`` stays ``distance_m`` away from the start and the goal."""
    ends = shapely.MultiPoint([layout.start[:2], layout.goal])
    return bool(geom.distance(ends) >= distance_m)


def connected(size_m: tuple[float, float], obstacles: Sequence[BaseGeometry],
              start: Sequence[float], goal: Sequence[float], radius_m: float) -> bool:
    """Whether the footprint can get from start to goal among ``obstacles``."""
    room = shapely.box(0.0, 0.0, *size_m)
    free = room.difference(shapely.union_all(list(obstacles))) if obstacles else room
    return reachable_piece(free, (start[0], start[1]), (goal[0], goal[1]), radius_m) is not None
