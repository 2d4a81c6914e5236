"""``fuzzynav convert IN OUT``: a rule base from one format to another, by extension.

Formats: our YAML (``.yaml``, ``.yml``), fuzzylite FLL (``.fll``), MATLAB FIS (``.fis``),
IEC 61131-7 FCL (``.fcl``). Reading validates like ``fuzzynav check`` (problems as
FILE:LINE:COL, reading and building problems together); what the target format cannot
hold is listed, all of it, and nothing is written (exit 1). ``--lossy`` writes it anyway
as near as the format allows and lists each loss (``warning: lossy: ...``): a source or
``relative_to`` kept as text, FIS's default the middle of the range with the difference, a
gaussian into FCL as points with the largest error. Warnings go to stderr.
"""

from __future__ import annotations

from pathlib import Path

import click

__all__ = ["convert"]


@click.command()
@click.argument("source", metavar="IN", type=click.Path(dir_okay=False))
@click.argument("target", metavar="OUT", type=click.Path(dir_okay=False))
@click.option("--lossy", is_flag=True,
              help="Convert what the format cannot hold anyway, listing each loss.")
def convert(source: str, target: str, lossy: bool) -> None:
    """Convert rule base IN to OUT; formats by extension (.yaml .yml .fll .fis .fcl)."""
    from fuzzynav.errors import ParameterError
    from fuzzynav.rulebase.interchange import format_of, read_any, write_any

    for name, path in (("IN", source), ("OUT", target)):
        try:
            format_of(path)
        except ParameterError as exc:
            raise click.BadParameter(str(exc), param_hint=name) from None
    if Path(source).resolve() == Path(target).resolve():
        raise click.BadParameter("OUT is IN: write to another file", param_hint="OUT")
    try:
        rb, warnings = read_any(source)
    except OSError as exc:
        raise click.FileError(source, hint=exc.strerror or str(exc)) from None
    for warning in warnings:
        click.echo(f"warning: {warning}", err=True)
    try:
        written = write_any(rb, target, header=f"converted from {Path(source).name} by "
                                                "fuzzynav convert", lossy=lossy)
    except OSError as exc:
        raise click.FileError(target, hint=exc.strerror or str(exc)) from None
    for warning in written:
        click.echo(f"warning: {warning}", err=True)
    click.echo(f"wrote {target}")
