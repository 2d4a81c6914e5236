"""What `fuzzynav run` and `fuzzynav teleop` share: config from flags, progress, outputs."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from fuzzynav.cli._numbers import fixed
from fuzzynav.cli._output import exit_if_interrupted, note_clipped, write_run

if TYPE_CHECKING:
    from fuzzynav.robot.params import PlatformParams
    from fuzzynav.sim.loop import Observer, Outcome, Simulation
    from fuzzynav.sim.navigation import NavigationResult
    from fuzzynav.world.model import World

__all__ = ["CALIBRATION_OPTION", "calibrated", "finish", "gif_options", "parse_sets",
           "progress_observers"]

#: ``--calibration CAL.yaml`` of track, run and teleop.
CALIBRATION_OPTION = click.option(
    "--calibration", "calibration_file", type=click.Path(dir_okay=False), metavar="CAL.yaml",
    help="Use this calibration (fuzzynav calibrate) as the controller's and the dead "
         "reckoning's geometry.")


def calibrated(platform: PlatformParams, calibration_file: str | None) -> PlatformParams:
    """``platform`` with the geometry of ``calibration_file`` as its nominal one (if given);
    a file for the other assembly kind is a located error."""
    if calibration_file is None:
        return platform
    from fuzzynav.calibfile import load_calibration

    return load_calibration(calibration_file, kind=platform.kind).apply(platform)


def parse_sets(items: Sequence[str]) -> dict[str, Any]:
    """``KEY=VALUE`` flags as run overrides; VALUE is JSON (number, true, [..]) or text."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise click.BadParameter(f"expected KEY=VALUE, but got {item!r}", param_hint="--set")
        try:
            value = json.loads(text)
        except json.JSONDecodeError:
            value = text
        out[key.strip()] = value
    return out


class _SimulatedTimeBar:
    """Observer: a tqdm bar (stderr) of simulated seconds out of the time budget."""

    def __init__(self, total_s: float, desc: str) -> None:
        self.total_s = total_s
        self.desc = desc
        self._bar: Any = None

    def start(self, sim: Simulation) -> None:
        from tqdm import tqdm

        self._bar = tqdm(total=round(self.total_s, 2), unit="s", desc=self.desc, leave=False,
                         bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} s "
                                    "simulated [{elapsed}<{remaining}]")

    def after_step(self, sim: Simulation) -> None:
        if sim.steps % 200 == 0:
            self._bar.update(round(sim.time_s - self._bar.n, 2))

    def finish(self, sim: Simulation, outcome: Outcome) -> None:
        self._bar.update(round(sim.time_s - self._bar.n, 2))
        self._bar.close()


def progress_observers(total_s: float, desc: str, *, quiet: bool) -> list[Observer]:
    """A progress bar on a terminal (stderr) unless ``quiet``."""
    if quiet or not sys.stderr.isatty():
        return []
    return [_SimulatedTimeBar(total_s, desc)]


def note_ray_caster(*, quiet: bool) -> None:
    """Unless ``quiet``, say on stderr when the sonar runs on the numpy ray caster."""
    from fuzzynav.sensors import RAY_CASTER

    if not quiet and RAY_CASTER != "c":
        click.echo("note: the compiled ray caster is not built (no C compiler when fuzzynav "
                   "was installed?): the sonar runs on numpy, about 5 times slower", err=True)


def gif_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """The --fps and --every options of the commands that write a GIF."""
    command = click.option("--every", "every_s", type=click.FloatRange(min=0, min_open=True),
                           default=None, metavar="S",
                           help="GIF: simulated seconds between frames (default 0.2, fewer "
                                "frames for long runs).")(command)
    return click.option("--fps", type=click.IntRange(min=1, max=50), default=15,
                        show_default=True, help="GIF: frames per second.")(command)


def finish(result: NavigationResult, world: World, out: Path, *, plot: bool, gif: bool,
           wall_s: float, quiet: bool, brief: bool = False, fps: int = 15,
           every_s: float | None = None) -> None:
    """Write the files, print the report, and exit 130 if the run was interrupted.

    The report is a few lines, or with ``brief`` (``run --watch``) its first line only:
    the outcome, simulated and wall time. ``quiet`` prints none of it.
    """

    def draw() -> None:
        from fuzzynav.viz.navigation import animate_navigation, plot_navigation

        s = result.summary
        mode = s["mode"] or "controller"
        title = f"{s['world']}: {s['rulebase'] or 'teleop'} ({mode}, seed {s['seed']})"
        if plot:
            plot_navigation(result, world, out / "path.png", title)
        if gif:
            animate_navigation(result, world, out / "run.gif", fps=fps, every_s=every_s)

    write_run(out, result.summary, result.trace, draw if plot or gif else None)
    if not quiet:
        _report(result, out, wall_s, brief=brief)
    note_clipped(result.summary, quiet=quiet)
    exit_if_interrupted(result.outcome)


def _report(result: NavigationResult, out: Path, wall_s: float, *, brief: bool) -> None:
    s = result.summary
    rate = s["steps"] / wall_s if wall_s > 0 else float("inf")
    head = (f"{s['world']}: {s['outcome']} after {s['time_s']:.2f} s simulated "
            f"({s['steps']} steps, {wall_s:.2f} s wall, {rate:,.0f} steps/s)")
    if brief:
        click.echo(head)
        return
    lines = [
        head,
        f"  path length      {s['path_length_m']:.2f} m",
        f"  min clearance    {fixed(100 * s['min_clearance_m'], '.1f')} cm",
        f"  odometry error   {100 * s['odometry_error_m']:.2f} cm",
    ]
    if s["goal_distance_m"] is not None:
        lines.append(f"  to the goal      {s['goal_distance_m']:.2f} m")
    lines.append(f"  written to       {out}")
    click.echo("\n".join(lines))
