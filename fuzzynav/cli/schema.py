"""``fuzzynav schema rulebase``: print the JSON Schema of a file format, for editors.

Save it, or point the YAML language server at the copy shipped in the package, with the
modeline ``# yaml-language-server: $schema=<path or URL>`` on the first line of the file.
"""

from __future__ import annotations

import click

__all__ = ["schema"]

_KINDS = ("rulebase",)


@click.command()
@click.argument("kind", type=click.Choice(_KINDS), metavar="KIND")
def schema(kind: str) -> None:
    """Print the JSON Schema of KIND files (rulebase) on stdout."""
    from fuzzynav.rulebase.schema import rulebase_schema_json

    click.echo(rulebase_schema_json(), nl=False)
