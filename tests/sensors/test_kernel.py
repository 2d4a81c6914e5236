"""The ray-casting kernels, numpy's and the compiled one: one pose, batches, edge cases.

Every expectation is an independent calculation: `cast_segments` (every ray against every
wall, the plain reference) or a distance worked out by hand. Each test runs on both
kernels (the ``kernel`` fixture); tests/sensors/test_ckernel.py compares them directly.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.sensors import _cast, _kernel
from fuzzynav.sensors._tables import wall_tables
from fuzzynav.sensors.raycast import RayFan, cast_segments
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.world._chains import Chains
from fuzzynav.world.model import World

Cast = Callable[..., np.ndarray]  # cast(fan, chains, poses (P, 3), min_cos) -> (P, rays)


def _caster(module: object) -> Cast:
    """`cast_fan` on the kernel functions of ``module`` (`_kernel` or `_cast`)."""
    def cast(fan: RayFan, chains: Chains, poses: object, min_cos: float = 0.0) -> np.ndarray:
        pose = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
        out = np.empty((pose.shape[0], fan.n_rays))
        if pose.shape[0] == 1:
            x, y, psi = pose[0].tolist()
            out[0] = module.cast_one(fan.tables, wall_tables(chains), x, y, psi,  # type: ignore[attr-defined]
                                     min_cos=min_cos)
        else:
            module.cast_many(fan.tables, wall_tables(chains), pose, min_cos=min_cos,  # type: ignore[attr-defined]
                             out=out)
        return out
    return cast


@pytest.fixture(scope="module", params=["numpy", "c"])
def kernel(request: pytest.FixtureRequest) -> Cast:
    if request.param == "c":
        assert _cast.KERNEL == "c", "the compiled kernel was not built"
        return _caster(_cast)
    return _caster(_kernel)


def _pillars(seed: int, n: int) -> World:
    rng = np.random.default_rng(seed)
    shapes = [shapely.Point(x, y).buffer(rng.uniform(0.2, 0.8), quad_segs=3)
              for x, y in rng.uniform(1.0, 11.0, size=(n, 2))]
    return World("pillars", (0, 0, 12, 12), shapely.union_all(shapes))


def _free(world: World, rng: np.random.Generator, n: int) -> np.ndarray:
    out: list[tuple[float, float, float]] = []
    while len(out) < n:
        x, y = rng.uniform(0.4, 11.6, 2)
        if world.clearance(x, y) > 0.31:
            out.append((x, y, rng.uniform(-4.0, 4.0)))  # headings beyond +-pi too
    return np.array(out)


def _brute(fan: RayFan, world: World, pose: np.ndarray) -> np.ndarray:
    rot = complex(math.cos(pose[2]), math.sin(pose[2]))
    origin = complex(pose[0], pose[1]) + fan.origins * rot
    return cast_segments(np.c_[origin.real, origin.imag], fan.headings_rad + pose[2],
                         world.edges)


@settings(deadline=None, max_examples=15)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(0, 12))
def test_one_pose_and_chunked_batch_equal_the_brute_force_cast(kernel: Cast, seed: int,
                                                               n: int) -> None:
    world = _pillars(seed, n)
    ring = SonarRing(noise=0.0, specular=False, min_range_m=0.0)
    chains = world.scene(ring.ring_radius_m + ring.max_range_m, ring.ring_radius_m) \
        .chains_at(0.0, 0.0)
    poses = _free(world, np.random.default_rng(seed), 7)
    old_chunk = _kernel._CHUNK_SEGMENTS
    try:
        _kernel._CHUNK_SEGMENTS = 3 * chains.vx.size  # chunks of 3 poses: 3, 3, then 1
        batch = kernel(ring.fan, chains, poses)
    finally:
        _kernel._CHUNK_SEGMENTS = old_chunk
    for pose, row in zip(poses, batch, strict=True):
        one = kernel(ring.fan, chains, pose)[0]
        expected = _brute(ring.fan, world, pose)
        assert np.array_equal(np.isinf(one), np.isinf(expected))
        finite = np.isfinite(expected)
        assert np.abs(one[finite] - expected[finite]).max(initial=0.0) <= 1e-9
        assert np.abs(row[finite] - one[finite]).max(initial=0.0) <= 1e-12
        assert np.array_equal(np.isinf(row), np.isinf(one))


def test_group_scans_equal_the_full_scan_with_specular_loss_and_noise() -> None:
    world = _pillars(4, 9)
    ring = SonarRing()  # specular loss, +-1 % noise
    for pose in _free(world, np.random.default_rng(3), 10):
        full = ring.scan(world, pose)
        for g, members in enumerate(ring.schedule.groups):
            assert np.abs(ring.scan_group(world, pose, g) - full[list(members)]).max() \
                <= 1e-12
            noisy = ring.scan_group(world, pose, g, np.random.default_rng(g))
            again = ring.scan_group(world, pose, g, np.random.default_rng(g))
            assert np.array_equal(noisy, again)
            clean = full[list(members)]
            echo = clean < ring.max_range_m
            assert np.all(np.abs(noisy[echo] / clean[echo] - 1.0) <= 0.01 + 1e-12)
            assert np.all(noisy[~echo] == ring.max_range_m)


def test_a_wall_along_the_ray_is_no_hit_but_its_end_is() -> None:
    # The wall y = 5 from x = 6 to 8 lies on the line of transducer 0's axis ray from
    # (4.3, 5): the collinear edge gives 0/0, and the ray must read the box's near face.
    world = World("line", (0, 0, 12, 10), shapely.box(6.0, 5.0, 8.0, 7.0))
    reading = SonarRing.ideal().scan(world, (4.0, 5.0, 0.0))[0]
    assert reading == pytest.approx(6.0 - 4.3, abs=1e-12)


def test_walls_behind_the_origin_never_read_zero(kernel: Cast) -> None:
    # Behind every transducer lie walls (they cross the ray line at t < 0): none may count.
    world = World("room", (0, 0, 3, 3))
    rays = kernel(SonarRing.ideal().fan, world.scene(11.0, 0.3).chains_at(1.5, 1.5),
                    (1.5, 1.5, 0.3))[0]
    assert np.all(rays > 1.0)
    assert np.all(np.isfinite(rays))


def test_an_empty_scene_reads_no_echo(kernel: Cast) -> None:
    fan = SonarRing.ideal().fan
    world = World("room", (0, 0, 3, 3))
    chains = world.scene(11.0, 0.3).chains_at(1.5, 1.5)
    empty = type(chains)(chains.vx[:1], chains.vy[:1], chains.length[:0],
                         chains.back_limit[:0])
    assert np.all(np.isinf(kernel(fan, empty, (1.5, 1.5, 0.0))))
    assert np.all(np.isinf(kernel(fan, empty, np.zeros((3, 3)))))
    walls_only = type(chains)(chains.vx[:2], chains.vy[:2], chains.length[:1],
                              np.array([np.inf]))  # one junction: always culled
    assert np.all(np.isinf(kernel(fan, walls_only, (1.5, 1.5, 0.0))))


@pytest.mark.parametrize("ring", [SonarRing(noise=0.0), SonarRing.ideal(),
                                  SonarRing(noise=0.0, specular=False, rays_per_beam=3)])
def test_numpy_all_pairs_and_binned_paths_agree_bit_for_bit(
        ring: SonarRing, monkeypatch: pytest.MonkeyPatch) -> None:
    # numpy casts a small scene by testing every (ray, wall) pair, a large one by bins: both
    # do the same arithmetic on every pair they test, so the nearest hits are the same floats.
    world = _pillars(11, 6)
    walls = wall_tables(world.scene(ring._reach_m, ring.ring_radius_m).chains_at(0.0, 0.0))
    poses = _free(world, np.random.default_rng(5), 12)
    fans = (ring.fan, ring._group_fans[1])

    def cast_all() -> list[np.ndarray]:
        return [_kernel.cast_one(fan.tables, walls, *pose.tolist(), min_cos=ring._min_cos)
                for pose in poses for fan in fans]

    monkeypatch.setattr(_kernel, "_DENSE_PAIRS", 10**9)
    dense = cast_all()
    monkeypatch.setattr(_kernel, "_DENSE_PAIRS", 0)
    binned = cast_all()
    assert any(np.isfinite(d).any() for d in dense)
    for d, b in zip(dense, binned, strict=True):
        assert d.tobytes() == b.tobytes()


def test_without_the_compiled_tables_the_dispatcher_casts_with_numpy() -> None:
    # What an install without a C compiler runs: tables carry no compiled copy.
    import copy

    ring = SonarRing(noise=0.0)
    world = _pillars(2, 5)
    walls = wall_tables(world.scene(ring._reach_m, ring.ring_radius_m).chains_at(0.0, 0.0))
    plain_fan, plain_walls = copy.copy(ring.fan.tables), copy.copy(walls)
    object.__setattr__(plain_fan, "native", None)
    object.__setattr__(plain_walls, "native", None)
    poses = _free(world, np.random.default_rng(8), 6)
    for pose in poses:
        args = (*pose.tolist(),)
        got = _cast.cast_one(plain_fan, plain_walls, *args, min_cos=ring._min_cos)
        want = _kernel.cast_one(ring.fan.tables, walls, *args, min_cos=ring._min_cos)
        assert got.tobytes() == want.tobytes()
    out = np.empty((poses.shape[0], ring.fan.n_rays))
    _cast.cast_many(plain_fan, walls, poses, min_cos=ring._min_cos, out=out)
    want_many = np.empty_like(out)
    _kernel.cast_many(ring.fan.tables, walls, poses, min_cos=ring._min_cos, out=want_many)
    assert out.tobytes() == want_many.tobytes()
