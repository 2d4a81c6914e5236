"""Paths for the footprint: the inflated free space, a shortest route, difficulty figures.

A disc of radius r can stand wherever its centre lies in the free space shrunk by r
(``free_space.buffer(-r)``, the *reachable* space; buffered a hair wider so that shapely's
polygonal arcs never come nearer an obstacle than r); start and goal are connected for it
exactly when one piece of that space covers both (shapely decides, no grid). The route is
found on a grid of the reachable space (`resolution_m`, 8-connected, no corner cutting,
scipy's Dijkstra) and then shortened by cutting every corner the reachable space allows
(a line of sight test): it lies in the reachable space, so the footprint can follow it, and
it is within a few per cent of the true shortest path (exact in open space).

Difficulty figures of a world (`difficulty`), all about its shortest route:

- ``shortest_path_m``: the route's length; ``straight_line_m``: start to goal as the crow
  flies;
- ``narrowest_passage_m``: the narrowest gap the route passes through, the length of the
  free chord across the route (perpendicular to it) at the tightest point, sampled every
  `_SAMPLE_M` along it;
- ``clutter``: the share of the area within `CLUTTER_BAND_M` of the route that obstacles
  and walls cover.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry.base import BaseGeometry

from fuzzynav._types import FloatArray
from fuzzynav.world.model import World

__all__ = ["CLUTTER_BAND_M", "Difficulty", "Route", "difficulty", "reachable_piece",
           "shortest_route"]

CLUTTER_BAND_M = 1.0  # [m] half-width of the band around the route that `clutter` measures
_SAMPLE_M = 0.05      # [m] spacing of the chords that find the narrowest passage
_MAX_CELLS = 1_500_000  # a finer grid than this is coarsened (memory, time)
_QUAD_SEGS = 8
#: shapely draws the buffer's arcs as chords, which come closer to an obstacle corner than
#: the radius by the factor cos(pi / (4 quad_segs)); buffering by r / cos(...) keeps every
#: point of the reachable space at least r from every obstacle (conservative by ~0.5 %).
_CHORD_FACTOR = 1.0 / math.cos(math.pi / (4 * _QUAD_SEGS))
_STEPS = ((1, 0), (0, 1), (1, 1), (1, -1))  # half of the 8-neighbourhood; edges go both ways


@dataclass(frozen=True)
class Route:
    """A polyline from start to goal [m] inside the reachable space, and its length."""

    points: tuple[tuple[float, float], ...]
    length_m: float


@dataclass(frozen=True)
class Difficulty:
    """How hard a world is for the footprint (module docstring); lengths in metres."""

    shortest_path_m: float
    straight_line_m: float
    narrowest_passage_m: float
    clutter: float
    footprint_radius_m: float

    def as_dict(self) -> dict[str, float]:
        return {"shortest_path_m": self.shortest_path_m,
                "straight_line_m": self.straight_line_m,
                "narrowest_passage_m": self.narrowest_passage_m,
                "clutter": self.clutter, "footprint_radius_m": self.footprint_radius_m}


def reachable_piece(free_space: BaseGeometry, start: tuple[float, float],
                    goal: tuple[float, float], radius_m: float) -> BaseGeometry | None:
    """The piece of reachable space holding both start and goal, or None (not connected)."""
    a, b = shapely.Point(start), shapely.Point(goal)
    for part in shapely.get_parts(free_space.buffer(-radius_m * _CHORD_FACTOR,
                                                    quad_segs=_QUAD_SEGS)):
        if part.covers(a):
            return part if part.covers(b) else None
    return None


def shortest_route(free_space: BaseGeometry, start: tuple[float, float],
                   goal: tuple[float, float], radius_m: float, *,
                   resolution_m: float = 0.05) -> Route | None:
    """A short route for a disc of ``radius_m`` from start to goal, or None if there is none
    (module docstring). A passage narrower than the grid is found on a finer one."""
    piece = reachable_piece(free_space, start, goal, radius_m)
    if piece is None:
        return None
    shapely.prepare(piece)
    if piece.covers(shapely.LineString([start, goal])):
        return Route((start, goal), math.dist(start, goal))
    res = resolution_m
    for _ in range(4):
        cells = _grid_path(piece, start, goal, res)
        if cells is not None:
            points = _shortcut(piece, [start, *cells, goal])
            length = sum(math.dist(p, q) for p, q in zip(points, points[1:], strict=False))
            return Route(tuple(points), length)
        res /= 2.0
    return None  # connected only through a gap narrower than a quarter of the grid


def _grid_path(piece: BaseGeometry, start: tuple[float, float], goal: tuple[float, float],
               res: float) -> list[tuple[float, float]] | None:
    """Cell centres from near start to near goal through cells inside ``piece``."""
    xmin, ymin, xmax, ymax = piece.bounds
    res = max(res, math.sqrt((xmax - xmin) * (ymax - ymin) / _MAX_CELLS))
    nx = max(int(math.ceil((xmax - xmin) / res)), 1)
    ny = max(int(math.ceil((ymax - ymin) / res)), 1)
    xs = xmin + (np.arange(nx) + 0.5) * res
    ys = ymin + (np.arange(ny) + 0.5) * res
    gx, gy = np.meshgrid(xs, ys)                      # (ny, nx)
    free = shapely.contains_xy(piece, gx, gy)
    index = np.full(free.shape, -1, dtype=np.int64)
    index[free] = np.arange(int(free.sum()))
    n = int(free.sum())
    if n == 0:
        return None
    rows, cols, weights = [], [], []
    for dx, dy in _STEPS:
        ok = free & _shift(free, dx, dy)
        if dx and dy:  # a diagonal step needs both cells it passes between free
            ok &= _shift(free, dx, 0) & _shift(free, 0, dy)
        src = index[ok]
        dst = _shift(index, dx, dy)[ok]
        rows.append(src)
        cols.append(dst)
        weights.append(np.full(src.size, res * math.hypot(dx, dy)))
    src_all, dst_all = np.concatenate(rows), np.concatenate(cols)
    graph = coo_matrix((np.concatenate(weights), (src_all, dst_all)), shape=(n, n)).tocsr()
    s, g = _nearest_cell(gx, gy, free, index, start), _nearest_cell(gx, gy, free, index, goal)
    _, pred = dijkstra(graph, directed=False, indices=s, return_predecessors=True)
    if g != s and pred[g] < 0:
        return None
    chain = [g]
    while chain[-1] != s:
        chain.append(int(pred[chain[-1]]))
    flat_x, flat_y = gx[free], gy[free]
    return [(float(flat_x[k]), float(flat_y[k])) for k in reversed(chain)]


def _shift(a: np.ndarray, dx: int, dy: int) -> np.ndarray:
    """``a`` moved so that out[i, j] = a[i + dy, j + dx] (False or -1 where there is none)."""
    out = np.full_like(a, False if a.dtype == bool else -1)
    rows_out, rows_in = _span(dy, a.shape[0])
    cols_out, cols_in = _span(dx, a.shape[1])
    out[rows_out, cols_out] = a[rows_in, cols_in]
    return out


def _span(d: int, n: int) -> tuple[slice, slice]:
    """(destination, source) slices of a shift by ``d`` along an axis of length ``n``."""
    return (slice(0, n - d), slice(d, n)) if d >= 0 else (slice(-d, n), slice(0, n + d))


def _nearest_cell(gx: np.ndarray, gy: np.ndarray, free: np.ndarray, index: np.ndarray,
                  point: tuple[float, float]) -> int:
    d2 = (gx - point[0]) ** 2 + (gy - point[1]) ** 2
    d2 = np.where(free, d2, np.inf)
    return int(index.flat[int(np.argmin(d2))])


def _shortcut(piece: BaseGeometry, points: list[tuple[float, float]]
              ) -> list[tuple[float, float]]:
    """Cut corners: from each kept point, jump to the farthest point still in sight."""
    out = [points[0]]
    i, n = 0, len(points)
    while i < n - 1:
        step, j = 1, i + 1
        while j + step < n and _sees(piece, points[i], points[j + step]):  # gallop
            j += step
            step *= 2
        lo, hi = j, min(j + step, n - 1)  # the last seen, the first unseen (or the end)
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if _sees(piece, points[i], points[mid]):
                lo = mid
            else:
                hi = mid
        if hi != lo and _sees(piece, points[i], points[hi]):
            lo = hi
        out.append(points[lo])
        i = lo
    return out


def _sees(piece: BaseGeometry, a: tuple[float, float], b: tuple[float, float]) -> bool:
    return bool(piece.covers(shapely.LineString([a, b])))


def difficulty(world: World, radius_m: float, route: Route | None = None) -> Difficulty | None:
    """The difficulty figures of ``world`` (module docstring), None if its goal cannot be
    reached (or it has no start or goal)."""
    if world.start is None or world.goal is None:
        return None
    start, goal = world.start[:2], world.goal
    found = route or shortest_route(world.free_space, start, goal, radius_m)
    if found is None:
        return None
    line = shapely.LineString(found.points)
    return Difficulty(
        shortest_path_m=found.length_m,
        straight_line_m=math.dist(start, goal),
        narrowest_passage_m=_narrowest(world, found),
        clutter=_clutter(world, line),
        footprint_radius_m=float(radius_m),
    )


def _narrowest(world: World, route: Route) -> float:
    """The shortest free chord across the route (perpendicular to it) over its samples."""
    xmin, ymin, xmax, ymax = world.bounds
    span = math.hypot(xmax - xmin, ymax - ymin)
    centres, normals = _samples(route)
    if len(centres) == 0:
        return span
    ends_a = centres + span * normals
    ends_b = centres - span * normals
    chords = shapely.linestrings(np.stack([ends_a, ends_b], axis=1))
    pieces = shapely.intersection(chords, world.free_space)
    best = span
    for piece, (cx, cy) in zip(pieces, centres, strict=True):
        here = shapely.Point(cx, cy)
        for part in shapely.get_parts(piece):
            if part.length > 0 and part.distance(here) < 1e-6:
                best = min(best, float(part.length))
                break
    return best


def _samples(route: Route) -> tuple[FloatArray, FloatArray]:
    """Points every `_SAMPLE_M` along each segment of the route, and the unit normals."""
    centres, normals = [], []
    for (x0, y0), (x1, y1) in zip(route.points, route.points[1:], strict=False):
        length = math.hypot(x1 - x0, y1 - y0)
        if length == 0.0:
            continue
        k = max(int(length / _SAMPLE_M), 1)
        t = (np.arange(k + 1) / k)[:, None]
        centres.append(np.array([x0, y0]) + t * np.array([x1 - x0, y1 - y0]))
        normal = np.array([-(y1 - y0), x1 - x0]) / length
        normals.append(np.broadcast_to(normal, (k + 1, 2)))
    if not centres:
        return np.zeros((0, 2)), np.zeros((0, 2))
    return np.concatenate(centres), np.concatenate(normals)


def _clutter(world: World, line: shapely.LineString) -> float:
    band = line.buffer(CLUTTER_BAND_M).intersection(shapely.box(*world.bounds))
    if band.area == 0.0:
        return 0.0
    return float(band.difference(world.free_space).area / band.area)
