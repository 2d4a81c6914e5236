"""The calibration procedure for an omnidirectional platform: which paths, and where they fit.

An orthogonal-wheel platform can translate in any body direction without turning, and each
direction loads the three wheels in its own mix, so straight legs driven at many body
directions separate the three effective radii (along-track end error) and the three mounting
angles (cross-track end error). Spins in place in both senses give the lever arms' sum (the
heading error) and their imbalance (the centre circles); spinning while translating, both
senses, couples every lever arm with every direction, and for longitudinal assemblies with
both wheels of each shaft. All runs lie on one straight strip of the floor:

- 24 straight legs, the length of the strip, holding the heading: 12 out with platform
  headings 0, 30, ..., 330 deg to the strip, 12 back with headings 15, 45, ..., 345 deg, so
  the body directions cover the circle every 15 deg;
- 2 spins of two and a half turns at the strip's middle, counter-clockwise and clockwise;
- 4 legs spinning two and a half turns while translating, out and back, both senses.

Half turns matter: lever arms that differ from nominal by amounts summing to zero only
shift the centre of rotation (by about 1 mm for 0.3 % errors); spinning moves the platform
around a circle of that radius, which whole turns would close.

Every run starts on its first via point, placed and known (a person puts the platform on a
mark); only its end poses are observed: the dead-reckoned one and an external measurement.
The strip is as long as fits the world, up to `MAX_LEG_M` (longer legs show the radii and
mountings more precisely, the measurement noise being fixed); a world without room for
`MIN_LEG_M` (with the footprint and a margin) is refused, with the room it needs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from fuzzynav.control.follower import FollowerParams
from fuzzynav.control.paths import ViaPointPath
from fuzzynav.errors import ParameterError
from fuzzynav.world.model import World

__all__ = ["FOLLOWER", "MAX_LEG_M", "MIN_LEG_M", "Strip", "place_strip", "procedure_paths"]

MAX_LEG_M = 6.0  # [m] the longest straight legs the procedure uses
MIN_LEG_M = 3.0  # [m] the shortest: below it the calibration is refused
_LEG_STEP_M = 0.25
MARGIN_M = 0.10  # [m] kept free beyond the footprint (the runs wander by millimetres)
#: How the follower drives the procedure: brisk, precise at the via points.
FOLLOWER = FollowerParams(
    speed_max_mps=0.5, turn_rate_max_radps=math.radians(90.0), accel_mps2=0.5,
    turn_accel_radps2=math.radians(180.0), r_slow_m=0.10, psi_slow_rad=math.radians(10.0),
    r_new_m=0.005, psi_new_rad=math.radians(1.0), heading_lead_s=0.02,
)
# Two and a half turns: a lever-arm imbalance shifts the centre of rotation, which moves the
# platform on a circle while it spins; whole turns would bring it back and hide it.
_TURNS_RAD = 5.0 * math.pi


@dataclass(frozen=True)
class Strip:
    """Where the procedure runs: from (x, y) [m] along ``angle_rad`` for ``length_m``."""

    x_m: float
    y_m: float
    angle_rad: float
    length_m: float

    def to_world(self, local: np.ndarray) -> np.ndarray:
        """Via points (N, 3) in strip coordinates (along, across, heading) -> world."""
        c, s = math.cos(self.angle_rad), math.sin(self.angle_rad)
        u, v, h = local.T
        return np.column_stack([self.x_m + u * c - v * s, self.y_m + u * s + v * c,
                                self.angle_rad + h])


def _local_runs(length_m: float) -> list[tuple[str, list[tuple[float, float, float]]]]:
    d = length_m
    runs: list[tuple[str, list[tuple[float, float, float]]]] = []
    for k in range(12):
        out = math.radians(30.0 * k)
        back = math.radians(30.0 * k + 15.0)
        runs.append((f"leg out, heading {30 * k} deg", [(0.0, 0.0, out), (d, 0.0, out)]))
        runs.append((f"leg back, heading {30 * k + 15} deg",
                     [(d, 0.0, back), (0.0, 0.0, back)]))
    for sense, sign in (("ccw", 1.0), ("cw", -1.0)):
        runs.append((f"spin {sense}", [(d / 2, 0.0, 0.0), (d / 2, 0.0, sign * _TURNS_RAD)]))
    for sense, sign in (("ccw", 1.0), ("cw", -1.0)):
        runs.append((f"spin-line out {sense}", [(0.0, 0.0, 0.0), (d, 0.0, sign * _TURNS_RAD)]))
        runs.append((f"spin-line back {sense}",
                     [(d, 0.0, math.pi), (0.0, 0.0, math.pi + sign * _TURNS_RAD)]))
    return runs


def procedure_paths(strip: Strip) -> list[ViaPointPath]:
    """The runs of the procedure on ``strip``, in world coordinates (module docstring)."""
    return [ViaPointPath(name, strip.to_world(np.asarray(points)), FOLLOWER)
            for name, points in _local_runs(strip.length_m)]


def _fits(world: World, strip: Strip, half_width_m: float) -> bool:
    c, s = math.cos(strip.angle_rad), math.sin(strip.angle_rad)
    line = shapely.LineString([(strip.x_m, strip.y_m), (strip.x_m + strip.length_m * c,
                                                       strip.y_m + strip.length_m * s)])
    return bool(world.free_space.contains(line.buffer(half_width_m)))


def place_strip(world: World, *, length_m: float | None = None,
                footprint_radius_m: float = 0.45) -> Strip:
    """A strip for the procedure in ``world``: along the longer side through the middle of
    the bounds, else from the world's start along its heading; as long as fits, from
    `MAX_LEG_M` down to `MIN_LEG_M` (or exactly ``length_m``). `ParameterError`, with the
    room needed, when none fits."""
    if length_m is not None and not (math.isfinite(length_m) and length_m > 0.0):
        raise ParameterError(f"length_m: expected a length > 0 m, but got {length_m!r}")
    half = footprint_radius_m + MARGIN_M
    steps = round((MAX_LEG_M - MIN_LEG_M) / _LEG_STEP_M)
    lengths = ([length_m] if length_m is not None else
               [MAX_LEG_M - k * _LEG_STEP_M for k in range(steps + 1)])
    for length in lengths:
        for strip in _candidates(world, length):
            if _fits(world, strip, half):
                return strip
    need = lengths[-1]
    raise ParameterError(
        f"calibration: the procedure does not fit in world '{world.name}': it needs a free "
        f"straight strip {need + 2 * half:.2f} m long and {2 * half:.2f} m wide (legs of at "
        f"least {need:g} m, footprint radius {footprint_radius_m:g} m, margin {MARGIN_M:g} m); "
        f"tried along the longer side through the middle of the bounds"
        + (" and from the world's start along its heading" if world.start else ""))


def _candidates(world: World, length_m: float) -> list[Strip]:
    xmin, ymin, xmax, ymax = world.bounds
    cx, cy = (xmin + xmax) / 2.0, (ymin + ymax) / 2.0
    angle = 0.0 if xmax - xmin >= ymax - ymin else math.pi / 2.0
    out = [Strip(cx - length_m / 2.0 * math.cos(angle), cy - length_m / 2.0 * math.sin(angle),
                 angle, length_m)]
    if world.start is not None:
        x, y, psi = world.start
        out.append(Strip(x, y, psi, length_m))
    return out
