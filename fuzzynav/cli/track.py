"""``fuzzynav track (PATH | --text STRING)``: follow a via-point list on the simulated platform.

Writes OUT/summary.json and OUT/trace.parquet, with --plot OUT/path.png and OUT/errors.png,
with --gif OUT/track.gif. A progress bar (via points reached) shows on a terminal only.
Ctrl-C stops the run and still writes the files for the part that ran (exit 130). Takes
the options of `run` and `teleop` (--set for duration_s and the platform.* keys, --seed,
--duration, --quiet); --time-limit is the deprecated name of --duration.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from fuzzynav.cli._navrun import CALIBRATION_OPTION, calibrated, gif_options, parse_sets
from fuzzynav.cli._numbers import fixed
from fuzzynav.cli._options import (
    RunCommand,
    directory_out,
    duration_option,
    quiet_option,
    seed_option,
    set_option,
)
from fuzzynav.cli._output import exit_if_interrupted, note_clipped, write_run

if TYPE_CHECKING:
    from fuzzynav.control.paths import ViaPointPath
    from fuzzynav.robot.params import PlatformParams
    from fuzzynav.sim.loop import Simulation
    from fuzzynav.sim.track import TrackingResult

__all__ = ["track"]


class _ViaPointBar:
    """Observer: a tqdm bar (on stderr) counting the via points reached."""

    def __init__(self, total: int) -> None:
        self.total = total
        self._bar: Any = None
        self._follower: Any = None

    def start(self, sim: Simulation) -> None:
        from tqdm import tqdm

        self._follower = sim.controller.follower  # type: ignore[attr-defined]
        self._bar = tqdm(total=self.total, unit="pt", desc="tracking", leave=False)

    def after_step(self, sim: Simulation) -> None:
        if sim.steps % 50 == 0:
            self._bar.update(self._follower.index - self._bar.n)

    def finish(self, sim: Simulation, outcome: object) -> None:
        self._bar.update(self._follower.index - self._bar.n)
        self._bar.close()


@click.command(cls=RunCommand)
@click.argument("path", required=False, type=click.Path(dir_okay=False))
@click.option("--text", "text", metavar="STRING",
              help="Write STRING as the paper's framed handwriting test (~6 m, ~3 cm points).")
@click.option("--assembly", type=click.Choice(["lateral", "longitudinal"]),
              help="Orthogonal-wheel assembly (default: the file's, else longitudinal).")
@seed_option
@duration_option(None, "Simulated time limit [s] (default: generous, from the path).")
@click.option("--time-limit", "time_limit_s", type=click.FloatRange(min=0, min_open=True),
              hidden=True, help="Deprecated: --duration.")
@set_option
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default="track-out",
              show_default=True, callback=directory_out, help="Output directory.")
@click.option("--plot", is_flag=True, help="Also write path.png and errors.png.")
@click.option("--gif", is_flag=True, help="Also write an animation, track.gif.")
@click.option("--ideal", is_flag=True,
              help="Ideal platform: no sensor bias or noise, true = nominal geometry.")
@quiet_option
@gif_options
@CALIBRATION_OPTION
def track(path: str | None, *, text: str | None, assembly: str | None, seed: int,
          duration_s: float | None, time_limit_s: float | None, sets: tuple[str, ...],
          out_dir: str, plot: bool, gif: bool, ideal: bool, quiet: bool, fps: int,
          every_s: float | None, calibration_file: str | None) -> None:
    """Follow the via points of PATH (YAML or CSV) or of --text on the simulated platform.

    Commands are clipped to the path's own limits (speed, turn_rate), or to
    platform.v_max_m_s / platform.psidot_max_rad_s when --set gives them.
    """
    if (path is None) == (text is None):
        raise click.UsageError("give either PATH or --text STRING, not both and not neither")
    duration_s = _duration(duration_s, time_limit_s, quiet=quiet)
    overrides = parse_sets(sets)
    _check_track_keys(overrides)
    from fuzzynav.control.paths import load_via_points
    from fuzzynav.viz.handwriting import text_path

    via = load_via_points(path) if path is not None else text_path(str(text))
    params, duration_s = _platform(via, assembly, ideal, overrides, duration_s)
    params = calibrated(params, calibration_file)
    limits = (params.v_max_m_s if "platform.v_max_m_s" in overrides else None,
              params.psidot_max_rad_s if "platform.psidot_max_rad_s" in overrides else None)
    result, wall_s = _simulate(via, params, seed, duration_s, limits, quiet=quiet)
    out = Path(out_dir)
    write_run(out, result.summary, result.trace,
              _drawer(result, via, out, plot=plot, gif=(fps, every_s) if gif else None)
              if plot or gif else None)
    if not quiet:
        _report(result, out, wall_s)
    note_clipped(result.summary, quiet=quiet)
    exit_if_interrupted(result.outcome)


def _duration(duration_s: float | None, time_limit_s: float | None, *,
              quiet: bool) -> float | None:
    """--duration, or the deprecated --time-limit (not both); at most a day, as for run."""
    from fuzzynav.errors import ParameterError
    from fuzzynav.sim.runconfig import MAX_DURATION_S

    if time_limit_s is not None:
        if duration_s is not None:
            raise click.UsageError("--time-limit is the old name of --duration: give one")
        if not quiet:
            click.echo("note: --time-limit is deprecated; use --duration", err=True)
        duration_s = time_limit_s
    if duration_s is not None and duration_s > MAX_DURATION_S:
        raise ParameterError(f"--duration: expected at most {MAX_DURATION_S:g} s (a day), "
                             f"but got {duration_s:g}")
    return duration_s


def _check_track_keys(overrides: dict[str, Any]) -> None:
    from fuzzynav.sim.keys import TRACK_KEYS

    other = [key for key in overrides if not key.startswith(TRACK_KEYS)]
    if other:
        raise click.BadParameter(f"track takes duration_s and the platform.* keys; "
                                 f"{', '.join(repr(k) for k in other)} "
                                 f"{'is a key' if len(other) == 1 else 'are keys'} of run "
                                 f"and teleop (fuzzynav keys)", param_hint="--set")


def _platform(via: ViaPointPath, assembly: str | None, ideal: bool,
              overrides: dict[str, Any], duration_s: float | None,
              ) -> tuple[PlatformParams, float | None]:
    """The platform (realistic or --ideal, then --set) and the time limit (None: default)."""
    from fuzzynav.robot.params import AssemblyKind, PlatformParams, SensorParams
    from fuzzynav.sim.runconfig import RunConfig
    from fuzzynav.sim.track import realistic_platform

    kind = AssemblyKind(assembly or via.assembly or "longitudinal")
    params = (PlatformParams(kind=kind, sensors=SensorParams.ideal()) if ideal
              else realistic_platform(kind))
    if not overrides:
        return params, duration_s
    config = RunConfig(platform=params).with_overrides(overrides)
    if duration_s is None and "duration_s" in overrides:
        duration_s = config.duration_s
    return config.platform, duration_s


def _simulate(via: ViaPointPath, params: PlatformParams, seed: int, duration_s: float | None,
              limits: tuple[float | None, float | None], *,
              quiet: bool) -> tuple[TrackingResult, float]:
    from fuzzynav.sim.track import run_tracking

    observers = []
    if not quiet and sys.stderr.isatty():
        observers.append(_ViaPointBar(len(via.points)))
    started = time.perf_counter()
    result = run_tracking(via, params, seed=seed, time_limit_s=duration_s,
                          observers=observers, limits=limits)
    return result, time.perf_counter() - started


def _drawer(result: TrackingResult, via: ViaPointPath, out: Path, *, plot: bool,
            gif: tuple[int, float | None] | None) -> Callable[[], None]:
    """What writes the plots into OUT (run by `write_run` after the data files)."""

    def draw() -> None:
        from fuzzynav.viz.track import animate_tracking, plot_errors, plot_paths

        title = f"{via.name} ({result.summary['assembly']}, seed {result.summary['seed']})"
        if plot:
            plot_paths(result.trace, via.points, out / "path.png", title)
            plot_errors(result.trace, via.points, out / "errors.png", title)
        if gif is not None:
            animate_tracking(result.trace, via.points, out / "track.gif", fps=gif[0],
                             every_s=gif[1])

    return draw


def _report(result: TrackingResult, out: Path, wall_s: float) -> None:
    s = result.summary
    rot = s["rotation_error_pct"]
    lines = [
        f"{s['path_name']}: {s['outcome']} after {s['duration_s']:.2f} s simulated "
        f"({s['steps']} steps, {wall_s:.2f} s wall)",
        f"  path length      {s['path_length_m']:.3f} m, {s['via_points_reached']}/"
        f"{s['via_points']} via points",
        f"  end error        {100 * s['end_error_m']:.2f} cm",
        f"  odometry error   {100 * s['odometry_error_m']:.2f} cm",
        f"  max tracking     {100 * s['max_tracking_error_m']:.2f} cm",
        f"  rotation error   {fixed(s['rotation_error_deg'], '+.3f')} deg of "
        f"{s['total_rotation_commanded_deg']:.1f} deg"
        + (f" ({rot:.2f} %)" if rot is not None and math.isfinite(rot) else ""),
        f"  written to       {out}",
    ]
    click.echo("\n".join(lines))
