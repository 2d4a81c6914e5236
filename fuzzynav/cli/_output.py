"""What every simulating command does at its end: write OUT, then exit 130 if interrupted."""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import click

if TYPE_CHECKING:
    from fuzzynav.sim.loop import Outcome

__all__ = ["INTERRUPTED_EXIT", "exit_if_interrupted", "note_clipped", "write_run",
           "write_text_output"]

INTERRUPTED_EXIT = 130  # as a shell reports a process stopped by Ctrl-C (128 + SIGINT)


class _Trace(Protocol):
    def write_parquet(self, path: str | Path) -> None: ...


def write_run(out: Path, summary: Mapping[str, Any], trace: _Trace,
              draw: Callable[[], None] | None = None) -> None:
    """OUT/summary.json (rounded for reading: `fuzzynav.cli._numbers`) and OUT/trace.parquet
    (full precision), then ``draw()`` (the plots, into OUT).

    A directory or file that cannot be written is a `ParameterError` (exit 1).
    """
    from fuzzynav.cli._numbers import edge_rounded
    from fuzzynav.errors import ParameterError

    try:
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").write_text(json.dumps(edge_rounded(summary), indent=2) + "\n",
                                          encoding="utf-8")
        trace.write_parquet(out / "trace.parquet")
        if draw is not None:
            draw()
    except OSError as exc:
        raise ParameterError(f"cannot write to {out}: {exc.strerror or exc}") from None


def exit_if_interrupted(outcome: Outcome) -> None:
    """After Ctrl-C (files written for the part that ran): say so, and exit 130."""
    from fuzzynav.sim.loop import Outcome

    if outcome is Outcome.INTERRUPTED:
        click.echo("interrupted: wrote what was simulated", err=True)
        raise click.exceptions.Exit(INTERRUPTED_EXIT)


def note_clipped(summary: Mapping[str, Any], *, quiet: bool) -> None:
    """Unless ``quiet``, one note on stderr when commands were clipped to the preset limits."""
    n = summary.get("clipped_commands", 0)
    if quiet or not n:
        return
    limits = summary["command_limits"]
    click.echo(f"note: {n} of {summary['steps']} commands "
               f"({100 * summary['clipped_fraction']:.1f} %) asked for more than the preset "
               f"limits (v_max_m_s {limits['v_max_m_s']:g} m/s, psidot_max_rad_s "
               f"{limits['psidot_max_rad_s']:g} rad/s) and were clipped to them "
               f"(summary.json: clipped_commands)", err=True)


def write_text_output(path: str, text: str) -> None:
    """``text`` to the file ``path``, or to stdout for ``-`` (as every --output takes it).

    A file that cannot be written is a click `FileError` (exit 1).
    """
    if path == "-":
        click.echo(text, nl=False)
        return
    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise click.FileError(path, hint=exc.strerror or str(exc)) from None
