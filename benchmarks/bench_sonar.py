"""Sonar ring speed: our ray caster against shapely and plain numpy, measured in one run.

    python benchmarks/bench_sonar.py [--quick]

World A: 20 ten-sided polygons (200 edges + 4 outer walls) in a 20 m x 20 m room.
World B: 2,060 such polygons (~20,000 edges) in 200 m x 200 m: the same density, 100 times
the size; the ring's reach (10.7 m + 0.3 m) sees about as much as in A.
Anchors, on the same 24 x 5 rays: naive shapely (one LineString a ray intersected with the
walls), shapely with an STRtree of the wall segments, and plain numpy over every edge.
Targets (issue 4): A scan <= 60 us; B scan <= 3 x A; a batch >= 5,000,000 rays/s.
Issue 14 item 1: the wedge cone model (`cone_model="wedge"`), a full scan <= 60 us in A,
a batch >= 1,000,000 beam readings/s. Issue 12 item 7: a cold scan in B (a pose in a cell
no scan visited before, in a world whose scene was just built) <= 3 x a warm one; the
scene's build at load is timed too.
Also timed: one firing group (`scan_group`, 4 transducers x 5 rays), the call the navigation
loop makes every 62 ms of simulated time (issue 6 needs it well under 60 us), and the cast
alone (no reading model) by the compiled kernel and by its numpy reference.
"""

from __future__ import annotations

import math
import os
import statistics
import sys
import time
from collections.abc import Callable

import numpy as np
import shapely
from _rings import ring_rays  # the script's own folder is on sys.path

from fuzzynav.sensors import _cast, _kernel
from fuzzynav.sensors._tables import wall_tables
from fuzzynav.sensors.raycast import cast_segments
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.world.model import World


def _world(n_polygons: int, size_m: float, seed: int) -> World:
    rng = np.random.default_rng(seed)
    polys: list[shapely.Polygon] = []
    tree_boxes: list[shapely.Polygon] = []
    while len(polys) < n_polygons:
        c = rng.uniform(1.0, size_m - 1.0, 2)
        r = rng.uniform(0.3, 1.0)
        a = np.sort(rng.uniform(0.0, 2.0 * math.pi, 10))
        poly = shapely.Polygon(np.c_[c[0] + r * np.cos(a), c[1] + r * np.sin(a)])
        hull = shapely.Point(c).buffer(r + 0.5)
        if poly.is_valid and not any(hull.intersects(b) for b in tree_boxes[-400:]):
            polys.append(poly)
            tree_boxes.append(hull)
    return World(f"{n_polygons} polygons", (0.0, 0.0, size_m, size_m),
                 shapely.union_all(polys))


