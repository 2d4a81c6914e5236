"""Pure ray-casting kernels: rays fixed to a platform against a world's wall segments.

Two kernels with one meaning (first hit of each ray, +inf when none):

- `cast_segments` tests every ray against every segment: the plain reference.
- `cast_fan` casts a `RayFan` (rays fixed in the platform frame) from many poses and tests
  each segment only against the few rays that can reach it. Bearings are binned as seen
  from the platform centre c (bins of 2*pi/n_bins in the platform frame). A ray leaving
  a point at bearing beta from c with heading phi (|phi - beta| < 90 deg) only ever passes
  points whose bearing from c lies between beta and phi, so a ray can hit a segment only if
  the segment's bearing arc shares a bin with the ray's sweep. Segments whose line has every
  ray origin on its obstacle side are culled (back faces), as are chain junctions.

Both assume ray origins in free space (a transducer inside an obstacle has no defined
reading). Distances are exact to rounding: every candidate is intersected in closed form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from fuzzynav._types import ArrayLike, FloatArray, IntArray
from fuzzynav.errors import ParameterError
from fuzzynav.world._chains import Chains

__all__ = ["RayFan", "cast_fan", "cast_segments"]

ComplexArray = npt.NDArray[np.complex128]

_PAD_BINS = 1e-7  # bearing padding [bins] against rounding at bin edges (~1e-8 rad)
_CROSS_TOL = 1e-12  # [m^2] a ray through a vertex hits it despite rounding
_CHUNK_PAIRS = 60_000  # bound the (pairs x rays-per-bin) work arrays of a batch


@dataclass(frozen=True, eq=False)
class RayFan:
    """Rays fixed in the platform frame: origins [m] and headings [rad], and the bin table.

    ``table_rays[b]`` lists the rays whose sweep crosses bin b (padded to a fixed width with
    repeats, harmless under a minimum), ``table_origin``/``table_turn`` their origins and
    exp(-i heading); ``cull_radius_m`` is the largest origin radius.
    """

    origins: ComplexArray
    headings_rad: FloatArray
    n_bins: int = 48
    table_rays: IntArray = field(init=False, repr=False)
    table_origin: ComplexArray = field(init=False, repr=False)
    table_turn: ComplexArray = field(init=False, repr=False)
    cull_radius_m: float = field(init=False)
    bin_pad: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        origins = np.asarray(self.origins, dtype=np.complex128).reshape(-1)
        headings = np.asarray(self.headings_rad, dtype=np.float64).reshape(-1)
        if origins.shape != headings.shape or origins.size == 0:
            raise ParameterError(f"RayFan: expected as many origins as headings (>= 1), but "
                                 f"got {origins.size} and {headings.size}")
        if self.n_bins < 4:
            raise ParameterError(f"RayFan: expected n_bins >= 4, but got {self.n_bins}")
        rays = _bin_table(origins, headings, self.n_bins)
        width = max(len(r) for r in rays)
        table_rays = np.array([r + [r[0]] * (width - len(r)) for r in rays], dtype=np.intp)
        # Tiled three times: bins come offset by n_bins, unwrapped, so no modulo is needed.
        table_rays = np.tile(table_rays, (3, 1))
        # Contiguous per column: gathers and products on strided views are several times
        # slower.
        object.__setattr__(self, "table_origin", np.ascontiguousarray(origins[table_rays]))
        object.__setattr__(self, "table_turn",
                           np.ascontiguousarray(np.exp(-1j * headings[table_rays])))
        pad = np.array([[self.n_bins - _PAD_BINS], [self.n_bins + _PAD_BINS]])
        object.__setattr__(self, "bin_pad", pad)
        object.__setattr__(self, "origins", origins)
        object.__setattr__(self, "headings_rad", headings)
        object.__setattr__(self, "table_rays", table_rays)
        object.__setattr__(self, "cull_radius_m", float(np.abs(origins).max()))


    @property
    def n_rays(self) -> int:
        return int(self.origins.size)


def _bin_table(origins: ComplexArray, headings: FloatArray, n_bins: int) -> list[list[int]]:
    """For each bin, the rays whose hit points can have a bearing in that bin."""
    per_bin: list[list[int]] = [[] for _ in range(n_bins)]
    scale = n_bins / (2.0 * math.pi)
    for ray, (origin, heading) in enumerate(zip(origins, headings, strict=True)):
        beta = math.atan2(origin.imag, origin.real) if abs(origin) > 0 else float(heading)
        turn = math.remainder(float(heading) - beta, 2.0 * math.pi)
        if abs(turn) >= 0.5 * math.pi:
            raise ParameterError(f"RayFan: ray {ray} points {math.degrees(turn):.1f} deg off "
                                 "the radial direction; expected less than 90 deg")
        # Snap to bin edges so that rays on the edges do not spill into a neighbour bin.
        a = round(beta * scale, 9)
        b = round((beta + turn) * scale, 9)
        # Hit points have bearings in [beta, phi) (phi only at infinite range; beta only at
        # the origin itself), or the single bearing phi for a radial ray.
        if b > a:
            bins = range(math.floor(a), math.ceil(b))
        elif b < a:
            bins = range(math.floor(b), math.ceil(a))
        else:
            bins = range(math.floor(a), math.floor(a) + 1)
        for k in bins:
            per_bin[k % n_bins].append(ray)
    for k, rays in enumerate(per_bin):
        if not rays:
            per_bin[k] = [0]  # never-hit filler keeps the table rectangular
    return per_bin


def cast_fan(fan: RayFan, chains: Chains, poses: ArrayLike,
             min_cos_incidence: float = 0.0) -> FloatArray:
    """First-hit distance [m] of every ray of ``fan`` from every pose: shape (P, n_rays).

    ``poses`` is (P, 3) of (x [m], y [m], psi [rad]). A ray that hits nothing reads +inf.
    With ``min_cos_incidence`` > 0, a ray whose first hit meets the surface with
    cos(incidence) below it (specular reflection away from the transducer) also reads +inf:
    the sound is reflected away, so what lies behind that surface is not seen either.
    """
    pose = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    out = np.empty((pose.shape[0], fan.n_rays))
    out.fill(np.inf)
    n_seg = chains.vx.size - 1
    if n_seg <= 0 or pose.shape[0] == 0:
        return out
    with np.errstate(divide="ignore", invalid="ignore"):
        if pose.shape[0] == 1:
            _cast_chunk(fan, chains, pose, min_cos_incidence, out)
            return out
        per_chunk = max(1, _CHUNK_PAIRS // (4 * n_seg))
        for lo in range(0, pose.shape[0], per_chunk):
            hi = min(lo + per_chunk, pose.shape[0])
            _cast_chunk(fan, chains, pose[lo:hi], min_cos_incidence, out[lo:hi])
    return out


def _cast_chunk(fan: RayFan, chains: Chains, pose: FloatArray, min_cos: float,
                out: FloatArray) -> None:
    n_poses = pose.shape[0]
    if n_poses == 1:  # scalars keep every array 1-D: numpy is quickest on those
        c: complex | ComplexArray = complex(pose[0, 0], pose[0, 1])
        rot: complex | ComplexArray = complex(math.cos(pose[0, 2]), -math.sin(pose[0, 2]))
    else:
        c = (pose[:, 0] + 1j * pose[:, 1])[:, None]
        rot = np.exp(-1j * pose[:, 2])[:, None]
    z, pair, bins = _candidates(fan, chains, c, rot, n_poses)
    if bins.size == 0:
        return
    # Segment end points in the platform frame, then in each candidate ray's frame
    # (origin at the transducer, ray along +x).
    flat_z = z.reshape(-1)
    p = flat_z.take(pair)
    e = (flat_z[1:] - flat_z[:-1]).take(pair)
    turn = fan.table_turn.take(bins, axis=0)
    a = p[:, None] - fan.table_origin.take(bins, axis=0)
    a *= turn
    b = e[:, None] * turn
    ay = a.imag
    by = b.imag
    t = ay * b.real
    t /= by
    np.subtract(a.real, t, out=t)  # x where the segment crosses the ray's line
    crosses = ay + by
    crosses *= ay  # <= 0 when the end points lie on both sides of the ray
    ok = t >= 0.0
    ok &= crosses <= _CROSS_TOL
    np.putmask(t, ~ok, np.inf)
    hit = t
    target = fan.table_rays.take(bins, axis=0)
    n_vertex = chains.vx.size
    if n_poses > 1:
        target += (pair // n_vertex * fan.n_rays)[:, None]
    flat = out.reshape(-1)
    if min_cos <= 0.0:
        np.minimum.at(flat, target.reshape(-1), hit.reshape(-1))
        return
    first = np.full(flat.shape, np.inf)
    np.minimum.at(first, target.reshape(-1), hit.reshape(-1))
    seg = pair % n_vertex if n_poses > 1 else pair
    grazing = np.abs(by) < min_cos * chains.length.take(seg)[:, None]
    hit[grazing] = np.inf
    np.minimum.at(flat, target.reshape(-1), hit.reshape(-1))
    flat[flat != first] = np.inf  # the first surface was grazed: no echo from this ray


def _candidates(fan: RayFan, chains: Chains, c: complex | ComplexArray,
                rot: complex | ComplexArray,
                n_poses: int) -> tuple[ComplexArray, IntArray, IntArray]:
    """Vertices in the platform frame, and the (segment, bin) of every candidate pair.

    Segment k of pose j is the vertex pair (j * N + k, j * N + k + 1) of the flattened
    vertices; bins come offset by ``n_bins`` (the table is tiled three times), so that no
    modulo is needed.
    """
    n_bins = fan.n_bins
    z = chains.vertices - c
    z *= rot
    u = np.arctan2(z.imag, z.real)
    u *= n_bins / (2.0 * math.pi)
    edge = np.floor(u[..., None, :] + fan.bin_pad).astype(np.intp)  # (..., 2, N): lower,
    # upper padded bin of each vertex
    cross = (z[..., :-1].conj() * z[..., 1:]).imag
    ccw = cross > 0.0  # the arc turns counter-clockwise from p to q
    # ccw arc: lower bin of p .. upper bin of q; cw arc: lower bin of q .. upper bin of p.
    arcs = np.where(ccw[..., None, :], chains.arc_ccw, chains.arc_cw)
    if n_poses > 1:
        arcs += (np.arange(n_poses) * (2 * chains.vx.size))[:, None, None]
    first_last = edge.take(arcs)
    count = first_last[..., 1, :] - first_last[..., 0, :]
    count %= n_bins  # arcs across the +-pi seam
    count += 1
    count[cross <= chains.back_limit] = 0
    counts = count.reshape(-1)
    ends = np.add.accumulate(counts)
    pair = chains.pair_index(n_poses).repeat(counts)
    bins = first_last[..., 0, :].reshape(-1)
    bins += counts
    bins -= ends
    bins = bins.repeat(counts)
    bins += np.arange(bins.size)
    return z, pair, bins


def cast_segments(origins: ArrayLike, headings_rad: ArrayLike,
                  segments: ArrayLike) -> FloatArray:
    """First-hit distance [m] of each ray (origin (R, 2), heading (R,)) over all segments.

    The plain O(rays x segments) reference; +inf when a ray hits nothing.
    """
    o = np.asarray(origins, dtype=np.float64).reshape(-1, 2)
    h = np.asarray(headings_rad, dtype=np.float64).reshape(-1)
    s = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    if s.shape[0] == 0:
        return np.full(o.shape[0], np.inf)
    dx = np.cos(h)[:, None]
    dy = np.sin(h)[:, None]
    wx = s[None, :, 0] - o[:, 0:1]
    wy = s[None, :, 1] - o[:, 1:2]
    ex = (s[:, 2] - s[:, 0])[None, :]
    ey = (s[:, 3] - s[:, 1])[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = dx * ey - dy * ex
        t = (wx * ey - wy * ex) / denom
        along = (wx * dy - wy * dx) / denom
    ok = (t >= 0.0) & (along >= 0.0) & (along <= 1.0)
    return np.asarray(np.where(ok, t, np.inf).min(axis=1), dtype=np.float64)
