"""A large world's cells (issue 12 item 7): every cell's wall list is built at load in one
vectorised pass, and the compiled kernel casts a cell on the world's own tables through
the cell's vertex list, so a scan in a cell never visited builds nothing."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from fuzzynav.sensors import _cast, _ckernel, _kernel, _tables
from fuzzynav.sensors.raycast import cast_segments
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.world.model import World


def _hall(seed: int = 2) -> World:
    rng = np.random.default_rng(seed)
    pillars = [shapely.Point(x, y).buffer(0.3, quad_segs=4)
               for x, y in rng.uniform(1, 59, size=(140, 2))]
    pillars.append(shapely.LineString([(5, 5), (55, 48)]).buffer(0.1))  # a long diagonal
    return World("hall", (0, 0, 60, 50), shapely.union_all(pillars))


HALL = _hall()
RING = SonarRing.ideal()
SCENE = HALL.scene(RING._reach_m, RING.ring_radius_m)


def test_every_cell_lists_every_wall_within_reach_of_it() -> None:
    # Reference: shapely's STRtree `dwithin` query of the cell's box, wall by wall.
    assert SCENE.gridded and SCENE.n_cells > 100
    chains = SCENE.chains
    walls = np.flatnonzero(np.isfinite(chains.back_limit))
    lines = shapely.linestrings(np.stack([np.c_[chains.vx[walls], chains.vy[walls]],
                                          np.c_[chains.vx[walls + 1], chains.vy[walls + 1]]],
                                         axis=1))
    tree = shapely.STRtree(lines)
    rng = np.random.default_rng(0)
    cell_m = SCENE._cell_m
    for cell in rng.integers(0, SCENE.n_cells, 60).tolist():
        i, j = cell % SCENE._shape[0], cell // SCENE._shape[0]
        x0, y0 = SCENE._origin[0] + i * cell_m, SCENE._origin[1] + j * cell_m
        box = shapely.box(x0, y0, x0 + cell_m, y0 + cell_m)
        want = set(walls[tree.query(box, predicate="dwithin",
                                    distance=SCENE.reach_m)].tolist())
        v = SCENE.cell_vertices(cell).astype(np.int64)
        listed = set(v[:-1][v[1:] == v[:-1] + 1].tolist()) & set(walls.tolist())
        assert want <= listed
        # ... and not many more (the test is by distance to the cell's centre)
        near = set(walls[tree.query(box, predicate="dwithin", distance=SCENE.reach_m
                                    + cell_m)].tolist())
        assert listed <= near
    assert SCENE.cell_at(-1e6, 0.0) == SCENE.n_cells  # off the grid
    assert SCENE.cell_vertices(SCENE.n_cells).size == 0


def _poses(rng: np.random.Generator, n: int) -> np.ndarray:
    out = []
    while len(out) < n:
        x, y = rng.uniform(0.5, 59.5), rng.uniform(0.5, 49.5)
        if HALL.clearance(x, y) > 0.31:
            out.append((x, y, rng.uniform(-math.pi, math.pi)))
    return np.array(out)


@pytest.mark.parametrize("ring", [RING, SonarRing(noise=0.0)])
def test_a_cell_cast_on_the_worlds_tables_is_the_cast_on_the_cells_own(ring: SonarRing
                                                                      ) -> None:
    scene = HALL.scene(ring._reach_m, ring.ring_radius_m)
    world = _tables.wall_tables(scene.chains)
    for pose in _poses(np.random.default_rng(1), 25):
        x, y, psi = pose.tolist()
        cell = scene.cell_at(x, y)
        compiled = _cast.cast_scene(ring.fan.tables, scene, cell, (x, y, psi),
                                    min_cos=ring._min_cos)
        gathered = _tables.cell_walls(scene, cell)
        numpy_ = _kernel.cast_one(ring.fan.tables, gathered, x, y, psi, min_cos=ring._min_cos)
        whole = _kernel.cast_one(ring.fan.tables, world, x, y, psi, min_cos=ring._min_cos)
        assert np.array_equal(np.isinf(compiled), np.isinf(numpy_))
        finite = np.isfinite(numpy_)
        assert np.abs(compiled[finite] - numpy_[finite]).max(initial=0.0) <= 1e-12
        # The cell holds everything within reach: in range, the same as all walls.
        seen = numpy_ <= ring._reach_m
        assert np.array_equal(seen, whole <= ring._reach_m)
        assert np.abs(numpy_[seen] - whole[seen]).max(initial=0.0) <= 1e-12


def test_a_scan_in_a_cell_never_visited_builds_nothing() -> None:
    # The compiled kernel reads the cell's vertex list: no per-cell tables are made.
    hall = _hall(5)
    ring = SonarRing(noise=0.0, specular=False)
    poses = _poses(np.random.default_rng(2), 40)
    for pose in poses:
        ring.scan(hall, pose)
    scene = hall.scene(ring._reach_m, ring.ring_radius_m)
    assert scene not in _tables._scenes  # no gathered cell tables
    assert len({scene.cell_at(p[0], p[1]) for p in poses}) > 20
    heading = poses[:, 2:3] + ring.angles_rad
    batch = ring.scan_batch(hall, poses)
    for pose, row, h in zip(poses, batch, heading, strict=True):
        origins = pose[:2] + 0.3 * np.stack([np.cos(h), np.sin(h)], axis=1)
        brute = cast_segments(np.repeat(origins, 5, axis=0), (h[:, None]
                              + ring.ray_offsets_rad).reshape(-1), hall.edges)
        want = np.clip(brute.reshape(24, 5).min(axis=1), ring.min_range_m, ring.max_range_m)
        assert np.abs(row - want).max() <= 1e-9


def test_a_pose_outside_the_bounds_sees_what_every_wall_shows_it() -> None:
    # The grid covers a reach round the bounds; farther off it, nothing is within reach.
    # (Outside the bounds is inside the walls: what is seen there has no meaning, but it
    # must not depend on the cells.)
    world = _tables.wall_tables(SCENE.chains)
    for x, y, psi in ((-3.0, 25.0, 0.0), (30.0, -5.0, 1.0), (70.0, 55.0, 4.0),
                      (-500.0, 25.0, 0.0)):
        cell = SCENE.cell_at(x, y)
        got = _cast.cast_scene(RING.fan.tables, SCENE, cell, (x, y, psi), min_cos=0.0)
        whole = _kernel.cast_one(RING.fan.tables, world, x, y, psi, min_cos=0.0)
        seen = whole <= RING._reach_m
        assert np.array_equal(got <= RING._reach_m, seen)
        assert np.abs(got[seen] - whole[seen]).max(initial=0.0) <= 1e-12
    assert SCENE.cell_at(-500.0, 25.0) == SCENE.n_cells


def test_the_compiled_kernel_refuses_a_bad_vertex_list() -> None:
    world = _tables.wall_tables(SCENE.chains).native
    fan = RING.fan.tables.native
    assert world is not None and fan is not None
    out = np.empty(24)
    with pytest.raises(ValueError, match="vertices: expected int32"):
        _ckernel.cast(fan, world, 1.0, 1.0, 0.0, 0.0, out, np.arange(4, dtype=np.int64))
    bad = np.array([0, 1, SCENE.chains.vx.size], dtype=np.int32)
    with pytest.raises(ValueError, match=r"vertices: expected indices in \[0, "):
        _ckernel.cast(fan, world, 1.0, 1.0, 0.0, 0.0, out, bad)
    with pytest.raises(ValueError, match="vertices: expected indices"):
        _ckernel.cast_many(fan, world, np.zeros((2, 3)), 0.0, np.empty((2, 24)),
                           np.array([-1], dtype=np.int32))
    _ckernel.cast(fan, world, 1.0, 1.0, 0.0, 0.0, out, np.zeros(0, dtype=np.int32))
    assert np.all(np.isinf(out))  # no vertex seen: no echo
