"""Paths for the footprint: the inflated free space, a shortest route, difficulty figures.

A disc of radius r can stand wherever its centre lies in the free space shrunk by r
(``free_space.buffer(-r)``, the *reachable* space; buffered a hair wider so that shapely's
polygonal arcs never come nearer an obstacle than r); start and goal are connected for it
exactly when one piece of that space covers both (shapely decides, no grid). The route is
found on a grid of the reachable space (`resolution_m`, 8-connected, no corner cutting,
scipy's Dijkstra: `fuzzynav.gridpath`) and then shortened by cutting every corner the
reachable space allows (a line of sight test): it lies in the reachable space, so the
footprint can follow it, and it is within a few per cent of the true shortest path (exact
in open space).

Difficulty figures of a world (`difficulty`), all about its shortest route:

- ``shortest_path_m``: the route's length; ``straight_line_m``: start to goal as the crow
  flies;
- ``narrowest_passage_m``: the narrowest gap the route passes through: the shortest free
  chord through a point of the route (points every `_SAMPLE_M`, chords in `_DIRECTIONS`
  directions through each), at most `PASSAGE_CAP_M` (wider is reported as the cap);
- ``clutter``: the share of the area within `CLUTTER_BAND_M` of the route that obstacles
  and walls cover.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from fuzzynav._types import FloatArray
from fuzzynav.gridpath import grid_route
from fuzzynav.world.model import World

__all__ = ["CLUTTER_BAND_M", "PASSAGE_CAP_M", "Difficulty", "Route", "difficulty",
           "reachable_piece", "shortest_route"]

CLUTTER_BAND_M = 1.0  # [m] half-width of the band around the route that `clutter` measures
PASSAGE_CAP_M = 6.0   # [m] a wider narrowest passage is reported as this
_SAMPLE_M = 0.05      # [m] spacing of the samples that find the narrowest passage
_DIRECTIONS = 12      # chords through each sample, 15 degrees apart (within 1 % of across)
_CHUNK = 64           # samples cast at a time (memory)
_MAX_CELLS = 1_500_000  # a finer grid than this is coarsened (memory, time)
_QUAD_SEGS = 8
_TIGHTEN_ROUNDS = 8
_RELAX_HALVINGS = 5
#: shapely draws the buffer's arcs as chords, which come closer to an obstacle corner than
#: the radius by the factor cos(pi / (4 quad_segs)); buffering by r / cos(...) keeps every
#: point of the reachable space at least r from every obstacle (conservative by ~0.5 %).
_CHORD_FACTOR = 1.0 / math.cos(math.pi / (4 * _QUAD_SEGS))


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
            points = _tighten(piece, _shortcut(piece, [start, *cells, goal]), res)
            return Route(tuple(points), _length(points))
        res /= 2.0
    return None  # connected only through a gap narrower than a quarter of the grid


def _grid_path(piece: BaseGeometry, start: tuple[float, float], goal: tuple[float, float],
               res: float) -> list[tuple[float, float]] | None:
    """Cell centres from near start to near goal through cells inside ``piece``."""
    xmin, ymin, xmax, ymax = piece.bounds
    res = max(res, math.sqrt((xmax - xmin) * (ymax - ymin) / _MAX_CELLS))
    nx = max(math.ceil((xmax - xmin) / res), 1)
    ny = max(math.ceil((ymax - ymin) / res), 1)
    xs = xmin + (np.arange(nx) + 0.5) * res
    ys = ymin + (np.arange(ny) + 0.5) * res
    gx, gy = np.meshgrid(xs, ys)                      # (ny, nx)
    free = np.asarray(shapely.contains_xy(piece, gx, gy), dtype=bool)
    if not free.any():
        return None
    index = np.full(free.shape, -1, dtype=np.int64)
    index[free] = np.arange(int(free.sum()))
    s, g = _nearest_cell(gx, gy, free, index, start), _nearest_cell(gx, gy, free, index, goal)
    flat_of = np.flatnonzero(free.ravel())
    cells = grid_route(free, divmod(int(flat_of[s]), nx), divmod(int(flat_of[g]), nx),
                       step_m=res)
    if cells is None:
        return None
    return [(float(gx[c]), float(gy[c])) for c in cells]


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


def _tighten(piece: BaseGeometry, points: list[tuple[float, float]],
             res: float) -> list[tuple[float, float]]:
    """Shortcut again along the polyline resampled every ``res``, while it gets shorter
    (a grid path's corners are cut where the grid chose them; resampling lets the cuts
    slide towards the taut string)."""
    for _ in range(_TIGHTEN_ROUNDS):
        tighter = _shortcut(piece, _relax(piece, _resample(points, res)))
        if _length(tighter) >= _length(points) - 1e-6:
            break
        points = tighter
    return points


def _relax(piece: BaseGeometry, points: list[tuple[float, float]]
           ) -> list[tuple[float, float]]:
    """Each inner point moved towards the middle of its neighbours as far as both its
    segments stay in sight (a few halvings): the string pulled taut round corners."""
    out = list(points)
    for i in range(1, len(out) - 1):
        (ax, ay), (px, py), (bx, by) = out[i - 1], out[i], out[i + 1]
        mx, my = (ax + bx) / 2.0, (ay + by) / 2.0
        step = 1.0
        for _ in range(_RELAX_HALVINGS):
            q = (px + step * (mx - px), py + step * (my - py))
            if _sees(piece, out[i - 1], q) and _sees(piece, q, out[i + 1]):
                out[i] = q
                break
            step /= 2.0
    return out


def _resample(points: list[tuple[float, float]], res: float) -> list[tuple[float, float]]:
    out = [points[0]]
    for (x0, y0), (x1, y1) in itertools.pairwise(points):
        k = max(math.ceil(math.hypot(x1 - x0, y1 - y0) / res), 1)
        out += [(x0 + (x1 - x0) * i / k, y0 + (y1 - y0) * i / k) for i in range(1, k + 1)]
    return out


def _length(points: list[tuple[float, float]]) -> float:
    return sum(math.dist(p, q) for p, q in itertools.pairwise(points))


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
    """The shortest free chord through a route sample, over the samples and `_DIRECTIONS`
    directions each (a gap crossed at a slant is still measured across), at most
    `PASSAGE_CAP_M`: rays cast both ways from each sample against the walls within half
    the cap (an STRtree picks them), in chunks of samples."""
    centres = _samples(route)
    edges = np.asarray(world.edges, dtype=np.float64)
    if len(centres) == 0 or len(edges) == 0:
        return PASSAGE_CAP_M
    reach = PASSAGE_CAP_M / 2.0
    angles = np.arange(2 * _DIRECTIONS) * (math.pi / _DIRECTIONS)
    ux, uy = np.cos(angles), np.sin(angles)                     # (2K,) both ways
    tree = shapely.STRtree(list(np.asarray(shapely.linestrings(edges.reshape(-1, 2, 2)))))
    best = PASSAGE_CAP_M
    for lo in range(0, len(centres), _CHUNK):
        part = centres[lo:lo + _CHUNK]
        si, ei = tree.query(shapely.points(part), predicate="dwithin", distance=reach)
        order = np.argsort(si, kind="stable")
        si, ei = si[order], ei[order]
        ex = (edges[ei, 2] - edges[ei, 0])[:, None]
        ey = (edges[ei, 3] - edges[ei, 1])[:, None]
        wx = (edges[ei, 0] - part[si, 0])[:, None]
        wy = (edges[ei, 1] - part[si, 1])[:, None]
        denom = ux * ey - uy * ex                                # (M, 2K)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (wx * ey - wy * ex) / denom                      # along the ray
            s = (wx * uy - wy * ux) / denom                      # along the edge
        t = np.where((s >= 0.0) & (s <= 1.0) & (t >= 0.0) & np.isfinite(t), t, reach)
        free = np.full((len(part), 2 * _DIRECTIONS), reach)
        if len(si):  # the nearest wall of each ray, sample by sample
            rows, starts = np.unique(si, return_index=True)
            free[rows] = np.minimum(np.minimum.reduceat(t, starts, axis=0), reach)
        chord = free[:, :_DIRECTIONS] + free[:, _DIRECTIONS:]
        best = min(best, float(chord.min()))
    return best


def _samples(route: Route) -> FloatArray:
    """Points every `_SAMPLE_M` or less along each segment of the route, shape (N, 2)."""
    centres = []
    for (x0, y0), (x1, y1) in itertools.pairwise(route.points):
        length = math.hypot(x1 - x0, y1 - y0)
        if length == 0.0:
            continue
        k = max(math.ceil(length / _SAMPLE_M), 1)
        t = (np.arange(k + 1) / k)[:, None]
        centres.append(np.array([x0, y0]) + t * np.array([x1 - x0, y1 - y0]))
    return np.concatenate(centres) if centres else np.zeros((0, 2))


def _clutter(world: World, line: shapely.LineString) -> float:
    band = line.buffer(CLUTTER_BAND_M).intersection(shapely.box(*world.bounds))
    if band.area == 0.0:
        return 0.0
    return float(band.difference(world.free_space).area / band.area)
