"""What each run parameter means at the edge (files, ``--set``): unit, valid range, help.

`RunConfig.with_overrides` takes dotted keys from sweep files and the command line; there a
bare angle is in degrees and a name with a unit suffix is in that unit, while the dataclasses
behind the keys hold SI (radians). This table, one `FieldSpec` per dataclass field, is the one
place that says, for every key: its unit, the values it accepts (checked on every override,
with the key, the value and the valid range in the error), and which elements the edge gives
in degrees (``start``'s heading). Ranges are physically meaningful bounds, not the
dataclasses' weaker sanity checks; constraints between keys (min range < max range, a
spin rate the drives can give) stay in the dataclasses, which say so in their errors.

Specs are keyed by (dataclass name, field name), so ``platform.nominal.*`` and
``platform.true.*`` share the `PlatformGeometry` entries.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

from fuzzynav.errors import ParameterError

__all__ = ["FIELD_SPECS", "Bound", "FieldSpec", "check_override", "from_edge", "spec_of",
           "to_edge"]


@dataclass(frozen=True)
class Bound:
    """A numeric range ``lo .. hi`` (open ends excluded); infinite ends mean no bound."""

    lo: float = -math.inf
    hi: float = math.inf
    lo_open: bool = False
    hi_open: bool = False

    def holds(self, value: float) -> bool:
        if not math.isfinite(value):
            return False
        above = value > self.lo if self.lo_open else value >= self.lo
        below = value < self.hi if self.hi_open else value <= self.hi
        return above and below

    def text(self, unit: str, var: str = "value") -> str:
        """``0 < value <= 86400 s``-style (``value > 0``, ``value finite``)."""
        u = f" {unit}" if unit else ""
        if self.lo == -math.inf and self.hi == math.inf:
            return f"{var} finite"
        if self.hi == math.inf:
            return f"{var} {'>' if self.lo_open else '>='} {_num(self.lo)}{u}"
        lo = "" if self.lo == -math.inf else f"{_num(self.lo)} {'<' if self.lo_open else '<='} "
        return f"{lo}{var} {'<' if self.hi_open else '<='} {_num(self.hi)}{u}"


@dataclass(frozen=True)
class FieldSpec:
    """One key: unit at the edge, bounds (one, or one per element), help, degree elements.

    ``degrees``: indices of the elements the edge gives in degrees (stored in radians);
    ``note``: a constraint checked elsewhere (by the dataclass), for the key list.
    ``nullable``: null (None) is a valid value; ``elements``: names of a point's elements.
    """

    unit: str
    help: str
    bound: Bound | tuple[Bound, ...] | None = None
    degrees: tuple[int, ...] = ()
    note: str = ""
    nullable: bool = False
    elements: tuple[str, ...] = ()

    def valid(self) -> str:
        """The valid values in words, as the key list and the errors give them."""
        if self.bound is None:
            text = ""
        elif isinstance(self.bound, Bound):
            text = self.bound.text(self.unit)
        else:
            text = ", ".join(b.text("", var) for b, var in
                             zip(self.bound, self.elements, strict=True))
        text += f"; {self.note}" if self.note and text else self.note
        return f"{text}; or null" if self.nullable and text else text


_POS = Bound(0.0, math.inf, lo_open=True)
_FRACTION = Bound(0.0, 1.0)
_ANY = Bound()
_HEADING = Bound(-3600.0, 3600.0)  # ten turns either way: unwrapped, but not absurd

FIELD_SPECS: dict[tuple[str, str], FieldSpec] = {
    ("RunConfig", "duration_s"): FieldSpec("s", "simulated time budget; then truncated",
                                           Bound(0.0, 86_400.0, lo_open=True)),
    ("RunConfig", "goal_radius_m"): FieldSpec("m", "goal reached: true centre this near it",
                                              Bound(0.0, 10.0, lo_open=True)),
    ("RunConfig", "footprint_radius_m"): FieldSpec(
        "m", "collision: this circle touches an obstacle", Bound(0.0, 5.0, lo_open=True)),
    ("RunConfig", "mode"): FieldSpec("", "arithmetic (null: the rule base's own)",
                                     nullable=True),
    ("RunConfig", "start"): FieldSpec(
        "m, m, deg", "start pose instead of the world's (heading in degrees)",
        (_ANY, _ANY, _HEADING), degrees=(2,), nullable=True,
        elements=("x_m", "y_m", "psi_deg")),
    ("RunConfig", "goal"): FieldSpec("m, m", "goal instead of the world's", (_ANY, _ANY),
                                     nullable=True, elements=("x_m", "y_m")),
    ("SonarRing", "n_transducers"): FieldSpec("", "transducers on the ring", Bound(1, 360)),
    ("SonarRing", "ring_radius_m"): FieldSpec("m", "radius of the transducer ring",
                                              Bound(0.0, 2.0)),
    ("SonarRing", "rays_per_beam"): FieldSpec("", "rays cast across each cone", Bound(1, 101)),
    ("SonarRing", "beam_width_deg"): FieldSpec("deg", "full cone width",
                                               Bound(0.0, 180.0, hi_open=True)),
    ("SonarRing", "min_range_m"): FieldSpec("m", "nearest echo (blanking)", Bound(0.0, 100.0),
                                            note="< max_range_m"),
    ("SonarRing", "max_range_m"): FieldSpec("m", "farthest echo; none reads this",
                                            Bound(0.0, 100.0, lo_open=True)),
    ("SonarRing", "noise"): FieldSpec("", "uniform noise, fraction of the reading", _FRACTION),
    ("SonarRing", "specular"): FieldSpec("", "specular loss beyond the critical angle"),
    ("SonarRing", "critical_angle_deg"): FieldSpec(
        "deg", "incidence beyond which a ray is reflected away", Bound(0.0, 90.0, lo_open=True)),
    ("SonarRing", "blanking"): FieldSpec("", "an echo nearer than min_range_m"),
    ("SonarRing", "dropout"): FieldSpec("", "probability a reading misses its echo", _FRACTION),
    ("SonarRing", "crosstalk"): FieldSpec("", "probability of hearing a co-fired echo",
                                          _FRACTION),
    ("SonarRing", "n_groups"): FieldSpec("", "firing groups", Bound(1, 360),
                                         note="a divisor of n_transducers"),
    ("SonarRing", "cone_model"): FieldSpec("", "rays across each cone, or the exact wedge"),
    ("SonarRing", "edge_range_m"): FieldSpec("m", "wedge: farthest echo of a convex vertex",
                                             Bound(0.0, 100.0, lo_open=True)),
    ("SonarRing", "corner_min_turn_deg"): FieldSpec(
        "deg", "wedge: a vertex turning less is part of a plane", Bound(0.0, 180.0,
                                                                       hi_open=True)),
    ("PlatformParams", "kind"): FieldSpec("", "orthogonal-wheel assembly"),
    ("PlatformParams", "loop_period_s"): FieldSpec("s", "control loop period",
                                                   Bound(0.0, 1.0, lo_open=True)),
    ("PlatformParams", "odometry"): FieldSpec("", "dead-reckoning scheme"),
    ("PlatformParams", "switch_timing"): FieldSpec(
        "", "when a longitudinal shaft's command steps at a contact switch, and where the "
            "dead reckoning cuts the cycle (track's realistic platform: stamped)"),
    ("PlatformParams", "switch_boost"): FieldSpec(
        "", "pre-emphasis of a timed contact-switch step, share of the drive lag's missing "
            "shaft angle", Bound(0.0, 2.0), note="needs switch_timing predictive or stamped"),
    ("PlatformParams", "v_max_m_s"): FieldSpec(
        "m/s", "preset speed limit: every command is clipped to it", _POS,
        note="at most what the drives give (R w_max / cos 30 deg: 1.155 m/s)"),
    ("PlatformParams", "psidot_max_rad_s"): FieldSpec(
        "rad/s", "preset spin-rate limit: every command is clipped to it", _POS,
        note="at most what the drives give (R w_max / L: 4.167 rad/s, lateral 2.857)"),
    ("PlatformGeometry", "wheel_radius_m"): FieldSpec("m", "wheel radius R, per assembly",
                                                      Bound(0.0, 1.0, lo_open=True)),
    ("PlatformGeometry", "centre_distance_m"): FieldSpec(
        "m", "centre distance Lc, per assembly", Bound(0.0, 5.0, lo_open=True)),
    ("PlatformGeometry", "wheel_spacing_m"): FieldSpec(
        "m", "wheel spacing d (longitudinal), per assembly", Bound(0.0, 5.0, lo_open=True),
        note="d/2 < centre_distance_m"),
    ("PlatformGeometry", "direction_error_rad"): FieldSpec(
        "rad", "mounting misalignment, per assembly", Bound(-0.5, 0.5)),
    ("DriveParams", "w_max_rad_s"): FieldSpec("rad/s", "shaft speed limit of the drives",
                                              Bound(0.0, 1000.0, lo_open=True)),
    ("DriveParams", "tau_s"): FieldSpec("s", "drive time constant (0: ideal)", Bound(0.0, 10.0)),
    ("SensorParams", "tach_scale_bias"): FieldSpec(
        "", "tachometer scale bias (fraction), per assembly", Bound(-0.5, 0.5)),
    ("SensorParams", "tach_noise_std_rad_s"): FieldSpec(
        "rad/s", "tachometer noise per reading (std)", Bound(0.0, 10.0)),
    ("SensorParams", "encoder_counts_per_rev"): FieldSpec(
        "", "shaft encoders for dead reckoning (null: tachometers)", Bound(1, 10_000_000),
        nullable=True),
    ("SensorParams", "contact_window_error_rad"): FieldSpec(
        "rad", "photosensor window calibration error, per assembly",
        Bound(-math.pi / 2, math.pi / 2, lo_open=True, hi_open=True)),
}


def spec_of(owner: object, name: str) -> FieldSpec | None:
    """The spec of field ``name`` of dataclass instance ``owner`` (None: not an edge key)."""
    return FIELD_SPECS.get((type(owner).__name__, name))


def check_override(owner: object, name: str, value: Any, key: str) -> Any:
    """``value`` (coerced to its field's type) checked against its spec, in SI.

    Raises `ParameterError` naming the key, the value and the valid range.
    """
    spec = spec_of(owner, name)
    if spec is None or value is None or isinstance(value, bool | enum.Enum | str):
        return from_edge(spec, value)
    items = value if isinstance(value, tuple | list) else (value,)
    bounds = spec.bound if isinstance(spec.bound, tuple) else (spec.bound,) * len(items)
    if spec.bound is not None and len(bounds) == len(items):
        numbers = [v for v in items if isinstance(v, int | float) and not isinstance(v, bool)]
        if len(numbers) == len(items) and not all(
                b is None or b.holds(float(v)) for b, v in zip(bounds, numbers, strict=True)):
            raise ParameterError(f"run parameter '{key}' = {_show(value)}: expected "
                                 f"{spec.valid()}")
    return from_edge(spec, value)


def from_edge(spec: FieldSpec | None, value: Any) -> Any:
    """An edge value in SI: the spec's degree elements in radians (a value of another
    shape is left for the dataclass to refuse, as given)."""
    if spec is None or not spec.degrees or not _point(value, len(spec.elements)):
        return value
    return tuple(math.radians(v) if i in spec.degrees else v for i, v in enumerate(value))


def _point(value: Any, n: int) -> bool:
    return isinstance(value, tuple | list) and len(value) == n and all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in value)


def to_edge(owner: object, name: str, value: Any) -> Any:
    """The edge form of a field's SI value (inverse of `from_edge`)."""
    spec = spec_of(owner, name)
    if spec is None or not spec.degrees or not isinstance(value, tuple | list):
        return value
    return tuple(math.degrees(v) if i in spec.degrees else v for i, v in enumerate(value))


def _num(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else f"{value:.6g}"


def _show(value: Any) -> str:
    if isinstance(value, tuple | list):
        return ",".join(f"{v:g}" if isinstance(v, float) else str(v) for v in value)
    return f"{value:g}" if isinstance(value, float) else repr(value)
