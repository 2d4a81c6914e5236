"""``rooms``: a floor plan of rooms joined by doors (a tree of doors plus a few more), with
furniture; start in one room, goal in the room farthest from it by doors."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import shapely
from scipy.sparse import coo_matrix  # type: ignore[import-untyped]
from scipy.sparse.csgraph import shortest_path  # type: ignore[import-untyped]
from shapely.geometry.base import BaseGeometry

from fuzzynav.world._layout import Layout, box_at, wall
from fuzzynav.world.families._base import Family, connected, keeps_clear
from fuzzynav.world.families._grid import grid_edges, random_tree
from fuzzynav.world.families._options import Option
from fuzzynav.world.families.maze import cells_of

__all__ = ["ROOMS"]

_TRIES = 30  # draws per piece of furniture


def _draw(rng: np.random.Generator, size_m: tuple[float, float], opt: Mapping[str, Any],
          r: float) -> Layout:
    nx, ny, cw, ch = cells_of(size_m, float(opt["room"]))
    edges = grid_edges(nx, ny)
    tree = random_tree(rng, nx * ny, edges)
    doors = [e for e in edges if e in tree or rng.random() < opt["loops"]]
    first = int(rng.integers(0, nx * ny))
    last = _farthest(rng, first, doors, nx * ny)

    def centre(k: int) -> tuple[float, float]:
        return ((k % nx + 0.5) * cw + rng.uniform(-0.2, 0.2) * cw,
                (k // nx + 0.5) * ch + rng.uniform(-0.2, 0.2) * ch)

    sx, sy = centre(first)
    layout = Layout(size_m, (sx, sy, float(rng.uniform(-180.0, 180.0))), centre(last))
    t, door = float(opt["wall"]), float(opt["door"])
    openings: list[tuple[float, float]] = []
    for a, b in edges:
        opening = _partition(layout, rng, (a, b), (nx, cw, ch), t=t,
                             door=door if (a, b) in doors else 0)
        if opening is not None:
            openings.append(opening)
    _furnish(layout, rng, (nx * ny, nx, cw, ch), openings, opt=opt, r=r)
    return layout


def _farthest(rng: np.random.Generator, first: int, doors: list[tuple[int, int]],
              n: int) -> int:
    """The room most doors away from ``first`` (ties drawn at random)."""
    a = np.array([d[0] for d in doors])
    b = np.array([d[1] for d in doors])
    graph = coo_matrix((np.ones(len(doors)), (a, b)), shape=(n, n))
    hops = shortest_path(graph, directed=False, unweighted=True, indices=first)
    far = np.flatnonzero(hops == np.max(hops[np.isfinite(hops)]))
    return int(far[rng.integers(0, len(far))])


def _partition(layout: Layout, rng: np.random.Generator, edge: tuple[int, int],
               cells: tuple[int, float, float], *, t: float,
               door: float) -> tuple[float, float] | None:
    """The wall between rooms a and b (``edge``), with a door of width ``door`` (0: none)
    at a random place along it; the door's centre, if any. ``cells``: columns, width,
    height."""
    (a, b), (nx, cw, ch) = edge, cells
    i, j = a % nx, a // nx
    vertical = b == a + 1   # a wall at x = (i + 1) cw from j ch up, or at y = (j + 1) ch
    x, y = (i + 1) * cw, (j + 1) * ch
    lo, hi = (j * ch, (j + 1) * ch) if vertical else (i * cw, (i + 1) * cw)

    def segment(u: float, v: float) -> tuple[str, BaseGeometry]:
        return wall(x, u, x, v, t) if vertical else wall(u, y, v, y, t)

    if door <= 0:
        layout.obstacles.append(segment(lo - t / 2, hi + t / 2))
        return None
    room = door / 2 + t / 2 + 0.05
    mid = float(rng.uniform(lo + room, hi - room)) if hi - lo > 2 * room else (lo + hi) / 2
    if mid - door / 2 > lo:
        layout.obstacles.append(segment(lo - t / 2, mid - door / 2))
    if mid + door / 2 < hi:
        layout.obstacles.append(segment(mid + door / 2, hi + t / 2))
    return (x, mid) if vertical else (mid, y)


def _furnish(layout: Layout, rng: np.random.Generator, rooms: tuple[int, int, float, float],
             openings: list[tuple[float, float]], *, opt: Mapping[str, Any],
             r: float) -> None:
    """Tables and shelves, each kept only if start and goal stay connected for the robot.
    ``rooms``: how many, columns, width, height."""
    n_rooms, nx, cw, ch = rooms
    kept: list[BaseGeometry] = [g for _, g in layout.obstacles]
    doorways = shapely.MultiPoint(openings) if openings else None
    door_clear = float(opt["door"]) / 2 + r + 0.2
    for k in range(n_rooms):
        x0, y0 = (k % nx) * cw, (k // nx) * ch
        for _ in range(int(rng.integers(0, int(opt["furniture"]) + 1))):
            for _ in range(_TRIES):
                hw, hh = rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.5)
                theta = float(rng.choice([0.0, np.pi / 2]))
                cx, cy = x0 + rng.uniform(0.0, cw), y0 + rng.uniform(0.0, ch)
                item = box_at(float(cx), float(cy), float(hw), float(hh), theta)
                if not keeps_clear(layout, item[1], r + 0.3) or (
                        doorways is not None and item[1].distance(doorways) < door_clear):
                    continue
                if connected(layout.size_m, [*kept, item[1]], layout.start, layout.goal, r):
                    kept.append(item[1])
                    layout.obstacles.append(item)
                    break


def _refusals(size_m: tuple[float, float], opt: Mapping[str, Any], r: float) -> list[str]:
    _, _, cw, ch = cells_of(size_m, float(opt["room"]))
    problems = []
    if float(opt["door"]) <= 2.0 * r:
        problems.append(f"doors {opt['door']:g} m wide do not let the footprint "
                        f"({2 * r:g} m across) through: raise door")
    if float(opt["door"]) + float(opt["wall"]) + 0.1 > min(cw, ch):
        problems.append(f"a door of {opt['door']:g} m does not fit in a wall of rooms "
                        f"{cw:.3g} x {ch:.3g} m: raise room or lower door")
    if min(cw, ch) - float(opt["wall"]) <= 2.0 * r:
        problems.append(f"rooms of {cw:.3g} x {ch:.3g} m are too small for the footprint: "
                        f"raise room")
    return problems


ROOMS = Family(
    name="rooms",
    summary="a floor plan: a grid of rooms, doors along a random tree plus extra ones "
            "(loops), furniture; start in one room, goal in the farthest by doors",
    default_size_m=(14.0, 10.0),
    options=(
        Option("room", 4.0, "room size [m] (the floor is cut into whole rooms)", 1.5, 20.0),
        Option("door", 1.2, "door width [m]", 0.3, 5.0),
        Option("wall", 0.12, "wall thickness [m]", 0.02, 1.0),
        Option("loops", 0.25, "chance of a door in a wall the tree leaves shut", 0.0, 1.0),
        Option("furniture", 2, "most pieces of furniture per room", 0, 12, integer=True),
    ),
    draw=_draw,
    refusals=_refusals,
)
