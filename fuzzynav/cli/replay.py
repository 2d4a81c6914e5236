"""``fuzzynav replay LOG --output OUT.csv``: run a rule base over a run's or a robot's readings.

LOG is a run directory (or its trace.parquet), or a robot log (CSV or Parquet: ``time_s``,
``sonar_00_m`` .. ``sonar_23_m``, and ``est_x_m``, ``est_y_m``, ``est_psi_rad`` when the rule
base uses the goal); see `fuzzynav.sim.replay`. OUT.csv: one row per inference, ``time_s``,
``in_*``, ``out_*``, ``no_rule_*``, ``clipped_*`` (true/false), ``rule_1..3``,
``strength_1..3`` and ``fired`` (the rules that fired, strongest first, space-separated);
numbers in shortest round-trip form (``float(text) == value``).
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

if TYPE_CHECKING:
    from fuzzynav.sim.replay import ReplayResult

__all__ = ["replay", "write_replay_csv"]


@click.command()
@click.argument("log", type=click.Path())
@click.option("--rulebase", "rulebase_file", type=click.Path(dir_okay=False),
              help="Rule base to run (default: the run's own; required for a robot log).")
@click.option("--mode", type=click.Choice(["board", "float"]),
              help="Arithmetic (default: the run's, else the rule base's own).")
@click.option("--set", "sets", multiple=True, metavar="KEY=VALUE",
              help="goal=X,Y (the goal [m], default: the run's), or NAME=VALUE for a named "
                   "input (repeatable).")
@click.option("--max-range", "max_range_m", type=click.FloatRange(min=0, min_open=True),
              default=None, help="Robot log: the sonar's maximum range [m] (no echo; "
                                 "default 10.7).")
@click.option("--output", "output_csv", required=True, type=click.Path(dir_okay=False),
              help="CSV to write, one row per inference.")
def replay(log: str, *, rulebase_file: str | None, mode: str | None, sets: tuple[str, ...],
           max_range_m: float | None, output_csv: str) -> None:
    """Run a rule base over the readings of LOG at its inference instants."""
    from fuzzynav.sim.replay import replay as run_replay

    goal, named = _parse_sets(sets)
    result = run_replay(log, rulebase_file, mode=mode, goal=goal, named_inputs=named,
                        max_range_m=max_range_m)
    try:
        write_replay_csv(result, output_csv)
    except OSError as exc:
        raise click.FileError(output_csv, hint=exc.strerror or str(exc)) from None
    click.echo(f"{result.rulebase} ({result.mode.value}): {result.rows} inferences -> "
               f"{output_csv}")


def _parse_sets(sets: tuple[str, ...]) -> tuple[tuple[float, float] | None, dict[str, float]]:
    goal: tuple[float, float] | None = None
    named: dict[str, float] = {}
    for item in sets:
        key, sep, text = item.partition("=")
        key = key.strip()
        try:
            numbers = [float(v) for v in text.split(",")] if sep else []
        except ValueError:
            numbers = []
        if key == "goal" and len(numbers) == 2:
            goal = (numbers[0], numbers[1])
        elif key and key != "goal" and len(numbers) == 1:
            named[key] = numbers[0]
        else:
            want = "goal=X,Y" if key == "goal" else "NAME=VALUE (a number)"
            raise click.BadParameter(f"expected {want}, but got {item!r}", param_hint="--set")
    return goal, named


def _cell(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write_replay_csv(result: ReplayResult, path: str | Path) -> None:
    """The replay's rows as CSV (module docstring)."""
    names = list(result.columns)
    columns = [result.columns[n].tolist() for n in names]
    with Path(path).open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(names)
        for r in range(result.rows):
            writer.writerow([_cell(c[r]) for c in columns])
