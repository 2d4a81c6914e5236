"""The kernel that casts: the compiled one (`_ckernel`) where it was built, else numpy's.

`_kernel` (numpy) is the reference; the compiled kernel runs the same algorithm in one call
a pose, without numpy's per-call overhead (~40 calls a scan). Both give the first hit of
every ray, +inf for none; they agree to rounding (tests/sensors/test_ckernel.py).
"""

from __future__ import annotations

from typing import Final

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.sensors import _kernel
from fuzzynav.sensors._tables import FanTables, WallTables, cell_walls, ckernel, wall_tables
from fuzzynav.world._scene import Scene

__all__ = ["KERNEL", "cast_many", "cast_one", "cast_scene", "cast_scene_many"]

KERNEL: Final = "numpy" if ckernel is None else "c"  # which kernel casts: for reports


def cast_one(ft: FanTables, wt: WallTables, x: float, y: float, psi: float, *,
             min_cos: float) -> FloatArray:
    """First-hit distance [m] of every ray of the fan from one pose; +inf: no echo."""
    fan, walls = ft.native, wt.native
    if fan is None or walls is None:
        return _kernel.cast_one(ft, wt, x, y, psi, min_cos=min_cos)
    out = np.empty(ft.n_rays)
    ckernel.cast(fan, walls, x, y, psi, min_cos, out)
    return out


def cast_many(ft: FanTables, wt: WallTables, pose: FloatArray, *, min_cos: float,
              out: FloatArray) -> None:
    """`cast_one` for poses (P, 3) into ``out`` (P, n_rays)."""
    fan, walls = ft.native, wt.native
    if fan is None or walls is None:
        _kernel.cast_many(ft, wt, pose, min_cos=min_cos, out=out)
        return
    poses = np.ascontiguousarray(pose, dtype=np.float64)
    if out.flags.c_contiguous and out.dtype == np.float64:
        ckernel.cast_many(fan, walls, poses, min_cos, out)
        return
    rays = np.empty(out.shape)  # the same bits whatever the layout asked for
    ckernel.cast_many(fan, walls, poses, min_cos, rays)
    out[...] = rays


def cast_scene(ft: FanTables, scene: Scene, cell: int, pose: tuple[float, float, float], *,
               min_cos: float) -> FloatArray:
    """`cast_one` against the chains of ``scene`` in ``cell`` (`Scene.cell_at`).

    The compiled kernel reads the cell's vertex list in the world's own tables (nothing
    is built for a cell); numpy casts on the cell's gathered tables (`cell_walls`).
    """
    x, y, psi = pose
    world = wall_tables(scene.chains)
    if ft.native is None or world.native is None:
        return _kernel.cast_one(ft, cell_walls(scene, cell), x, y, psi, min_cos=min_cos)
    out = np.empty(ft.n_rays)
    if cell < 0:
        ckernel.cast(ft.native, world.native, x, y, psi, min_cos, out)
    else:
        ckernel.cast(ft.native, world.native, x, y, psi, min_cos, out,
                     scene.cell_vertices(cell))
    return out


def cast_scene_many(ft: FanTables, scene: Scene, cell: int, pose: FloatArray, *,
                    min_cos: float) -> FloatArray:
    """`cast_scene` for poses (P, 3) in one cell: (P, n_rays)."""
    world = wall_tables(scene.chains)
    out = np.empty((pose.shape[0], ft.n_rays))
    if ft.native is None or world.native is None:
        _kernel.cast_many(ft, cell_walls(scene, cell), pose, min_cos=min_cos, out=out)
        return out
    poses = np.ascontiguousarray(pose, dtype=np.float64)
    if cell < 0:
        ckernel.cast_many(ft.native, world.native, poses, min_cos, out)
    else:
        ckernel.cast_many(ft.native, world.native, poses, min_cos, out,
                          scene.cell_vertices(cell))
    return out
