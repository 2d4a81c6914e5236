"""``fuzzynav scan WORLD``: the 24 sonar readings at one pose, or for every row of a CSV.

``--pose X,Y,PSI_DEG`` prints the readings [m] (``--json`` for a JSON object);
``--poses IN.csv --output OUT.csv`` reads columns x, y, psi_deg and writes r0..r23 in the
same row order, numbers in shortest round-trip form. ``--ideal`` is one ray per beam with
no noise, specular loss or minimum range; ``--seed`` adds the ring's noise, dropouts and
crosstalk from a seeded generator (without it the default ring reads noise-free).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING

import click

if TYPE_CHECKING:
    from fuzzynav._types import FloatArray

__all__ = ["parse_pose", "read_pose_csv", "scan"]

POSE_COLUMNS = ("x", "y", "psi_deg")


@click.command()
@click.argument("world_file", metavar="WORLD", type=click.Path(dir_okay=False))
@click.option("--pose", default=None, metavar="X,Y,PSI_DEG",
              help="One pose: x [m], y [m], heading [deg].")
@click.option("--poses", "poses_file", default=None, type=click.Path(dir_okay=False),
              help="CSV with columns x, y, psi_deg (one pose a row).")
@click.option("--output", default=None, type=click.Path(dir_okay=False),
              help="CSV to write r0..r23 to (with --poses).")
@click.option("--ideal", is_flag=True, help="One ray per beam, no noise, no specular loss.")
@click.option("--json", "as_json", is_flag=True, help="Print JSON (with --pose).")
@click.option("--seed", type=int, default=None, help="Seed for noise, dropouts, crosstalk.")
def scan(world_file: str, *, pose: str | None, poses_file: str | None, output: str | None,
         ideal: bool, as_json: bool, seed: int | None) -> None:
    """Print the sonar readings [m] in WORLD at --pose, or write them for --poses."""
    if (pose is None) == (poses_file is None):
        raise click.UsageError("give exactly one of --pose or --poses")
    if poses_file is not None and output is None:
        raise click.UsageError("--poses needs --output OUT.csv")
    parsed = parse_pose(pose) if pose is not None else None
    import numpy as np

    from fuzzynav.sensors.sonar import SonarRing
    from fuzzynav.world.io import load_world

    world = load_world(world_file)
    ring = SonarRing.ideal() if ideal else SonarRing()
    rng = None if seed is None else np.random.default_rng(seed)
    if parsed is not None:
        readings = ring.scan(world, parsed, rng)
        _print_readings(parsed, readings, as_json)
        return
    assert poses_file is not None and output is not None  # checked above (for mypy)
    poses = read_pose_csv(poses_file)
    table = ring.scan_batch(world, poses, rng) if len(poses) else np.zeros((0, 24))
    _write_csv(output, table, ring.n_transducers)
    click.echo(f"wrote {output} ({len(poses)} rows)")


def parse_pose(text: str) -> tuple[float, float, float]:
    """``X,Y,PSI_DEG`` -> (x [m], y [m], psi [rad]); a click usage error otherwise."""
    parts = text.split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise click.BadParameter(f"expected X,Y,PSI_DEG as three numbers, but got '{text}'",
                                 param_hint="--pose")
    return values[0], values[1], math.radians(values[2])


def _print_readings(pose: tuple[float, float, float], readings: FloatArray,
                    as_json: bool) -> None:
    values = [float(r) for r in readings]
    if as_json:
        click.echo(json.dumps({"pose": {"x": pose[0], "y": pose[1],
                                        "psi_deg": math.degrees(pose[2])},
                               "readings_m": values}))
        return
    click.echo(" ".join(repr(v) for v in values))


def read_pose_csv(path: str | Path) -> FloatArray:
    """Poses (N, 3) (x [m], y [m], psi [rad]) from a CSV with columns x, y, psi_deg.

    `PathFileError` lists every bad cell with its line and column.
    """
    import numpy as np

    from fuzzynav.csvsource import read_numeric_csv

    table = read_numeric_csv(path, POSE_COLUMNS)
    return np.column_stack([table["x"], table["y"], np.radians(table["psi_deg"])])


def _write_csv(output: str, table: FloatArray, n: int) -> None:
    lines = [",".join(f"r{i}" for i in range(n))]
    lines += [",".join(repr(float(v)) for v in row) for row in table]
    try:
        Path(output).write_text("\n".join(lines) + "\n", encoding="utf-8")
    except OSError as exc:
        raise click.FileError(output, hint=str(exc)) from None
