"""Pose-independent lookup tables for the ray-casting kernel, built once and kept.

`fan_tables` builds, for a `RayFan` (which keeps them), the rays whose sweep crosses each
bearing bin as one flat list with offsets (so that the candidate rays of a run of bins are
one contiguous range), the ray constants exp(-i heading) and origin of every list entry,
and the lookup turning a (lower, upper) bin pair into a bin count.
`wall_tables` holds, for a `Chains`, the complex vertices and edges and the two
cross-product thresholds that decide a segment's arc orientation and its back-face culling
from the platform centre alone.

Wall tables are cached on the chains they describe (weak keys: an entry goes with its
world), so a scan does no per-world or per-fan set-up. A large world's cells (`Scene`) get
theirs by `cell_walls`: a gather of the world's tables along the cell's vertex list, a few
array takes, kept per scene (the most recent `CELLS_KEPT` cells: a bounded cache however
many cells a batch visits); only the numpy kernel needs them: the compiled one casts a cell
on the world's tables through the cell's vertex list. Each table also holds its copy for
the compiled kernel (`_ckernel`), None where that kernel was not built.
"""

from __future__ import annotations

import math
import threading
import weakref
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from fuzzynav._types import FloatArray, IntArray
from fuzzynav.world._chains import Chains, build_chains
from fuzzynav.world._scene import Scene

try:
    from fuzzynav.sensors import _ckernel as ckernel
except ImportError:  # a source tree without its build step: the numpy kernel casts
    ckernel = None  # type: ignore[assignment]

__all__ = ["ComplexArray", "FanTables", "WallTables", "cell_walls", "ckernel", "fan_tables",
           "wall_tables"]

ComplexArray = npt.NDArray[np.complex128]

PAD_BINS = 1e-7  # bearing padding [bins] against rounding at bin edges (~1e-8 rad)
TILES = 3  # bins are offset into [0.5, 2.5) * n_bins: no modulo on the hot path
CELLS_KEPT = 4096  # cell tables kept per scene (~40 kB each in a dense world)


class _CompiledCopy:
    """Pickles and copies without the compiled copy (which cannot be pickled), then builds
    it anew from the arrays."""

    def __post_init__(self) -> None:
        raise NotImplementedError

    def __getstate__(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if k != "native"}

    def __setstate__(self, state: dict[str, Any]) -> None:
        for key, value in state.items():
            object.__setattr__(self, key, value)
        self.__post_init__()


@dataclass(frozen=True, eq=False)
class FanTables(_CompiledCopy):
    """Per-fan tables (see the module text). Bins are numbered in the tiled range."""

    n_bins: int
    n_rays: int
    scale: float           # [bins/rad]
    pad: FloatArray        # (2, 1): offsets of the lower and upper padded bin
    count_of: IntArray     # (2 * n_bins + 2,): upper - lower bin -> bins in the arc
    offsets: IntArray      # (TILES * n_bins + 1,): start of each bin's rays in `rays`
    rays: IntArray         # ray index of each list entry
    frame: ComplexArray    # (entries, 2): exp(-i heading), origin [m]
    ray_turn: ComplexArray   # (n_rays,): exp(-i heading), for the all-pairs test
    ray_origin: ComplexArray  # (n_rays,) [m]
    native: ckernel.Fan | None = field(init=False, repr=False)  # for the compiled kernel

    def __post_init__(self) -> None:
        native = None if ckernel is None else ckernel.Fan(
            self.n_bins, self.n_rays, self.rays.size, self.scale, float(self.pad[0, 0]),
            float(self.pad[1, 0]), self.offsets.astype(np.int64), self.rays.astype(np.int64),
            self.count_of.astype(np.int64), self.frame)
        object.__setattr__(self, "native", native)


@dataclass(frozen=True, eq=False)
class WallTables(_CompiledCopy):
    """Per-chains tables: vertices, edges and the orientation and back-face thresholds.

    With w = Im(conj(c) e_k) for centre c, the cross product (p - c) x (q - c) equals
    ``cross0 - w``: the arc turns counter-clockwise when w < cross0, and the segment is
    a back face (or a junction) when w >= ``cull``.
    """

    vertices: ComplexArray   # (N,)
    edges: ComplexArray      # (N,): segment k joins vertex k to k + 1; the last is padding
    cross0: FloatArray       # (N,)
    cull: FloatArray         # (N,)
    length: FloatArray       # (N,) [m]
    arc_ccw: IntArray        # (2, N) flat indices into the (2, N) bin table
    arc_cw: IntArray
    n_segments: int          # N - 1 (walls and junctions)
    wall: FloatArray         # (N - 1, 1): 1 for a wall, 0 for a junction
    # min_cos -> min_cos * length, filled by the kernel on first use of a critical angle
    graze: dict[float, FloatArray] = field(default_factory=dict, repr=False)
    native: ckernel.Walls | None = field(init=False, repr=False)  # for the compiled kernel

    def __post_init__(self) -> None:
        n = self.vertices.size
        native = None if ckernel is None or n < 1 else ckernel.Walls(
            n, self.vertices, self.edges, self.cross0, self.cull, self.length)
        object.__setattr__(self, "native", native)


_walls: weakref.WeakKeyDictionary[Chains, WallTables] = weakref.WeakKeyDictionary()
_lock = threading.Lock()


