"""``fuzzynav plot FILE --out FILE.png``: draw a rule base (membership functions, surface).

A world file draws the world instead (`fuzzynav.viz.world`); the kind of the file decides
(`fuzzynav.filekind`); any other kind is named, with what draws it. A run directory, or a
trace.parquet, is re-plotted into ``--out DIR`` (default: the run's directory): path.png,
errors.png, timeline.png (`fuzzynav.viz.runplot`).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING

import click

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from fuzzynav.errors import Problem
    from fuzzynav.filekind import Identified
    from fuzzynav.yamlsource import Document

__all__ = ["plot"]


@click.command()
@click.argument("file", type=click.Path(allow_dash=False))
@click.option("--out", "out", default=None, type=click.Path(allow_dash=True),
              help="Image to write (.png, .svg, .pdf; - writes a PNG to stdout); for a run, "
                   "the directory (default: the run's).")
@click.option("--surface", default=None, metavar="IN1,IN2",
              help="Two inputs for the control surface (default: the first two).")
@click.option("--output", "output", default=None, metavar="OUT",
              help="The output drawn on the surface (default: the first).")
@click.option("--mode", type=click.Choice(["board", "float"]), default=None,
              help="Arithmetic of the surface (default: the rule base's engine.mode).")
@click.option("--pose", default=None, metavar="X,Y,PSI_DEG",
              help="World: where to draw the robot and its sonar cones (default: start).")
def plot(file: str, out: str | None, surface: str | None, output: str | None,
         mode: str | None, *, pose: str | None) -> None:
    """Draw FILE to --out: a rule base (membership functions, a control surface), a
    world (walls, obstacles, start, goal, the robot and its sonar cones at --pose), or a
    finished run (its directory or trace.parquet: path, errors, timeline into --out DIR)."""
    if Path(file).is_dir() or file.lower().endswith(".parquet"):
        _plot_run(file, out)
        return
    if out is None:
        raise click.UsageError("Missing option '--out' (the image to write).")
    pair = _surface_pair(surface)
    from fuzzynav.errors import RuleBaseError
    from fuzzynav.filekind import FileKind, identify
    from fuzzynav.yamlsource import load_document

    loaded = None if file.lower().endswith(".csv") else load_document(file)
    if isinstance(loaded, list):
        raise RuleBaseError(loaded)
    found = identify(file, loaded)
    if found is not None and found.kind is FileKind.WORLD and loaded is not None:
        _plot_world(loaded, out, pose)
        return
    if found is None or found.kind is not FileKind.RULEBASE:
        raise RuleBaseError([_not_plotted(file, found, loaded)])
    _plot_rulebase(file, out, pair, output, mode)


def _not_plotted(file: str, found: Identified | None, loaded: Document | None) -> Problem:
    """The problem of a file plot does not draw: what it is, and what draws it."""
    from fuzzynav.errors import Problem
    from fuzzynav.filekind import FileKind, unknown_kind_problem

    if found is None:
        return (unknown_kind_problem(loaded) if loaded is not None else
                Problem(file, 1, 1, "", "plot draws rule bases and worlds, but this is a CSV "
                                        "file of no known kind"))
    hints = {FileKind.VIA_POINTS: "see fuzzynav track PATH --plot",
             FileKind.SWEEP: "see notebook 04",
             FileKind.JOYSTICK: "see fuzzynav teleop WORLD --script FILE --plot"}
    return found.problem(f"plot draws rule bases and worlds, but this is a {found.kind.value}"
                         f"{found.evidence}; {hints.get(found.kind, found.goes())}")


def _plot_run(run: str, out: str | None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from fuzzynav.viz.runplot import plot_run

    if out == "-":
        raise click.BadParameter("a run is re-plotted into a directory (three images), "
                                 "not to stdout", param_hint="--out")
    target = out if out is not None else (run if Path(run).is_dir() else str(Path(run).parent))
    try:
        written = plot_run(run, target)
    except OSError as exc:
        raise click.FileError(target, hint=exc.strerror or str(exc)) from None
    click.echo(f"wrote {', '.join(str(p) for p in written)}")


def _surface_pair(surface: str | None) -> tuple[str, str] | None:
    if surface is None:
        return None
    names = [s.strip() for s in surface.split(",")]
    if len(names) != 2 or not all(names):
        raise click.BadParameter(f"expected two inputs as IN1,IN2, but got '{surface}'",
                                 param_hint="--surface")
    return names[0], names[1]


def _plot_world(doc: Document, out: str, pose: str | None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from fuzzynav.cli.scan import parse_pose
    from fuzzynav.viz.world import plot_world
    from fuzzynav.world.io import world_from_document

    where = parse_pose(pose) if pose is not None else None
    world = world_from_document(doc)
    fig = plot_world(world, where)
    _save(fig, out, dpi=130)


def _plot_rulebase(file: str, out: str, pair: tuple[str, str] | None, output: str | None,
                   mode: str | None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from fuzzynav.rulebase.loader import load_rulebase
    from fuzzynav.viz.rulebase import plot_rulebase

    rb = load_rulebase(file)
    fig = plot_rulebase(rb, surface=pair, output=output, mode=mode)
    _save(fig, out, dpi=110)


def _save(fig: Figure, out: str, *, dpi: int) -> None:
    """``fig`` to the image file ``out``, or as PNG to stdout for ``-``."""
    if out == "-":
        fig.savefig(sys.stdout.buffer, format="png", dpi=dpi)
        return
    try:
        fig.savefig(out, dpi=dpi)
    except (OSError, ValueError) as exc:
        raise click.FileError(out, hint=str(exc)) from None
    click.echo(f"wrote {out}")
