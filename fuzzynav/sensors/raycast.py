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

from fuzzynav._types import ArrayLike, FloatArray
from fuzzynav.errors import ParameterError
from fuzzynav.sensors._cast import cast_many, cast_one
from fuzzynav.sensors._tables import FanTables, fan_tables, wall_tables
from fuzzynav.world._chains import Chains

__all__ = ["RayFan", "cast_fan", "cast_segments"]

ComplexArray = npt.NDArray[np.complex128]

@dataclass(frozen=True, eq=False)
class RayFan:
    """Rays fixed in the platform frame: origins [m] and headings [rad], and the bin lists.

    ``bin_rays[b]`` lists the rays whose sweep crosses bearing bin b (bins of
    2*pi/n_bins from the platform's +x); ``cull_radius_m`` is the largest origin radius.
    """

    origins: ComplexArray
    headings_rad: FloatArray
    n_bins: int = 48
    bin_rays: tuple[tuple[int, ...], ...] = field(init=False, repr=False)
    cull_radius_m: float = field(init=False)
    tables: FanTables = field(init=False, repr=False)

    def __post_init__(self) -> None:
        origins = np.asarray(self.origins, dtype=np.complex128).reshape(-1)
        headings = np.asarray(self.headings_rad, dtype=np.float64).reshape(-1)
        if origins.shape != headings.shape or origins.size == 0:
            raise ParameterError(f"RayFan: expected as many origins as headings (>= 1), but "
                                 f"got {origins.size} and {headings.size}")
        if self.n_bins < 4:
            raise ParameterError(f"RayFan: expected n_bins >= 4, but got {self.n_bins}")
        rays = _bin_table(origins, headings, self.n_bins)
        object.__setattr__(self, "origins", origins)
        object.__setattr__(self, "headings_rad", headings)
        object.__setattr__(self, "bin_rays", tuple(tuple(r) for r in rays))
        object.__setattr__(self, "cull_radius_m", float(np.abs(origins).max()))
        # The kernel's lookup tables (pose-independent), built once with the fan.
        object.__setattr__(self, "tables", fan_tables(rays, origins, headings))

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
    if not np.all(np.isfinite(pose)):
        raise ParameterError("poses: expected finite (x, y, psi) values, but got "
                             f"{pose[~np.isfinite(pose).all(axis=1)][0].tolist()}")
    tables, walls = fan.tables, wall_tables(chains)
    if pose.shape[0] == 1:
        x, y, psi = pose[0].tolist()
        return cast_one(tables, walls, x, y, psi, min_cos=min_cos_incidence)[None, :]
    out = np.empty((pose.shape[0], fan.n_rays))
    cast_many(tables, walls, pose, min_cos=min_cos_incidence, out=out)
    return out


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
