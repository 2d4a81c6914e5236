"""Wall segments laid out for ray casting: chains of consecutive vertices.

A world's walls are the boundary of its free space, oriented so that free space lies on the
left of every segment (shapely's CCW exteriors, CW holes). Consecutive segments of a ring
share a vertex, so per-vertex work (the bearing from the robot) is done once and a segment
is the pair (vertex k, vertex k + 1). Where one chain ends and the next begins, the pair is a
*junction*, not a wall: its back-face limit is +inf so the ray caster always culls it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from fuzzynav._types import FloatArray, IntArray

__all__ = ["Chains", "build_chains"]

ComplexArray = npt.NDArray[np.complex128]


@dataclass(frozen=True, eq=False)
class Chains:
    """Oriented segments as vertex chains (free space on the left of each segment).

    ``vx``/``vy`` hold N vertices; pseudo-segment k joins vertex k to k + 1 (N - 1 of them).
    ``length`` is its length [m], ``back_limit`` = -cull_radius * length for walls and +inf
    for junctions: a segment whose cross product cross(p - c, q - c) is <= back_limit has
    every point within ``cull_radius`` of the centre c on its obstacle side, so no ray from
    there can see it.
    """

    vx: FloatArray
    vy: FloatArray
    length: FloatArray
    back_limit: FloatArray
    vertices: ComplexArray = field(init=False, repr=False)
    arc_ccw: IntArray = field(init=False, repr=False)
    arc_cw: IntArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        n = self.vx.size
        k = np.arange(max(n - 1, 0))
        # Flat indices into a (2, N) table of (lower, upper) bins per vertex: the arc of
        # segment k runs from the lower bin of its first vertex to the upper bin of its
        # last, in the direction the arc turns (counter-clockwise or clockwise).
        object.__setattr__(self, "vertices", self.vx + 1j * self.vy)
        object.__setattr__(self, "arc_ccw", np.stack([k, n + k + 1]))
        object.__setattr__(self, "arc_cw", np.stack([k + 1, n + k]))

    @property
    def n_segments(self) -> int:
        """Number of pseudo-segments (walls and junctions)."""
        return max(int(self.vx.size) - 1, 0)

    def pair_index(self, n_poses: int) -> IntArray:
        """Flat vertex index of every segment's first vertex, pose after pose."""
        n = self.vx.size
        first: IntArray = self.arc_ccw[0]
        if n_poses == 1:
            return first
        return np.asarray((np.arange(n_poses)[:, None] * n + first).reshape(-1),
                          dtype=np.intp)

    @property
    def segments(self) -> FloatArray:
        """The wall segments (E, 4) [x0, y0, x1, y1], junctions left out."""
        keep = np.isfinite(self.back_limit)
        seg = np.stack([self.vx[:-1], self.vy[:-1], self.vx[1:], self.vy[1:]], axis=1)
        return np.ascontiguousarray(seg[keep])


def build_chains(segments: FloatArray, cull_radius_m: float) -> Chains:
    """Lay out ``segments`` (E, 4) [x0, y0, x1, y1], given in ring order, as chains.

    A segment continues the chain when its first point equals the previous segment's last
    point exactly (as shapely's ring coordinates do); otherwise a junction is inserted.
    """
    seg = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    if seg.shape[0] == 0:
        return Chains(np.zeros(1), np.zeros(1), np.zeros(0), np.zeros(0))
    joins = np.ones(seg.shape[0], dtype=bool)
    joins[1:] = (seg[1:, 0] != seg[:-1, 2]) | (seg[1:, 1] != seg[:-1, 3])
    # Vertex list: the first point of each chain, then every segment's end point.
    n_vertices = seg.shape[0] + int(joins.sum())
    is_wall = np.ones(n_vertices - 1, dtype=bool)
    end_slot = np.arange(seg.shape[0]) + np.cumsum(joins)
    vx = np.empty(n_vertices)
    vy = np.empty(n_vertices)
    vx[end_slot] = seg[:, 2]
    vy[end_slot] = seg[:, 3]
    vx[end_slot[joins] - 1] = seg[joins, 0]
    vy[end_slot[joins] - 1] = seg[joins, 1]
    starts = end_slot[joins] - 1
    is_wall[starts[1:] - 1] = False  # the pair (end of a chain, start of the next)
    length = np.hypot(np.diff(vx), np.diff(vy))
    back_limit = np.where(is_wall, -max(cull_radius_m, 0.0) * length, np.inf)
    return Chains(vx, vy, length, back_limit)
