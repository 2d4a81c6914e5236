"""What end poses can tell apart about a platform, and the nominal geometry a calibration gives.

Per assembly i, the end poses of driven paths (dead-reckoned and externally measured) see:

- the **effective rolling radius** R_i / (1 + b_i): the velocity loop regulates the
  tachometer reading (1 + b) w, so the shaft turns at w_cmd / (1 + b) while the dead
  reckoning integrates the reading; wheel radius and tachometer gain error only ever appear
  as this ratio (`effective_geometry`);
- the **lever arm**: centre distance Lc_i, and for a longitudinal assembly the wheel spacing
  d_i (inner and outer lever arms Lc ∓ d/2);
- the **mounting angle** δ_i (direction error of the constrained direction).

A `Calibration` holds these estimates as a `PlatformGeometry` (the effective radii in
``wheel_radius_m``) with their one-sigma uncertainties; `Calibration.apply` makes it the
controller's nominal geometry, so the commands and the dead reckoning use it while the
simulated truth and the sensors keep their own values. The estimator works on the relative
deviations from the nominal geometry (`deviation_vector`), all of order 1e-3.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.errors import ParameterError
from fuzzynav.robot.params import AssemblyKind, PlatformGeometry, PlatformParams, SensorParams

__all__ = [
    "Calibration",
    "calibrated_fields",
    "deviation_vector",
    "effective_geometry",
    "geometry_from_deviations",
    "parameter_names",
]

Triple = tuple[float, float, float]
_RELATIVE = ("wheel_radius_m", "centre_distance_m", "wheel_spacing_m")  # scaled by nominal
_ABSOLUTE = ("direction_error_rad",)  # [rad], nominal 0


def calibrated_fields(kind: AssemblyKind) -> tuple[str, ...]:
    """The `PlatformGeometry` fields end poses can tell apart for ``kind``, in vector order.

    A lateral assembly has the same lever arm whichever wheel touches: its wheel spacing
    never enters the kinematics, so it is not estimated.
    """
    if kind is AssemblyKind.LONGITUDINAL:
        return (*_RELATIVE, *_ABSOLUTE)
    return ("wheel_radius_m", "centre_distance_m", *_ABSOLUTE)


def parameter_names(kind: AssemblyKind) -> list[str]:
    """``field[i]`` (assembly i = 1, 2, 3) for every entry of a deviation vector."""
    return [f"{name}[{i}]" for name in calibrated_fields(kind) for i in (1, 2, 3)]


def deviation_vector(geometry: PlatformGeometry, nominal: PlatformGeometry,
                     kind: AssemblyKind) -> FloatArray:
    """Relative deviations (value / nominal - 1) of the length fields and the mounting angles
    [rad] of ``geometry`` from ``nominal``, in `calibrated_fields` order."""
    parts = []
    for name in calibrated_fields(kind):
        value = np.asarray(getattr(geometry, name), dtype=np.float64)
        base = np.asarray(getattr(nominal, name), dtype=np.float64)
        parts.append(value / base - 1.0 if name in _RELATIVE else value - base)
    return np.concatenate(parts)


def geometry_from_deviations(deviations: FloatArray, nominal: PlatformGeometry,
                             kind: AssemblyKind) -> PlatformGeometry:
    """The inverse of `deviation_vector`: fields not estimated keep their nominal values."""
    names = calibrated_fields(kind)
    values = np.asarray(deviations, dtype=np.float64)
    if values.shape != (3 * len(names),):
        raise ParameterError(f"deviations: expected {3 * len(names)} values for a {kind.value} "
                             f"platform, but got shape {values.shape}")
    changes: dict[str, Triple] = {}
    for k, name in enumerate(names):
        part = values[3 * k: 3 * k + 3]
        base = np.asarray(getattr(nominal, name), dtype=np.float64)
        new = base * (1.0 + part) if name in _RELATIVE else base + part
        changes[name] = (float(new[0]), float(new[1]), float(new[2]))
    return replace(nominal, **changes)


def effective_geometry(geometry: PlatformGeometry, sensors: SensorParams) -> PlatformGeometry:
    """``geometry`` with each wheel radius divided by its tachometer gain, R / (1 + b): what
    a perfect calibration from end poses recovers."""
    radii = tuple(r / (1.0 + b) for r, b in zip(geometry.wheel_radius_m,
                                                  sensors.tach_scale_bias, strict=True))
    return replace(geometry, wheel_radius_m=radii)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Calibration:
    """A platform's calibrated geometry for one assembly kind, with one-sigma uncertainties.

    ``geometry.wheel_radius_m`` holds the effective rolling radii R / (1 + b) [m];
    ``std`` maps each of `calibrated_fields` to its three standard deviations (same units).
    """

    kind: AssemblyKind
    geometry: PlatformGeometry
    std: Mapping[str, Triple] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.kind, AssemblyKind):
            raise ParameterError(f"kind: expected an AssemblyKind, but got {self.kind!r}")
        if not isinstance(self.geometry, PlatformGeometry):
            raise ParameterError(f"geometry: expected a PlatformGeometry, but got "
                                 f"{self.geometry!r}")
        unknown = set(self.std) - set(calibrated_fields(self.kind))
        if unknown:
            known = ", ".join(calibrated_fields(self.kind))
            raise ParameterError(f"std: expected keys among {known}, but got "
                                 f"{', '.join(sorted(unknown))}")

    def apply(self, params: PlatformParams) -> PlatformParams:
        """``params`` with this geometry as the nominal one (the controller's and the dead
        reckoning's); the truth and the sensors are left as they are."""
        if params.kind is not self.kind:
            raise ParameterError(f"calibration: it is for a {self.kind.value} platform, but the "
                                 f"platform is {params.kind.value}")
        return replace(params, true=params.true_geometry, nominal=self.geometry)
