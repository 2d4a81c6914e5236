"""The numpy ray-casting kernel: the reference of the compiled one (`_ckernel.c`), and what
`cast_fan` falls back to where that was not built. Few, fused numpy operations per call.

One call handles P poses (P = 1 for a scan, a chunk for a batch):

1. vertices into each platform frame; their bearing bins (lower and upper padded bin);
2. per segment: the arc of bins it spans (orientation and back-face culling come from
   one cross product with the platform centre), hence one contiguous range of candidate
   entries in the fan's flat bin lists;
3. every (segment, candidate ray) pair is intersected in closed form in the ray's frame
   (`_crossing`: the compiled kernel does the same operations in the same order), and
   each ray keeps its nearest hit.

The per-call cost is dominated by numpy's call overhead, hence the layout: tables are
precomputed (`_tables`), pairs are flat 1-D arrays, and the specular test is a second reduction.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from fuzzynav._types import FloatArray, IntArray
from fuzzynav.sensors._tables import ComplexArray, FanTables, WallTables

__all__ = ["cast_many", "cast_one"]

# A segment end within SIDE_TOL * (1 m + the pair's coordinates, |x| + |y| in the platform
# frame) of a ray's line counts as on it: a ray through a vertex hits it despite rounding
# (64 ulp of the coordinates, far above their rounding, far below any wall's offset).
SIDE_TOL = 2.0**-46
# |sin| between a ray and an edge below which the edge runs along the ray (to rounding):
# its t would be a ratio of rounding errors, and its near end is its neighbour's vertex.
PARALLEL = 1e-9
_ARANGE = np.arange(1 << 16, dtype=np.intp)  # read-only: slices are added, never written
_ARANGE.setflags(write=False)
_DENSE_PAIRS = 3_000  # up to this many (ray, segment) pairs, test them all: fewer calls
_CHUNK_SEGMENTS = 8_192  # poses x segments per batch chunk: the work arrays stay in cache
# Parallel edges divide by zero (inf, or nan for a collinear one: no hit either way). The
# decorator form sets numpy's error state at half the cost of a `with` block a call.
_QUIET = np.errstate(divide="ignore", invalid="ignore")
_INFS = np.full(1 << 12, np.inf)  # read-only: `_no_hits` copies a slice
_INFS.setflags(write=False)


def _no_hits(n: int) -> FloatArray:
    """A fresh array of n times +inf (one copy: cheaper than empty and fill)."""
    return _INFS[:n].copy() if n <= _INFS.size else np.full(n, np.inf)


def _graze(wt: WallTables, min_cos: float) -> FloatArray:
    """min_cos * length [m] of each segment (cached): a smaller |cross| is a grazing ray."""
    found = wt.graze.get(min_cos)
    if found is None:
        found = wt.graze.setdefault(min_cos, min_cos * wt.length)
    return found


def cast_one(ft: FanTables, wt: WallTables, x: float, y: float, psi: float, *,
             min_cos: float) -> FloatArray:
    """First-hit distance [m] of every ray of the fan from one pose; +inf: no echo."""
    if wt.n_segments <= 0:
        return np.full(ft.n_rays, np.inf)
    rot = complex(math.cos(psi), -math.sin(psi))
    c = complex(x, y)
    buf = np.zeros((wt.vertices.size, 2), dtype=np.complex128)  # vertex, edge: platform
    z = buf[:, 0]
    np.subtract(wt.vertices, c, out=z)
    z *= rot
    np.subtract(z[1:], z[:-1], out=buf[:-1, 1])  # the last (padding) edge stays 0
    w = (wt.edges * c.conjugate()).imag
    tol = _side_tol(z)
    if ft.n_rays * wt.n_segments <= _DENSE_PAIRS:
        return _dense(ft, wt, buf, tol[:-1, None], keep=w < wt.cull, min_cos=min_cos)
    u = np.arctan2(z.imag, z.real)
    u *= ft.scale
    counts, slot = _slots(ft, wt, u, w, (wt.arc_ccw, wt.arc_cw))
    pairs = buf.repeat(counts, axis=0)
    length = _graze(wt, min_cos).repeat(counts) if min_cos > 0.0 else None
    frame = ft.frame.take(slot, axis=0)
    return _hits(pairs, frame, ft.rays.take(slot), ft.n_rays, tol.repeat(counts),
                 length=length, min_cos=min_cos)


def _side_tol(z: ComplexArray) -> FloatArray:
    """SIDE_TOL [m] of each segment from its vertices ``z`` (..., N) in the platform frame
    (the last, padding, entry of the last axis is unused)."""
    size = np.abs(z.real)
    size += np.abs(z.imag)
    tol = np.empty(z.shape)
    np.add(size[..., :-1], size[..., 1:], out=tol[..., :-1])
    tol[..., -1] = 0.0
    tol += 1.0
    tol *= SIDE_TOL
    return tol


def cast_many(ft: FanTables, wt: WallTables, pose: FloatArray, *, min_cos: float,
              out: FloatArray) -> None:
    """`cast_one` for poses (P, 3), in chunks, into ``out`` (P, n_rays)."""
    if wt.n_segments <= 0:
        out.fill(np.inf)
        return
    per_chunk = max(1, _CHUNK_SEGMENTS // wt.vertices.size)
    arcs: dict[int, tuple[IntArray, IntArray]] = {}
    for lo in range(0, pose.shape[0], per_chunk):
        hi = min(lo + per_chunk, pose.shape[0])
        if hi - lo not in arcs:
            arcs[hi - lo] = _chunk_arcs(wt, hi - lo)
        out[lo:hi] = _cast_chunk(ft, wt, arcs[hi - lo], pose[lo:hi], min_cos=min_cos)


def _chunk_arcs(wt: WallTables, n_poses: int) -> tuple[IntArray, IntArray]:
    """`WallTables.arc_ccw` and ``arc_cw`` for P poses: flat indices into (2, P, N)."""
    n = wt.vertices.size
    row = np.array([[[0]], [[n_poses - 1]]]) * n  # upper-bin entries skip P - 1 poses more
    shift = (np.arange(n_poses, dtype=np.intp) * n)[:, None]
    ccw = wt.arc_ccw[:, None, :]
    cw = wt.arc_cw[:, None, :]
    return ccw + shift + (ccw >= n) * row, cw + shift + (cw >= n) * row


def _cast_chunk(ft: FanTables, wt: WallTables, arcs: tuple[IntArray, IntArray],
                pose: FloatArray, *, min_cos: float) -> FloatArray:
    n_poses, n = pose.shape[0], wt.vertices.size
    rot = np.exp(-1j * pose[:, 2])[:, None]
    c = (pose[:, 0] + 1j * pose[:, 1])[:, None]
    buf = np.empty((n_poses, n, 2), dtype=np.complex128)
    z = buf[:, :, 0]
    np.subtract(wt.vertices, c, out=z)
    z *= rot
    np.subtract(z[:, 1:], z[:, :-1], out=buf[:, :-1, 1])
    buf[:, -1, 1] = 0.0
    u = np.arctan2(z.imag, z.real)
    u *= ft.scale
    w = (wt.edges * c.conj()).imag
    counts, slot = _slots(ft, wt, u, w, arcs)
    pairs = buf.reshape(-1, 2).repeat(counts, axis=0)
    length = np.tile(_graze(wt, min_cos), n_poses).repeat(counts) if min_cos > 0.0 else None
    target = ft.rays.take(slot)
    per_pose = np.add.reduce(counts.reshape(n_poses, n), axis=1)
    target += (np.arange(n_poses, dtype=np.intp) * ft.n_rays).repeat(per_pose)
    tol = _side_tol(z).reshape(-1).repeat(counts)
    hits = _hits(pairs, ft.frame.take(slot, axis=0), target, n_poses * ft.n_rays, tol,
                 length=length, min_cos=min_cos)
    return hits.reshape(n_poses, ft.n_rays)


def _slots(ft: FanTables, wt: WallTables, u: FloatArray, w: FloatArray,
           arcs: tuple[IntArray, IntArray]) -> tuple[IntArray, IntArray]:
    """Candidate entries per segment (flat counts) and the fan-list entry of every pair.

    ``u`` holds vertex bearings [bins] (..., N), ``w`` = Im(conj(c) e) per segment,
    ``arcs`` the (ccw, cw) flat indices of each segment's (first, last) bin in lohi.
    """
    bins = ft.pad.reshape((2,) + (1,) * u.ndim)
    lohi = (u + bins).astype(np.intp)  # truncation is floor: values are > 0
    ends_bins = lohi.take(np.where(w < wt.cross0, arcs[0], arcs[1]))
    first = ends_bins[0].reshape(-1)
    lo = ft.offsets.take(first)
    first += ft.count_of.take(ends_bins[1].reshape(-1) - first)
    counts = ft.offsets.take(first)
    counts -= lo
    np.multiply(counts, (w < wt.cull).reshape(-1), out=counts)
    ends = np.add.accumulate(counts)
    total = int(ends[-1])
    lo -= ends
    lo += counts
    slot = lo.repeat(counts)
    slot += _ARANGE[:total] if total <= _ARANGE.size else np.arange(total)
    return counts, slot


@_QUIET
def _dense(ft: FanTables, wt: WallTables, buf: ComplexArray, tol: FloatArray, *,
           keep: npt.NDArray[np.bool_], min_cos: float) -> FloatArray:
    """Every ray against every wall (a small scene or fan), the arithmetic of `_hits`;
    ``keep`` marks the segments that are not culled (back faces, junctions), as in `_slots`."""
    a = buf[:-1, :1] - ft.ray_origin
    a *= ft.ray_turn
    b = buf[:-1, 1:] * wt.wall  # junctions: a zero edge, by = 0, t = nan: no hit
    b = b * ft.ray_turn
    t, ok = _crossing(a, b, tol)
    ok &= keep[:-1, None]
    t = np.where(ok, t, np.inf)
    best: FloatArray = np.minimum.reduce(t, axis=0)
    if min_cos <= 0.0:
        return best
    np.putmask(t, np.abs(b.imag) < _graze(wt, min_cos)[:-1, None], np.inf)
    echo: FloatArray = np.minimum.reduce(t, axis=0)
    np.putmask(echo, echo != best, np.inf)
    return echo


def _crossing(a: ComplexArray, b: ComplexArray, tol: FloatArray
              ) -> tuple[FloatArray, npt.NDArray[np.bool_]]:
    """Where segments (start ``a``, edge ``b``, in each ray's frame: the ray runs along +x
    from 0) cross their rays' lines, and whether that is a hit.

    A hit: the ends lie on both sides of the line, or the nearer within ``tol`` of it (a ray
    through a vertex); the crossing at x >= 0; the edge not along the ray (|sin| >
    PARALLEL: its t would be a ratio of rounding errors, and its near end is its
    neighbour's vertex). The crossing is clamped to the segment's extent along the ray, so
    an end that counts as on the line reads as that end, never as the extended line.
    """
    ax, ay = a.real, a.imag
    bx, by = b.real, b.imag
    t = ay * bx
    t /= by
    np.subtract(ax, t, out=t)  # x where the segment crosses the ray's line
    ex = ax + bx  # the far end along the ray
    np.maximum(t, np.minimum(ax, ex), out=t)
    np.minimum(t, np.maximum(ax, ex), out=t)
    ey = ay + by
    ok = np.minimum(ay, ey) <= tol
    ok &= np.maximum(ay, ey) >= -tol
    ok &= t >= 0.0
    ok &= np.abs(by) > PARALLEL * np.abs(bx)
    return t, ok


@_QUIET
def _hits(pairs: ComplexArray, frame: ComplexArray, target: IntArray, n_out: int,
          tol: FloatArray, *, length: FloatArray | None, min_cos: float) -> FloatArray:
    """Nearest hit per output slot from (segment start, edge) ``pairs`` (M, 2) and the
    candidate rays' ``frame`` (M, 2): exp(-i heading), origin.

    ``tol`` is each pair's `SIDE_TOL` [m], ``length`` min_cos * segment length per pair
    (`_graze`), None without specular.
    """
    turn = frame[:, 0]
    a = pairs[:, 0] - frame[:, 1]  # segment start and edge in the ray's frame
    a *= turn
    b = pairs[:, 1] * turn
    t, ok = _crossing(a, b, tol)
    t = np.where(ok, t, np.inf)
    best = _no_hits(n_out)
    np.minimum.at(best, target, t)
    if length is None:
        return best
    # Specular: the ray echoes only if its nearest surface is not grazed.
    np.putmask(t, np.abs(b.imag) < length, np.inf)  # length: min_cos * length
    echo = _no_hits(n_out)
    np.minimum.at(echo, target, t)
    np.putmask(echo, echo != best, np.inf)
    return echo
