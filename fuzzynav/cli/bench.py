"""``fuzzynav bench SUITE.yaml --out DIR``: judge a navigator on a suite of worlds.

Generates the suite's worlds (DIR/worlds/), runs each with the rule base (mapless by
default; ``--map``: a global planner's via points as sub-goals) on the sweep machinery
(a local pool, or ``--scheduler`` a Dask cluster; rerun to resume), prints the table by
family and the score, and writes DIR/results.parquet, DIR/bench.json and DIR/bench.png.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import click

from fuzzynav.cli._options import batch_size_option
from fuzzynav.cli._output import INTERRUPTED_EXIT
from fuzzynav.cli.sweep import _Bar

if TYPE_CHECKING:
    from fuzzynav.bench import BenchReport
    from fuzzynav.bench.table import FamilyRow

__all__ = ["bench", "format_table"]


@click.command()
@click.argument("suite_file", metavar="SUITE", type=click.Path(dir_okay=False))
@click.option("--out", "out_dir", required=True, type=click.Path(file_okay=False),
              help="Output folder (worlds/, runs/, results.parquet, bench.png); reused to "
                   "resume.")
@click.option("--rulebase", type=click.Path(dir_okay=False),
              help="Rule base (default: the shipped navigator).")
@click.option("--mode", type=click.Choice(["board", "float"]),
              help="Arithmetic (default: the rule base's own).")
@click.option("--controller", metavar="MODULE:FACTORY",
              help="Bench your own controller instead of a rule base (and the suite's "
                   "controllers), e.g. fuzzynav.control.vfh:make_vfh.")
@click.option("--map", "map_aided", is_flag=True,
              help="Map-aided: a global planner's via points as sub-goals (default mapless).")
@click.option("--workers", type=click.IntRange(min=1),
              help="Local worker processes (default: the CPUs available; 1 runs here).")
@click.option("--scheduler", metavar="ADDRESS",
              help="Run on an existing Dask cluster, e.g. tcp://10.0.0.5:8786.")
@click.option("--retry-failed", is_flag=True, help="Run again the runs stored with an error.")
@click.option("--progress/--no-progress", default=None,
              help="Show the progress bar (default: on a terminal).")
@batch_size_option
def bench(suite_file: str, *, out_dir: str, rulebase: str | None, mode: str | None,
          controller: str | None,
          map_aided: bool, workers: int | None, scheduler: str | None, retry_failed: bool,
          progress: bool | None, batch_size: int) -> None:
    """Run every world of SUITE; print goal, collision and time-out rates by family
    (drift: the time-outs whose dead-reckoned estimate ended at the goal).

    SUITE is a suite file, or the name of a shipped suite: ci, test or train."""
    import sys

    from fuzzynav.bench import load_suite, run_bench

    if scheduler is not None and workers is not None:
        raise click.UsageError("--workers is for the local pool; with --scheduler the "
                               "cluster's workers run the bench")
    if controller is not None and (rulebase is not None or mode is not None):
        raise click.UsageError("--controller benches instead of a rule base: give it without "
                               "--rulebase and --mode")
    plan = load_suite(suite_file)
    bar = _Bar(enabled=sys.stderr.isatty() if progress is None else progress)
    try:
        report = run_bench(plan, out_dir, rulebase=rulebase, controller=controller,
                           mode=mode, map_aided=map_aided,
                           workers=workers, scheduler=scheduler, retry_failed=retry_failed,
                           progress=bar, batch_size=batch_size)
    except KeyboardInterrupt:
        click.echo(f"\ninterrupted: finished runs are kept in {out_dir}; run the same "
                   "command again to go on", err=True)
        raise click.exceptions.Exit(INTERRUPTED_EXIT) from None
    finally:
        bar.close()
    click.echo(format_table(report))
    drawn = _picture(report)
    click.echo(f"  results   {report.results_path} ({report.sweep.rows} rows)\n"
               f"  picture   {Path(out_dir) / 'bench.png'} ({drawn} failed runs drawn)")


def format_table(report: BenchReport) -> str:
    """The table by family, one per driver (rule base, controllers) each headed by its
    name when there are several, as ``fuzzynav bench`` prints it."""
    tables = report.tables or (("", report.rows, report.score),)
    if len(tables) == 1:  # one driver: the table as it always was, no name in its head
        tables = (("", tables[0][1], tables[0][2]),)
    return "\n\n".join(_table(report, label, rows, total) for label, rows, total in tables)


def _table(report: BenchReport, label: str, rows: tuple[FamilyRow, ...], total: float) -> str:
    by = f" with {label}" if label else ""
    head = (f"{report.name}{' (map-aided)' if report.map_aided else ''}{by}: "
            f"{rows[-1].runs} runs")
    lines = [head, f"{'family':<10} {'runs':>5} {'goal':>6} {'coll.':>6} {'t-out':>6} "
                   f"{'drift':>6} {'err':>4} {'time[s]':>8} {'path/sp':>8} {'min cl[m]':>10} "
                   f"{'score':>6}"]
    for r in rows:
        lines.append(f"{r.family:<10} {r.runs:>5} {_pct(r.goal)} {_pct(r.collision)} "
                     f"{_pct(r.time_out)} {_pct(r.drift)} {r.errors:>4} "
                     f"{_num(r.mean_time_s, 8, 1)} "
                     f"{_num(r.path_ratio, 8, 2)} {_num(r.min_clearance_m, 10, 3)} "
                     f"{r.score:>6.3f}")
    lines.append(f"score {total:.3f} (mean over runs of success x ideal time / time "
                 "taken; README); drift: time-outs ended with the estimate at the goal")
    return "\n".join(lines)


def _pct(share: float) -> str:
    return f"{100 * share:>5.0f}%"


def _num(value: float, width: int, digits: int) -> str:
    return f"{'-':>{width}}" if math.isnan(value) else f"{value:>{width}.{digits}f}"


def _picture(report: BenchReport) -> int:
    import pandas as pd

    from fuzzynav.viz.bench import plot_bench
    from fuzzynav.world import load_world

    frame = pd.read_parquet(report.results_path)
    return plot_bench(frame, lambda label: load_world(report.out_dir / label),
                      report.out_dir / "bench.png", title=f"{report.name}: outcomes by family")
