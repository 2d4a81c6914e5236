"""DIR/report.md of a tune: before and after on TRAIN and TEST, what moved, the diff."""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from typing import Any

__all__ = ["FIGURE_COLUMNS", "report_markdown"]

#: (key of `bench_figures`, column heading) of the before/after table.
FIGURE_COLUMNS = (("runs", "runs"), ("goals", "goals"), ("collisions", "collisions"),
                  ("time_outs", "time-outs"), ("errors", "errors"),
                  ("mean_time_s", "mean time to goal [s]"),
                  ("mean_time_ratio", "time / ideal"), ("objective", "objective"))


def _cell(value: Any) -> str:
    if isinstance(value, float):
        return "–" if math.isnan(value) else f"{value:.2f}"
    return str(value)


def figures_table(rows: Sequence[tuple[str, str, Mapping[str, Any]]]) -> list[str]:
    """A Markdown table of (suite, rule base, figures) rows."""
    head = ["suite", "rule base", *(h for _, h in FIGURE_COLUMNS)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for suite, label, figures in rows:
        cells = [suite, label, *(_cell(figures.get(k, math.nan)) for k, _ in FIGURE_COLUMNS)]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def moved_lines(start: Mapping[str, list[float]], tuned: Mapping[str, list[float]]) -> list[str]:
    """One line a group whose values changed: ``path: [start] -> [tuned]``."""
    return [f"- `{path}`: {list(start[path])} -> {list(values)}"
            for path, values in tuned.items() if list(values) != list(start.get(path, []))]


def rulebase_diff(before: str, after: str, name: str) -> list[str]:
    diff = difflib.unified_diff(before.splitlines(), after.splitlines(),
                                f"{name} (start)", "tuned.yaml", lineterm="")
    return ["```diff", *diff, "```"]


def report_markdown(info: Mapping[str, Any], rows: Sequence[tuple[str, str, Mapping[str, Any]]],
                    moved: list[str], diff: list[str], plot_file: str | None) -> str:
    """The report (``info``: rule base, suites, sampler, seed, trials, best, weights, dir)."""
    lines = [f"# fuzzynav tune: {info['rulebase']}", "",
             f"- training suite: `{info['train']}`; held-out suite: `{info['holdout']}` "
             "(never seen by the optimiser)",
             f"- sampler {info['sampler']}, seed {info['seed']}; {info['finished']} trials "
             f"finished{' (interrupted: the best so far is kept)' if info['interrupted'] else ''}"
             f"; best: trial {info['best']}",
             f"- objective (mean per run): {info['weights']['collision']} x collision + "
             f"{info['weights']['time_out']} x time-out + {info['weights']['time']} x "
             "time / ideal time (goals only); computed on the training suite only",
             f"- live view: `optuna-dashboard {info['storage']}`", "",
             "## Before and after", "", *figures_table(rows), "",
             "## What moved", "", *(moved or ["- nothing: the start was the best trial"]), "",
             "## Rule-base diff", "", *diff, ""]
    if plot_file is not None:
        lines += ["## Optimisation history", "", f"![objective by trial]({plot_file})", ""]
    return "\n".join(lines)
