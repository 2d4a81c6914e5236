"""The parameters of one navigation run: a frozen tree of dataclasses, changed by dotted keys.

`RunConfig` holds what `fuzzynav.sim.navigation.run_navigation` needs besides the world, the
rule base and the seed: the time budget, the goal radius and footprint, the arithmetic, the
sonar ring (a `SonarRing`, whose fields are its keyword arguments) and the platform (a
`PlatformParams` tree). Sweeps change it by dotted keys::

    cfg.with_overrides({"sonar.noise": 0.0, "platform.kind": "lateral",
                        "platform.sensors.tach_noise_std_rad_s": 0.02, "duration_s": 60})

The real platform's geometry (``platform.true``, None: the nominal one) takes its keys one by
one: ``platform.true.wheel_radius_m=0.1002,0.0998,0.1001`` starts from the nominal geometry,
so the keys not set stay nominal.

Keys are the edge's names (files, ``--set``): a bare angle is in degrees (``start`` is
x [m], y [m], psi [deg]), a suffix names the unit. Values are coerced to the type of the
value they replace (an enum from its value string, a tuple from a list, a float from an
int) and checked against the range `fuzzynav.sim.keyspec` gives the key (the error names
key, value and range); the dataclasses check what ties keys together. An unknown key is a
`ParameterError` naming the valid keys at that level, with a did-you-mean.
`fuzzynav.sim.keys.settable_keys` lists them all.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from fuzzynav.errors import ParameterError, did_you_mean
from fuzzynav.fuzzy.model import Mode
from fuzzynav.robot.params import PlatformParams
from fuzzynav.sensors.sonar import SonarRing
from fuzzynav.sim.keyspec import check_override, to_edge

__all__ = ["MAX_DURATION_S", "RunConfig"]

MAX_DURATION_S = 86_400.0  # [s] the longest simulated run a RunConfig accepts


@dataclass(frozen=True)
class RunConfig:
    """Everything a navigation run takes besides world, rule base and seed.

    ``mode`` None runs the rule base in its own arithmetic. ``start`` (x [m], y [m],
    psi [rad]; in degrees through `with_overrides`) and ``goal`` (x [m], y [m]) replace the
    world's when given.
    """

    duration_s: float = 120.0            # simulated time budget [s]: then truncated
    goal_radius_m: float = 0.25          # goal reached: true centre within this radius [m]
    footprint_radius_m: float = 0.45     # collision: this circle touches an obstacle [m]
    mode: Mode | None = None
    sonar: SonarRing = field(default_factory=SonarRing)
    platform: PlatformParams = field(default_factory=PlatformParams)
    start: tuple[float, float, float] | None = None
    goal: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if isinstance(self.mode, str):
            object.__setattr__(self, "mode", _enum(Mode, self.mode, "mode"))
        for name in ("duration_s", "goal_radius_m", "footprint_radius_m"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0.0):
                raise ParameterError(f"{name}: expected a finite number > 0, but got {value!r}")
        if self.duration_s > MAX_DURATION_S:  # a day's trace is ~2 GB in memory already
            raise ParameterError(f"duration_s: expected at most {MAX_DURATION_S:g} s (a day), "
                                 f"but got {self.duration_s!r}")
        if not isinstance(self.sonar, SonarRing):
            raise ParameterError(f"sonar: expected a SonarRing, but got {self.sonar!r}")
        if not isinstance(self.platform, PlatformParams):
            raise ParameterError(f"platform: expected PlatformParams, but got "
                                 f"{self.platform!r}")
        for name, n in (("start", 3), ("goal", 2)):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, _floats(value, n, name))

    def with_overrides(self, overrides: Mapping[str, Any]) -> RunConfig:
        """A copy with the dotted keys of ``overrides`` replaced (module docstring)."""
        config: RunConfig = self
        for key, value in overrides.items():
            config = _replace(config, key.split("."), value, key)
        return config

    def to_dict(self) -> dict[str, Any]:
        """Every leaf as a dotted key -> its edge value (enums as their values, tuples as
        lists, ``start``'s heading in degrees): what `with_overrides` takes back."""
        out: dict[str, Any] = {}
        _flatten(self, "", out)
        return out


def _fields(obj: Any) -> list[str]:
    return [f.name for f in dataclasses.fields(obj) if f.init and not f.name.startswith("_")]


def _replace(obj: Any, parts: list[str], value: Any, key: str) -> Any:
    head = parts[0]
    names = _fields(obj)
    if head not in names:
        prefix = key[: len(key) - len(".".join(parts))]
        full = [prefix + n for n in names]
        raise ParameterError(f"unknown run parameter '{key}'"
                             f"{did_you_mean(prefix + head, full)} (valid here: "
                             f"{', '.join(full)})")
    current = getattr(obj, head)
    if current is None and len(parts) > 1:
        current = _unset_group(obj, head)
    if len(parts) > 1:
        if not dataclasses.is_dataclass(current):
            if current is None:
                raise ParameterError(f"run parameter '{key}': '{head}' is not set (None), so "
                                     f"it has no field '{parts[1]}'; set '{head}' first")
            raise ParameterError(f"run parameter '{key}': '{head}' is a value, not a group")
        new = _replace(current, parts[1:], value, key)
    else:
        new = check_override(obj, head, _coerce(current, value, key), key)
    try:
        return dataclasses.replace(obj, **{head: new})
    except ParameterError as exc:
        raise ParameterError(f"run parameter '{key}' = {value!r}: {exc}") from None
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"run parameter '{key}' = {value!r}: {exc}") from None


