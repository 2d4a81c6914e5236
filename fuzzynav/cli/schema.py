"""``fuzzynav schema KIND``: print the JSON Schema of a file format, for editors.

KIND is one of `fuzzynav.batch.schemas.SCHEMAS` (rulebase, world, viapoints, sweep, ...).
Save it, or point the YAML language server at the copy shipped in the package (rule bases:
fuzzynav/data/rulebase.schema.json), with the modeline
``# yaml-language-server: $schema=<path or URL>`` on the first line of the file.
"""

from __future__ import annotations

import json

import click

from fuzzynav.batch.schemas import SCHEMAS

__all__ = ["schema"]


@click.command()
@click.argument("kind", type=click.Choice(list(SCHEMAS)), metavar="KIND")
def schema(kind: str) -> None:
    """Print the JSON Schema of KIND files (rulebase, world, viapoints, sweep, calibration,
    suite, tune: a tune SPEC, map: a ROS map_server YAML for `world from-map`) on stdout."""
    from fuzzynav.batch.schemas import file_schema

    click.echo(json.dumps(file_schema(kind), indent=2))
