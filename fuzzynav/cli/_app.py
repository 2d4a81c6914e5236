"""The click group and the mapping from our exceptions to exit codes."""

from __future__ import annotations

import sys
from typing import IO, Any

import click

from fuzzynav.errors import FuzzyNavError, InputFileError


class UserError(click.ClickException):
    """A FuzzyNavError on its way out: printed without traceback, exit status 1."""

    exit_code = 1

    def __init__(self, error: FuzzyNavError) -> None:
        super().__init__(str(error))
        self.error = error

    def show(self, file: IO[Any] | None = None) -> None:
        err: IO[Any] = sys.stderr if file is None else file
        if isinstance(self.error, InputFileError):
            for problem in self.error.problems:
                click.echo(str(problem), file=err)
            files = sorted({p.file for p in self.error.problems})
            n = len(self.error.problems)
            click.echo(f"Error: {n} problem{'s' if n != 1 else ''} in {', '.join(files)}",
                       file=err)
        else:
            click.echo(f"Error: {self.format_message()}", file=err)


class FuzzyNavGroup(click.Group):
    """A group whose commands turn FuzzyNavError into a clean exit 1."""

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except FuzzyNavError as exc:
            raise UserError(exc) from exc


def _print_version(ctx: click.Context, _param: click.Parameter, value: bool) -> None:
    if not value or ctx.resilient_parsing:
        return
    from importlib.metadata import PackageNotFoundError, version

    from fuzzynav.sensors import RAY_CASTER  # imported here: numpy and shapely come with it

    try:
        release = version("fuzzynav")
    except PackageNotFoundError:  # a source tree used without installing it
        release = "(not installed)"
    caster = "compiled (C)" if RAY_CASTER == "c" else "numpy (the C extension was not built)"
    click.echo(f"fuzzynav {release}, ray caster: {caster}")
    ctx.exit()


@click.group(cls=FuzzyNavGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--version", is_flag=True, expose_value=False, is_eager=True,
              callback=_print_version, help="Show the version and which ray caster runs.")
def main() -> None:
    """Fuzzy-logic navigation for omnidirectional platforms (after Pin & Killough, 1994)."""
