"""``clutter``: random rectangles, convex polygons and circles (`fuzzynav world random`)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from fuzzynav.world._layout import Layout
from fuzzynav.world.families._base import Family
from fuzzynav.world.families._options import Option
from fuzzynav.world.generate import clutter_layout

__all__ = ["CLUTTER"]


def _draw(rng: np.random.Generator, size_m: tuple[float, float], opt: Mapping[str, Any],
          r: float) -> Layout:
    return clutter_layout(rng, int(opt["obstacles"]), size_m, r)[0]


def _refusals(size_m: tuple[float, float], opt: Mapping[str, Any], r: float) -> list[str]:
    if size_m[0] < 8 * r or size_m[1] < 4 * r:
        return [f"a room of {size_m[0]:g} x {size_m[1]:g} m is too small for the footprint: "
                f"at least {8 * r:g} x {4 * r:g} m"]
    return []


CLUTTER = Family(
    name="clutter",
    summary="random rectangles, convex polygons and circles, each kept only if start and "
            "goal stay connected (fuzzynav world random)",
    default_size_m=(12.0, 8.0),
    options=(Option("obstacles", 12, "obstacles to place (fewer if they do not fit)",
                    0, 500, integer=True),),
    draw=_draw,
    refusals=_refusals,
)
