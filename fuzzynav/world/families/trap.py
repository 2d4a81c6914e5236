"""``trap``: a U, V or C shaped trap between start and goal, its open side to the start."""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from shapely.geometry.base import BaseGeometry

from fuzzynav.world._layout import Layout, circle, wall
from fuzzynav.world.families._base import Family, connected, keeps_clear
from fuzzynav.world.families._options import Option

__all__ = ["TRAP"]

_ARC_SEGMENTS = 8
_TRIES = 40


def _shape(kind: str, width: float, depth: float) -> list[tuple[tuple[float, float],
                                                                 tuple[float, float]]]:
    """Wall segments of a trap in its own frame: open towards -x, centred on the origin."""
    h, d = width / 2.0, depth / 2.0
    if kind == "u":
        return [((-d, h), (d, h)), ((d, h), (d, -h)), ((d, -h), (-d, -h))]
    if kind == "v":
        return [((-d, h), (d, 0.0)), ((d, 0.0), (-d, -h))]
    angles = np.linspace(math.pi / 2, -math.pi / 2, _ARC_SEGMENTS + 1)  # "c": a half circle
    pts = [(float(h * math.cos(a)), float(h * math.sin(a))) for a in angles]
    return list(itertools.pairwise(pts))


def _draw(rng: np.random.Generator, size_m: tuple[float, float], opt: Mapping[str, Any],
          r: float) -> Layout:
    width, height = size_m
    layout = Layout(size_m, (1.5, height / 2 + float(rng.uniform(-0.5, 0.5)),
                             float(rng.uniform(-180.0, 180.0))),
                    (width - 1.5, height / 2 + float(rng.uniform(-0.5, 0.5))))
    kind = str(opt["kind"]) if opt["kind"] != "mixed" else str(rng.choice(["u", "v", "c"]))
    w, depth = float(opt["width"]), float(opt["depth"])
    cx = float(rng.uniform(0.45, 0.55)) * width
    cy = height / 2 + float(rng.uniform(-0.5, 0.5)) * opt["offset"] * w
    theta = math.radians(float(rng.uniform(-15.0, 15.0)))
    c, s = math.cos(theta), math.sin(theta)
    for (ax, ay), (bx, by) in _shape(kind, w, depth):
        layout.obstacles.append(wall(cx + c * ax - s * ay, cy + s * ax + c * ay,
                                     cx + c * bx - s * by, cy + s * bx + c * by,
                                     float(opt["wall"])))
    kept: list[BaseGeometry] = [g for _, g in layout.obstacles]
    for _ in range(int(opt["extras"])):
        for _ in range(_TRIES):
            item = circle(float(rng.uniform(0, width)), float(rng.uniform(0, height)),
                          float(rng.uniform(0.15, 0.5)))
            if keeps_clear(layout, item[1], r + 0.5) and connected(
                    size_m, [*kept, item[1]], layout.start, layout.goal, r):
                kept.append(item[1])
                layout.obstacles.append(item)
                break
    return layout


def _refusals(size_m: tuple[float, float], opt: Mapping[str, Any], r: float) -> list[str]:
    problems = []
    around = size_m[1] - float(opt["width"]) * (1 + float(opt["offset"]) / 2) \
        - 2 * float(opt["wall"])
    if around < 2 * (2 * r + 0.2):
        problems.append(f"a trap {opt['width']:g} m wide leaves {around:.3g} m beside it "
                        f"in a room {size_m[1]:g} m high; the footprint needs "
                        f"{2 * r + 0.2:g} m on a side: lower width or raise the height")
    if size_m[0] < float(opt["depth"]) + 6.0:
        problems.append(f"a room {size_m[0]:g} m long has no room for start, trap "
                        f"{opt['depth']:g} m deep and goal: at least depth + 6 m")
    return problems


TRAP = Family(
    name="trap",
    summary="a U, V or C (concave) trap between start and goal, its open side to the start, "
            "and a few pillars",
    default_size_m=(14.0, 9.0),
    options=(
        Option("kind", "mixed", "the trap's shape (mixed: one of the three at random)",
               choices=("u", "v", "c", "mixed")),
        Option("width", 3.0, "width of its mouth [m]", 1.0, 20.0),
        Option("depth", 2.5, "depth of a U or V [m] (a C is a half circle)", 0.5, 20.0),
        Option("wall", 0.15, "wall thickness [m]", 0.02, 1.0),
        Option("offset", 0.5, "how far its centre may lie off the middle, as a share of "
               "its width", 0.0, 1.0),
        Option("extras", 4, "pillars added round it", 0, 50, integer=True),
    ),
    draw=_draw,
    refusals=_refusals,
)
