"""``fuzzynav infer``: run a rule base on one row (``--set``, JSON out) or a CSV file.

CSV in: a header row, one column per rule-base input (named after it; other columns are
ignored). CSV out: the inputs, one column per output, then ``no_rule_fired`` (outputs that
took their default), ``clipped`` (inputs clipped to their range), both space-separated
names, and ``strongest_rule`` (its index, -1 when none fired); rows in input order.
Numbers are written in Python's shortest round-trip form: ``float(text) == value``.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import IO, TYPE_CHECKING

import click

if TYPE_CHECKING:
    from fuzzynav._types import FloatArray
    from fuzzynav.errors import Problem
    from fuzzynav.fuzzy.engine import Engine
    from fuzzynav.fuzzy.result import BatchResult

__all__ = ["infer"]

_MAX_CELL_PROBLEMS = 20   # then "... and N more": a broken file need not print every cell


@click.command()
@click.argument("rulebase", type=click.Path(dir_okay=False))
@click.option("--mode", type=click.Choice(["board", "float"]), default=None,
              help="Arithmetic (default: the rule base's engine.mode).")
@click.option("--set", "assignments", multiple=True, metavar="NAME=VALUE",
              help="An input value; repeat for every input. Prints JSON.")
@click.option("--input", "input_csv", type=click.Path(dir_okay=False), default=None,
              help="CSV of input rows (a column per input).")
@click.option("--output", "output_csv", type=click.Path(dir_okay=False), default=None,
              help="CSV to write: inputs, outputs and flags per row.")
def infer(rulebase: str, mode: str | None, assignments: tuple[str, ...],
          input_csv: str | None, output_csv: str | None) -> None:
    """Infer the outputs of RULEBASE for --set values (JSON) or a CSV of rows."""
    files = _csv_files(assignments, input_csv, output_csv)
    values = _parse_assignments(assignments)
    from fuzzynav.rulebase.loader import load_rulebase

    engine = load_rulebase(rulebase).engine(mode)
    if files is None:
        result = engine.infer(values)
        summary = {"rulebase": engine.rulebase.name, **result.to_dict()}
        click.echo(json.dumps(summary, indent=2, allow_nan=False))
        return
    columns = read_input_csv(files[0], engine.input_names)
    batch = engine.infer_batch(columns)
    try:
        write_output_csv(files[1], engine, columns, batch)
    except OSError as exc:
        raise click.FileError(files[1], hint=exc.strerror or str(exc)) from None


def _csv_files(assignments: Sequence[str], input_csv: str | None,
               output_csv: str | None) -> tuple[str, str] | None:
    """(IN.csv, OUT.csv) for a CSV run, None for --set; a usage error for anything else."""
    if assignments:
        if input_csv or output_csv:
            raise click.UsageError("give either --set NAME=VALUE ... or --input/--output, "
                                   "not both")
        return None
    if input_csv and output_csv:
        return input_csv, output_csv
    if input_csv or output_csv:
        raise click.UsageError("--input IN.csv and --output OUT.csv go together")
    raise click.UsageError("give --set NAME=VALUE for each input, or --input IN.csv "
                           "--output OUT.csv")


def _parse_assignments(assignments: Sequence[str]) -> dict[str, float]:
    values: dict[str, float] = {}
    for text in assignments:
        name, sep, value = text.partition("=")
        name = name.strip()
        if not sep or not name:
            raise click.BadParameter(f"expected NAME=VALUE, but got '{text}'",
                                     param_hint="--set")
        try:
            number = float(value)
        except ValueError:
            raise click.BadParameter(f"{name}: expected a number, but got '{value}'",
                                     param_hint="--set") from None
        if not math.isfinite(number):
            raise click.BadParameter(f"{name}: expected a finite number, but got '{value}'",
                                     param_hint="--set")
        if name in values:
            raise click.BadParameter(f"{name} is set twice", param_hint="--set")
        values[name] = number
    return values


# ---------------------------------------------------------------- CSV


def read_input_csv(path: str, names: Sequence[str]) -> dict[str, FloatArray]:
    """The columns ``names`` of a CSV file as float arrays; `PathFileError` on problems."""
    import numpy as np

    from fuzzynav.errors import PathFileError, Problem

    try:
        with Path(path).open(newline="", encoding="utf-8") as handle:
            rows = [(n, row) for n, row in _numbered(handle) if row]
    except FileNotFoundError:
        raise PathFileError([Problem(path, None, None, "", "no such file")]) from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise PathFileError([Problem(path, None, None, "", f"cannot read CSV: {exc}")]) from None
    if not rows:
        raise PathFileError([Problem(path, None, None, "", "expected a header row naming the "
                                     f"inputs ({', '.join(names)}), but the file is empty")])
    header = [h.strip() for h in rows[0][1]]
    problems = _header_problems(path, rows[0][0], header, names)
    if problems:
        raise PathFileError(problems)
    index = {name: header.index(name) for name in names}
    data = rows[1:]
    columns = {name: np.empty(len(data)) for name in names}
    cells: list[Problem] = []
    for r, (line, row) in enumerate(data):
        for name, k in index.items():
            columns[name][r], wrong = _cell(row, k)
            if wrong:
                cells.append(Problem(path, line, None, name, f"row {r + 1}: {wrong}"))
    if cells:
        raise PathFileError(_trimmed(cells))
    return columns


def _numbered(handle: IO[str]) -> list[tuple[int, list[str]]]:
    """Rows with the line each starts on (quoted cells may span lines)."""
    reader = csv.reader(handle)
    out = []
    start = 1
    for row in reader:
        out.append((start, row))
        start = reader.line_num + 1
    return out


def _header_problems(path: str, line: int, header: list[str],
                     names: Sequence[str]) -> list[Problem]:
    from fuzzynav.errors import Problem, did_you_mean

    problems = []
    for name in names:
        if name not in header:
            others = [h for h in header if h not in names]
            hint = did_you_mean(name, others)
            problems.append(Problem(path, line, None, "header",
                                    f"missing column '{name}'{hint}; the rule base's inputs "
                                    f"are: {', '.join(names)}"))
        elif header.count(name) > 1:
            problems.append(Problem(path, line, None, "header",
                                    f"column '{name}' appears {header.count(name)} times"))
    return problems


def _cell(cells: list[str], k: int) -> tuple[float, str]:
    """Cell ``k`` of a row as a float, or NaN and what is wrong with it."""
    if k >= len(cells):
        return math.nan, f"missing cell (the row ends after {len(cells)} of them)"
    text = cells[k].strip()
    try:
        value = float(text)
    except ValueError:
        found = f"'{text}'" if text else "an empty cell"
        return math.nan, f"expected a number, but got {found}"
    if not math.isfinite(value):
        return value, f"expected a finite number, but got '{text}'"
    return value, ""


def _trimmed(problems: list[Problem]) -> list[Problem]:
    from fuzzynav.errors import Problem

    if len(problems) <= _MAX_CELL_PROBLEMS:
        return problems
    rest = len(problems) - _MAX_CELL_PROBLEMS
    last = problems[_MAX_CELL_PROBLEMS - 1]
    return [*problems[:_MAX_CELL_PROBLEMS],
            Problem(last.file, last.line, None, "", f"... and {rest} more bad cells")]


def write_output_csv(path: str, engine: Engine, columns: dict[str, FloatArray],
                     out: BatchResult) -> None:
    """Inputs, outputs and flags per row, numbers in shortest round-trip form."""
    ins, outs = engine.input_names, engine.output_names
    in_cols = [columns[n].tolist() for n in ins]
    out_cols = [out.outputs[n].tolist() for n in outs]
    no_rule = [out.no_rule_fired[n].tolist() for n in outs]
    clipped = [out.clipped[n].tolist() for n in ins]
    strongest = out.strongest_rule.tolist()
    with Path(path).open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow([*ins, *outs, "no_rule_fired", "clipped", "strongest_rule"])
        for r in range(out.n_rows):
            writer.writerow([
                *(repr(float(c[r])) for c in in_cols),
                *(repr(float(c[r])) for c in out_cols),
                " ".join(n for n, f in zip(outs, no_rule, strict=True) if f[r]),
                " ".join(n for n, f in zip(ins, clipped, strict=True) if f[r]),
                strongest[r]])
