"""The wedge cone model (issue 14 item 1) against an independent shapely construction.

For each transducer the reference builds the wedge as a shapely polygon, then the echo
sources the model defines (fuzzynav/sensors/_wedge.py), each by shapely's own means: the
foot of the perpendicular on each wall (`project`/`interpolate`), every ring vertex with
its turn from the ring's coordinates, the opening and free-side tests as "a step from the
source towards the transducer lies in free space", sight as "the line of sight meets the
walls nowhere nearer" (an intersection). Without specular loss the reading is shapely's
distance from the transducer to the walls clipped to the wedge.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.errors import ParameterError
from fuzzynav.sensors.sonar import ConeModel, SonarRing
from fuzzynav.world.model import World

STEP = 1e-6  # [m] the step towards the transducer that must land in free space
TOL = 1e-9   # [m] the kernels' tolerance, the reference's too


def _world(seed: int, n: int) -> World:
    rng = np.random.default_rng(seed)
    shapes = []
    for _ in range(n):
        c = rng.uniform(0.5, 11.5, 2)
        if rng.random() < 0.4:  # small cylinders: polygonised circles, convex vertices
            shapes.append(shapely.Point(c).buffer(rng.uniform(0.05, 0.6),
                                                  quad_segs=int(rng.integers(2, 9))))
        else:  # concave shapes: corners of both kinds
            pts = c + rng.uniform(-1.5, 1.5, size=(int(rng.integers(3, 8)), 2))
            shapes.append(shapely.Polygon(pts).buffer(0.05, join_style="mitre"))
    shapes = [s for s in shapes if s.is_valid and not s.is_empty]
    return World("random", (0, 0, 12, 9), shapely.union_all(shapes) if shapes
                 else shapely.Polygon())


def _poses(world: World, rng: np.random.Generator, n: int) -> list[tuple[float, float, float]]:
    out: list[tuple[float, float, float]] = []
    for _ in range(200 * n):
        x, y = rng.uniform(0.4, 11.6), rng.uniform(0.4, 8.6)
        if world.clearance(x, y) > 0.32:
            out.append((x, y, rng.uniform(-math.pi, math.pi)))
            if len(out) == n:
                break
    return out


def _rings(free: shapely.Geometry) -> list[np.ndarray]:
    out = []
    for poly in shapely.get_parts(free):
        out.append(np.asarray(poly.exterior.coords))
        out.extend(np.asarray(r.coords) for r in poly.interiors)
    return out


def _in_sight(walls: shapely.Geometry, o: shapely.Point, p: shapely.Point, d: float) -> bool:
    """Nothing of the walls on the line of sight nearer than the source (but at it)."""
    hit = shapely.LineString([o, p]).intersection(walls)
    rest = hit.difference(p.buffer(1e-7))
    return rest.is_empty or o.distance(rest) >= d - 1e-7


def _reference(world: World, ring: SonarRing, o_xy: np.ndarray, axis: float) -> float:
    o = shapely.Point(o_xy)
    half = math.radians(ring.beam_width_deg) / 2.0
    reach = 2.0 * ring.max_range_m
    wedge = shapely.Polygon([o_xy, o_xy + reach * np.array([math.cos(axis - half),
                                                            math.sin(axis - half)]),
                             o_xy + reach * np.array([math.cos(axis), math.sin(axis)]),
                             o_xy + reach * np.array([math.cos(axis + half),
                                                      math.sin(axis + half)])])
    walls, free = world.walls, world.free_space
    if not ring.specular:
        seen = walls.intersection(wedge)
        return ring.max_range_m if seen.is_empty else min(o.distance(seen), ring.max_range_m)
    best = math.inf
    min_turn = math.radians(ring.corner_min_turn_deg)
    for coords in _rings(free):
        for k in range(len(coords) - 1):
            line = shapely.LineString(coords[k:k + 2])
            along = line.project(o)
            foot = line.interpolate(along)
            d = o.distance(foot)
            toward = shapely.Point(np.asarray(foot.coords[0]) + STEP * (o_xy - foot.coords[0])
                                   / max(d, 1e-300))
            if 0.0 < along < line.length and wedge.contains(foot) and free.contains(toward) \
                    and _in_sight(walls, o, foot, d):
                best = min(best, d)
        for k in range(len(coords) - 1):
            v = coords[k]
            e_in, e_out = v - coords[k - 1 if k > 0 else -2], coords[k + 1] - v
            turn = math.atan2(e_in[0] * e_out[1] - e_in[1] * e_out[0],
                              e_in[0] * e_out[0] + e_in[1] * e_out[1])
            d = float(np.hypot(*(v - o_xy)))
            if abs(turn) < min_turn or (turn < 0 and d > ring.edge_range_m):
                continue
            toward = shapely.Point(v + STEP * (o_xy - v) / d)
            if wedge.contains(shapely.Point(v)) and free.contains(toward) \
                    and _in_sight(walls, o, shapely.Point(v), d):
                best = min(best, d)
    return min(best, ring.max_range_m)


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 12), specular=st.booleans())
def test_wedge_readings_equal_the_shapely_construction(seed: int, n: int, specular: bool
                                                       ) -> None:
    world = _world(seed, n)
    ring = SonarRing(cone_model="wedge", noise=0.0, min_range_m=0.0, specular=specular,
                     edge_range_m=3.0)
    for pose in _poses(world, np.random.default_rng(seed), 2):
        readings = ring.scan(world, pose)
        for i, angle in enumerate(ring.angles_rad):
            axis = pose[2] + angle
            o = np.array(pose[:2]) + ring.ring_radius_m * np.array([math.cos(axis),
                                                                    math.sin(axis)])
            want = _reference(world, ring, o, axis)
            assert readings[i] == pytest.approx(want, abs=TOL), (i, pose)


def test_a_post_between_the_rays_of_a_cone_is_seen_by_the_wedge() -> None:
    # A 2 cm post 3 m out, 6 deg off transducer 0's axis: between the 5 rays (7.5 deg apart)
    # of the ray model, which reads the far wall; the wedge reads the post's near side.
    post = shapely.Point(2.3 + 3.0 * math.cos(math.radians(6.0)),
                         2.0 + 3.0 * math.sin(math.radians(6.0))).buffer(0.01, quad_segs=4)
    world = World("post", (0, 0, 12, 4), post)
    rays = SonarRing(noise=0.0).scan(world, (2.0, 2.0, 0.0))[0]
    wedge = SonarRing(noise=0.0, cone_model="wedge").scan(world, (2.0, 2.0, 0.0))[0]
    assert rays == pytest.approx(12.0 - 2.3, abs=1e-9)
    assert wedge == pytest.approx(3.0 - 0.01, abs=2e-4)  # a vertex of the polygonised post


def test_a_wall_echoes_only_near_normal_incidence() -> None:
    # Transducer 0 at (2.3, 2) facing +x; the wall x = 6 is normal to it: 3.7 m. Turned by
    # 20 deg (> 15 deg half-width) the foot of the perpendicular leaves the cone, and so do
    # the room's corners (6, 0) and (6, 12): no echo.
    world = World("room", (0, 0, 6, 12))
    ring = SonarRing(noise=0.0, cone_model="wedge")
    assert ring.scan(world, (2.0, 2.0, 0.0))[0] == pytest.approx(3.7, abs=1e-12)
    psi = math.radians(20.0)
    o = np.array([2.0, 2.0]) + 0.3 * np.array([math.cos(psi), math.sin(psi)])
    for corner in ((6.0, 0.0), (6.0, 12.0)):
        assert abs(math.atan2(corner[1] - o[1], corner[0] - o[0]) - psi) > math.radians(15)
    assert ring.scan(world, (2.0, 2.0, psi))[0] == ring.max_range_m
    # Without specular loss the nearest point in the cone: where its lower edge meets x = 6.
    diffuse = SonarRing(noise=0.0, cone_model="wedge", specular=False)
    near = diffuse.scan(world, (2.0, 2.0, psi))[0]
    assert near == pytest.approx((6.0 - o[0]) / math.cos(math.radians(5.0)), abs=1e-9)


def test_a_concave_corner_echoes_from_off_axis() -> None:
    # Transducer 0 looks at the room's corner (6, 4) 10 deg off its axis: no wall's foot is
    # in the cone, the corner reflector echoes.
    world = World("room", (0, 0, 6, 4))
    ring = SonarRing(noise=0.0, cone_model="wedge")
    x, y = 2.0, 2.0
    bearing = math.atan2(4.0 - 2.0, 6.0 - 2.3)
    psi = bearing - math.radians(10.0)  # nearly: the transducer moves with psi
    o = np.array([x, y]) + 0.3 * np.array([math.cos(psi), math.sin(psi)])
    off = math.degrees(math.atan2(4.0 - o[1], 6.0 - o[0]) - psi)
    assert 5.0 < off < 15.0
    got = ring.scan(world, (x, y, psi))[0]
    assert got == pytest.approx(float(np.hypot(6.0 - o[0], 4.0 - o[1])), abs=1e-12)


def test_the_ray_model_stays_the_default_and_options_are_checked() -> None:
    assert SonarRing().cone_model is ConeModel.RAYS
    assert SonarRing(cone_model="wedge").cone_model is ConeModel.WEDGE
    with pytest.raises(ParameterError, match=r"cone_model: expected one of: rays, wedge"):
        SonarRing(cone_model="cones")
    with pytest.raises(ParameterError, match=r"edge_range_m: expected > 0.*corner_min_turn"):
        SonarRing(edge_range_m=0.0, corner_min_turn_deg=-1.0)


def test_noise_dropouts_crosstalk_and_blanking_work_with_the_wedge() -> None:
    world = _world(3, 8)
    pose = _poses(world, np.random.default_rng(3), 1)[0]
    clean = SonarRing(cone_model="wedge", noise=0.0).scan(world, pose)
    noisy_ring = SonarRing(cone_model="wedge", noise=0.01, dropout=0.2, crosstalk=0.3)
    a = noisy_ring.scan(world, pose, np.random.default_rng(7))
    b = noisy_ring.scan(world, pose, np.random.default_rng(7))
    assert a.tobytes() == b.tobytes() and not np.array_equal(a, clean)
    batch = SonarRing(cone_model="wedge", noise=0.0).scan_batch(world, np.array([pose] * 2))
    assert np.abs(batch - clean).max() <= 1e-12
    groups = SonarRing(cone_model="wedge", noise=0.0)
    for g, members in enumerate(groups.schedule.groups):
        assert np.abs(groups.scan_group(world, pose, g) - clean[list(members)]).max() <= 1e-12
    # Blanking: a wall 0.1 m from transducer 0 (inside the 0.15 m minimum range).
    box = World("box", (0, 0, 6, 4))
    near = (5.6, 2.0, 0.0)
    assert SonarRing(cone_model="wedge", noise=0.0).scan(box, near)[0] == 0.15
    lost = SonarRing(cone_model="wedge", noise=0.0, blanking="lost").scan(box, near)[0]
    assert lost == 10.7
    assert SonarRing(cone_model="wedge").ray_ranges(box, near).shape == (24, 1)


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 14), specular=st.booleans(),
       lost=st.booleans(), edge_range=st.sampled_from([10.7, 2.0]))
def test_the_compiled_wedges_agree_with_the_numpy_reference(seed: int, n: int, specular: bool,
                                                            lost: bool, edge_range: float
                                                            ) -> None:
    from fuzzynav.sensors import _wedge

    assert _wedge.cwedge is not None, "the compiled wedge model was not built"
    world = _world(seed, n)
    ring = SonarRing(cone_model="wedge", noise=0.0, specular=specular,
                     blanking="lost" if lost else "clamp", edge_range_m=edge_range)
    assert ring._wedge is not None
    scene = world.scene(ring._reach_m, ring.ring_radius_m)
    walls = _wedge.scene_wedge_walls(scene, scene.cell_at(0.0, 0.0))
    for pose in _poses(world, np.random.default_rng(seed), 4):
        for members in (ring._members, ring._group_members[seed % ring.n_groups]):
            got = _wedge.cast_ring(walls, np.array(pose), ring._wedge, ring_radius_m=0.3,
                                   members=members, n_ring=24)[0]
            axes = np.exp(1j * (pose[2] + ring.angles_rad[members]))
            want = _wedge.cast_wedges(walls, complex(pose[0], pose[1]) + 0.3 * axes, axes,
                                      ring._wedge)
            # The compiled model skips sources beyond reach of the centre: no echo either way.
            want[want > ring.max_range_m] = np.inf
            got[got > ring.max_range_m] = np.inf
            assert np.array_equal(np.isinf(got), np.isinf(want))
            finite = np.isfinite(want)
            assert np.abs(got[finite] - want[finite]).max(initial=0.0) <= 1e-12


def test_wedges_in_a_large_worlds_cells_are_those_of_all_its_walls() -> None:
    from fuzzynav.sensors import _wedge

    rng = np.random.default_rng(4)
    pillars = [shapely.Point(x, y).buffer(rng.uniform(0.05, 0.4), quad_segs=3)
               for x, y in rng.uniform(1, 59, size=(150, 2))]
    hall = World("hall", (0, 0, 60, 50), shapely.union_all(pillars))
    ring = SonarRing(cone_model="wedge", noise=0.0)
    assert ring._wedge is not None
    scene = hall.scene(ring._reach_m, ring.ring_radius_m)
    assert scene.gridded
    whole = _wedge.wedge_walls(scene.chains)
    for pose in _poses_in(hall, rng, 15):
        cell = _wedge.scene_wedge_walls(scene, scene.cell_at(pose[0], pose[1]))
        a = _wedge.cast_ring(cell, np.array(pose), ring._wedge, ring_radius_m=0.3,
                             members=ring._members, n_ring=24)[0]
        b = _wedge.cast_ring(whole, np.array(pose), ring._wedge, ring_radius_m=0.3,
                             members=ring._members, n_ring=24)[0]
        inside = b <= ring.max_range_m
        assert np.array_equal(a <= ring.max_range_m, inside)
        assert np.abs(a[inside] - b[inside]).max(initial=0.0) <= 1e-12


def _poses_in(world: World, rng: np.random.Generator, n: int) -> list[tuple[float, float,
                                                                             float]]:
    xmin, ymin, xmax, ymax = world.bounds
    out: list[tuple[float, float, float]] = []
    while len(out) < n:
        x, y = rng.uniform(xmin + 0.5, xmax - 0.5), rng.uniform(ymin + 0.5, ymax - 0.5)
        if world.clearance(x, y) > 0.32:
            out.append((x, y, rng.uniform(-math.pi, math.pi)))
    return out


def test_a_run_configured_with_wedge_cones_navigates_on_them() -> None:
    # Every SonarRing field is a run parameter (sonar.cone_model=wedge on the command line).
    from pathlib import Path

    from fuzzynav.rulebase import load_rulebase
    from fuzzynav.sim.navigation import RunConfig, run_navigation
    from fuzzynav.sim.shipped import shipped_rulebase
    from fuzzynav.world import load_world

    cfg = RunConfig(duration_s=3.0).with_overrides({"sonar.cone_model": "wedge",
                                                    "sonar.edge_range_m": 4,
                                                    "sonar.corner_min_turn_deg": 5})
    assert cfg.sonar.cone_model is ConeModel.WEDGE and cfg.sonar.edge_range_m == 4.0
    assert cfg.to_dict()["sonar.cone_model"] == "wedge"
    world = load_world(Path(__file__).parents[2] / "worlds" / "empty.yaml")
    engine = load_rulebase(shipped_rulebase()).engine()
    result = run_navigation(world, engine, cfg, seed=1)
    again = run_navigation(world, engine, cfg, seed=1)
    assert result.summary["steps"] == 300 and result.summary == again.summary
    firings = result.trace.firings.rows
    assert firings > 40
