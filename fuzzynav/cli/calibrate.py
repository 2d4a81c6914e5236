"""``fuzzynav calibrate --out CAL.yaml``: calibrate the simulated platform from end poses.

Drives the procedure of `fuzzynav.sim.calibration_procedure` in WORLD (default
worlds/lab.yaml) on the platform `fuzzynav track` uses (``--set platform.KEY=VALUE``
describes another real platform), fits the geometry by least squares and writes CAL.yaml
(`fuzzynav.calibfile`); ``--plot`` also writes CAL.png beside it (the runs in the world).
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import TYPE_CHECKING

import click

from fuzzynav.cli._navrun import parse_sets

if TYPE_CHECKING:
    from fuzzynav.sim.calibrate import CalibrationResult

__all__ = ["calibrate", "platform_overrides"]

_DEFAULT_WORLD = Path("worlds") / "lab.yaml"


def platform_overrides(items: tuple[str, ...]) -> dict[str, object]:
    """``--set`` items that must all be platform keys (``platform.<...>``)."""
    overrides = parse_sets(items)
    bad = [k for k in overrides if not k.startswith("platform.")]
    if bad:
        from fuzzynav.errors import ParameterError

        raise ParameterError(f"--set: expected platform keys (platform.true.*, "
                             f"platform.sensors.*, ...), but got {', '.join(bad)}")
    return overrides


def _default_world() -> Path:
    if _DEFAULT_WORLD.is_file():
        return _DEFAULT_WORLD
    repo = Path(__file__).resolve().parents[2] / _DEFAULT_WORLD  # a source tree
    return repo if repo.is_file() else _DEFAULT_WORLD


@click.command()
@click.option("--assembly", type=click.Choice(["lateral", "longitudinal"]),
              default="longitudinal", show_default=True, help="Orthogonal-wheel assembly.")
@click.option("--world", "world_file", type=click.Path(dir_okay=False),
              help="Where the procedure runs (default: worlds/lab.yaml).")
@click.option("--set", "sets", multiple=True, metavar="KEY=VALUE",
              help="Describe the real platform, e.g. platform.true.wheel_radius_m=0.1002,"
                   "0.0998,0.1001 (repeatable; platform keys only).")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Seed of the runs' random errors and of the measurement noise.")
@click.option("--out", "out_file", required=True, type=click.Path(dir_okay=False),
              help="The calibration file to write (CAL.yaml).")
@click.option("--plot", is_flag=True, help="Also write the runs as a PNG beside --out.")
def calibrate(*, assembly: str, world_file: str | None, sets: tuple[str, ...], seed: int,
              out_file: str, plot: bool) -> None:
    """Calibrate the platform's geometry from the end poses of a driving procedure."""
    from fuzzynav.calibfile import calibration_yaml
    from fuzzynav.robot.params import AssemblyKind
    from fuzzynav.sim.calibrate import calibrate as run_calibration
    from fuzzynav.sim.runconfig import RunConfig
    from fuzzynav.sim.track import realistic_platform
    from fuzzynav.world import load_world

    base = realistic_platform(AssemblyKind(assembly))
    platform = RunConfig(platform=base).with_overrides(platform_overrides(sets)).platform
    world_path = Path(world_file) if world_file else _default_world()
    world = load_world(world_path)
    started = time.perf_counter()
    result = run_calibration(platform, world, seed=seed)
    wall_s = time.perf_counter() - started
    out = Path(out_file)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(calibration_yaml(result.calibration, _procedure(result, world.name)),
                   encoding="utf-8")
    if plot:
        from fuzzynav.viz.calibration import plot_calibration

        plot_calibration(result, world, out.with_suffix(".png"))
    _report(result, out, wall_s)


def _procedure(result: CalibrationResult, world: str) -> dict[str, object]:
    s = result.strip
    return {"world": world, "seed": result.seed, "runs": len(result.runs),
            "leg_m": s.length_m, "strip": [round(s.x_m, 4), round(s.y_m, 4),
                                           round(math.degrees(s.angle_rad), 4)],
            "measurement_noise": {"position_m": result.noise.position_m,
                                  "heading_deg": math.degrees(result.noise.heading_rad)},
            "residual_rms": round(result.residual_rms, 4)}


def _report(result: CalibrationResult, out: Path, wall_s: float) -> None:
    cal = result.calibration
    lines = [f"calibrated a {cal.kind.value} platform: {len(result.runs)} runs, residual RMS "
             f"{result.residual_rms:.2f} sigma ({wall_s:.1f} s wall)"]
    for name, value, std in zip(result.parameter_names, result.deviations,
                                result.deviation_std, strict=True):
        unit = "mrad" if name.startswith("direction") else "%  "
        scale = 1e3 if name.startswith("direction") else 1e2
        lines.append(f"  {name:24s} {scale * value:+8.3f} ± {scale * std:.3f} {unit} "
                     f"from nominal")
    lines.append(f"  written to       {out}")
    click.echo("\n".join(lines))
