"""The World: clearance and collision against hand computation, edges, scenes."""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import numpy as np
import pytest
import shapely

from fuzzynav.errors import ParameterError
from fuzzynav.world import load_world
from fuzzynav.world.model import World

ROOT = Path(__file__).resolve().parents[2]


def _room() -> World:
    return World("room", (0, 0, 10, 8), shapely.box(4, 3, 6, 5))


def test_clearance_is_the_signed_distance_to_walls_and_obstacles() -> None:
    world = _room()
    assert world.clearance(1.0, 2.0) == pytest.approx(1.0)          # the wall x = 0
    assert world.clearance(3.0, 4.0) == pytest.approx(1.0)          # the box face x = 4
    assert world.clearance(7.0, 6.0) == pytest.approx(math.hypot(1, 1))  # the box corner
    assert world.clearance(5.0, 4.5) == pytest.approx(-0.5)         # inside the box
    assert world.clearance(-1.0, 4.0) == pytest.approx(-1.0)        # outside the room
    got = world.clearance(np.array([1.0, 3.0]), np.array([2.0, 4.0]))
    assert got.tolist() == pytest.approx([1.0, 1.0])


def test_collides_counts_touching() -> None:
    world = _room()
    assert not world.collides(3.0, 4.0, 0.99)
    assert world.collides(3.0, 4.0, 1.0)   # touches the face x = 4
    assert world.collides(5.0, 4.0, 0.1)   # inside
    assert world.collides(0.2, 4.0, 0.45)  # through the outer wall


def test_edges_are_oriented_with_free_space_on_the_left() -> None:
    world = _room()
    assert world.edges.shape == (8, 4)
    assert not world.edges.flags.writeable
    mid = (world.edges[:, :2] + world.edges[:, 2:]) / 2
    d = world.edges[:, 2:] - world.edges[:, :2]
    left = mid + 1e-3 * np.stack([-d[:, 1], d[:, 0]], axis=1) / np.hypot(d[:, 0], d[:, 1])[:, None]
    assert world.contains(left[:, 0], left[:, 1]).all()
    perimeter = np.hypot(d[:, 0], d[:, 1]).sum()
    assert perimeter == pytest.approx(2 * (10 + 8) + 2 * (2 + 2))


def test_obstacles_are_clipped_to_the_bounds_and_merged() -> None:
    world = World("clip", (0, 0, 4, 4), shapely.union_all([shapely.box(-1, -1, 1, 1),
                                                           shapely.box(0.5, 0.5, 2, 2)]))
    assert world.obstacles.area == pytest.approx(1 + 1.5**2 - 0.25)
    assert world.free_space.area == pytest.approx(16 - world.obstacles.area)


def test_bad_bounds_are_refused() -> None:
    with pytest.raises(ParameterError, match="xmin < xmax"):
        World("x", (1, 0, 0, 1))
    with pytest.raises(ParameterError, match="shapely geometry"):
        World("x", (0, 0, 1, 1), [[0, 0]])  # type: ignore[arg-type]


def test_scene_is_built_once_and_kept() -> None:
    world = _room()
    assert world.scene(11.0, 0.3) is world.scene(11.0, 0.3)
    assert not world.scene(11.0, 0.3).gridded


def test_a_world_survives_pickling_for_worker_processes() -> None:
    # Sweeps and Dask ship worlds to other processes: the copy must read the same bits.
    from fuzzynav.sensors.sonar import SonarRing  # the reader the copy must satisfy

    world = load_world(ROOT / "worlds" / "office.yaml")
    ring = SonarRing()
    pose = (*world.start[:2], 0.4) if world.start else (2.0, 2.0, 0.4)
    before = ring.scan(world, pose)  # builds a scene first: caches must not travel
    copy = pickle.loads(pickle.dumps(world))
    assert copy is not world and copy.name == world.name and copy.goal == world.goal
    assert copy.edges.tobytes() == world.edges.tobytes() and not copy.edges.flags.writeable
    assert copy.free_space.equals_exact(world.free_space, 0.0)
    assert shapely.is_prepared(copy.free_space) and shapely.is_prepared(copy.walls)
    assert copy._scenes == {}
    assert ring.scan(copy, pose).tobytes() == before.tobytes()
    assert copy.collides(*pose[:2]) == world.collides(*pose[:2])
    assert copy.clearance(pose[0], pose[1]) == world.clearance(pose[0], pose[1])


def test_heights_in_obstacle_coordinates_are_dropped() -> None:
    # GeoJSON allows [x, y, z]: edges must stay (x0, y0, x1, y1), or the ray caster would
    # read z as coordinates (15 of 24 beams once read 0.15 m in an empty stretch).
    flat = World("flat", (0, 0, 10, 8), shapely.box(4, 3, 6, 5))
    tall = World("tall", (0, 0, 10, 8),
                 shapely.Polygon([(4, 3, 1.0), (6, 3, 1.0), (6, 5, 2.0), (4, 5, 2.0)]))
    assert tall.edges.shape == flat.edges.shape and tall.edges.shape[1] == 4
    assert tall.free_space.equals(flat.free_space)
    from fuzzynav.sensors.sonar import SonarRing

    ring = SonarRing.ideal()
    assert np.abs(ring.scan(tall, (2.0, 4.0, 0.0)) - ring.scan(flat, (2.0, 4.0, 0.0))).max() \
        <= 1e-12
