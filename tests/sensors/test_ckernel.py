"""The compiled kernel (`_ckernel`) against its numpy reference (`_kernel`), and its guards.

Both kernels run one algorithm; numpy may fuse multiply-adds where the CPU has them and the
compiled kernel never does, so they agree to rounding, not bit for bit. Exactness against
shapely is tests/sensors/test_exactness.py's (scans go through the compiled kernel).
These tests need the extension built (pip install builds it where a C compiler exists): the
fast path is what users run, so the suite fails rather than skips without it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.sensors import _cast, _ckernel, _kernel
from fuzzynav.sensors._tables import WallTables, wall_tables
from fuzzynav.sensors.raycast import RayFan, cast_segments
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.world.model import World

RINGS = {
    "default": SonarRing(noise=0.0),
    "ideal": SonarRing.ideal(),
    "wide, 3 rays, no specular": SonarRing(noise=0.0, specular=False, rays_per_beam=3,
                                           beam_width_deg=50.0),
    "grazing at 30 deg": SonarRing(noise=0.0, critical_angle_deg=30.0),
}


def _world(seed: int, n: int) -> World:
    rng = np.random.default_rng(seed)
    shapes = []
    for _ in range(n):
        c = rng.uniform(0.5, 13.5, 2)
        if rng.random() < 0.4:
            shapes.append(shapely.Point(c).buffer(rng.uniform(0.1, 1.2), quad_segs=3))
        else:  # thin walls and concave shapes meet rays at every angle
            pts = c + rng.uniform(-1.5, 1.5, size=(int(rng.integers(3, 8)), 2))
            shapes.append(shapely.Polygon(pts).buffer(0.05))
    shapes = [s for s in shapes if s.is_valid and not s.is_empty]
    return World("random", (0, 0, 14, 11), shapely.union_all(shapes) if shapes
                 else shapely.Polygon())


def _poses(world: World, rng: np.random.Generator, n: int) -> np.ndarray:
    out: list[tuple[float, float, float]] = []
    for _ in range(200 * n):
        x, y = rng.uniform(0.35, 13.65), rng.uniform(0.35, 10.65)
        if world.clearance(x, y) > 0.31:
            out.append((x, y, rng.uniform(-7.0, 7.0)))  # headings beyond +-2 pi too
            if len(out) == n:
                break
    return np.array(out).reshape(-1, 3)


def _walls(world: World, ring: SonarRing) -> WallTables:
    return wall_tables(world.scene(ring._reach_m, ring.ring_radius_m).chains_at(0.0, 0.0))


def _agree(got: np.ndarray, want: np.ndarray) -> None:
    assert np.array_equal(np.isinf(got), np.isinf(want))
    finite = np.isfinite(want)
    assert np.abs(got[finite] - want[finite]).max(initial=0.0) <= 1e-12


def test_the_compiled_kernel_is_built_and_in_use() -> None:
    # pip install builds it (setup.py); without it every scan would fall back to numpy.
    assert _cast.KERNEL == "c"
    ring = SonarRing()
    assert isinstance(ring.fan.tables.native, _ckernel.Fan)
    assert isinstance(_walls(World("room", (0, 0, 3, 3)), ring).native, _ckernel.Walls)


@settings(deadline=None, max_examples=30)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 16),
       ring_name=st.sampled_from(sorted(RINGS)))
def test_compiled_and_numpy_kernels_agree(seed: int, n: int, ring_name: str) -> None:
    ring = RINGS[ring_name]
    world = _world(seed, n)
    walls = _walls(world, ring)
    hits = 0
    poses = _poses(world, np.random.default_rng(seed), 5)
    for pose in poses:
        for fan in (ring.fan, *ring._group_fans):
            x, y, psi = pose.tolist()
            want = _kernel.cast_one(fan.tables, walls, x, y, psi, min_cos=ring._min_cos)
            got = _cast.cast_one(fan.tables, walls, x, y, psi, min_cos=ring._min_cos)
            _agree(got, want)
            hits += int(np.isfinite(got).sum())
    assert hits > 0 or poses.size == 0  # the room's walls are always there to be hit


@pytest.mark.parametrize("ring_name", sorted(RINGS))
def test_a_compiled_batch_is_its_poses_cast_one_by_one_bit_for_bit(ring_name: str) -> None:
    ring = RINGS[ring_name]
    world = _world(7, 12)
    walls = _walls(world, ring)
    poses = _poses(world, np.random.default_rng(1), 40)
    batch = np.empty((poses.shape[0], ring.fan.n_rays))
    _cast.cast_many(ring.fan.tables, walls, poses, min_cos=ring._min_cos, out=batch)
    for pose, row in zip(poses, batch, strict=True):
        one = _cast.cast_one(ring.fan.tables, walls, *pose.tolist(), min_cos=ring._min_cos)
        assert one.tobytes() == row.tobytes()
    reference = np.empty_like(batch)
    _kernel.cast_many(ring.fan.tables, walls, poses, min_cos=ring._min_cos, out=reference)
    _agree(batch, reference)


def test_specular_loss_removes_only_grazing_first_hits() -> None:
    # A wall y = 3 seen from (1, 1): the ray at heading h meets it at incidence 90 - h deg.
    world = World("room", (0, 0, 40, 3))
    fan = RayFan(np.zeros(3, dtype=complex), np.radians([90.0, 45.0, 20.0]))
    walls = wall_tables(world.scene(50.0, 0.0).chains_at(1.0, 1.0))
    clean = _cast.cast_one(fan.tables, walls, 1.0, 1.0, 0.0, min_cos=0.0)
    expected = 2.0 / np.sin(np.radians([90.0, 45.0, 20.0]))
    assert np.abs(clean - expected).max() <= 1e-12
    lossy = _cast.cast_one(fan.tables, walls, 1.0, 1.0, 0.0,
                           min_cos=math.cos(math.radians(60.0)))
    assert lossy[:2].tolist() == clean[:2].tolist() and math.isinf(lossy[2])


def test_the_compiled_kernel_refuses_inconsistent_tables_and_buffers() -> None:
    fan = SonarRing.ideal().fan.tables
    offsets = np.zeros(3 * fan.n_bins + 1, dtype=np.int64)
    offsets[-1] = fan.rays.size  # not the fan's: every entry in the last bin, others empty
    bad_rays = fan.rays.astype(np.int64) + fan.n_rays  # ray numbers out of range
    args = (fan.n_bins, fan.n_rays, fan.rays.size, fan.scale, 0.0, 0.0)
    with pytest.raises(ValueError, match="inconsistent tables"):
        _ckernel.Fan(*args, offsets, bad_rays, fan.count_of.astype(np.int64), fan.frame)
    with pytest.raises(ValueError, match="offsets: expected"):
        _ckernel.Fan(*args, offsets[:-1], fan.rays.astype(np.int64),
                     fan.count_of.astype(np.int64), fan.frame)
    walls = _walls(World("room", (0, 0, 3, 3)), SonarRing.ideal()).native
    assert walls is not None and fan.native is not None
    with pytest.raises(ValueError, match="out: expected 24 float64"):
        _ckernel.cast(fan.native, walls, 1.5, 1.5, 0.0, 0.0, np.empty(23))
    with pytest.raises(TypeError, match="a Fan and a Walls"):
        _ckernel.cast(walls, fan.native, 1.5, 1.5, 0.0, 0.0, np.empty(24))  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="expected 7 arguments"):
        _ckernel.cast(fan.native, walls, 1.5, 1.5, 0.0, np.empty(24))  # type: ignore[call-arg, arg-type]
    frozen = np.empty(24)
    frozen.setflags(write=False)
    with pytest.raises((BufferError, ValueError, TypeError)):
        _ckernel.cast(fan.native, walls, 1.5, 1.5, 0.0, 0.0, frozen)
    with pytest.raises(ValueError, match=r"poses: expected \(P, 3\)"):
        _ckernel.cast_many(fan.native, walls, np.zeros(5), 0.0, np.empty(24))


def test_a_pose_far_outside_the_world_sees_nothing_and_raises_nothing() -> None:
    ring = SonarRing.ideal()
    walls = _walls(World("room", (0, 0, 3, 3)), ring)
    far = _cast.cast_one(ring.fan.tables, walls, 1e6, -1e6, 0.3, min_cos=0.0)
    near_wall = _cast.cast_one(ring.fan.tables, walls, 1.5, 1.5, 0.3, min_cos=0.0)
    assert np.all(np.isfinite(near_wall))
    # From far away the room's walls lie beyond every ray that misses them, and those that
    # hit agree with numpy: no reading out of the kernel's bins.
    _agree(far, _kernel.cast_one(ring.fan.tables, walls, 1e6, -1e6, 0.3, min_cos=0.0))


# ----------------------------------------- edge cases a review found (each failed once)


def test_a_wall_collinear_with_a_ray_reads_no_nearer_than_its_near_end() -> None:
    # The forward ray from (0.6, 0.6) at 45 deg runs along the triangle's edge (3, 3)-(5, 5):
    # in the ray's frame that edge has ay ~ by ~ 1e-16, so crosses ~ 1e-32 passes CROSS_TOL
    # and t = ax - ay * bx / by was a ratio of rounding errors (both kernels read a phantom
    # obstacle: 0.27 m compiled, 1.52 m numpy). Shapely's first contact is the vertex (3, 3).
    tri = shapely.Polygon([(3, 3), (5, 5), (5, 3)])
    world = World("diagonal", (0, 0, 6, 6), tri)
    ring = SonarRing.ideal()
    x = y = 0.6
    psi = math.pi / 4
    origin = shapely.Point(x + ring.ring_radius_m * math.cos(psi),
                           y + ring.ring_radius_m * math.sin(psi))
    ray = shapely.LineString([(origin.x, origin.y), (origin.x + 20.0 * math.cos(psi),
                                                     origin.y + 20.0 * math.sin(psi))])
    contact = origin.distance(ray.intersection(tri.boundary))  # 3.094 m
    walls = _walls(world, ring)
    for kernel in (_cast, _kernel):
        first = kernel.cast_one(ring.fan.tables, walls, x, y, psi, min_cos=0.0)[0]
        assert first >= contact - 1e-9, (kernel.__name__, first, contact)


def test_table_sizes_whose_byte_counts_overflow_are_refused() -> None:
    # 2 * n * 8 and n * 8 wrap to 0 for n = 2**61 (CPython builds with -fwrapv): five empty
    # buffers pass the length checks, the scratch buffers are malloc(0), and a cast then
    # writes 2**62 doubles into them (ASan: heap-buffer-overflow in frame_vertices).
    empty = np.empty(0)
    with pytest.raises((ValueError, OverflowError, MemoryError)):
        _ckernel.Walls(2**61, empty, empty, empty, empty, empty)
    # n_rays * 8 wraps to 0: an empty `out` would pass get_out and cast_pose writes 2**61
    # +inf values into it (ASan: heap-buffer-overflow in cast_pose).
    i64 = np.zeros(4, dtype=np.int64)
    with pytest.raises((ValueError, OverflowError, MemoryError)):
        _ckernel.Fan(1, 2**61, 0, 1.0, 0.5, 1.5, i64, i64[:0], np.ones(2, dtype=np.int64),
                     empty)


def test_out_buffers_that_are_not_native_float64_are_refused() -> None:
    # Checking only the byte count once let int64 or big-endian outputs be filled with
    # native doubles' bit patterns (garbage readings, no error).
    ring = SonarRing.ideal()
    walls = _walls(World("room", (0, 0, 3, 3)), ring).native
    assert walls is not None and ring.fan.tables.native is not None
    for dtype in (np.int64, np.dtype(">f8")):
        with pytest.raises((ValueError, TypeError, BufferError)):
            _ckernel.cast(ring.fan.tables.native, walls, 1.5, 1.5, 0.0, 0.0,
                          np.empty(24, dtype=dtype))


def test_a_sonar_ring_with_its_compiled_tables_pickles_and_deep_copies() -> None:
    # The compiled copies (_ckernel.Fan and Walls) cannot be pickled: the tables leave them
    # out and build them anew, so a ring still pickles and deep-copies (worker processes).
    import copy
    import pickle

    ring = SonarRing(noise=0.0)
    world = World("room", (0, 0, 3, 3))
    for clone in (pickle.loads(pickle.dumps(ring)), copy.deepcopy(ring)):
        assert clone.scan(world, (1.5, 1.5, 0.3)).tobytes() == \
            ring.scan(world, (1.5, 1.5, 0.3)).tobytes()


def test_a_non_finite_pose_is_an_error_not_an_empty_scan() -> None:
    # Unchecked, the compiled kernel read +inf (nothing seen) for a NaN/inf pose and
    # numpy's raised an IndexError from np.take or a math domain error (psi = inf).
    from fuzzynav.errors import ParameterError
    from fuzzynav.sensors.raycast import cast_fan

    ring = SonarRing.ideal()
    chains = World("room", (0, 0, 3, 3)).scene(ring._reach_m, ring.ring_radius_m) \
        .chains_at(1.5, 1.5)
    for pose in ([math.nan, 1.5, 0.0], [1.5, 1.5, math.inf], [[1.5, 1.5, 0.0],
                                                            [1.5, math.nan, 0.0]]):
        with pytest.raises(ParameterError, match="finite"):
            cast_fan(ring.fan, chains, pose)


def test_a_batch_into_a_fortran_ordered_out_is_the_batch_into_a_c_ordered_one() -> None:
    # A non-C-contiguous `out` once fell back to numpy, whose readings differ from the
    # compiled kernel's by rounding: results must not depend on out's memory layout.
    ring = RINGS["default"]
    world = _world(7, 12)
    walls = _walls(world, ring)
    poses = _poses(world, np.random.default_rng(1), 40)
    c_order = np.empty((poses.shape[0], ring.fan.n_rays))
    f_order = np.empty_like(c_order, order="F")
    for out in (c_order, f_order):
        _cast.cast_many(ring.fan.tables, walls, poses, min_cos=ring._min_cos, out=out)
    assert c_order.tobytes() == np.ascontiguousarray(f_order).tobytes()


def test_numpy_reference_handles_a_wall_pointing_at_the_robot_from_behind() -> None:
    # Vertex bearings that round to -pi and +pi give upper - lower = 2 n_bins + 1: both
    # kernels take every bin there (numpy's count_of.take once raised IndexError).
    from fuzzynav.world._chains import build_chains

    ring = SonarRing.ideal()
    seg = np.array([[-0.8095033264399267, 1.8518789301319993,
                     0.09524833678003664, 1.4259394650659996]])
    walls = wall_tables(build_chains(seg, ring.ring_radius_m))
    pose = np.array([[1.0, 1.0, -0.44]])
    out, compiled = np.empty((1, ring.fan.n_rays)), np.empty((1, ring.fan.n_rays))
    _kernel.cast_many(ring.fan.tables, walls, pose, min_cos=0.0, out=out)
    _cast.cast_many(ring.fan.tables, walls, pose, min_cos=0.0, out=compiled)
    _agree(compiled, out)
    rot = complex(math.cos(-0.44), math.sin(-0.44))
    origin = complex(1.0, 1.0) + ring.fan.origins * rot
    heading = ring.fan.headings_rad - 0.44
    brute = cast_segments(np.c_[origin.real, origin.imag], heading, seg)
    # The wall lies along ray 12 (seen edge-on from the centre): that ray's closed form is
    # 0/0 noise and the kernels leave it to the neighbouring edge (none here); every other
    # ray agrees with the brute-force cast.
    along = np.abs(np.sin(heading - math.atan2(seg[0, 3] - seg[0, 1], seg[0, 2] - seg[0, 0])))
    assert along.argmin() == 12 and along[12] < 1e-9
    others = np.arange(ring.fan.n_rays) != 12
    _agree(out[0, others], brute[others])


def test_the_kernels_agree_for_a_pose_closer_to_a_wall_than_the_ring() -> None:
    # numpy's cast_one tests every pair below 3000 pairs (_dense), which once skipped the
    # back-face culling the binned paths do: inside the cull radius the kernels differed
    # by metres, so a scan depended on whether the extension was built.
    world = World("box", (0, 0, 6, 3), shapely.box(1.0, 1.0, 2.0, 2.0))
    ring = SonarRing.ideal()
    x, y = 2.1, 1.5  # clearance 0.1 m < ring radius 0.3 m
    walls = wall_tables(world.scene(ring._reach_m, ring.ring_radius_m).chains_at(x, y))
    _agree(_cast.cast_one(ring.fan.tables, walls, x, y, 0.0, min_cos=0.0),
           _kernel.cast_one(ring.fan.tables, walls, x, y, 0.0, min_cos=0.0))


def test_an_edge_within_a_micron_of_a_ray_is_no_hit_where_its_line_crosses() -> None:
    # Issue 12 item 6: the sliver edge (4, 2 + 1e-6)-(5, 2 + 0.5e-6) lies above transducer
    # 0's axis from (2.3, 2); its extended line crosses the axis at x = 6. The fixed
    # tolerance ay * (ay + by) <= 1e-12 m^2 let it through (5e-13): both kernels read 3.70 m
    # (the line's crossing seen from the transducer) where shapely sees the far wall, 9.70 m.
    sliver = shapely.Polygon([(4.0, 2.0 + 1e-6), (5.0, 2.0 + 0.5e-6), (4.5, 3.0)])
    world = World("sliver", (0, 0, 12, 6), sliver)
    ring = SonarRing.ideal()
    origin = shapely.Point(2.3, 2.0)
    ray = shapely.LineString([(2.3, 2.0), (2.3 + ring.max_range_m, 2.0)])
    walls = shapely.union_all([sliver.boundary, shapely.box(0, 0, 12, 6).boundary])
    expected = origin.distance(ray.intersection(walls))
    assert expected == pytest.approx(9.7, abs=1e-12)
    walls_t = _walls(world, ring)
    for kernel in (_cast, _kernel):
        first = kernel.cast_one(ring.fan.tables, walls_t, 2.0, 2.0, 0.0, min_cos=0.0)[0]
        assert first == pytest.approx(expected, abs=1e-12), kernel.__name__
    # Mirrored below the axis, and tilted to cross it just past its start: then it is hit.
    assert ring.scan(World("below", (0, 0, 12, 6), shapely.Polygon(
        [(4.0, 2.0 - 1e-6), (4.5, 1.0), (5.0, 2.0 - 0.5e-6)])), (2.0, 2.0, 0.0))[0] == \
        pytest.approx(9.7, abs=1e-12)
    crossing = shapely.Polygon([(4.0, 2.0 + 1e-6), (5.0, 2.0 - 1e-6), (4.5, 3.0)])
    assert ring.scan(World("crossing", (0, 0, 12, 6), crossing), (2.0, 2.0, 0.0))[0] == \
        pytest.approx(4.5 - 2.3, abs=1e-9)
