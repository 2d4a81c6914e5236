"""``maze``: a grid maze (a random spanning tree: dead ends) with some walls taken out (loops)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from fuzzynav.world._layout import Layout, wall
from fuzzynav.world.families._base import Family
from fuzzynav.world.families._grid import grid_edges, random_tree
from fuzzynav.world.families._options import Option

__all__ = ["MAZE", "cells_of"]


def cells_of(size_m: tuple[float, float], cell_m: float) -> tuple[int, int, float, float]:
    """Columns, rows and the cell width and height [m] for cells near ``cell_m``."""
    nx = max(2, round(size_m[0] / cell_m))
    ny = max(2, round(size_m[1] / cell_m))
    return nx, ny, size_m[0] / nx, size_m[1] / ny


def _draw(rng: np.random.Generator, size_m: tuple[float, float], opt: Mapping[str, Any],
          r: float) -> Layout:
    nx, ny, cw, ch = cells_of(size_m, float(opt["cell"]))
    edges = grid_edges(nx, ny)
    tree = random_tree(rng, nx * ny, edges)
    walled = [e for e in edges if e not in tree and rng.random() >= opt["loops"]]
    js = rng.integers(0, ny, size=2)
    start = (0.5 * cw, (js[0] + 0.5) * ch, float(rng.uniform(-180.0, 180.0)))
    goal = ((nx - 0.5) * cw, (js[1] + 0.5) * ch)
    layout = Layout(size_m, start, goal)
    layout.obstacles += _walls(walled, nx, cw, ch, size_m=size_m, t=float(opt["wall"]))
    return layout


def _walls(walled: list[tuple[int, int]], nx: int, cw: float, ch: float, *,
           size_m: tuple[float, float], t: float) -> list[tuple[str, Any]]:
    """The walls between the cell pairs, collinear neighbours merged into one wall each,
    lengthened by half the thickness at each end (closed corners), inside the room."""
    vertical: dict[int, list[int]] = {}    # x index of the line -> rows walled
    horizontal: dict[int, list[int]] = {}  # y index of the line -> columns walled
    for a, b in walled:
        i, j = a % nx, a // nx
        if b == a + 1:
            vertical.setdefault(i + 1, []).append(j)
        else:
            horizontal.setdefault(j + 1, []).append(i)
    out = []
    for line, runs in sorted(vertical.items()):
        for lo, hi in _runs(runs):
            y0, y1 = max(lo * ch - t / 2, 0.0), min((hi + 1) * ch + t / 2, size_m[1])
            out.append(wall(line * cw, y0, line * cw, y1, t))
    for line, runs in sorted(horizontal.items()):
        for lo, hi in _runs(runs):
            x0, x1 = max(lo * cw - t / 2, 0.0), min((hi + 1) * cw + t / 2, size_m[0])
            out.append(wall(x0, line * ch, x1, line * ch, t))
    return out


def _runs(values: list[int]) -> list[tuple[int, int]]:
    """Consecutive runs of the sorted values, as (first, last)."""
    out: list[tuple[int, int]] = []
    for v in sorted(values):
        if out and v == out[-1][1] + 1:
            out[-1] = (out[-1][0], v)
        else:
            out.append((v, v))
    return out


def _refusals(size_m: tuple[float, float], opt: Mapping[str, Any], r: float) -> list[str]:
    _, _, cw, ch = cells_of(size_m, float(opt["cell"]))
    corridor = min(cw, ch) - float(opt["wall"])
    if corridor <= 2.0 * r:
        return [f"cells of {cw:.3g} x {ch:.3g} m with walls {opt['wall']:g} m thick leave "
                f"corridors {corridor:.3g} m wide, and the footprint is {2 * r:g} m across: "
                f"raise cell"]
    return []


MAZE = Family(
    name="maze",
    summary="a grid maze: a random spanning tree of cells (dead ends), some walls removed "
            "(loops); start in the left column, goal in the right",
    default_size_m=(12.0, 9.0),
    options=(
        Option("cell", 1.5, "cell size [m] (the room is cut into whole cells)", 0.5, 10.0),
        Option("wall", 0.1, "wall thickness [m]", 0.02, 1.0),
        Option("loops", 0.1, "share of the tree's remaining walls taken out", 0.0, 1.0),
    ),
    draw=_draw,
    refusals=_refusals,
)
