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


@settings(deadline=None, max_examples=60)
@given(seed=st.integers(0, 2**32 - 1), side=st.sampled_from(["same", "crossing"]),
       offset_exp=st.tuples(st.floats(-9.0, -4.0), st.floats(-9.0, -4.0)))
def test_near_collinear_slivers_read_as_shapely_says(seed: int, side: str,
                                                     offset_exp: tuple[float, float]) -> None:
    # A thin triangle whose edge runs within 1e-9 .. 1e-4 m of a transducer's axis: on one
    # side it must not be hit where its extended line crosses the ray (a fixed 1e-12 m^2
    # tolerance once read 3.70 m for 9.70 m), across the ray it must. Crossing slivers are
    # kept at |sin| >= 1e-5 so the crossing itself is well conditioned (error ~1e-15 / sin).
    rng = np.random.default_rng(seed)
    # The sliver lies within 4.3 m of the centre: inside the 16 m x 14 m room.
    pose = np.array([rng.uniform(5.5, 10.5), rng.uniform(5.0, 9.0), rng.uniform(-math.pi,
                                                                                math.pi)])
    ring = SonarRing.ideal()
    i = int(rng.integers(0, ring.n_transducers))
    heading = pose[2] + ring.angles_rad[i]
    u = np.array([math.cos(heading), math.sin(heading)])
    n = np.array([-u[1], u[0]])
    origin = pose[:2] + 0.3 * u
    s0 = rng.uniform(0.5, 2.0)
    length = rng.uniform(0.2, 1.5)
    d0, d1 = 10.0 ** offset_exp[0], 10.0 ** offset_exp[1]
    sign = 1.0 if rng.random() < 0.5 else -1.0
    if side == "crossing":
        d1 = -max(d1, 1e-5 * length)
    width = rng.uniform(0.05, 0.5) * (1.0 if d1 > 0 else -1.0)
    pts = [origin + s0 * u + sign * d0 * n, origin + (s0 + length) * u + sign * d1 * n,
           origin + (s0 + length) * u + sign * (d1 + width) * n]
    sliver = shapely.Polygon(pts)
    world = World("sliver", (0, 0, 16, 14), sliver)
    walls = shapely.union_all([sliver.boundary, shapely.box(0, 0, 16, 14).boundary])
    readings = ring.scan(world, pose)
    batch = ring.scan_batch(world, np.array([pose, pose]))
    for k, angle in enumerate(ring.angles_rad):
        h = pose[2] + angle
        o = pose[:2] + 0.3 * np.array([math.cos(h), math.sin(h)])
        assert abs(readings[k] - _shapely_reading(walls, o, h)) <= 1e-9, k
    assert np.abs(batch - readings).max() <= 1e-12
    empty = ring.scan(World("room", (0, 0, 16, 14)), pose)[i]
    if side == "same":  # the sliver is not seen along its own edge
        assert readings[i] == empty
    else:  # it is seen where it crosses the axis, within its extent
        assert s0 - 1e-9 <= readings[i] <= s0 + length + 1e-9 < empty
