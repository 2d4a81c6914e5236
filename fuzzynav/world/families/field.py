"""``field``: a cellular-automaton obstacle course on a grid of small cylinders or blocks.

After the BARN benchmark's worlds (Perille et al., "Benchmarking Metric Ground Navigation",
SSRR 2020): cells of a grid are filled at random (``fill``), then smoothed by a few steps of
a cellular automaton (an empty cell fills with at least ``birth`` of its 8 neighbours
filled, a filled one stays with at least ``survive``); every filled cell is a cylinder (or
a block). The field's left, top and bottom border cells are always filled: a U round the
start, which is inside it near the left; the goal lies beyond the field's open right side.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from scipy.ndimage import convolve  # type: ignore[import-untyped]

from fuzzynav.world._layout import Layout, box_at, circle
from fuzzynav.world.families._base import Family
from fuzzynav.world.families._options import Option

__all__ = ["FIELD"]

_MARGIN_M = 1.2     # [m] free space between the field and the outer walls (top, bottom, left)
_EXIT_M = 3.0       # [m] free space right of the field, where the goal is
_POCKET_M = 1.0     # [m] around the start, cells are cleared
_KERNEL = np.array([[1, 1, 1], [1, 0, 1], [1, 1, 1]])


def _grid(size_m: tuple[float, float], cell: float) -> tuple[int, int]:
    width, height = size_m
    return (int((width - _MARGIN_M - _EXIT_M) // cell),
            int((height - 2 * _MARGIN_M) // cell))


def _automaton(rng: np.random.Generator, nx: int, ny: int,
               opt: Mapping[str, Any]) -> np.ndarray:
    filled = rng.random((ny, nx)) < opt["fill"]
    for _ in range(int(opt["steps"])):
        around = convolve(filled.astype(np.int64), _KERNEL, mode="constant", cval=0)
        filled = np.where(filled, around >= opt["survive"], around >= opt["birth"])
    filled[0, :] = filled[-1, :] = True   # the U: bottom, top
    filled[:, 0] = True                    # and left
    return np.asarray(filled, dtype=bool)


def _draw(rng: np.random.Generator, size_m: tuple[float, float], opt: Mapping[str, Any],
          r: float) -> Layout:
    cell = float(opt["cell"])
    nx, ny = _grid(size_m, cell)
    filled = _automaton(rng, nx, ny, opt)
    x0, y0 = _MARGIN_M, _MARGIN_M
    start_xy = (x0 + 1.5 * cell + _POCKET_M * 0.6,
                float(rng.uniform(y0 + 0.3 * ny * cell, y0 + 0.7 * ny * cell)))
    xs = x0 + (np.arange(nx) + 0.5) * cell
    ys = y0 + (np.arange(ny) + 0.5) * cell
    gx, gy = np.meshgrid(xs, ys)
    pocket = np.hypot(gx - start_xy[0], gy - start_xy[1]) < _POCKET_M + r
    filled &= ~pocket | _border(ny, nx)
    height = size_m[1]
    goal = (size_m[0] - _EXIT_M / 2, float(rng.uniform(r + 0.5, height - r - 0.5)))
    layout = Layout(size_m, (*start_xy, float(rng.uniform(-180.0, 180.0))), goal)
    radius = float(opt["radius"]) * cell
    for j, i in zip(*np.nonzero(filled), strict=True):
        cx, cy = float(xs[i]), float(ys[j])
        layout.obstacles.append(circle(cx, cy, radius) if opt["shape"] == "cylinder"
                                else box_at(cx, cy, radius, radius))
    return layout


def _border(ny: int, nx: int) -> np.ndarray:
    border = np.zeros((ny, nx), dtype=bool)
    border[0, :] = border[-1, :] = True
    border[:, 0] = True
    return border


def _refusals(size_m: tuple[float, float], opt: Mapping[str, Any], r: float) -> list[str]:
    nx, ny = _grid(size_m, float(opt["cell"]))
    if nx < 4 or ny < 6:
        return [f"a room of {size_m[0]:g} x {size_m[1]:g} m holds a field of only {nx} x {ny} "
                f"cells of {opt['cell']:g} m (it keeps {_MARGIN_M:g} m free round it and "
                f"{_EXIT_M:g} m beyond it): at least 4 x 6; enlarge --size or lower cell"]
    return []


FIELD = Family(
    name="field",
    summary="a cellular-automaton obstacle course of small cylinders or blocks on a grid "
            "(BARN-like); start inside a U of them, goal beyond the field",
    default_size_m=(14.0, 10.0),
    options=(
        Option("cell", 0.5, "grid spacing [m]", 0.2, 3.0),
        Option("radius", 0.4, "obstacle radius (half side of a block) as a share of the "
               "cell (0.5: neighbours touch)", 0.05, 0.5),
        Option("fill", 0.3, "share of cells filled before smoothing", 0.0, 0.9),
        Option("steps", 2, "smoothing steps of the automaton", 0, 10, integer=True),
        Option("birth", 4, "filled neighbours that fill an empty cell", 0, 9, integer=True),
        Option("survive", 3, "filled neighbours that keep a cell filled", 0, 9,
               integer=True),
        Option("shape", "cylinder", "what a filled cell holds", choices=("cylinder", "block")),
    ),
    draw=_draw,
    refusals=_refusals,
    hint="lower fill, or raise birth (fewer cells fill)",
)
