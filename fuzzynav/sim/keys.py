"""Every key `RunConfig.with_overrides` takes (``--set KEY=VALUE``, sweep ``overrides``).

`settable_keys()` walks a default `RunConfig` and gives one `SettableKey` a leaf: its default
(edge form: degrees where the name has no unit), unit, valid values (`fuzzynav.sim.keyspec`)
and meaning, and the commands that take it. ``fuzzynav keys`` prints it; README's table is
`keys_markdown()` (a test keeps them equal).
"""

from __future__ import annotations

import dataclasses
import enum
import types
import typing
from dataclasses import dataclass
from typing import Any

from fuzzynav.sim import runconfig
from fuzzynav.sim.keyspec import FieldSpec, spec_of, to_edge
from fuzzynav.sim.runconfig import RunConfig

__all__ = ["TRACK_KEYS", "SettableKey", "keys_markdown", "settable_keys"]

#: What ``fuzzynav track`` takes of them (it has no world, sonar or rule base).
TRACK_KEYS = ("duration_s", "platform.")


@dataclass(frozen=True)
class SettableKey:
    """One run parameter as the edge sees it (``default`` as ``--set`` would write it)."""

    key: str
    kind: str          # number, integer, 3 numbers, choice, true/false, point
    unit: str
    default: Any
    valid: str
    help: str
    commands: tuple[str, ...]

    def default_text(self) -> str:
        """The default as ``--set`` takes it (``1,2,90``, ``true``, ``null``)."""
        value = self.default
        if isinstance(value, list | tuple):
            return ",".join(_text(v) for v in value)
        return _text(value)


def settable_keys() -> list[SettableKey]:
    """Every key of a default `RunConfig`, in its order (module docstring)."""
    out: list[SettableKey] = []
    _walk(RunConfig(), "", out, unset=False)
    return out


def keys_markdown() -> str:
    """The key list as README's Markdown table."""
    lines = ["| key | default | unit | valid | what it is | commands |",
             "|---|---|---|---|---|---|"]
    for k in settable_keys():
        valid = k.valid.replace("|", "\\|")
        lines.append(f"| `{k.key}` | `{k.default_text()}` | {k.unit} | {valid} | "
                     f"{k.help} | {', '.join(k.commands)} |")
    return "\n".join(lines) + "\n"


def _walk(obj: Any, prefix: str, out: list[SettableKey], *, unset: bool) -> None:
    for f in dataclasses.fields(obj):
        if not f.init or f.name.startswith("_"):
            continue
        key = prefix + f.name
        value = getattr(obj, f.name)
        group = runconfig._unset_group(obj, f.name) if value is None else None
        if dataclasses.is_dataclass(value) or group is not None:
            _walk(value if group is None else group, key + ".", out,
                  unset=unset or group is not None)
            continue
        out.append(_key(key, obj, f.name, unset=unset))


def _key(key: str, owner: Any, name: str, *, unset: bool) -> SettableKey:
    spec = spec_of(owner, name)
    if spec is None:
        raise RuntimeError(f"run parameter '{key}' has no FieldSpec in "
                           f"fuzzynav.sim.keyspec.FIELD_SPECS: add one")
    value = getattr(owner, name)
    kind, valid = _kind(typing.get_type_hints(type(owner))[name], spec)
    default = "nominal" if unset else to_edge(owner, name, value)
    if isinstance(default, enum.Enum):
        default = default.value
    elif isinstance(default, tuple):
        default = list(default)
    commands = ("run", "teleop", "track") if key.startswith(TRACK_KEYS) else ("run", "teleop")
    return SettableKey(key, kind, spec.unit, default, valid, spec.help, commands)


def _kind(hint: Any, spec: FieldSpec) -> tuple[str, str]:
    """What a key takes, from its field's type: (kind, valid values in words)."""
    union = typing.get_origin(hint) in (typing.Union, types.UnionType)
    kinds = [t for t in typing.get_args(hint) if t is not type(None)] if union else [hint]
    enums = [t for t in kinds if isinstance(t, type) and issubclass(t, enum.Enum)]
    if enums:
        null = " | null" if spec.nullable else ""
        return "choice", " | ".join(str(m.value) for m in enums[0]) + null
    if bool in kinds:
        return "true/false", "true | false"
    if spec.elements:
        return ",".join(spec.elements), spec.valid()
    if any(typing.get_origin(t) is tuple for t in kinds):
        return "3 numbers (or one for all)", spec.valid()
    return ("integer" if int in kinds and float not in kinds else "number"), spec.valid()


def _text(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    return f"{value:g}" if isinstance(value, float) else str(value)

