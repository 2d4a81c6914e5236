"""What a sensor of limited reach can see: the world's walls cut into cells, built once.

A small world is one set of chains. A large one (many segments spread wider than the
reach) is cut into square cells of a quarter of the reach; the chains of a cell hold every
segment within reach of any point of the cell (an STRtree ``dwithin`` query), built the
first time a pose falls in that cell and kept.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Iterator

import numpy as np
import shapely

from fuzzynav._types import FloatArray, IntArray
from fuzzynav.world._chains import Chains, build_chains

__all__ = ["Scene"]

_GRID_MIN_SEGMENTS = 1000  # below this, culling by reach costs more than it saves


class Scene:
    """The wall segments of a world as chains, culled to ``reach_m`` around a query point."""

    def __init__(self, segments: FloatArray, bounds: tuple[float, float, float, float],
                 reach_m: float, cull_radius_m: float) -> None:
        self.reach_m = float(reach_m)
        self.cull_radius_m = float(cull_radius_m)
        self._segments = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
        xmin, ymin, xmax, ymax = bounds
        self._origin = (xmin, ymin)
        self._cell_m = max(self.reach_m / 4.0, 1e-3)
        span = max(xmax - xmin, ymax - ymin)
        self._gridded = (self._segments.shape[0] >= _GRID_MIN_SEGMENTS
                         and span > 2.0 * self.reach_m)
        self._cells: dict[tuple[int, int], Chains] = {}
        self._lock = threading.Lock()
        self._tree: shapely.STRtree | None = None
        self._all = None if self._gridded else build_chains(self._segments, cull_radius_m)

    @property
    def gridded(self) -> bool:
        """Whether segments are culled by cell (large worlds) or all kept (small ones)."""
        return self._gridded

    def chains_at(self, x_m: float, y_m: float) -> Chains:
        """Chains holding every segment within reach of (x, y)."""
        if self._all is not None:
            return self._all
        return self._cell(self._cell_index(x_m, y_m))

    def groups(self, poses: FloatArray) -> Iterator[tuple[IntArray, Chains]]:
        """(row indices, chains) for the poses (N, 3), grouped by cell."""
        if self._all is not None:
            yield np.arange(poses.shape[0]), self._all
            return
        ix = np.floor((poses[:, 0] - self._origin[0]) / self._cell_m).astype(np.int64)
        iy = np.floor((poses[:, 1] - self._origin[1]) / self._cell_m).astype(np.int64)
        keys = np.stack([ix, iy], axis=1)
        uniq, inverse = np.unique(keys, axis=0, return_inverse=True)
        order = np.argsort(inverse.reshape(-1), kind="stable")
        splits = np.cumsum(np.bincount(inverse.reshape(-1), minlength=len(uniq)))[:-1]
        for (i, j), rows in zip(uniq, np.split(order, splits), strict=True):
            yield rows, self._cell((int(i), int(j)))

    def _cell_index(self, x_m: float, y_m: float) -> tuple[int, int]:
        return (math.floor((x_m - self._origin[0]) / self._cell_m),
                math.floor((y_m - self._origin[1]) / self._cell_m))

    def _cell(self, key: tuple[int, int]) -> Chains:
        found = self._cells.get(key)
        if found is not None:
            return found
        with self._lock:
            if self._tree is None:
                s = self._segments
                lines = np.asarray(shapely.linestrings(np.stack([s[:, :2], s[:, 2:]], axis=1)))
                self._tree = shapely.STRtree(list(lines))
            x0 = self._origin[0] + key[0] * self._cell_m
            y0 = self._origin[1] + key[1] * self._cell_m
            cell = shapely.box(x0, y0, x0 + self._cell_m, y0 + self._cell_m)
            hits = np.sort(self._tree.query(cell, predicate="dwithin", distance=self.reach_m))
            chains = build_chains(self._segments[hits], self.cull_radius_m)
            self._cells[key] = chains
            return chains