def _unset_group(obj: Any, head: str) -> Any:
    """The group an unset (None) field stands for, so its keys can be set one by one.

    ``platform.true`` None means "the real platform is the nominal one": setting one of its
    keys starts from a copy of ``platform.nominal`` (every other key stays nominal).
    """
    if isinstance(obj, PlatformParams) and head == "true":
        return obj.nominal
    return None


def _coerce(current: Any, value: Any, key: str) -> Any:
    """``value`` in the type of ``current`` (the value it replaces)."""
    if isinstance(value, str) and "," in value and (current is None or isinstance(current, tuple)):
        try:  # a point from the command line: --set goal=6,4
            value = tuple(float(part) for part in value.split(","))
        except ValueError:
            raise ParameterError(f"run parameter '{key}': expected numbers separated by "
                                 f"commas, but got {value!r}") from None
    if isinstance(current, enum.Enum):
        return value if isinstance(value, type(current)) else _enum(type(current), value, key)
    if isinstance(current, bool):
        if not isinstance(value, bool):
            raise ParameterError(f"run parameter '{key}': expected true or false, but got "
                                 f"{value!r}")
        return value
    if isinstance(current, int | float):
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ParameterError(f"run parameter '{key}': expected a number, but got "
                                 f"{value!r}")
        if isinstance(current, float):
            return float(value)
        if not float(value).is_integer():
            raise ParameterError(f"run parameter '{key}': expected a whole number, but got "
                                 f"{value!r}")
        return int(value)
    if isinstance(current, tuple) and isinstance(value, list | tuple):
        return tuple(value)
    if dataclasses.is_dataclass(current) and not isinstance(value, type(current)):
        raise ParameterError(f"run parameter '{key}': expected a {type(current).__name__} "
                             f"or one of its fields ('{key}.<field>'), but got {value!r}")
    return value


def _enum(kind: type[enum.Enum], value: Any, key: str) -> Any:
    choices = [m.value for m in kind]
    try:
        return kind(value)
    except ValueError:
        hint = did_you_mean(value, [str(c) for c in choices]) if isinstance(value, str) else ""
        raise ParameterError(f"{key}: expected one of {', '.join(map(str, choices))}, but got "
                             f"{value!r}{hint}") from None


def _floats(value: Any, n: int, name: str) -> tuple[float, ...]:
    try:
        out = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected {n} numbers, but got {value!r}") from None
    if len(out) != n or not all(math.isfinite(v) for v in out):
        raise ParameterError(f"{name}: expected {n} finite numbers, but got {value!r}")
    return out


def _flatten(obj: Any, prefix: str, out: dict[str, Any]) -> None:
    for name in _fields(obj):
        value = getattr(obj, name)
        if dataclasses.is_dataclass(value):
            _flatten(value, f"{prefix}{name}.", out)
        elif isinstance(value, enum.Enum):
            out[prefix + name] = value.value
        elif isinstance(value, tuple):
            out[prefix + name] = list(to_edge(obj, name, value))
        else:
            out[prefix + name] = value
