"""The ring of 24 Polaroid-class sonars (SPEC section 8), cast against a `World`.

Geometry: transducer i sits on a ring of radius ``ring_radius_m`` at angle i * 360/n deg
from the platform's +x, counting counter-clockwise, facing outwards. Its beam is a cone of
``beam_width_deg`` (30 deg: +-15 deg) cast as ``rays_per_beam`` rays spread evenly across
the cone, all leaving the transducer's own position (rays of one cone share that origin;
neighbouring cones do not share rays, their origins differ).

Reading of one transducer (in this order):

1. each ray's first hit; none within ``max_range_m`` is no echo;
2. specular reflection (``specular``): a ray meeting its first surface at more than
   ``critical_angle_deg`` from the normal is reflected away: no echo from that ray;
3. blanking: an echo nearer than ``min_range_m`` (the receiver is blanked while the
   transducer rings) reads ``min_range_m`` (``Blanking.CLAMP``, default: a very near
   obstacle must not vanish) or is lost (``Blanking.LOST``);
4. the reading is the nearest echo of the cone; no echo at all reads ``max_range_m``;
5. with a Generator: noise, uniform in +-``noise`` of the reading (the datasheet's +-1 %),
   clipped to the range; ``dropout``: the echo is missed, reads max range; ``crosstalk``:
   the transducer hears a co-fired neighbour's echo, reading the shorter of the two.

With ``cone_model="wedge"`` steps 1 and 2 are the exact wedge instead of rays: the nearest
echo source inside the cone (planes at the foot of the perpendicular, concave corners,
convex vertices up to ``edge_range_m``; with ``specular`` off, the nearest wall point in
the cone; fuzzynav/sensors/_wedge.py); steps 3 to 5 are the same.

Firing: the ring fires in ``n_groups`` groups of transducers spread evenly round the ring
(6 groups of 4, 90 deg apart, by default); a group's ping lasts 2 * max_range / 343 s
(62.4 ms at 10.7 m), the time for the farthest echo to return, so a full ring takes
6 * 62.4 = 374 ms. `SonarRing.scan_group` reads one group at the pose of its firing time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TypeVar

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray, IntArray
from fuzzynav.errors import ParameterError
from fuzzynav.geometry import check_pose
from fuzzynav.sensors._cast import cast_scene, cast_scene_many
from fuzzynav.sensors._schedule import Blanking, ConeModel, Firing, FiringSchedule
from fuzzynav.sensors._wedge import WedgeParams, cast_ring, scene_wedge_walls
from fuzzynav.sensors.raycast import RayFan
from fuzzynav.world._scene import Scene
from fuzzynav.world.model import World

__all__ = ["Blanking", "ConeModel", "Firing", "FiringSchedule", "SonarRing"]

SPEED_OF_SOUND_M_S = 343.0  # in air at 20 C
_FLOAT_PATH_MAX = 8  # up to this many transducers a scan, the reading model runs on floats


@dataclass(frozen=True, eq=False)
class SonarRing:
    """A ring of range sonars; a description (no run state): scans take the world and pose.

    Every option is a keyword; see the module text for the reading model.
    """

    n_transducers: int = 24
    ring_radius_m: float = 0.30
    rays_per_beam: int = 5
    beam_width_deg: float = 30.0
    min_range_m: float = 0.15
    max_range_m: float = 10.7
    noise: float = 0.01
    specular: bool = True
    critical_angle_deg: float = 60.0
    blanking: Blanking | str = Blanking.CLAMP
    dropout: float = 0.0
    crosstalk: float = 0.0
    n_groups: int = 6
    cone_model: ConeModel | str = ConeModel.RAYS
    edge_range_m: float = 10.7        # wedge: convex vertices echo up to this range
    corner_min_turn_deg: float = 2.0  # wedge: a vertex turning less is part of a plane
    fan: RayFan = field(init=False, repr=False)
    schedule: FiringSchedule = field(init=False, repr=False)
    _group_fans: tuple[RayFan, ...] = field(init=False, repr=False)
    _members: IntArray = field(init=False, repr=False)
    _group_members: tuple[IntArray, ...] = field(init=False, repr=False)
    _reach_m: float = field(init=False, repr=False)  # ring radius + max range
    _min_cos: float = field(init=False, repr=False)  # cos(critical angle); 0: no specular
    _per_beam: int = field(init=False, repr=False)  # values a beam casts: rays, or 1 (wedge)
    _wedge: WedgeParams | None = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._check()
        object.__setattr__(self, "blanking", _choice(Blanking, self.blanking, "blanking"))
        model = _choice(ConeModel, self.cone_model, "cone_model")
        object.__setattr__(self, "cone_model", model)
        object.__setattr__(self, "_per_beam", 1 if model is ConeModel.WEDGE
                           else self.rays_per_beam)
        object.__setattr__(self, "_wedge", None if model is not ConeModel.WEDGE else WedgeParams(
            math.radians(self.beam_width_deg) / 2.0, self.edge_range_m,
            math.radians(self.corner_min_turn_deg), not self.specular,
            self.min_range_m if self.blanking is Blanking.LOST else 0.0,
            self.ring_radius_m + self.max_range_m + 1e-6))
        n = self.n_transducers
        groups = tuple(tuple(range(g, n, self.n_groups)) for g in range(self.n_groups))
        period = 2.0 * self.max_range_m / SPEED_OF_SOUND_M_S
        object.__setattr__(self, "schedule", FiringSchedule(groups, period))
        object.__setattr__(self, "fan", self._fan(range(n)))
        object.__setattr__(self, "_group_fans", tuple(self._fan(g) for g in groups))
        object.__setattr__(self, "_members", np.arange(n))
        object.__setattr__(self, "_group_members", tuple(np.array(g) for g in groups))
        object.__setattr__(self, "_reach_m", self.ring_radius_m + self.max_range_m)
        object.__setattr__(self, "_min_cos", math.cos(math.radians(self.critical_angle_deg))
                           if self.specular else 0.0)

    @classmethod
    def ideal(cls, n_transducers: int = 24, ring_radius_m: float = 0.30,
              max_range_m: float = 10.7) -> SonarRing:
        """One ray per transducer along its axis; no noise, specular loss or minimum range."""
        return cls(n_transducers=n_transducers, ring_radius_m=ring_radius_m, rays_per_beam=1,
                   min_range_m=0.0, max_range_m=max_range_m, noise=0.0, specular=False)

    # ------------------------------------------------------------------ geometry

    @property
    def angles_rad(self) -> FloatArray:
        """Facing of each transducer in the platform frame [rad] (index 0 along +x, CCW)."""
        step = 2.0 * math.pi / self.n_transducers
        return np.arange(self.n_transducers, dtype=np.float64) * step

    @property
    def ray_offsets_rad(self) -> FloatArray:
        """Angles of a cone's rays about its axis [rad]."""
        half = math.radians(self.beam_width_deg) / 2.0
        if self.rays_per_beam == 1:
            return np.zeros(1)
        return np.asarray(np.linspace(-half, half, self.rays_per_beam), dtype=np.float64)

    def _fan(self, transducers: range | tuple[int, ...]) -> RayFan:
        angle = self.angles_rad[list(transducers)]
        origin = self.ring_radius_m * np.exp(1j * angle)
        heading = angle[:, None] + self.ray_offsets_rad[None, :]
        return RayFan(np.repeat(origin, self.rays_per_beam), heading.reshape(-1))

    # ------------------------------------------------------------------ scans

    def scan(self, world: World, pose: ArrayLike,
             rng: np.random.Generator | None = None) -> FloatArray:
        """The readings [m] of every transducer, shape (n_transducers,), at ``pose``.

        ``pose`` is (x [m], y [m], psi [rad]). Without ``rng`` the random effects (noise,
        dropout, crosstalk) are left out; specular loss and blanking always apply.
        """
        return self._scan_one(world, self.fan, self._members, pose, rng)

    def scan_batch(self, world: World, poses: ArrayLike,
                   rng: np.random.Generator | None = None) -> FloatArray:
        """Readings for many poses (N, 3) at once: shape (N, n_transducers)."""
        p = np.asarray(poses, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 3 or not np.all(np.isfinite(p)):
            raise ParameterError(f"poses: expected finite (x, y, psi) rows of shape (N, 3), "
                                 f"but got shape {p.shape}")
        out = np.empty((p.shape[0], self.n_transducers))
        scene = world.scene(self._reach_m, self.ring_radius_m)
        for rows, cell in scene.cells(p):
            if self._wedge is None:
                rays = cast_scene_many(self.fan.tables, scene, cell, p[rows],
                                       min_cos=self._min_cos)
            else:
                assert self._wedge is not None
                rays = cast_ring(scene_wedge_walls(scene, cell), p[rows], self._wedge,
                                 ring_radius_m=self.ring_radius_m, members=self._members,
                                 n_ring=self.n_transducers)
            out[rows] = self._readings(rays)
        if rng is not None:
            out = self._randomise(out, np.arange(self.n_transducers), rng)
        return out

    def scan_group(self, world: World, pose: ArrayLike, group: int,
                   rng: np.random.Generator | None = None) -> FloatArray:
        """Readings of the transducers of ``schedule.groups[group]`` only, in that order.

        A simulation fires group ``schedule.group_of(k)`` at ``schedule.time_of(k)`` with
        the true pose at that time.
        """
        if not 0 <= group < self.n_groups:
            raise ParameterError(f"group: expected 0..{self.n_groups - 1}, but got {group}")
        return self._scan_one(world, self._group_fans[group], self._group_members[group], pose,
                              rng)

    def ray_ranges(self, world: World, pose: ArrayLike) -> FloatArray:
        """Echo distance of every ray (n_transducers, rays_per_beam) [m]; inf: no echo.

        With the wedge model, one value a transducer: (n_transducers, 1)."""
        x, y, psi = check_pose(pose).tolist()
        rays = self._cast_xy(world, self.fan, self._members, (x, y, psi))
        return self._echoes(rays).reshape(self.n_transducers, self._per_beam)

    def _cast_xy(self, world: World, fan: RayFan, members: IntArray,
                 pose: tuple[float, float, float]) -> FloatArray:
        """First hits (n_rays,) of ``fan`` from one pose, or with the wedge model the
        nearest echo of each of ``members``; +inf where nothing echoes."""
        scene = world.scene(self._reach_m, self.ring_radius_m)
        cell = scene.cell_at(pose[0], pose[1])
        if self._wedge is not None:
            return self._wedges(scene, cell, members, pose)
        return cast_scene(fan.tables, scene, cell, pose, min_cos=self._min_cos)

    def _wedges(self, scene: Scene, cell: int, members: IntArray,
                pose: tuple[float, float, float]) -> FloatArray:
        """The wedge model's nearest echo of each of ``members`` (`_wedge`)."""
        assert self._wedge is not None
        out: FloatArray = cast_ring(scene_wedge_walls(scene, cell), np.array(pose),
                                    self._wedge, ring_radius_m=self.ring_radius_m,
                                    members=members, n_ring=self.n_transducers)[0]
        return out

    def _scan_one(self, world: World, fan: RayFan, members: IntArray, pose: ArrayLike,
                  rng: np.random.Generator | None) -> FloatArray:
        """One pose's readings of ``fan``'s transducers (``members``).

        A firing group reads a handful of values: its reading model runs on Python floats,
        the same IEEE operations as the numpy path (bit for bit) without numpy's per-call
        overhead. A whole ring is faster in numpy.
        """
        rays = self._cast_xy(world, fan, members, _pose_xy(pose))
        if members.size > _FLOAT_PATH_MAX or (rng is not None and self.crosstalk > 0.0):
            readings = self._readings(rays[None, :])
            if rng is not None:
                readings = self._randomise(readings, members, rng)
            out: FloatArray = readings[0]
            return out
        nearest = self._nearest(rays.tolist())
        return np.array(nearest if rng is None else self._noisy(nearest, rng))

    # ------------------------------------------------------------------ reading model

    def _echoes(self, rays: FloatArray) -> FloatArray:
        echo = np.where(rays <= self.max_range_m, rays, np.inf)
        near = echo < self.min_range_m
        if self.blanking is Blanking.CLAMP:
            echo[near] = self.min_range_m
        else:
            echo[near] = np.inf
        return echo

    def _readings(self, rays: FloatArray) -> FloatArray:
        if self.blanking is Blanking.CLAMP:
            # min over rays of max(echo, min range), clipped: the same, in two steps
            nearest = rays if self._per_beam == 1 else np.minimum.reduce(
                rays.reshape(rays.shape[0], -1, self._per_beam), axis=2)
            np.maximum(nearest, self.min_range_m, out=nearest)
            return np.minimum(nearest, self.max_range_m, out=nearest)
        echo = self._echoes(rays)
        nearest = echo.reshape(rays.shape[0], -1, self._per_beam).min(axis=2)
        return np.asarray(np.minimum(nearest, self.max_range_m), dtype=np.float64)

    def _nearest(self, rays: list[float]) -> list[float]:
        """`_readings` of one pose, on floats."""
        k, lo, hi = self._per_beam, self.min_range_m, self.max_range_m
        if self.blanking is Blanking.CLAMP:
            return [min(max(min(rays[i:i + k]), lo), hi) for i in range(0, len(rays), k)]
        # LOST: echoes outside [lo, hi] are dropped; those kept are <= hi already
        return [min([r for r in rays[i:i + k] if lo <= r <= hi], default=hi)
                for i in range(0, len(rays), k)]

    def _noisy(self, readings: list[float], rng: np.random.Generator) -> list[float]:
        """`_randomise` without crosstalk, on floats: the same draws in the same order.

        ``rng.uniform(-n, n)`` is numpy's ``-n + (n - -n) * rng.random()``: written out
        here, one draw call fewer; `_randomise` is the reference it must match.
        """
        lo, hi = self.min_range_m, self.max_range_m
        if self.noise > 0.0:
            low, span = -self.noise, self.noise - -self.noise
            draw = rng.random(len(readings)).tolist()
            readings = [min(max(((low + span * d) + 1.0) * r, lo), hi) if r < hi else r
                        for d, r in zip(draw, readings, strict=True)]
        if self.dropout > 0.0:
            draw = rng.random(len(readings)).tolist()
            readings = [hi if d < self.dropout else r
                        for d, r in zip(draw, readings, strict=True)]
        return readings

    def _randomise(self, readings: FloatArray, members: IntArray,
                   rng: np.random.Generator) -> FloatArray:
        """Noise, dropouts and crosstalk on readings (N, k) of transducers ``members``.

        In place (every caller passes a fresh array); returns the result.
        """
        out = readings
        if self.noise > 0.0:
            gain = rng.uniform(-self.noise, self.noise, size=out.shape)
            gain += 1.0
            gain *= out
            np.maximum(gain, self.min_range_m, out=gain)
            np.minimum(gain, self.max_range_m, out=gain)
            np.copyto(out, gain, where=out < self.max_range_m)  # no echo stays max range
        if self.crosstalk > 0.0:
            out = self._crosstalk(out, members, rng)
        if self.dropout > 0.0:
            out[rng.random(out.shape) < self.dropout] = self.max_range_m
        return out

    def _crosstalk(self, out: FloatArray, members: IntArray,
                   rng: np.random.Generator) -> FloatArray:
        # Partner: another transducer of the same firing group, among those read here.
        group_of = members % self.n_groups
        heard = rng.random(out.shape) < self.crosstalk
        pick = rng.integers(0, max(len(members) - 1, 1), size=out.shape)
        result = out.copy()
        for col in range(out.shape[1]):
            mates = np.flatnonzero((group_of == group_of[col]) & (np.arange(len(members))
                                                                  != col))
            if mates.size == 0:
                continue
            partner = mates[pick[:, col] % mates.size]
            other = out[np.arange(out.shape[0]), partner]
            result[:, col] = np.where(heard[:, col], np.minimum(out[:, col], other),
                                      out[:, col])
        return np.asarray(result, dtype=np.float64)

    def _check(self) -> None:
        problems = []
        if self.n_transducers < 1:
            problems.append(f"n_transducers: expected >= 1, but got {self.n_transducers}")
        if self.rays_per_beam < 1:
            problems.append(f"rays_per_beam: expected >= 1, but got {self.rays_per_beam}")
        if not 0.0 <= self.beam_width_deg < 180.0:
            problems.append(f"beam_width_deg: expected 0 <= width < 180, but got "
                            f"{self.beam_width_deg}")
        if not 0.0 <= self.min_range_m < self.max_range_m:
            problems.append(f"min_range_m, max_range_m: expected 0 <= min < max, but got "
                            f"{self.min_range_m}, {self.max_range_m}")
        if self.ring_radius_m < 0.0:
            problems.append(f"ring_radius_m: expected >= 0, but got {self.ring_radius_m}")
        for name in ("noise", "dropout", "crosstalk"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                problems.append(f"{name}: expected a fraction in [0, 1], but got {value}")
        if not 0.0 < self.critical_angle_deg <= 90.0:
            problems.append(f"critical_angle_deg: expected 0 < angle <= 90, but got "
                            f"{self.critical_angle_deg}")
        if not 1 <= self.n_groups <= max(self.n_transducers, 1) or (
                self.n_transducers % max(self.n_groups, 1)):
            problems.append(f"n_groups: expected a divisor of n_transducers "
                            f"({self.n_transducers}), but got {self.n_groups}")
        problems += self._wedge_problems()
        if problems:
            raise ParameterError("SonarRing: " + "; ".join(problems))

    def _wedge_problems(self) -> list[str]:
        problems = []
        if not self.edge_range_m > 0.0:
            problems.append(f"edge_range_m: expected > 0, but got {self.edge_range_m}")
        if not 0.0 <= self.corner_min_turn_deg < 180.0:
            problems.append(f"corner_min_turn_deg: expected 0 <= angle < 180, but got "
                            f"{self.corner_min_turn_deg}")
        return problems


def _pose_xy(pose: ArrayLike) -> tuple[float, float, float]:
    """`check_pose` as floats, with a quick path for the common good case."""
    if isinstance(pose, tuple) and len(pose) == 3:  # the simulation's poses
        x, y, psi = pose
        if type(x) is float and type(y) is float and type(psi) is float and math.isfinite(
                x + y + psi):
            return x, y, psi
    elif isinstance(pose, np.ndarray) and pose.shape == (3,) and pose.dtype == np.float64:
        x, y, psi = pose.tolist()
        if math.isfinite(x + y + psi):
            return x, y, psi
    x, y, psi = check_pose(pose).tolist()  # raises the usual error
    return x, y, psi


_E = TypeVar("_E", Blanking, ConeModel)


def _choice(kind: type[_E], value: _E | str, name: str) -> _E:
    if isinstance(value, kind):
        return value
    try:
        return kind(value)
    except ValueError:
        choices = ", ".join(str(b.value) for b in kind)
        raise ParameterError(f"{name}: expected one of: {choices}, but got "
                             f"{value!r}") from None
