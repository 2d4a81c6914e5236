"""``fuzzynav analyze RULEBASE``: coverage, conflicts, redundancy, board fit, quantization.

A text report on stdout by default, JSON with ``--json``; with ``--out DIR`` the coverage
maps (``coverage.png`` with every pair, ``coverage_IN1_IN2.png`` each) and the JSON
(``analysis.json``) are written into DIR. Rule numbers are 0-based, as everywhere.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import TYPE_CHECKING

import click

from fuzzynav.cli._numbers import fixed
from fuzzynav.cli._options import directory_out

if TYPE_CHECKING:
    from fuzzynav.fuzzy.model import RuleBase
    from fuzzynav.rulebase.analysis import Analysis

__all__ = ["analyze", "format_report"]

_MAX_DEFAULT_PAIRS = 15


@click.command()
@click.argument("rulebase", type=click.Path(dir_okay=False))
@click.option("--mode", type=click.Choice(["board", "float"]), default=None,
              help="Arithmetic of the coverage figures (default: the rule base's).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of the report.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default=None,
              callback=directory_out,
              help="Directory for the coverage maps and analysis.json.")
@click.option("--grid", type=click.IntRange(min=2), default=None,
              help="Grid points per input (default: about 3.2 million points in all).")
@click.option("--pair", "pairs", multiple=True, metavar="IN1,IN2",
              help="Inputs of a coverage map; repeat. Default with --out: every pair.")
def analyze(rulebase: str, *, mode: str | None, as_json: bool, out_dir: str | None,
            grid: int | None, pairs: tuple[str, ...]) -> None:
    """Analyze RULEBASE over a grid of its input space."""
    chosen = [_parse_pair(p) for p in pairs]
    from fuzzynav.rulebase.analysis import analyze as run_analysis
    from fuzzynav.rulebase.loader import load_rulebase

    rb = load_rulebase(rulebase)
    if out_dir is not None and not chosen:
        chosen = list(itertools.combinations(rb.inputs, 2))[:_MAX_DEFAULT_PAIRS]
    result = run_analysis(rb, mode=mode, grid=grid, pairs=chosen)
    data = json.dumps(result.to_dict(), indent=2, allow_nan=False)
    if out_dir is not None:
        _write_outputs(Path(out_dir), result, data)
    click.echo(data if as_json else format_report(rb, result))


def _parse_pair(text: str) -> tuple[str, str]:
    names = [s.strip() for s in text.split(",")]
    if len(names) != 2 or not all(names):
        raise click.BadParameter(f"expected two inputs as IN1,IN2, but got '{text}'",
                                 param_hint="--pair")
    return names[0], names[1]


def _write_outputs(out: Path, result: Analysis, data: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from fuzzynav.viz.analysis import plot_coverage_map, plot_coverage_maps

    try:
        out.mkdir(parents=True, exist_ok=True)
        (out / "analysis.json").write_text(data + "\n", encoding="utf-8")
        if result.coverage_maps:
            plot_coverage_maps(result.coverage_maps, title=f"{result.name}: where no rule "
                               f"fires ({result.mode.value} mode)").savefig(
                out / "coverage.png", dpi=100)
            for cmap in result.coverage_maps:
                plot_coverage_map(cmap).savefig(out / f"coverage_{cmap.x}_{cmap.y}.png",
                                                dpi=100)
    except OSError as exc:
        raise click.FileError(str(out), hint=exc.strerror or str(exc)) from None
    click.echo(f"wrote {out}", err=True)


def _pct(fraction: float) -> str:
    return f"{100.0 * fraction:.3g} %"


def format_report(rb: RuleBase, a: Analysis) -> str:
    """The text report of ``fuzzynav analyze``."""
    lines = [f"{a.name}: {len(rb.inputs)} inputs, {len(rb.outputs)} outputs, "
             f"{len(rb.rules)} rules; grid {a.grid}^{len(rb.inputs)} = {a.points:,} points, "
             f"{a.mode.value} mode", ""]
    lines += _coverage_lines(a)
    lines += _rule_lines(rb, a)
    lines += _board_lines(a)
    lines += _quantization_lines(a)
    lines += [f"note: {n}" for n in a.notes]
    return "\n".join(lines).rstrip()


def _coverage_lines(a: Analysis) -> list[str]:
    lines = [f"coverage: no rule fires on {_pct(a.uncovered_fraction)} of the grid"]
    for out, frac in a.uncovered_by_output.items():
        lines.append(f"  {out}: takes its default on {_pct(frac)}")
    for point in a.uncovered_examples:
        lines.append("  e.g. " + ", ".join(f"{k}={fixed(v, '.4g')}" for k, v in point.items()))
    return [*lines, ""]


def _rule_lines(rb: RuleBase, a: Analysis) -> list[str]:
    texts = [r.text or "(no text)" for r in rb.rules]
    lines = [f"conflicts: {len(a.conflicts) or 'none'}"]
    lines += [f"  rules {c.rules[0]} and {c.rules[1]}: same antecedent, {c.output} is "
              f"{c.terms[0]} / {c.terms[1]}" for c in a.conflicts]
    lines.append(f"redundant rules: {len(a.redundant) or 'none'}")
    lines += [f"  rule {r.rule} ({r.reason} by rule{'s' if len(r.by) > 1 else ''} "
              f"{', '.join(map(str, r.by))}): {texts[r.rule]}" for r in a.redundant]
    lines.append(f"rules that can never fire: {len(a.dead_rules) or 'none'}")
    lines += [f"  rule {d.rule} ({', '.join(d.modes)}): {d.reason}" for d in a.dead_rules]
    u = a.unused
    unused = ([f"input {v}" for v in u.inputs] + [f"output {v}" for v in u.outputs]
              + [f"input term {v}.{t}" for v, t in u.input_terms if v not in u.inputs]
              + [f"output term {v}.{t}" for v, t in u.output_terms if v not in u.outputs])
    lines.append(f"unused: {', '.join(unused) or 'none'}")
    return [*lines, ""]


def _board_lines(a: Analysis) -> list[str]:
    b = a.board
    lines = [f"board: {'fits' if b.fits else 'does NOT fit'}; {b.chip_rules} chip rules, "
             f"{b.chips_needed} chip{'s' if b.chips_needed != 1 else ''} needed of "
             f"{b.chips} ({b.rules_per_chip} rules, {b.inputs_per_chip} input and "
             f"{b.outputs_per_chip} output ports a chip); rule slots per chip: "
             f"{', '.join(map(str, b.per_chip))}"]
    lines += [f"  {p}" for p in b.problems]
    if b.overflow_rules:
        lines.append(f"  rules beyond the board: {', '.join(map(str, b.overflow_rules))}")
    lines.append("placement (chip: input ports; output ports: rules):")
    for chip in b.placement_dict():
        rules = ", ".join(str(s["rule"]) + ("" if len(s["outputs"]) == len(chip["outputs"])
                                            else f"[{'+'.join(s['outputs'])}]")
                          for s in chip["rules"])
        lines.append(f"  chip {chip['chip']}: {', '.join(chip['inputs']) or '-'}; "
                     f"{', '.join(chip['outputs'])}: rules {rules}")
    return [*lines, ""]


def _quantization_lines(a: Analysis) -> list[str]:
    if a.quantization is None:
        return []
    lines = ["quantization (|board - float| over the grid):"]
    for out, q in a.quantization.items():
        where = ", ".join(f"{k}={fixed(v, '.4g')}" for k, v in q.where.items())
        lines.append(f"  {out}: max {q.max_error:.4g} at {where} (board {q.board_value:.4g}, "
                     f"float {q.float_value:.4g}); mean {q.mean_error:.4g}")
        if q.default_disagreements:
            lines.append(f"    only one arithmetic took the default at "
                         f"{q.default_disagreements:,} points")
    return [*lines, ""]
