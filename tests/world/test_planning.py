"""Routes for the footprint and difficulty figures, against independent geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from fuzzynav.world.model import World
from fuzzynav.world.planning import difficulty, reachable_piece, shortest_route

R = 0.45


def test_open_room_route_is_the_straight_line() -> None:
    world = World("open", (0, 0, 10, 6), start=(1.0, 1.0, 0.0), goal=(9.0, 5.0))
    route = shortest_route(world.free_space, (1.0, 1.0), (9.0, 5.0), R)
    assert route is not None
    assert route.points == ((1.0, 1.0), (9.0, 5.0))
    assert route.length_m == pytest.approx(math.hypot(8, 4), abs=1e-12)


def test_route_round_a_pillar_matches_the_tangent_and_arc_length() -> None:
    """Start and goal 4 m either side of a pillar of radius 1: the shortest path of a disc
    of radius r runs on tangents to the circle of radius 1 + r and along its arc."""
    pillar = shapely.Point(6, 5).buffer(1.0, quad_segs=64)
    world = World("pillar", (0, 0, 12, 10), pillar, (2.0, 5.0, 0.0), (10.0, 5.0))
    route = shortest_route(world.free_space, (2.0, 5.0), (10.0, 5.0), R)
    assert route is not None
    rho, d = 1.0 + R, 4.0
    tangent = math.sqrt(d * d - rho * rho)
    arc = rho * (math.pi - 2.0 * math.acos(rho / d))
    exact = 2 * tangent + arc
    assert exact <= route.length_m <= exact * 1.02
    line = shapely.LineString(route.points)
    assert line.distance(pillar) >= R - 1e-9      # the footprint never touches it


def test_no_route_through_a_gap_narrower_than_the_footprint() -> None:
    wall = shapely.box(4.9, 0, 5.1, 10).difference(shapely.box(4.8, 4.6, 5.2, 5.4))  # 0.8 m
    world = World("gap", (0, 0, 10, 10), wall, (2.0, 5.0, 0.0), (8.0, 5.0))
    assert reachable_piece(world.free_space, (2.0, 5.0), (8.0, 5.0), R) is None
    assert shortest_route(world.free_space, (2.0, 5.0), (8.0, 5.0), R) is None
    assert difficulty(world, R) is None


def test_narrowest_passage_is_the_door_width() -> None:
    door = 1.2
    wall = shapely.box(4.95, 0, 5.05, 10).difference(
        shapely.box(4.9, 3.0, 5.1, 3.0 + door))
    world = World("door", (0, 0, 10, 10), wall, (2.0, 8.0, 0.0), (8.0, 8.0))
    figures = difficulty(world, R)
    assert figures is not None
    assert figures.narrowest_passage_m == pytest.approx(door, abs=0.01)
    assert figures.straight_line_m == pytest.approx(6.0)
    # down to the door, through it and back up: at least the two straight legs
    legs = 2 * math.hypot(3.0, 8.0 - (3.0 + door - R))
    assert legs <= figures.shortest_path_m <= legs * 1.03


def test_clutter_agrees_with_counting_points_near_the_route() -> None:
    rng = np.random.default_rng(3)
    pillars = shapely.union_all([shapely.Point(x, y).buffer(0.4) for x, y in
                                 rng.uniform([3, 1], [9, 7], size=(8, 2))])
    world = World("p", (0, 0, 12, 8), pillars, (1.0, 4.0, 0.0), (11.0, 4.0))
    figures = difficulty(world, R)
    route = shortest_route(world.free_space, (1.0, 4.0), (11.0, 4.0), R)
    assert figures is not None and route is not None
    xs, ys = np.meshgrid(np.arange(0.005, 12, 0.01), np.arange(0.005, 8, 0.01))
    near = shapely.distance(shapely.LineString(route.points), shapely.points(xs, ys)) <= 1.0
    blocked = ~shapely.contains_xy(world.free_space, xs, ys)
    assert figures.clutter == pytest.approx(blocked[near].mean(), abs=0.005)
    assert 0.0 < figures.clutter < 0.5
