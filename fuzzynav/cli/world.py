"""``fuzzynav world random``: write a random world (seeded, start and goal connected)."""

from __future__ import annotations

from pathlib import Path

import click

from fuzzynav.cli._output import write_text_output

__all__ = ["world"]


@click.group()
def world() -> None:
    """Make worlds."""


@world.command("random")
@click.option("--seed", type=int, required=True, help="Seed: the same seed, the same file.")
@click.option("--obstacles", type=click.IntRange(min=0), required=True,
              help="Number of obstacles to place.")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, allow_dash=True),
              help="World YAML to write (- for stdout).")
@click.option("--size", default="12,8", metavar="W,H", show_default=True,
              help="Width and height of the room [m].")
def random_world(seed: int, obstacles: int, out: str, size: str) -> None:
    """Write a random world YAML to --out; start and goal are connected for the robot."""
    try:
        w, h = (float(v) for v in size.split(","))
    except ValueError:
        raise click.BadParameter(f"expected W,H as two numbers, but got '{size}'",
                                 param_hint="--size") from None
    import numpy as np

    from fuzzynav.world.generate import random_world_yaml

    text = random_world_yaml(np.random.default_rng(seed), obstacles, (w, h),
                             name="random" if out == "-" else Path(out).stem)
    write_text_output(out, text)
    if out != "-":
        click.echo(f"wrote {out}")
