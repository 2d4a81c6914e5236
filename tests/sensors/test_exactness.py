"""Every reading of the ideal ring equals shapely's exact intersection of the same ray.

The reference is built independently of the World's own edges: the boundaries of the
obstacles as drawn (unclipped, overlapping) and of the bounds box, intersected with the
LineString from the transducer to the max-range point.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.sensors.raycast import cast_segments
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.world.model import World

MAX_RANGE_M = 10.7


def _random_obstacles(rng: np.random.Generator, n: int, w: float, h: float) -> list:
    out = []
    for _ in range(n):
        c = rng.uniform([-1, -1], [w + 1, h + 1])
        if rng.random() < 0.3:
            out.append(shapely.Point(c).buffer(rng.uniform(0.1, 1.5), quad_segs=4))
        else:
            pts = c + rng.uniform(-1.5, 1.5, size=(int(rng.integers(3, 9)), 2))
            out.append(shapely.MultiPoint(pts).convex_hull.buffer(0.0))
    return [o for o in out if isinstance(o, shapely.Polygon) and o.area > 1e-3]


def _free_poses(world: World, rng: np.random.Generator, n: int) -> np.ndarray:
    xmin, ymin, xmax, ymax = world.bounds
    poses = []
    for _ in range(50 * n):
        x, y = rng.uniform(xmin, xmax), rng.uniform(ymin, ymax)
        if world.clearance(x, y) > 0.31:  # every transducer (0.3 m out) in free space
            poses.append((x, y, rng.uniform(-math.pi, math.pi)))
            if len(poses) == n:
                break
    return np.array(poses).reshape(-1, 3)


def _shapely_reading(walls: shapely.Geometry, origin: np.ndarray, heading: float) -> float:
    end = origin + MAX_RANGE_M * np.array([math.cos(heading), math.sin(heading)])
    hit = shapely.intersection(shapely.LineString([origin, end]), walls)
    if hit.is_empty:
        return MAX_RANGE_M
    return min(float(shapely.Point(origin).distance(hit)), MAX_RANGE_M)


@settings(deadline=None, max_examples=40)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 14),
       size=st.sampled_from([(6.0, 5.0), (14.0, 9.0), (30.0, 24.0)]))
def test_ideal_ring_equals_shapely_to_1e_9(seed: int, n: int, size: tuple[float, float]
                                           ) -> None:
    rng = np.random.default_rng(seed)
    w, h = size
    obstacles = _random_obstacles(rng, n, w, h)
    world = World("random", (0, 0, w, h), shapely.union_all(obstacles) if obstacles
                  else shapely.Polygon())
    walls = shapely.union_all([o.boundary for o in obstacles] + [shapely.box(0, 0, w, h)
                                                                 .boundary])
    ring = SonarRing.ideal()
    poses = _free_poses(world, rng, 3)
    batch = ring.scan_batch(world, poses) if len(poses) else np.zeros((0, 24))
    for pose, from_batch in zip(poses, batch, strict=True):
        readings = ring.scan(world, pose)
        assert np.abs(readings - from_batch).max() <= 1e-12  # two kernels, one answer
        for i, angle in enumerate(ring.angles_rad):
            heading = pose[2] + angle
            origin = pose[:2] + 0.3 * np.array([math.cos(heading), math.sin(heading)])
            assert abs(readings[i] - _shapely_reading(walls, origin, heading)) <= 1e-9


@settings(deadline=None, max_examples=25)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 20))
def test_five_ray_cones_equal_the_brute_force_cast(seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    obstacles = _random_obstacles(rng, n, 12.0, 9.0)
    world = World("random", (0, 0, 12, 9), shapely.union_all(obstacles) if obstacles
                  else shapely.Polygon())
    ring = SonarRing(noise=0.0, specular=False, min_range_m=0.0)
    offsets = ring.ray_offsets_rad
    for pose in _free_poses(world, rng, 4):
        heading = (pose[2] + ring.angles_rad[:, None] + offsets[None, :]).reshape(-1)
        axis = np.repeat(pose[2] + ring.angles_rad, ring.rays_per_beam)
        origins = pose[:2] + 0.3 * np.stack([np.cos(axis), np.sin(axis)], axis=1)
        brute = cast_segments(origins, heading, world.edges).reshape(24, -1)
        expected = np.minimum(brute.min(axis=1), ring.max_range_m)
        assert np.abs(ring.scan(world, pose) - expected).max() <= 1e-9
        rays = ring.ray_ranges(world, pose)
        assert np.abs(np.where(np.isinf(rays), -1, rays)
                      - np.where(brute > ring.max_range_m, -1, brute)).max() <= 1e-9
