"""The scripted joystick of the paper's teleoperation mode: a CSV of body commands over time.

A file has a header naming the columns ``t, vx, vy, psidot`` (any order) and one joystick
reading a row: time [s], Vx and Vy [m/s] in the platform frame, ψ̇ [rad/s]. A column
``psidot_deg`` [deg/s] may stand instead of ``psidot``. Blank lines and lines starting with
``#`` are skipped; times must start at or after 0 and increase strictly. Every problem of a
file is reported at once, as ``FILE:LINE:COL: column: message``.

The platform holds each reading until the next one (zero-order hold, sampled at its loop
instants); before the first reading the command is zero. The platform's own saturation
(w_max) limits what a reading can ask for.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.errors import ParameterError, PathFileError, Problem, did_you_mean
from fuzzynav.robot.platform import Platform
from fuzzynav.robot.trace import PlatformTrace

__all__ = ["JoystickScript", "drive_platform", "read_joystick_csv"]

_REQUIRED = ("t", "vx", "vy")
_RATE_COLUMNS = ("psidot", "psidot_deg")
_KNOWN = (*_REQUIRED, *_RATE_COLUMNS)


@dataclass(frozen=True)
class JoystickScript:
    """Joystick readings: times (n,) [s] and body commands (n, 3) (Vx, Vy [m/s], ψ̇ [rad/s])."""

    times_s: FloatArray
    commands: FloatArray

    def __post_init__(self) -> None:
        t = np.asarray(self.times_s, dtype=np.float64)
        c = np.asarray(self.commands, dtype=np.float64)
        if t.ndim != 1 or c.shape != (t.size, 3) or t.size == 0:
            raise ParameterError(f"expected times (n,) and commands (n, 3) with n >= 1, but got "
                                 f"{t.shape} and {c.shape}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(c))):
            raise ParameterError("expected finite times and commands")
        if t[0] < 0.0 or np.any(np.diff(t) <= 0.0):
            raise ParameterError("times_s: expected times >= 0 that increase strictly")
        object.__setattr__(self, "times_s", t)
        object.__setattr__(self, "commands", c)

    def command_at(self, t_s: float) -> tuple[float, float, float]:
        """The reading held at time ``t_s`` (zeros before the first reading)."""
        i = bisect_right(self.times_s.tolist(), t_s) - 1
        if i < 0:
            return (0.0, 0.0, 0.0)
        vx, vy, rate = self.commands[i]
        return (float(vx), float(vy), float(rate))


def drive_platform(
    platform: Platform, script: JoystickScript, duration_s: float,
    *, trace: PlatformTrace | None = None,
) -> int:
    """Step ``platform`` for ``duration_s`` seconds under ``script``; returns the cycles run.

    At each loop instant t_k = k h (script time counts from this call) the reading held at
    t_k is sent as the body command. ``trace`` (if given) records every cycle.
    """
    if not (math.isfinite(duration_s) and duration_s >= 0.0):
        raise ParameterError(f"duration_s: expected a finite time >= 0, but got {duration_s}")
    period = platform.params.loop_period_s
    cycles = round(duration_s / period)
    times = script.times_s.tolist()
    rows = script.commands.tolist()
    at = -1  # index of the reading in force
    step = platform.step
    for k in range(cycles):
        t = k * period + 1e-9 * period  # a reading stamped t_k applies at t_k despite rounding
        while at + 1 < len(times) and times[at + 1] <= t:
            at += 1
        if at < 0:
            step(0.0, 0.0, 0.0)
        else:
            step(*rows[at])
        if trace is not None:
            trace.record()
    return cycles


def read_joystick_csv(path: str | Path) -> JoystickScript:
    """Read a joystick script (module docstring); raises PathFileError with every problem."""
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise PathFileError([Problem(name, None, None, "", "no such file")]) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise PathFileError([Problem(name, None, None, "", f"cannot read file: {exc}")]) from None
    lines = [(n, line) for n, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise PathFileError([Problem(name, 1, 1, "", "expected a header 't,vx,vy,psidot', "
                                     "but the file is empty")])
    header_no, header = lines[0]
    columns, problems = _header(name, header_no, header)
    if problems:
        raise PathFileError(problems)
    rows: list[list[float]] = []
    for line_no, line in lines[1:]:
        rows.append(_row(name, line_no, line, columns, problems))
    if not rows:
        problems.append(Problem(name, header_no, 1, "", "expected at least one joystick "
                                "reading after the header, but got none"))
    problems += _time_problems(name, lines[1:], columns, rows)
    if problems:
        raise PathFileError(problems)
    table = np.array(rows, dtype=np.float64)
    return JoystickScript(times_s=table[:, 0].copy(), commands=table[:, 1:].copy())


def _fields(line: str) -> list[tuple[int, str]]:
    """Split on commas: (1-based column of the field's first non-blank, stripped text)."""
    out, start = [], 0
    for part in line.split(","):
        lead = len(part) - len(part.lstrip())
        out.append((start + lead + 1, part.strip()))
        start += len(part) + 1
    return out


def _header(file: str, line_no: int, line: str) -> tuple[list[str], list[Problem]]:
    fields = _fields(line)
    columns = [text for _, text in fields]
    problems = [Problem(file, line_no, col, text, f"unknown column '{text}'; expected "
                        f"{', '.join(_KNOWN)}" + did_you_mean(text, _KNOWN))
                for col, text in fields if text not in _KNOWN]
    problems += [Problem(file, line_no, 1, "", f"missing column '{c}'")
                 for c in _REQUIRED if c not in columns]
    rates = [c for c in _RATE_COLUMNS if c in columns]
    if len(rates) != 1 and not [p for p in problems if p.key_path in _KNOWN]:
        found = " and ".join(f"'{c}'" for c in rates) or "neither"
        problems.append(Problem(file, line_no, 1, "", "expected exactly one of the columns "
                                f"'psidot' [rad/s] or 'psidot_deg' [deg/s], but got {found}"))
    problems += [Problem(file, line_no, 1, c, f"column '{c}' appears more than once")
                 for c in _KNOWN if columns.count(c) > 1]
    return columns, problems


def _row(file: str, line_no: int, line: str, columns: list[str],
         problems: list[Problem]) -> list[float]:
    """(t, vx, vy, psidot [rad/s]) of one line; its problems go to ``problems``."""
    fields = _fields(line)
    if len(fields) != len(columns):
        problems.append(Problem(file, line_no, 1, "", f"expected {len(columns)} fields, "
                                f"but got {len(fields)}"))
        return [math.nan] * 4
    values: dict[str, float] = {}
    for (col, text), column in zip(fields, columns, strict=True):
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            problems.append(Problem(file, line_no, col, column,
                                    f"expected a finite number, but got '{text}'"))
        values[column] = value
    rate = values["psidot"] if "psidot" in values else math.radians(values["psidot_deg"])
    return [values["t"], values["vx"], values["vy"], rate]


def _time_problems(file: str, lines: list[tuple[int, str]], columns: list[str],
                   rows: list[list[float]]) -> list[Problem]:
    col_index = columns.index("t")
    problems, previous = [], -math.inf
    for (line_no, line), row in zip(lines, rows, strict=True):
        t = row[0]
        if not math.isfinite(t):
            continue
        col = _fields(line)[col_index][0] if len(_fields(line)) == len(columns) else 1
        if t < 0.0:
            problems.append(Problem(file, line_no, col, "t", f"expected a time >= 0 s, "
                                    f"but got {t:g}"))
        elif t <= previous:
            problems.append(Problem(file, line_no, col, "t", "expected times that increase "
                                    f"strictly, but got {t:g} after {previous:g}"))
        previous = max(previous, t)
    return problems
