"""``fuzzynav run WORLD``: navigate a world with a rule base on the emulated fuzzy board.

Writes OUT/summary.json and OUT/trace.parquet, with --plot OUT/path.png and with --gif
OUT/run.gif. A completed run exits 0 whatever its outcome (goal, collision, time limit:
the summary says which); Ctrl-C stops the run, writes the files for the part that ran and
exits 130; a bad file or value exits 1.
"""

from __future__ import annotations

import time
from pathlib import Path

import click

from fuzzynav.cli._navrun import finish, parse_sets, progress_observers

__all__ = ["run"]


@click.command()
@click.argument("world_file", metavar="WORLD", type=click.Path(dir_okay=False))
@click.option("--rulebase", "rulebase_file", type=click.Path(dir_okay=False),
              help="Rule-base YAML (default: the shipped rulebases/navigator.yaml).")
@click.option("--mode", type=click.Choice(["board", "float"]),
              help="Arithmetic (default: the rule base's own).")
@click.option("--seed", type=int, default=0, show_default=True,
              help="Seed of every random error source (platform and sonar).")
@click.option("--duration", "duration_s", type=click.FloatRange(min=0, min_open=True),
              default=120.0, show_default=True, help="Simulated time budget [s].")
@click.option("--set", "sets", multiple=True, metavar="KEY=VALUE",
              help="Override a run parameter, e.g. sonar.noise=0 or platform.kind=lateral "
                   "(repeatable).")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default="run-out",
              show_default=True, help="Output directory.")
@click.option("--plot", is_flag=True, help="Also write path.png.")
@click.option("--gif", is_flag=True, help="Also write an animation, run.gif.")
@click.option("--quiet", is_flag=True, help="No progress bar and no report.")
def run(world_file: str, *, rulebase_file: str | None, mode: str | None, seed: int,
        duration_s: float, sets: tuple[str, ...], out_dir: str, plot: bool, gif: bool,
        quiet: bool) -> None:
    """Navigate WORLD from its start to its goal with the sonar ring and a rule base."""
    from fuzzynav.rulebase import load_rulebase
    from fuzzynav.sim.navigation import RunConfig, run_navigation
    from fuzzynav.sim.shipped import shipped_rulebase
    from fuzzynav.world import load_world

    overrides = parse_sets(sets)
    world = load_world(world_file)
    rulebase = load_rulebase(rulebase_file or shipped_rulebase())
    config = RunConfig(duration_s=duration_s).with_overrides(
        {"mode": mode, **overrides} if mode else overrides)
    observers = progress_observers(config.duration_s, world.name, quiet=quiet)
    started = time.perf_counter()
    result = run_navigation(world, rulebase, config, seed=seed, observers=observers)
    wall_s = time.perf_counter() - started
    result.summary["world_file"] = world_file
    finish(result, world, Path(out_dir), plot=plot, gif=gif, wall_s=wall_s, quiet=quiet)
