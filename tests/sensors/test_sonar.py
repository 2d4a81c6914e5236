"""The sonar ring's reading model: geometry, specular loss, blanking, noise, schedule."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from fuzzynav.errors import ParameterError
from fuzzynav.sensors.raycast import cast_segments
from fuzzynav.sensors.sonar import Blanking, SonarRing
from fuzzynav.world.model import World

ROOM = World("room", (0, 0, 10, 10))


def test_ring_geometry_index_0_along_x_counter_clockwise() -> None:
    ring = SonarRing()
    assert ring.angles_rad[0] == 0.0
    assert math.degrees(ring.angles_rad[6]) == pytest.approx(90.0)
    assert np.degrees(ring.ray_offsets_rad).tolist() == pytest.approx([-15, -7.5, 0, 7.5, 15])
    readings = SonarRing.ideal().scan(ROOM, (3.0, 4.0, 0.0))
    # Axis rays to the walls: +x wall at 10, +y at 10, -x at 0, -y at 0, minus the ring.
    assert readings[[0, 6, 12, 18]].tolist() == pytest.approx([6.7, 5.7, 2.7, 3.7], abs=1e-12)


def test_rays_through_corners_hit_the_corner() -> None:
    readings = SonarRing.ideal().scan(ROOM, (5.0, 5.0, 0.0))
    corner = 5.0 * math.sqrt(2.0) - 0.3
    assert readings[[3, 9, 15, 21]].tolist() == pytest.approx([corner] * 4, abs=1e-9)


def test_cone_reads_its_nearest_ray() -> None:
    ring = SonarRing(noise=0.0, specular=False)
    # Facing the wall x = 10 from 1 m away: the +-15 deg rays are longer, the axis nearest.
    assert ring.scan(ROOM, (8.7, 5.0, 0.0))[0] == pytest.approx(1.0, abs=1e-12)
    # Transducer 1 (15 deg) has its -15 deg ray along +x: it reads 1 m too.
    assert ring.scan(ROOM, (8.7, 5.0, 0.0))[1] == pytest.approx(
        10 - 8.7 - 0.3 * math.cos(math.radians(15)), abs=1e-12)


def test_specular_loss_beyond_the_critical_angle() -> None:
    pose = (5.0, 5.0, 0.0)
    # Transducer 2 (30 deg) meets the wall x = 10 at 30 deg and y = 10 at 60 deg.
    ring = SonarRing(rays_per_beam=1, noise=0.0, specular=True, critical_angle_deg=25.0)
    assert ring.scan(ROOM, pose)[2] == ring.max_range_m  # 30 deg > 25: no echo
    assert ring.scan(ROOM, pose)[0] < ring.max_range_m   # normal incidence
    looser = SonarRing(rays_per_beam=1, noise=0.0, specular=True, critical_angle_deg=35.0)
    expected = (10 - 5 - 0.3 * math.cos(math.radians(30))) / math.cos(math.radians(30))
    assert looser.scan(ROOM, pose)[2] == pytest.approx(expected, abs=1e-12)


def test_a_grazed_surface_hides_what_is_behind_it() -> None:
    # Transducer 0 meets the top of a thin wall at 65 deg from its normal (beyond 30):
    # the sound is reflected away. Through the wall, a face at 25 deg would echo: it must
    # not, since the ray never gets there.
    world = World("graze", (0, 0, 20, 10), shapely.union_all([
        shapely.box(2.5, 2.9, 14, 3.0), shapely.box(6, 0, 7, 2.8)]))
    pose = (2.0, 3.4, math.radians(-25.0))
    glance = SonarRing(rays_per_beam=1, noise=0.0, min_range_m=0.0, specular=True,
                       critical_angle_deg=30.0)
    plain = SonarRing(rays_per_beam=1, noise=0.0, min_range_m=0.0, specular=False)
    drop = 0.3 * math.sin(math.radians(25.0))  # how far the transducer sits below 3.4
    assert plain.scan(world, pose)[0] == pytest.approx((0.4 - drop) / math.sin(
        math.radians(25.0)), abs=1e-12)
    assert glance.scan(world, pose)[0] == glance.max_range_m


def test_blanking_clamps_or_loses_near_echoes() -> None:
    pose = (9.2, 5.0, 0.0)  # transducer 0 is 0.5 m from the wall x = 10
    clamp = SonarRing(rays_per_beam=1, noise=0.0, specular=False, min_range_m=0.8)
    lost = SonarRing(rays_per_beam=1, noise=0.0, specular=False, min_range_m=0.8,
                     blanking="lost")
    assert lost.blanking is Blanking.LOST
    assert clamp.scan(ROOM, pose)[0] == 0.8
    assert lost.scan(ROOM, pose)[0] == lost.max_range_m


def test_no_echo_within_range_reads_max_range() -> None:
    big = World("big", (0, 0, 40, 40))
    assert SonarRing.ideal().scan(big, (20, 20, 0)).tolist() == [10.7] * 24


def test_noise_stays_within_one_percent_and_is_seeded() -> None:
    ring = SonarRing()
    pose = (3.0, 4.0, 0.4)
    clean = ring.scan(ROOM, pose)
    noisy = ring.scan(ROOM, pose, np.random.default_rng(5))
    assert np.all(np.abs(noisy / clean - 1) <= 0.01 + 1e-12)
    assert not np.array_equal(noisy, clean)
    assert np.array_equal(noisy, ring.scan(ROOM, pose, np.random.default_rng(5)))


def test_dropout_and_crosstalk() -> None:
    pose = (3.0, 4.0, 0.4)
    assert SonarRing(dropout=1.0).scan(ROOM, pose, np.random.default_rng(1)).tolist() == \
        [10.7] * 24
    clean = SonarRing(noise=0.0).scan(ROOM, pose)
    heard = SonarRing(noise=0.0, crosstalk=1.0).scan(ROOM, pose, np.random.default_rng(1))
    assert np.all(heard <= clean)
    # Every reading is its own or a co-fired neighbour's (same group: index mod 6).
    for i, r in enumerate(heard):
        assert r in clean[i % 6::6]
    assert np.any(heard < clean)


def test_firing_schedule_groups_and_timing() -> None:
    ring = SonarRing()
    sched = ring.schedule
    assert sched.groups[0] == (0, 6, 12, 18)  # 90 deg apart
    assert sched.period_s == pytest.approx(2 * 10.7 / 343)  # 62.4 ms
    assert sched.cycle_s == pytest.approx(6 * 2 * 10.7 / 343)
    fired = list(sched.firings(0.1, 0.3))
    assert [f.group for f in fired] == [2, 3, 4]
    assert fired[0].time_s == pytest.approx(2 * sched.period_s)
    pose = (3.0, 4.0, 0.4)
    full = ring.scan(ROOM, pose)
    for g, members in enumerate(sched.groups):
        assert np.array_equal(ring.scan_group(ROOM, pose, g), full[list(members)])
    with pytest.raises(ParameterError, match=r"group: expected 0\.\.5"):
        ring.scan_group(ROOM, pose, 6)


def test_large_world_is_culled_by_cell_and_still_exact() -> None:
    rng = np.random.default_rng(2)
    pillars = [shapely.Point(x, y).buffer(0.3, quad_segs=4)
               for x, y in rng.uniform(1, 79, size=(160, 2))]
    world = World("hall", (0, 0, 80, 80), shapely.union_all(pillars))
    ring = SonarRing.ideal()
    scene = world.scene(ring.ring_radius_m + ring.max_range_m, ring.ring_radius_m)
    assert scene.gridded and world.edges.shape[0] > 1000
    poses = np.array([p for p in np.c_[rng.uniform(1, 79, (200, 2)), rng.uniform(-3, 3, 200)]
                      if world.clearance(p[0], p[1]) > 0.31][:60])
    batch = ring.scan_batch(world, poses)
    for pose, row in zip(poses, batch, strict=True):
        heading = pose[2] + ring.angles_rad
        origins = pose[:2] + 0.3 * np.stack([np.cos(heading), np.sin(heading)], axis=1)
        expected = np.minimum(cast_segments(origins, heading, world.edges), 10.7)
        assert np.abs(row - expected).max() <= 1e-9
        assert np.abs(ring.scan(world, pose) - row).max() <= 1e-12


def test_bad_options_are_refused_all_at_once() -> None:
    with pytest.raises(ParameterError, match=r"rays_per_beam: expected >= 1, but got 0; "
                                             r"noise: expected a fraction"):
        SonarRing(rays_per_beam=0, noise=2.0)
    with pytest.raises(ParameterError, match="blanking: expected one of: clamp, lost"):
        SonarRing(blanking="maybe")
    with pytest.raises(ParameterError, match="pose: expected"):
        SonarRing().scan(ROOM, (1.0, 2.0))
