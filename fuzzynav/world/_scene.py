"""What a sensor of limited reach can see: the world's walls as chains, cut into cells.

All walls are one set of chains (`Scene.chains`). A large world (many segments spread wider
than the reach) is also cut into square cells of a quarter of the reach, on a grid that
covers the bounds and a reach around them: a cell lists, as indices of the world's chain
vertices, every segment within reach of any point of the cell. The lists of every cell are
built at construction in one vectorised pass (no per-cell query later), so a scan in a
cell never visited costs a gather of its vertices (`fuzzynav.sensors` keeps the result),
not a spatial query. A pose off the grid is farther than the reach from every wall.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Iterator

import numpy as np
import numpy.typing as npt

from fuzzynav._types import FloatArray, IntArray
from fuzzynav.world._chains import Chains, build_chains

__all__ = ["Scene"]

Int32Array = npt.NDArray[np.int32]  # vertex lists: half the memory of int64

_GRID_MIN_SEGMENTS = 1000  # below this, culling by reach costs more than it saves
_PAIRS_PER_PASS = 1 << 20  # (segment, cell) candidates a vectorised pass holds at once


class Scene:
    """The wall segments of a world as chains, culled to ``reach_m`` around a query point."""

    def __init__(self, segments: FloatArray, bounds: tuple[float, float, float, float],
                 reach_m: float, cull_radius_m: float) -> None:
        self.reach_m = float(reach_m)
        self.cull_radius_m = float(cull_radius_m)
        seg = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
        self.chains = build_chains(seg, cull_radius_m)
        xmin, ymin, xmax, ymax = bounds
        self._cell_m = max(self.reach_m / 4.0, 1e-3)
        span = max(xmax - xmin, ymax - ymin)
        self._gridded = seg.shape[0] >= _GRID_MIN_SEGMENTS and span > 2.0 * self.reach_m
        self._origin = (xmin - self.reach_m, ymin - self.reach_m)
        self._shape = (math.ceil((xmax - xmin + 2.0 * self.reach_m) / self._cell_m),
                       math.ceil((ymax - ymin + 2.0 * self.reach_m) / self._cell_m))
        self._cell_chains: dict[int, Chains] = {}
        self._lock = threading.Lock()
        self._offsets: IntArray = np.zeros(1, dtype=np.int64)
        self._vertices: Int32Array = np.zeros(0, dtype=np.int32)
        if self._gridded:
            self._offsets, self._vertices = _cell_lists(self.chains, self._origin,
                                                        self._shape, self._cell_m,
                                                        self.reach_m)

    @property
    def gridded(self) -> bool:
        """Whether segments are culled by cell (large worlds) or all kept (small ones)."""
        return self._gridded

    @property
    def n_cells(self) -> int:
        """Cells of the grid (0 for a small world: every pose sees `chains`)."""
        return self._shape[0] * self._shape[1] if self._gridded else 0

    def cell_at(self, x_m: float, y_m: float) -> int:
        """The cell of (x, y): -1 for a small world (all chains), ``n_cells`` off the grid."""
        if not self._gridded:
            return -1
        i = math.floor((x_m - self._origin[0]) / self._cell_m)
        j = math.floor((y_m - self._origin[1]) / self._cell_m)
        nx, ny = self._shape
        return j * nx + i if 0 <= i < nx and 0 <= j < ny else nx * ny

    def cell_vertices(self, cell: int) -> Int32Array:
        """Indices into `chains`' vertices of the chains of ``cell`` (runs of consecutive
        vertices; a pair of entries that are not consecutive is a junction). Empty off the
        grid; every vertex for cell -1."""
        if cell < 0:
            return np.arange(self.chains.vx.size, dtype=np.int32)
        if cell >= self.n_cells:
            return self._vertices[:0]
        return self._vertices[self._offsets[cell]:self._offsets[cell + 1]]

    def chains_at(self, x_m: float, y_m: float) -> Chains:
        """Chains holding every segment within reach of (x, y)."""
        cell = self.cell_at(x_m, y_m)
        if cell < 0:
            return self.chains
        found = self._cell_chains.get(cell)
        if found is None:
            with self._lock:
                found = self._cell_chains.setdefault(cell, _gather(self.chains,
                                                                   self.cell_vertices(cell)))
        return found

    def cells(self, poses: FloatArray) -> Iterator[tuple[IntArray, int]]:
        """(row indices, cell) for the poses (N, 3), grouped by cell (see `cell_at`)."""
        if not self._gridded:
            yield np.arange(poses.shape[0]), -1
            return
        ix = np.floor((poses[:, 0] - self._origin[0]) / self._cell_m)
        iy = np.floor((poses[:, 1] - self._origin[1]) / self._cell_m)
        nx, ny = self._shape
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        keys = np.where(inside, iy * nx + ix, nx * ny).astype(np.int64)
        uniq, inverse = np.unique(keys, return_inverse=True)
        order = np.argsort(inverse.reshape(-1), kind="stable")
        splits = np.cumsum(np.bincount(inverse.reshape(-1), minlength=len(uniq)))[:-1]
        for cell, rows in zip(uniq.tolist(), np.split(order, splits), strict=True):
            yield rows, int(cell)

    def groups(self, poses: FloatArray) -> Iterator[tuple[IntArray, Chains]]:
        """(row indices, chains) for the poses (N, 3), grouped by cell."""
        for rows, cell in self.cells(poses):
            first = poses[rows[0]]
            yield rows, self.chains_at(float(first[0]), float(first[1])) if cell >= 0 \
                else self.chains


def _gather(chains: Chains, vertices: Int32Array) -> Chains:
    """The chains through ``vertices`` (indices into ``chains``; see `Scene.cell_vertices`)."""
    if vertices.size == 0:
        return build_chains(np.zeros((0, 4)), 0.0)
    length = chains.length.take(vertices[:-1])
    back_limit = chains.back_limit.take(vertices[:-1])
    back_limit[np.diff(vertices) != 1] = np.inf  # junctions between runs
    return Chains(chains.vx.take(vertices), chains.vy.take(vertices), length, back_limit)


def _cell_lists(chains: Chains, origin: tuple[float, float], shape: tuple[int, int],
                cell_m: float, reach_m: float) -> tuple[IntArray, Int32Array]:
    """Offsets (n_cells + 1) and vertex indices of every cell's chains, in one pass.

    A wall is listed in a cell when it passes within reach + half the cell's diagonal of
    the cell's centre: every wall within reach of some point of the cell (and a few more).
    """
    walls = np.flatnonzero(np.isfinite(chains.back_limit))
    cells: list[IntArray] = []
    segs: list[IntArray] = []
    lo = 0
    while lo < walls.size:  # passes over runs of walls, a bounded number of pairs each
        c, s, done = _pairs(chains, walls[lo:], origin, shape, cell_m=cell_m, reach_m=reach_m)
        cells.append(c)
        segs.append(s)
        lo += done
    cell = np.concatenate(cells) if cells else np.zeros(0, dtype=np.int64)
    seg = np.concatenate(segs) if segs else np.zeros(0, dtype=np.int64)
    order = np.argsort(cell, kind="stable")  # walls stay in chain order within a cell
    cell, seg = cell[order], seg[order]
    # A run ends where the next pair is another cell or not the next segment.
    end = np.ones(seg.size, dtype=bool)
    end[:-1] = (cell[1:] != cell[:-1]) | (seg[1:] != seg[:-1] + 1)
    before = np.cumsum(end) - end
    at = np.arange(seg.size) + before  # each pair's first vertex, then its run's last
    out = np.empty(seg.size + int(end.sum()), dtype=np.int32)
    out[at] = seg
    out[at[end] + 1] = seg[end] + 1
    n_cells = shape[0] * shape[1]
    per_cell = np.bincount(cell, minlength=n_cells) + np.bincount(cell[end],
                                                                   minlength=n_cells)
    offsets = np.zeros(n_cells + 1, dtype=np.int64)
    np.cumsum(per_cell, out=offsets[1:])
    return offsets, out


def _pairs(chains: Chains, walls: IntArray, origin: tuple[float, float],
           shape: tuple[int, int], *, cell_m: float, reach_m: float
           ) -> tuple[IntArray, IntArray, int]:
    """(cell, segment) pairs of the first walls of ``walls`` (up to _PAIRS_PER_PASS
    candidates, at least one wall), segment-major, and how many walls that was."""
    reach = reach_m + cell_m * math.sqrt(0.5)
    px, py = chains.vx[walls], chains.vy[walls]
    qx, qy = chains.vx[walls + 1], chains.vy[walls + 1]
    nx, ny = shape

    def span(a: FloatArray, b: FloatArray, o: float, n: int) -> tuple[IntArray, IntArray]:
        first = np.clip(np.floor((np.minimum(a, b) - reach - o) / cell_m - 0.5), 0, n - 1)
        last = np.clip(np.ceil((np.maximum(a, b) + reach - o) / cell_m - 0.5), 0, n - 1)
        return first.astype(np.int64), last.astype(np.int64)

    ix0, ix1 = span(px, qx, origin[0], nx)
    iy0, iy1 = span(py, qy, origin[1], ny)
    wide = ix1 - ix0 + 1
    count = wide * (iy1 - iy0 + 1)
    keep = max(1, int(np.searchsorted(np.cumsum(count), _PAIRS_PER_PASS, side="right")))
    count = count[:keep]
    k = np.repeat(np.arange(keep, dtype=np.int32), count)
    local = np.arange(k.size, dtype=np.int32)
    local -= np.repeat((np.cumsum(count) - count).astype(np.int32), count)
    row, col = np.divmod(local, wide[:keep].astype(np.int32)[k])
    # The cell centre relative to the segment's start, and the segment, per pair.
    ex, ey = (qx - px)[:keep], (qy - py)[:keep]
    cx = (origin[0] + (ix0[:keep] + 0.5) * cell_m - px[:keep])[k]
    cx += col * cell_m
    cy = (origin[1] + (iy0[:keep] + 0.5) * cell_m - py[:keep])[k]
    cy += row * cell_m
    inv = 1.0 / np.maximum(ex * ex + ey * ey, 1e-300)  # a zero-length wall: its point
    ex_k, ey_k = ex[k], ey[k]
    u = cx * ex_k
    u += cy * ey_k
    u *= inv[k]
    np.clip(u, 0.0, 1.0, out=u)
    cx -= u * ex_k
    cy -= u * ey_k
    cx *= cx
    cy *= cy
    cx += cy
    near = np.flatnonzero(cx <= reach * reach)
    k = k[near]
    cell = (iy0[k] + row[near]) * nx + (ix0[k] + col[near])
    return cell.astype(np.int64), walls.take(k.astype(np.int64)), keep