def _poses(world: World, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    xmin, ymin, xmax, ymax = world.bounds
    out: list[tuple[float, float, float]] = []
    while len(out) < n:
        x, y = rng.uniform(xmin + 0.5, xmax - 0.5), rng.uniform(ymin + 0.5, ymax - 0.5)
        if world.clearance(x, y) > 0.45:
            out.append((x, y, rng.uniform(-math.pi, math.pi)))
    return np.array(out)


def _naive_shapely(world: World, ring: SonarRing) -> Callable[[np.ndarray], object]:
    walls = world.walls

    def scan(pose: np.ndarray) -> list[float]:
        origins, heading = ring_rays(ring, pose)
        out = []
        for o, h in zip(origins, heading, strict=True):
            end = o + ring.max_range_m * np.array([math.cos(h), math.sin(h)])
            hit = shapely.LineString([o, end]).intersection(walls)
            out.append(ring.max_range_m if hit.is_empty else shapely.Point(o).distance(hit))
        return out
    return scan


def _strtree(world: World, ring: SonarRing) -> Callable[[np.ndarray], object]:
    e = world.edges
    segments = np.asarray(shapely.linestrings(np.stack([e[:, :2], e[:, 2:]], axis=1)))
    tree = shapely.STRtree(list(segments))

    def scan(pose: np.ndarray) -> list[float]:
        origins, heading = ring_rays(ring, pose)
        ends = origins + ring.max_range_m * np.stack([np.cos(heading), np.sin(heading)], 1)
        rays = np.asarray(shapely.linestrings(np.stack([origins, ends], axis=1)))
        ray_idx, seg_idx = tree.query(rays, predicate="intersects")
        hits = shapely.intersection(rays[ray_idx], segments[seg_idx])
        dist = shapely.distance(shapely.points(origins[ray_idx]), hits)
        out = np.full(len(rays), ring.max_range_m)
        np.minimum.at(out, ray_idx, dist)
        return out.tolist()
    return scan


def _numpy_all_edges(world: World, ring: SonarRing) -> Callable[[np.ndarray], object]:
    def scan(pose: np.ndarray) -> np.ndarray:
        origins, heading = ring_rays(ring, pose)
        return cast_segments(origins, heading, world.edges)
    return scan


def _kernel_alone(module: object, world: World, ring: SonarRing
                  ) -> Callable[[np.ndarray], object]:
    """The cast of the whole fan from one pose by ``module`` (`_cast` or `_kernel`)."""
    scene = world.scene(ring.ring_radius_m + ring.max_range_m, ring.ring_radius_m)
    cast = module.cast_one  # type: ignore[attr-defined]

    def scan(pose: np.ndarray) -> object:
        x, y, psi = pose.tolist()
        return cast(ring.fan.tables, wall_tables(scene.chains_at(x, y)), x, y, psi,
                    min_cos=0.0)
    return scan


def _per_call_us(fn: Callable[[np.ndarray], object], poses: np.ndarray, repeats: int) -> float:
    """Median over repeats of the mean time per call over ``poses`` [us]."""
    fn(poses[0])  # warm: builds the world's scene on first use
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for pose in poses:
            fn(pose)
        runs.append((time.perf_counter() - t0) / len(poses))
    return statistics.median(runs) * 1e6


def _cold_scans(ring: SonarRing, quick: bool) -> tuple[float, float, float]:
    """World B anew: the scene's build [s], then the mean first scan at poses in distinct,
    never visited cells [us] and the mean scan at the same poses again [us]."""
    world = _world(2060, 200.0, seed=2)
    t0 = time.perf_counter()
    scene = world.scene(ring.ring_radius_m + ring.max_range_m, ring.ring_radius_m)
    load_s = time.perf_counter() - t0
    poses, cells = [], set()
    for pose in _poses(world, 600 if quick else 2000, seed=6):
        cell = scene.cell_at(pose[0], pose[1])
        if cell not in cells:
            cells.add(cell)
            poses.append(pose)
    ring.scan(world, poses.pop())  # the world's own tables (built once per world)
    t0 = time.perf_counter()
    for pose in poses:
        ring.scan(world, pose)
    cold = (time.perf_counter() - t0) / len(poses)
    warm = _per_call_us(lambda p: ring.scan(world, p), np.array(poses), 3)
    return load_s, cold * 1e6, warm


def main() -> None:
    quick = "--quick" in sys.argv
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    ring = SonarRing(noise=0.0)  # geometry, specular loss and blanking; no random draws
    plain = SonarRing(noise=0.0, specular=False)
    rng_ring = SonarRing()
    world_a = _world(20, 20.0, seed=1)
    world_b = _world(2060, 200.0, seed=2)
    poses_a = _poses(world_a, 100 if quick else 300, seed=3)
    poses_b = _poses(world_b, 100 if quick else 300, seed=4)
    reps = 3 if quick else 7
    print(f"world A: {world_a.edges.shape[0]} edges; world B: {world_b.edges.shape[0]} "
          f"edges; ring 24 x {ring.rays_per_beam} rays; one core; kernel: {_cast.KERNEL}")
    rows: list[tuple[str, float]] = []
    few = poses_a[: 20 if quick else 40]
    rows.append(("naive shapely, A", _per_call_us(_naive_shapely(world_a, ring), few, 1)))
    rows.append(("shapely + STRtree, A", _per_call_us(_strtree(world_a, ring), few, 3)))
    rows.append(("numpy over all edges, A", _per_call_us(_numpy_all_edges(world_a, ring),
                                                         poses_a, reps)))
    ours_a = _per_call_us(lambda p: plain.scan(world_a, p), poses_a, reps)
    rows.append(("fuzzynav scan, A (no specular)", ours_a))
    rows.append(("fuzzynav scan, A (specular)", _per_call_us(lambda p: ring.scan(world_a, p),
                                                             poses_a, reps)))
    gen = np.random.default_rng(0)
    rows.append(("fuzzynav scan, A (default ring, rng)",
                 _per_call_us(lambda p: rng_ring.scan(world_a, p, gen), poses_a, reps)))
    ours_b = _per_call_us(lambda p: plain.scan(world_b, p), poses_b, reps)
    rows.append(("fuzzynav scan, B 20k edges (no specular)", ours_b))
    wedge = SonarRing(noise=0.0, cone_model="wedge")
    wedge_a = _per_call_us(lambda p: wedge.scan(world_a, p), poses_a, reps)
    rows.append(("fuzzynav scan, A, wedge (echo physics)", wedge_a))
    diffuse = SonarRing(noise=0.0, cone_model="wedge", specular=False)
    rows.append(("fuzzynav scan, A, wedge (nearest in cone)",
                 _per_call_us(lambda p: diffuse.scan(world_a, p), poses_a, reps)))
    rows.append(("fuzzynav scan, B, wedge (echo physics)",
                 _per_call_us(lambda p: wedge.scan(world_b, p), poses_b, reps)))
    load_s, cold_b, warm_b = _cold_scans(plain, quick)
    rows.append(("fuzzynav scan_group, A (no specular)",
                 _per_call_us(lambda p: plain.scan_group(world_a, p, 2), poses_a, reps)))
    group = _per_call_us(lambda p: rng_ring.scan_group(world_a, p, 2, gen), poses_a, reps)
    rows.append(("fuzzynav scan_group, A (default ring, rng)", group))
    rows.append((f"cast alone, {_cast.KERNEL} kernel, A",
                 _per_call_us(_kernel_alone(_cast, world_a, plain), poses_a, reps)))
    rows.append(("cast alone, numpy reference kernel, A",
                 _per_call_us(_kernel_alone(_kernel, world_a, plain), poses_a, reps)))
    anchor = rows[2][1]
    print(f"\n{'one call (24 x 5 rays; a group: 4 x 5)':44s} {'us':>10s} {'vs numpy':>9s}")
    for name, us in rows:
        print(f"{name:44s} {us:10.1f} {anchor / us:8.2f}x")
    print(f"\nB / A scan time: {ours_b / ours_a:.2f} (target <= 3)")
    print(f"B cold scan (a cell never visited): {cold_b:.1f} us, warm {warm_b:.1f} us: "
          f"{cold_b / warm_b:.2f}x (target <= 3); the scene's cells built at load in "
          f"{load_s * 1e3:.0f} ms")
    print(f"A scan: {ours_a:.1f} us (target <= 60 us); wedge model {wedge_a:.1f} us "
          "(target <= 60 us)")
    print(f"A group scan (default ring): {group:.1f} us (target: well under 60 us)")
    batch = _poses(world_a, 2000 if quick else 10_000, seed=5)
    times = []
    for _ in range(1 if quick else 3):
        t0 = time.perf_counter()
        plain.scan_batch(world_a, batch)
        times.append(time.perf_counter() - t0)
    rays = batch.shape[0] * plain.n_transducers * plain.rays_per_beam
    rate = rays / statistics.median(times)
    numpy_rate = 120 / (anchor * 1e-6)
    print(f"batch of {batch.shape[0]} poses: {rate:,.0f} rays/s (target >= 5,000,000; "
          f"numpy over all edges, one pose at a time: {numpy_rate:,.0f} rays/s, "
          f"{rate / numpy_rate:.1f}x)")
    times = []
    for _ in range(1 if quick else 3):
        t0 = time.perf_counter()
        wedge.scan_batch(world_a, batch)
        times.append(time.perf_counter() - t0)
    beams = batch.shape[0] * wedge.n_transducers / statistics.median(times)
    print(f"wedge model, batch of {batch.shape[0]} poses: {beams:,.0f} beam readings/s "
          "(target >= 1,000,000)")


if __name__ == "__main__":
    main()
