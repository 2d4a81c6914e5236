"""``forest``: round pillars and square posts of mixed sizes, start on the left, goal right."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from fuzzynav.world._layout import Layout, box_at, circle
from fuzzynav.world.families._base import Family, keeps_clear
from fuzzynav.world.families._ends import left_to_right
from fuzzynav.world.families._options import Option

__all__ = ["FOREST"]

_TRIES = 60  # draws per obstacle before it is given up


def _draw(rng: np.random.Generator, size_m: tuple[float, float], opt: Mapping[str, Any],
          r: float) -> Layout:
    width, height = size_m
    layout = left_to_right(rng, size_m, r)
    placed: list[BaseGeometry] = []
    for _ in range(int(opt["count"])):
        for _ in range(_TRIES):
            radius = float(rng.uniform(opt["min_radius"], opt["max_radius"]))
            cx, cy = float(rng.uniform(0.0, width)), float(rng.uniform(0.0, height))
            if rng.random() < opt["posts"]:
                item = box_at(cx, cy, radius, radius, float(rng.uniform(0.0, math.pi / 2)))
            else:
                item = circle(cx, cy, radius)
            geom = item[1]
            if not keeps_clear(layout, geom, r + 0.3):
                continue
            if placed and float(np.min(shapely.distance(geom, placed))) < opt["min_gap"]:
                continue
            placed.append(geom)
            layout.obstacles.append(item)
            break
    return layout


def _refusals(size_m: tuple[float, float], opt: Mapping[str, Any], r: float) -> list[str]:
    if opt["min_radius"] > opt["max_radius"]:
        return [f"min_radius {opt['min_radius']:g} m is above max_radius "
                f"{opt['max_radius']:g} m"]
    return []


FOREST = Family(
    name="forest",
    summary="pillars (circles) and posts (turned squares) of mixed sizes; start left, goal right",
    default_size_m=(14.0, 10.0),
    options=(
        Option("count", 30, "pillars and posts to place (fewer if they do not fit)",
               0, 500, integer=True),
        Option("min_radius", 0.1, "smallest radius (half side of a post) [m]", 0.05, 2.0),
        Option("max_radius", 0.5, "largest radius [m]", 0.05, 3.0),
        Option("posts", 0.3, "share of square posts among them", 0.0, 1.0),
        Option("min_gap", 1.0, "least distance between two of them [m] (below 0.9 the "
               "footprint may be shut out: drawn again)", 0.0, 10.0),
    ),
    draw=_draw,
    refusals=_refusals,
    hint="raise min_gap or lower count",
)
