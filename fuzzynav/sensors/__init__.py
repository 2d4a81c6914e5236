"""Sensors (L2): the ring of 24 sonars cast against a `World`.

`SonarRing` is the description (geometry, beam and its cone model, range, noise, specular
loss, blanking, dropouts, crosstalk, firing groups); `SonarRing.scan`, ``scan_batch`` and
``scan_group`` read it at poses. The kernels under it (`cast_fan`, `cast_segments`) are
pure functions on arrays. ``RAY_CASTER`` says which kernel casts: "c" (compiled) or
"numpy" (the fallback).
"""

from __future__ import annotations

from fuzzynav.sensors._cast import KERNEL as RAY_CASTER
from fuzzynav.sensors.raycast import RayFan, cast_fan, cast_segments
from fuzzynav.sensors.sonar import Blanking, ConeModel, Firing, FiringSchedule, SonarRing

__all__ = [
    "RAY_CASTER",
    "Blanking",
    "ConeModel",
    "Firing",
    "FiringSchedule",
    "RayFan",
    "SonarRing",
    "cast_fan",
    "cast_segments",
]
