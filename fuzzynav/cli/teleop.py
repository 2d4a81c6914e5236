"""``fuzzynav teleop WORLD --script JOYSTICK.csv``: drive the navigation loop by joystick.

The paper's teleoperated mode: a scripted joystick (columns t, vx, vy and psidot_rad_s or
psidot_deg_s; see `fuzzynav.control.joystick`) instead of the rule base, in the same loop:
sonar fired and recorded, collisions judged on the true pose, every reading clipped to the
platform's preset limits (counted in summary.json, one note on stderr). Writes what
`fuzzynav run` writes; exits as it does.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import replace
from pathlib import Path

import click

from fuzzynav.cli._navrun import (
    CALIBRATION_OPTION,
    calibrated,
    finish,
    gif_options,
    note_ray_caster,
    parse_sets,
    progress_observers,
)
from fuzzynav.cli._options import (
    RunCommand,
    directory_out,
    duration_option,
    quiet_option,
    seed_option,
    set_option,
)

__all__ = ["teleop"]


@click.command(cls=RunCommand)
@click.argument("world_file", metavar="WORLD", type=click.Path(dir_okay=False))
@click.option("--script", "script_file", required=True, type=click.Path(dir_okay=False),
              help="Joystick CSV: t [s], vx, vy [m/s] and psidot_rad_s [rad/s] or "
                   "psidot_deg_s [deg/s] (psidot: rad/s, deprecated).")
@seed_option
@duration_option(None, "Simulated time [s] (default: the script's last reading + 2 s).")
@set_option
@CALIBRATION_OPTION
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default="teleop-out",
              show_default=True, callback=directory_out, help="Output directory.")
@click.option("--plot", is_flag=True, help="Also write path.png.")
@click.option("--gif", is_flag=True, help="Also write an animation, run.gif.")
@quiet_option
@gif_options
def teleop(world_file: str, *, script_file: str, seed: int, duration_s: float | None,
           sets: tuple[str, ...], calibration_file: str | None, out_dir: str, plot: bool,
           gif: bool, quiet: bool, fps: int, every_s: float | None) -> None:
    """Drive WORLD from its start with the joystick readings of a script."""
    from fuzzynav.control.joystick import read_joystick_csv
    from fuzzynav.sim.runconfig import RunConfig
    from fuzzynav.sim.teleop import default_teleop_duration, run_teleop
    from fuzzynav.world import load_world

    overrides = parse_sets(sets)
    world = load_world(world_file)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", FutureWarning)
        script = read_joystick_csv(script_file)
    for warning in caught if not quiet else ():
        click.echo(f"note: {warning.message}", err=True)
    budget_s = duration_s if duration_s is not None else default_teleop_duration(script)
    config = RunConfig(duration_s=budget_s).with_overrides(overrides)
    config = replace(config, platform=calibrated(config.platform, calibration_file))
    note_ray_caster(quiet=quiet)
    observers = progress_observers(config.duration_s, world.name, quiet=quiet)
    started = time.perf_counter()
    result = run_teleop(world, script, config, seed=seed, observers=observers)
    wall_s = time.perf_counter() - started
    result.summary.update(world_file=world_file, script_file=script_file)
    finish(result, world, Path(out_dir), plot=plot, gif=gif, wall_s=wall_s, quiet=quiet,
           fps=fps, every_s=every_s)
