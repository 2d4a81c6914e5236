"""``fuzzynav keys``: every ``--set KEY=VALUE`` key, its default, unit and valid values.

The same list is in ``run --help`` (and ``teleop``, ``track``) and in README (``--markdown``
prints that table). Python: `fuzzynav.settable_keys`.
"""

from __future__ import annotations

import json
from dataclasses import asdict

import click

__all__ = ["keys"]


@click.command()
@click.option("--json", "as_json", is_flag=True, help="Print a JSON list of objects.")
@click.option("--markdown", is_flag=True, help="Print README's Markdown table.")
def keys(as_json: bool, markdown: bool) -> None:
    """List the run parameters --set takes (run, teleop, track) and sweep overrides."""
    if as_json and markdown:
        raise click.UsageError("give --json or --markdown, not both")
    from fuzzynav.sim.keys import keys_markdown, settable_keys

    listed = settable_keys()
    if as_json:
        click.echo(json.dumps([asdict(k) for k in listed], indent=2))
    elif markdown:
        click.echo(keys_markdown(), nl=False)
    else:
        width = max(len(k.key) for k in listed)
        for k in listed:
            unit = f" [{k.unit}]" if k.unit else ""
            click.echo(f"{k.key:<{width}}  {k.default_text()}{unit}  ({k.valid})  {k.help}"
                       + ("" if "track" in k.commands else "  (run, teleop)"))
