"""``fuzzynav world generate|random|from-map``: write worlds (seeded families, ROS maps).

``--out -`` writes the world to stdout, as every file output does."""

from __future__ import annotations

from pathlib import Path

import click

from fuzzynav.cli._output import write_text_output

__all__ = ["world"]


def _families_help() -> str:
    from fuzzynav.world.families import FAMILIES

    lines = ["\b", "Families and their options (--set NAME=VALUE):"]
    for fam in FAMILIES.values():
        w, h = fam.default_size_m
        lines += ["\b", f"  {fam.name} (default --size {w:g},{h:g}): {fam.summary}"]
        lines += [f"    {o.describe()}" for o in fam.options]
    lines += ["\b", "  random: an alias of clutter"]
    return "\n".join(lines)


def _size(size: str | None) -> tuple[float, float] | None:
    if size is None:
        return None
    try:
        w, h = (float(v) for v in size.split(","))
    except ValueError:
        raise click.BadParameter(f"expected W,H as two numbers, but got '{size}'",
                                 param_hint="--size") from None
    return w, h


def _write(out: str, text: str) -> None:
    write_text_output(out, text)
    if out != "-":
        click.echo(f"wrote {out}")


def _name(out: str, default: str) -> str:
    """The world's name: the file's stem (``default`` when it goes to stdout)."""
    return default if out == "-" else Path(out).stem


@click.group()
def world() -> None:
    """Make worlds: seeded families (generate, random) or from a ROS map (from-map)."""


class _GenerateCommand(click.Command):
    def format_epilog(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        formatter.write_paragraph()
        formatter.write(_families_help() + "\n")


@world.command("generate", cls=_GenerateCommand)
@click.argument("family_name", metavar="FAMILY")
@click.option("--seed", type=click.IntRange(min=0), required=True,
              help="Seed: the same seed, options and size give the same file.")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, allow_dash=True),
              help="World YAML to write (- for stdout).")
@click.option("--size", metavar="W,H", help="Width and height of the room [m] (default: the "
              "family's).")
@click.option("--set", "settings", multiple=True, metavar="OPTION=VALUE",
              help="A family option (repeatable); see below.")
def generate(family_name: str, seed: int, out: str, size: str | None,
             settings: tuple[str, ...]) -> None:
    """Write a world of FAMILY to --out: start and goal connected for the footprint, with
    its difficulty figures (shortest route, narrowest passage, clutter)."""
    from fuzzynav.errors import ParameterError
    from fuzzynav.world.families import family, generate_world, parse_value

    try:
        family(family_name)
    except ParameterError as exc:
        raise click.BadParameter(str(exc), param_hint="FAMILY") from None
    options = {}
    for item in settings:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise click.BadParameter(f"expected OPTION=VALUE, but got '{item}'",
                                     param_hint="--set")
        options[key.strip()] = parse_value(value)
    made = generate_world(family_name, seed, size_m=_size(size), options=options,
                          name=_name(out, f"{family_name}-{seed}"))
    _write(out, made.text)


@world.command("random")
@click.option("--seed", type=click.IntRange(min=0), required=True,
              help="Seed: the same seed, the same file.")
@click.option("--obstacles", type=click.IntRange(min=0), required=True,
              help="Number of obstacles to place.")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, allow_dash=True),
              help="World YAML to write (- for stdout).")
@click.option("--size", default="12,8", metavar="W,H", show_default=True,
              help="Width and height of the room [m].")
def random_world(seed: int, obstacles: int, out: str, size: str) -> None:
    """Write a random world YAML to --out (an alias of `world generate clutter`)."""
    from fuzzynav.world.families import generate_world

    made = generate_world("clutter", seed, size_m=_size(size),
                          options={"obstacles": obstacles}, name=_name(out, "random"))
    _write(out, made.text)


@world.command("from-map")
@click.argument("map_file", metavar="MAP.yaml", type=click.Path(dir_okay=False))
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False, allow_dash=True),
              help="World YAML to write (- for stdout).")
@click.option("--simplify", "simplify_m", type=click.FloatRange(min=0), metavar="METRES",
              help="Tolerance of the polygon simplification [m] (default: half a cell).")
@click.option("--start", metavar="X,Y,PSI_DEG", help="A start pose to put in the world.")
@click.option("--goal", metavar="X,Y", help="A goal to put in the world.")
def from_map(map_file: str, out: str, simplify_m: float | None, start: str | None,
             goal: str | None) -> None:
    """Turn a ROS map_server map (MAP.yaml and its PGM or PNG image) into a world: occupied
    and unknown cells become obstacle polygons, merged and simplified."""
    from fuzzynav.world.mapimport import world_from_map

    made = world_from_map(map_file, simplify_m=simplify_m, name=_name(out, Path(map_file).stem),
                          start=_numbers(start, 3, "--start", "X,Y,PSI_DEG"),
                          goal=_numbers(goal, 2, "--goal", "X,Y"))
    _write(out, made.text)


def _numbers(text: str | None, n: int, hint: str, metavar: str) -> tuple[float, ...] | None:
    if text is None:
        return None
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != n:
        raise click.BadParameter(f"expected {metavar} as {n} numbers, but got '{text}'",
                                 param_hint=hint)
    return values
