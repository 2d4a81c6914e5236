"""Random worlds: seeded, valid, and with start and goal connected for the footprint.

`random_world_yaml` places obstacles (rotated rectangles, convex polygons, circles) one by
one and keeps an obstacle only if the robot's footprint can still get from start to goal:
the free space shrunk by the footprint radius (`fuzzynav.world.planning.reachable_piece`)
must hold start and goal in one piece (the ``clutter`` world family draws its layouts
here). Coordinates are rounded to the millimetre before every check, so the file written is
exactly the world checked; the same seed gives the same bytes.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from fuzzynav.errors import ParameterError
from fuzzynav.world._layout import Layout, emit_yaml
from fuzzynav.world._layout import mm as _mm
from fuzzynav.world._layout import num as _num
from fuzzynav.world.model import DEFAULT_FOOTPRINT_RADIUS_M
from fuzzynav.world.planning import reachable_piece

__all__ = ["clutter_layout", "random_world_yaml"]

_MAX_TRIES_PER_OBSTACLE = 50
_CLEAR_OF_ENDS_M = 0.5  # extra room kept around start and goal [m]


def random_world_yaml(rng: np.random.Generator, n_obstacles: int,
                      size_m: tuple[float, float] = (12.0, 8.0), *,
                      footprint_radius_m: float = DEFAULT_FOOTPRINT_RADIUS_M,
                      name: str = "random") -> str:
    """The YAML text of a random world with ``n_obstacles`` obstacles (fewer if they do
    not fit after many tries: the header comment says how many were placed)."""
    layout, placed = clutter_layout(rng, n_obstacles, size_m, footprint_radius_m)
    header = [f"Random world: seed-reproducible, {placed} of {n_obstacles} obstacles placed;",
              "start and goal are connected for a footprint of radius "
              f"{float(footprint_radius_m):g} m (fuzzynav world random)."]
    return emit_yaml(layout, name=name, header=header, difficulty=None, generator=None)


def clutter_layout(rng: np.random.Generator, n_obstacles: int, size_m: tuple[float, float],
                   footprint_radius_m: float) -> tuple[Layout, int]:
    """A room with up to ``n_obstacles`` random obstacles, each kept only if start and goal
    stay connected; the layout and how many were placed."""
    width, height = (float(v) for v in size_m)
    r = float(footprint_radius_m)
    if n_obstacles < 0:
        raise ParameterError(f"n_obstacles: expected >= 0, but got {n_obstacles}")
    if width < 8 * r or height < 4 * r:
        raise ParameterError(f"size_m: expected at least {8 * r:g} x {4 * r:g} m for a "
                             f"footprint of radius {r:g} m, but got {width:g} x {height:g}")
    room = shapely.box(0.0, 0.0, width, height)
    margin = r + 0.1
    start = (_mm(rng.uniform(margin, 0.2 * width)), _mm(rng.uniform(margin, height - margin)))
    goal = (_mm(rng.uniform(0.8 * width, width - margin)),
            _mm(rng.uniform(margin, height - margin)))
    psi_deg = _mm(float(rng.uniform(-180.0, 180.0)))
    keep_clear = shapely.union_all([shapely.Point(start).buffer(r + _CLEAR_OF_ENDS_M),
                                    shapely.Point(goal).buffer(r + _CLEAR_OF_ENDS_M)])
    layout = Layout((width, height), (*start, psi_deg), goal)
    for _ in range(n_obstacles):
        for _ in range(_MAX_TRIES_PER_OBSTACLE):
            text, geom = _obstacle(rng, width, height)
            # A hull need not contain its draw centre, so near a wall it can fall outside.
            if geom.intersects(keep_clear) or geom.intersection(room).area < 0.5 * geom.area:
                continue
            if _connected(room, [g for _, g in layout.obstacles] + [geom], start, goal, r):
                layout.obstacles.append((text, geom))
                break
    return layout, len(layout.obstacles)


def _obstacle(rng: np.random.Generator, width: float,
              height: float) -> tuple[str, BaseGeometry]:
    """One random obstacle as (YAML flow text, the geometry the loader will build)."""
    kind = int(rng.integers(0, 3))
    cx = float(rng.uniform(0.0, width))
    cy = float(rng.uniform(0.0, height))
    if kind == 0:
        radius = _mm(float(rng.uniform(0.2, 0.7)))
        center = (_mm(cx), _mm(cy))
        geom = shapely.Point(center).buffer(radius, quad_segs=8)
        return f"circle: {{center: [{_num(center[0])}, {_num(center[1])}], " \
               f"radius: {_num(radius)}}}", geom
    if kind == 1:
        half_w, half_h = rng.uniform(0.2, 1.0, size=2)
        theta = rng.uniform(0.0, math.pi)
        corners = np.array([[-half_w, -half_h], [half_w, -half_h], [half_w, half_h],
                            [-half_w, half_h]])
    else:
        n = int(rng.integers(5, 9))
        angles = np.sort(rng.uniform(0.0, 2.0 * math.pi, size=n))
        radii = rng.uniform(0.3, 0.9, size=n)
        corners = np.stack([radii * np.cos(angles), radii * np.sin(angles)], axis=1)
        theta = 0.0
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    points = [(_mm(float(x + cx)), _mm(float(y + cy))) for x, y in corners @ rot.T]
    hull_geom = shapely.Polygon(points).convex_hull  # convex, hence valid, whatever the draw
    if not isinstance(hull_geom, shapely.Polygon):  # a degenerate draw: use a small square
        hull_geom = shapely.Point(cx, cy).buffer(0.3, quad_segs=1)
    hull = [(_mm(x), _mm(y)) for x, y in np.asarray(hull_geom.exterior.coords)[:-1]]
    text = ", ".join(f"[{_num(x)}, {_num(y)}]" for x, y in hull)
    return f"polygon: [{text}]", shapely.Polygon(hull)


def _connected(room: BaseGeometry, obstacles: list[BaseGeometry],
               start: tuple[float, float], goal: tuple[float, float], r: float) -> bool:
    """Whether a disc of radius r can move from start to goal among the obstacles."""
    free = room.difference(shapely.union_all(obstacles)) if obstacles else room
    return reachable_piece(free, start, goal, r) is not None
