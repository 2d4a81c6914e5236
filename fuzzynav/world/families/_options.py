"""The options of a world family: declared with their range, checked all at once."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from fuzzynav.errors import ParameterError, did_you_mean

__all__ = ["Option", "parse_value", "resolve_options"]


@dataclass(frozen=True)
class Option:
    """One option: a number in [low, high] (whole for ``integer``) or one of ``choices``."""

    name: str
    default: float | int | str
    help: str
    low: float = -math.inf
    high: float = math.inf
    integer: bool = False
    choices: tuple[str, ...] = ()

    def describe(self) -> str:
        """``name`` (default, range): help: for --help and README."""
        allowed = ("|".join(self.choices) if self.choices
                   else f"{_fmt(self.low)}..{_fmt(self.high)}")
        return f"{self.name}={_fmt(self.default)} ({allowed}): {self.help}"

    def check(self, value: Any) -> tuple[Any, str]:
        """(the value in its type, "") or (None, why it is refused)."""
        if self.choices:
            if isinstance(value, str) and value in self.choices:
                return value, ""
            hint = did_you_mean(value, self.choices) if isinstance(value, str) else ""
            return None, (f"expected one of {', '.join(self.choices)}, but got "
                          f"{value!r}{hint}")
        if isinstance(value, bool) or not isinstance(value, int | float) \
                or not math.isfinite(value):
            return None, f"expected a number in [{_fmt(self.low)}, {_fmt(self.high)}], " \
                         f"but got {value!r}"
        if self.integer and not float(value).is_integer():
            return None, f"expected a whole number, but got {value!r}"
        if not self.low <= value <= self.high:
            return None, f"expected a number in [{_fmt(self.low)}, {_fmt(self.high)}], " \
                         f"but got {_fmt(value)}"
        return (int(value) if self.integer else float(value)), ""


def resolve_options(family: str, declared: Sequence[Option],
                    given: Mapping[str, Any]) -> dict[str, Any]:
    """Every option of ``family``: the given ones checked, the rest their defaults.
    `ParameterError` naming every unknown or refused option at once."""
    by_name = {o.name: o for o in declared}
    values: dict[str, Any] = {o.name: o.default for o in declared}
    problems = []
    for key, value in given.items():
        option = by_name.get(key)
        if option is None:
            problems.append(f"unknown option '{key}'{did_you_mean(key, list(by_name))} "
                            f"(options of {family}: {', '.join(by_name) or 'none'})")
            continue
        checked, why = option.check(value)
        if why:
            problems.append(f"option '{key}': {why}")
        else:
            values[key] = checked
    if problems:
        raise ParameterError(f"world family '{family}': " + "; ".join(problems))
    return values


def parse_value(text: str) -> float | int | str:
    """A ``--set`` value: a number when it reads as one, else the word."""
    try:
        return int(text)
    except ValueError:
        pass
    try:
        value = float(text)
    except ValueError:
        return text.strip()
    return value


def _fmt(value: Any) -> str:
    if isinstance(value, float) and value.is_integer() and math.isfinite(value):
        return str(int(value))
    return str(value)
