"""``fuzzynav fmt RULEBASE...``: rewrite rule bases in canonical form, keeping comments.

``--check`` writes nothing and exits 1 when any file would change (for CI and pre-commit);
``--diff`` writes nothing either and prints a unified diff of the changes, alone on stdout
(the lines saying what would change go to stderr), so that it can go to ``patch``; like
black and ruff, it exits 0 unless ``--check`` is given too. See `fuzzynav.rulebase.fmt` for
the canonical form. A file with problems is not touched: its problems are listed, exit 1.
"""

from __future__ import annotations

import difflib
from pathlib import Path
from typing import TYPE_CHECKING

import click

if TYPE_CHECKING:
    from fuzzynav.errors import Problem

__all__ = ["fmt"]


@click.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--check", "check_only", is_flag=True,
              help="Change nothing; exit 1 if any file would be reformatted.")
@click.option("--diff", "show_diff", is_flag=True,
              help="Change nothing; print a diff of what would change.")
@click.option("--upgrade", is_flag=True,
              help="Also rewrite keys of earlier file versions (board.inputs_per_rule -> "
                   "inputs_per_chip, ...), raising board.chips to what the rules take.")
def fmt(files: tuple[str, ...], check_only: bool, show_diff: bool, upgrade: bool) -> None:
    """Rewrite rule-base FILES in canonical form (key order, rule spacing, flow terms)."""
    from fuzzynav.errors import RuleBaseError
    from fuzzynav.rulebase.fmt import format_file
    from fuzzynav.rulebase.upgrade import upgrade_file

    changed = 0
    problems: list[Problem] = []
    for file in files:
        try:
            if upgrade:
                original, canonical, notes = upgrade_file(file)
                for note in notes:
                    click.echo(f"{file}: {note}", err=show_diff)
            else:
                original, canonical = format_file(file)
        except OSError as exc:
            raise click.FileError(file, hint=exc.strerror or str(exc)) from None
        except RuleBaseError as exc:
            problems.extend(exc.problems)
            continue
        if original == canonical:
            click.echo(f"{file}: already formatted", err=show_diff)
            continue
        changed += 1
        if show_diff:
            click.echo("".join(difflib.unified_diff(
                original.splitlines(keepends=True), canonical.splitlines(keepends=True),
                fromfile=file, tofile=f"{file} (formatted)")), nl=False)
        if check_only or show_diff:
            click.echo(f"{file}: would be reformatted", err=show_diff)
        else:
            Path(file).write_text(canonical, encoding="utf-8")
            click.echo(f"{file}: reformatted")
    if problems:
        raise RuleBaseError(problems)
    if check_only and changed:
        raise click.exceptions.Exit(1)
