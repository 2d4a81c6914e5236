"""The wedge (honest cone) echo model, numpy: the reference of the compiled `cast_wedges`.

A transducer at o with axis u hears the nearest echo from anywhere inside its wedge
(apex o, half-angle h about u). Echo sources, after Kuc & Siegel (1987) and Leonard &
Durrant-Whyte (1992), for a smooth (specular) world:

- a plane (a wall segment) echoes from the foot of the perpendicular from o, only when that
  foot lies on the segment and inside the wedge, and o sees the segment's free side;
- a concave corner (a vertex where free space turns less than 180 degrees: a room's inside
  corner, a corner reflector) echoes from its vertex when o lies in its opening;
- a convex vertex (an obstacle's corner, a vertex of a polygonised cylinder) echoes from its
  vertex from any direction o sees it from, up to ``edge_range_m``;
- a vertex turning less than ``min_turn_rad`` is part of a plane, no echo of its own.

An echo source counts only if nothing lies between it and o (no wall crosses the open segment
from o to it). ``diffuse`` (no specular loss): every surface echoes, and a transducer reads
the nearest point of the walls inside its wedge (always in sight). Echo sources nearer than
``near_m`` are lost (blanking). Distances are from o [m]; +inf: no echo.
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
from fuzzynav.world._chains import Chains
from fuzzynav.world._scene import Scene

try:
    from fuzzynav.sensors import _cwedge as cwedge
except ImportError:  # a source tree without its build step: numpy casts
    cwedge = None  # type: ignore[assignment]

__all__ = ["WedgeParams", "WedgeWalls", "cast_ring", "cast_wedges", "scene_wedge_walls",
           "wedge_walls"]

ComplexArray = npt.NDArray[np.complex128]
BoolArray = npt.NDArray[np.bool_]
SEEN_TOL = 1e-9  # [m, and relative] a wall crossing the line of sight this near the source
# counts as the source itself (its own segment, the neighbours at its vertex)


@dataclass(frozen=True)
class WedgeParams:
    """Everything the echo model needs besides geometry (see the module text)."""

    half_angle_rad: float
    edge_range_m: float
    min_turn_rad: float
    diffuse: bool
    near_m: float
    reach_m: float = math.inf  # the compiled model skips walls beyond this from the centre


@dataclass(frozen=True, eq=False)
class WedgeWalls:
    """Walls as (start, edge) segments and the vertices with a corner's class.

    ``turn`` per vertex: the signed angle free space's boundary turns there (> 0: concave
    corner, < 0: convex vertex), 0 where the vertex ends no wall pair.
    """

    start: ComplexArray     # (S,) segment starts [m]
    edge: ComplexArray      # (S,) segment vectors [m]
    vertex: ComplexArray    # (V,) vertices that join two walls [m]
    incoming: ComplexArray  # (V,) the wall ending at the vertex
    outgoing: ComplexArray  # (V,) the wall starting at it
    turn: FloatArray        # (V,) [rad]
    wall_of: IntArray       # (S,) each segment's index in the chains
    corner_of: IntArray     # (V,) the chains' index of each corner's outgoing wall
    native: Any = field(init=False, repr=False)  # the compiled copy, None without it

    def __post_init__(self) -> None:
        # The corner at each wall's start (the compiled model takes both in one loop).
        corner_at = np.full(self.start.size, -1, dtype=np.int64)
        slot = np.searchsorted(self.wall_of, self.corner_of)  # wall_of is ascending
        corner_at[slot] = np.arange(self.corner_of.size)
        c = np.ascontiguousarray
        native = None if cwedge is None else cwedge.WedgeWalls(
            self.start.size, self.vertex.size, c(self.start), c(self.edge), c(self.vertex),
            c(self.incoming), c(self.outgoing), c(self.turn), corner_at)
        object.__setattr__(self, "native", native)

    def subset(self, walls: BoolArray) -> WedgeWalls:
        """Only the segments whose chains index is marked in ``walls`` and the corners of
        their starts (a cell of a large world: every corner in reach has both walls)."""
        keep, corner = walls[self.wall_of], walls[self.corner_of]
        return WedgeWalls(self.start[keep], self.edge[keep], self.vertex[corner],
                          self.incoming[corner], self.outgoing[corner], self.turn[corner],
                          self.wall_of[keep], self.corner_of[corner])


def wedge_walls(chains: Chains) -> WedgeWalls:
    """The walls and corners of ``chains`` (free space on the left of each wall)."""
    v = chains.vx + 1j * chains.vy
    wall = np.isfinite(chains.back_limit)
    k = np.flatnonzero(wall)
    start, edge = v[k], v[k + 1] - v[k]
    # Corners: consecutive walls k, k + 1, and each closed chain's last wall with its first.
    nxt = np.flatnonzero(wall[:-1] & wall[1:])
    pairs_in: list[int] = nxt.tolist()
    pairs_out: list[int] = (nxt + 1).tolist()
    first = np.flatnonzero(wall & ~np.r_[False, wall[:-1]])
    last = np.flatnonzero(wall & ~np.r_[wall[1:], False])
    for a, b in zip(first, last, strict=True):
        if v[a] == v[b + 1]:  # a closed ring: its end joins its start
            pairs_in.append(int(b))
            pairs_out.append(int(a))
    p_in, p_out = np.array(pairs_in, dtype=np.intp), np.array(pairs_out, dtype=np.intp)
    e_in, e_out = v[p_in + 1] - v[p_in], v[p_out + 1] - v[p_out]
    turn = np.angle(e_out * e_in.conj()) if p_in.size else np.zeros(0)
    return WedgeWalls(start, edge, v[p_out], e_in, e_out, np.asarray(turn, dtype=np.float64),
                      k.astype(np.int64), p_out.astype(np.int64))


def _cross(a: ComplexArray, b: ComplexArray) -> FloatArray:
    """a x b (z of the 3-D cross product) of complex numbers as vectors."""
    return np.asarray((a.conj() * b).imag, dtype=np.float64)


def cast_ring(walls: WedgeWalls, poses: FloatArray, p: WedgeParams, *,
              ring_radius_m: float, members: IntArray, n_ring: int) -> FloatArray:
    """Nearest echo [m] of the transducers ``members`` of a radial ring of ``n_ring`` (index
    0 along the platform's +x) from each of ``poses`` (P, 3): (P, members), compiled where
    built. The compiled model reads +inf for sources beyond ``p.reach_m`` of the centre."""
    pose = np.ascontiguousarray(poses, dtype=np.float64).reshape(-1, 3)
    out = np.empty((pose.shape[0], members.size))
    if walls.native is None:
        for row, (x, y, psi) in zip(out, pose.tolist(), strict=True):
            axes = np.asarray(np.exp(1j * (psi + members * (2.0 * math.pi / n_ring))),
                              dtype=np.complex128)
            row[:] = cast_wedges(walls, complex(x, y) + ring_radius_m * axes, axes, p)
        return out
    cwedge.cast(walls.native, pose, ring_radius_m, n_ring, members.astype(np.int64),
                p.half_angle_rad, p.edge_range_m, p.min_turn_rad, p.diffuse, p.near_m,
                p.reach_m, out)
    return out


def cast_wedges(walls: WedgeWalls, origins: ComplexArray, axes: ComplexArray,
                p: WedgeParams) -> FloatArray:
    """Nearest echo distance [m] of each transducer (origins, unit axes, world frame)."""
    o, u = origins[None, :], axes[None, :]
    tan_h = math.tan(p.half_angle_rad)
    a = (walls.start[:, None] - o) * u.conj()  # (S, T) segment start, transducer frame
    b = walls.edge[:, None] * u.conj()
    if p.diffuse:  # walls facing away are never nearer than those in front of them
        near = np.where(_cross(a, b) > 0.0, _nearest_in_wedge(a, b, tan_h), np.inf)
        near[near < p.near_m] = np.inf
        return np.asarray(near.min(axis=0, initial=np.inf), dtype=np.float64)
    # Planes: the foot of the perpendicular, on the segment, in the wedge, seen from the
    # free side.
    with np.errstate(divide="ignore", invalid="ignore"):
        s = -(a.conj() * b).real / (b.real**2 + b.imag**2)
    foot = a + s * b
    plane = (s >= 0.0) & (s <= 1.0) & (_cross(a, b) > 0.0) & _in_wedge(foot, tan_h)
    points = [np.where(plane, foot, np.nan)]
    # Corners and convex vertices.
    q = (walls.vertex[:, None] - o) * u.conj()  # (V, T)
    to_o = o - walls.vertex[:, None]
    left_in = _cross(walls.incoming[:, None], to_o) > 0.0
    left_out = _cross(walls.outgoing[:, None], to_o) > 0.0
    turn = walls.turn[:, None]
    concave = (turn > 0.0) & (turn >= p.min_turn_rad) & left_in & left_out
    convex = (turn < 0.0) & (turn <= -p.min_turn_rad) & (left_in | left_out) \
        & (np.abs(q) <= p.edge_range_m)
    points.append(np.where((concave | convex) & _in_wedge(q, tan_h), q, np.nan))
    cand = np.concatenate(points, axis=0)  # (C, T) in the transducer frames
    dist = np.abs(cand)
    ok = np.isfinite(dist) & (dist >= p.near_m)
    best = np.full(origins.size, np.inf)
    for t in range(origins.size):
        rows = np.flatnonzero(ok[:, t])
        if rows.size == 0:
            continue
        seen = _in_sight(a[:, t], b[:, t], cand[rows, t], dist[rows, t])
        if seen.any():
            best[t] = dist[rows, t][seen].min()
    return best


def _in_wedge(z: ComplexArray, tan_h: float) -> BoolArray:
    return np.asarray((np.abs(z.imag) <= tan_h * z.real) & (z.real > 0.0))


def _nearest_in_wedge(a: ComplexArray, b: ComplexArray, tan_h: float) -> FloatArray:
    """Distance from the apex to the nearest point of each segment (a + s b, s in [0, 1])
    inside the wedge |y| <= tan_h x; +inf where the segment misses the wedge."""
    lo = np.zeros(a.shape)
    hi = np.ones(a.shape)
    for sign in (1.0, -1.0):  # g(s) = tan_h x + sign y >= 0, linear in s
        g0 = tan_h * a.real + sign * a.imag
        dg = tan_h * b.real + sign * b.imag
        with np.errstate(divide="ignore", invalid="ignore"):
            root = -g0 / dg
        lo = np.where(dg > 0.0, np.maximum(lo, root), lo)
        hi = np.where(dg < 0.0, np.minimum(hi, root), hi)
        hi = np.where((dg == 0.0) & (g0 < 0.0), -1.0, hi)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = -(a.conj() * b).real / (b.real**2 + b.imag**2)
    s = np.clip(np.nan_to_num(s), lo, np.maximum(lo, hi))
    d = np.abs(a + s * b)
    return np.asarray(np.where(hi >= lo, d, np.inf), dtype=np.float64)


def _in_sight(a: ComplexArray, b: ComplexArray, cand: ComplexArray, dist: FloatArray
              ) -> BoolArray:
    """Whether each candidate point (C,) in one transducer's frame is in sight of it: no
    wall (a, b: (S,), same frame) crosses the open segment from the apex to it."""
    r = (cand / dist).conj()[:, None]  # rotate each line of sight onto +x
    ra, rb = a[None, :] * r, b[None, :] * r
    ay, by = ra.imag, rb.imag
    ey = ay + by
    with np.errstate(divide="ignore", invalid="ignore"):
        x = ra.real - ay * rb.real / by
    crosses = (np.minimum(ay, ey) < 0.0) & (np.maximum(ay, ey) > 0.0)
    limit = dist[:, None] - SEEN_TOL * (1.0 + dist[:, None])
    blocked = crosses & (x > SEEN_TOL) & (x < limit)
    return np.asarray(~blocked.any(axis=1))


_kept: weakref.WeakKeyDictionary[Scene, dict[int, WedgeWalls]] = weakref.WeakKeyDictionary()
_lock = threading.Lock()


def scene_wedge_walls(scene: Scene, cell: int) -> WedgeWalls:
    """The walls and corners of ``scene`` in ``cell`` (`Scene.cell_at`), built once."""
    kept = _kept.get(scene)
    if kept is None:
        with _lock:
            kept = _kept.setdefault(scene, {})
    found = kept.get(cell)
    if found is None:
        world = kept.get(-1) or wedge_walls(scene.chains)
        if cell < 0:
            found = world
        else:
            v = scene.cell_vertices(cell).astype(np.int64)
            mask = np.zeros(scene.chains.vx.size, dtype=bool)
            mask[v[:-1][v[1:] == v[:-1] + 1]] = True
            found = world.subset(mask)
        with _lock:
            kept.setdefault(-1, world)
            if len(kept) >= 4096:  # bounded, as the ray caster's cell tables
                del kept[next(iter(kept))]
            found = kept.setdefault(cell, found)
    return found