def wall_tables(chains: Chains) -> WallTables:
    """The tables of ``chains`` (built on first use, then kept)."""
    found = _walls.get(chains)
    if found is None:
        found = _build_walls(chains)
        with _lock:
            found = _walls.setdefault(chains, found)
    return found


_scenes: weakref.WeakKeyDictionary[Scene, dict[int, WallTables]] = \
    weakref.WeakKeyDictionary()


def cell_walls(scene: Scene, cell: int) -> WallTables:
    """The tables of ``scene``'s chains in ``cell`` (`Scene.cell_at`; -1: all of them)."""
    if cell < 0:
        return wall_tables(scene.chains)
    kept = _scenes.get(scene)
    if kept is None:
        with _lock:
            kept = _scenes.setdefault(scene, {})
    found = kept.get(cell)
    if found is None:
        found = _gather_walls(wall_tables(scene.chains), scene.cell_vertices(cell))
        with _lock:
            if len(kept) >= CELLS_KEPT:  # the oldest goes first (dicts keep insertion order)
                del kept[next(iter(kept))]
            found = kept.setdefault(cell, found)
    return found


def _gather_walls(world: WallTables, vertices: npt.NDArray[np.int32]) -> WallTables:
    """The tables of the chains through ``vertices`` of ``world``'s (runs of consecutive
    indices; a pair of entries that are not consecutive is a junction)."""
    n = vertices.size
    if n == 0:
        return wall_tables(_EMPTY)
    index = vertices.astype(np.intp)  # once, not in every take
    cull = world.cull.take(index)
    junction = index[1:] != index[:-1] + 1
    cull[:-1][junction] = -np.inf  # junctions between runs: always culled
    cull[-1] = -np.inf
    edges = world.edges.take(index)
    edges[-1] = 0.0
    cross0 = world.cross0.take(index)
    cross0[-1] = 0.0
    # arcs: rows k, n + min(k + 1, n - 1), min(k + 1, n - 1), n + k (see _build_walls)
    arcs = np.empty((4, n), dtype=np.intp)
    arcs[0] = _ARANGE[:n] if n <= _ARANGE.size else np.arange(n)
    np.add(arcs[0], 1, out=arcs[2])
    arcs[2, -1] = n - 1
    np.add(arcs[2], n, out=arcs[1])
    np.add(arcs[0], n, out=arcs[3])
    wall = np.isfinite(cull[:-1]).astype(np.float64)[:, None]
    return WallTables(world.vertices.take(index), edges, cross0, cull,
                      world.length.take(index), arcs[:2], arcs[2:], n - 1, wall)


_ARANGE = np.arange(1 << 14, dtype=np.intp)
_ARANGE.setflags(write=False)
_EMPTY = build_chains(np.zeros((0, 4)), 0.0)


def fan_tables(per_bin: list[list[int]], origins: ComplexArray,
               headings_rad: FloatArray) -> FanTables:
    """The tables of a fan with rays ``per_bin[b]`` crossing bin b (a fan keeps them)."""
    n_bins = len(per_bin)
    flat: list[int] = []
    offsets = [0]
    for _ in range(TILES):
        for rays in per_bin:
            flat.extend(rays)
            offsets.append(len(flat))
    rays_arr = np.array(flat, dtype=np.intp)
    turn = np.exp(-1j * headings_rad)
    frame = np.ascontiguousarray(np.stack([turn[rays_arr], origins[rays_arr]], 1))
    diff = np.arange(2 * n_bins + 2)
    # Lower bins come offset by n_bins, upper by 2 n_bins: the difference is in (0, 2 n),
    # or up to 2 n + 1 for a segment seen edge-on across the -pi/pi seam (vertex bearings
    # rounding to either side): there, every bin.
    count_of = (diff - n_bins) % n_bins + 1
    count_of[2 * n_bins:] = n_bins
    pad = np.array([[n_bins - PAD_BINS], [2 * n_bins + PAD_BINS]])
    return FanTables(n_bins, int(origins.size), n_bins / (2.0 * math.pi), pad,
                     count_of.astype(np.intp), np.array(offsets, dtype=np.intp), rays_arr,
                     frame, turn, np.ascontiguousarray(origins))


def _build_walls(chains: Chains) -> WallTables:
    v = np.ascontiguousarray(chains.vertices, dtype=np.complex128)
    n = v.size
    # Segment k joins vertex k to k + 1; a last, always culled, segment pads the per-segment
    # arrays to one entry a vertex, so that (vertex, edge) rows are one contiguous table.
    e = np.zeros(n, dtype=np.complex128)
    e[:-1] = v[1:] - v[:-1]
    cross0 = np.zeros(n)
    cross0[:-1] = (v[:-1].conj() * v[1:]).imag
    cull = np.full(n, -np.inf)
    # cross <= back_limit (junctions: +inf) is a back face: cross0 - w <= back_limit.
    with np.errstate(invalid="ignore"):
        cull[:-1] = cross0[:-1] - chains.back_limit
    k = np.arange(n, dtype=np.intp)
    last = np.minimum(k + 1, n - 1)
    arc_ccw = np.stack([k, n + last])
    arc_cw = np.stack([last, n + k])
    wall = np.isfinite(chains.back_limit).astype(np.float64)[:, None]
    return WallTables(v, e, cross0, cull, np.abs(e), arc_ccw, arc_cw, n - 1, wall)
