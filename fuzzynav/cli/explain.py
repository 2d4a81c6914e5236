"""``fuzzynav explain RUN_DIR --time T``: the inference of a run nearest T, opened up.

Prints each input with its value and its grade in every term, each rule that fired with
its strength, each output's term activations and crisp value (`fuzzynav.sim.explain`);
``--json`` prints the same as JSON; ``--plot F.png`` draws the rule-viewer picture and
the sonar ring at that moment.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import click

if TYPE_CHECKING:
    from fuzzynav.sim.explain import Explanation

__all__ = ["explain"]


@click.command()
@click.argument("run_dir", metavar="RUN_DIR", type=click.Path())
@click.option("--time", "time_s", required=True, type=float, metavar="T",
              help="Simulated time [s]: the inference nearest it is explained.")
@click.option("--rulebase", "rulebase_file", type=click.Path(dir_okay=False),
              help="Rule base (default: the run's own, from summary.json).")
@click.option("--mode", type=click.Choice(["board", "float"]),
              help="Arithmetic (default: the run's).")
@click.option("--plot", "plot_file", type=click.Path(dir_okay=False),
              help="Also draw it to this image (.png, .svg, .pdf).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of text.")
def explain(run_dir: str, *, time_s: float, rulebase_file: str | None, mode: str | None,
            plot_file: str | None, as_json: bool) -> None:
    """Explain the inference of RUN_DIR (or its trace.parquet) nearest --time."""
    from fuzzynav.sim.explain import explain as explain_run
    from fuzzynav.sim.rundir import load_run, run_rulebase

    ex = explain_run(run_dir, time_s, rulebase=rulebase_file, mode=mode)
    if as_json:
        click.echo(json.dumps(ex.to_dict(), indent=2))
    else:
        click.echo(_text(ex))
    if plot_file is not None:
        import matplotlib

        matplotlib.use("Agg")
        from fuzzynav.viz.explain import plot_explanation

        rb = run_rulebase(load_run(run_dir), rulebase_file)
        try:
            plot_explanation(ex, rb, plot_file)
        except (OSError, ValueError) as exc:
            raise click.FileError(plot_file, hint=str(exc)) from None
        click.echo(f"wrote {plot_file}", err=as_json)


def _in_block(ex: Explanation, rule: int) -> str:
    block = ex.block(rule)
    return f"[{block}] " if block else ""


def _text(ex: Explanation) -> str:
    lines = [f"{ex.rulebase} ({ex.mode.value}): the inference at t = {ex.time_s:.2f} s "
             f"(trace row {ex.row})"]
    if not ex.matches_run:
        lines.append("  note: these outputs differ from the recorded ones (the rule base "
                     "changed since the run, or another one or another mode was given)")
    lines.append("inputs (value: grade in each term)")
    for i in ex.inputs:
        grades = "  ".join(f"{t} {g:.3f}" for t, g in i.grades.items())
        clipped = " (clipped to its range)" if i.clipped else ""
        lines.append(f"  {i.name:16s} {i.value:10.4g}{clipped}   {grades}")
    lines.append(f"rules fired ({len(ex.fired)}, strongest first)")
    lines += [f"  #{r:<3d} {s:.3f}  {_in_block(ex, r)}{t}" for r, s, t in ex.fired] or ["  none"]
    if ex.blocks:
        lines.append("blocks (strongest firing)")
        lines += [f"  {name:16s} {s:.3f}" for name, s in ex.blocks.items()]
    lines.append("outputs (term activations -> crisp value)")
    for o in ex.outputs:
        acts = "  ".join(f"{t} {a:.3f}" for t, a in o.activation.items())
        default = "  (no rule fired: its default)" if o.no_rule else ""
        rel = f" = {o.value - o.offset:.4g} + {o.offset:.4g}" if o.offset else ""
        lines.append(f"  {o.name:16s} {o.value:10.4g}{rel}{default}   {acts}")
    return "\n".join(lines)
