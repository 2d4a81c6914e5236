"""``fuzzynav world random``: write a random world (seeded, start and goal connected)."""

from __future__ import annotations

from pathlib import Path

import click

__all__ = ["world"]


@click.group()
def world() -> None:
    """Make worlds."""


@world.command("random")
@click.option("--seed", type=int, required=True, help="Seed: the same seed, the same file.")
@click.option("--obstacles", type=click.IntRange(min=0), required=True,
              help="Number of obstacles to place.")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False),
              help="World YAML to write.")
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
                             name=Path(out).stem)
    try:
        Path(out).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise click.FileError(out, hint=str(exc)) from None
    click.echo(f"wrote {out}")
