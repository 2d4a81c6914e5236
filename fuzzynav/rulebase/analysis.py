"""Analysis of a rule base: coverage, conflicts, redundancy, dead rules, board fit, quantization.

``analyze(rb)`` combines a static part (`analysis_rules`: what the rules say) and one batch
pass over a product grid of the input space (`analysis_grid`):

* coverage: the fraction of grid points where no rule fires at all, and per output where
  no rule concluding it fires (the output takes its ``default`` there), with example points
  and, for pairs of inputs, a map of the uncovered fraction over the two (the other inputs
  run over their whole grid);
* quantization: per output, |board - float| over the grid: max (and where), mean.

The grid has ``n`` points per input, ``numpy.linspace(lo, hi, n)``: ``n ** inputs`` points.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.errors import BoardCapacityError, ParameterError, did_you_mean
from fuzzynav.fuzzy.compile import compile_rulebase
from fuzzynav.fuzzy.features import float_only
from fuzzynav.fuzzy.model import Mode, RuleBase
from fuzzynav.rulebase.analysis_grid import CHUNK_ROWS, GridStats, grid_values, run_grid
from fuzzynav.rulebase.analysis_rules import (
    BoardFit,
    Conflict,
    DeadRule,
    Redundancy,
    Unused,
    board_fit,
    conflicts,
    dead_rules,
    redundancies,
    unused,
)

__all__ = ["MAX_GRID_POINTS", "Analysis", "CoverageMap", "Quantization", "analyze",
           "default_grid"]

MAX_GRID_POINTS = 50_000_000     # beyond this, a pass takes minutes: refuse, say so
_DEFAULT_POINTS = 3_200_000      # the default grid: about this many points (20^5)
_MAX_DEFAULT_N = 101
_EXAMPLES = 5


@dataclass(frozen=True)
class CoverageMap:
    """Fraction of grid points where no rule fires, over inputs ``x`` (axis 1) and ``y``."""

    x: str
    y: str
    x_values: FloatArray
    y_values: FloatArray
    uncovered: FloatArray        # (len(y_values), len(x_values)) in [0, 1]


@dataclass(frozen=True)
class Quantization:
    """|board - float| of one output over the grid."""

    max_error: float
    mean_error: float
    where: dict[str, float]          # the grid point of the max error
    board_value: float
    float_value: float
    default_disagreements: int       # points where only one arithmetic took the default


@dataclass(frozen=True)
class Analysis:
    """Everything `analyze` found; ``to_dict()`` gives the JSON of ``fuzzynav analyze``."""

    name: str
    mode: Mode
    grid: int                                   # points per input
    points: int                                 # grid points in all
    uncovered_fraction: float                   # no rule fires at all
    uncovered_by_output: dict[str, float]       # the output takes its default
    uncovered_examples: tuple[dict[str, float], ...]
    coverage_maps: tuple[CoverageMap, ...]
    conflicts: tuple[Conflict, ...]
    redundant: tuple[Redundancy, ...]
    unused: Unused
    dead_rules: tuple[DeadRule, ...]
    board: BoardFit
    quantization: dict[str, Quantization] | None   # None: the rule base does not fit
    notes: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready data (rule indices are 0-based, as in `InferenceResult.firing`)."""
        unused_terms = ([{"role": "input", "variable": v, "term": t}
                         for v, t in self.unused.input_terms]
                        + [{"role": "output", "variable": v, "term": t}
                           for v, t in self.unused.output_terms])
        return {
            "name": self.name, "mode": self.mode.value, "grid": self.grid,
            "points": self.points,
            "uncovered_fraction": self.uncovered_fraction,
            "coverage": {"outputs": self.uncovered_by_output,
                         "examples": list(self.uncovered_examples)},
            "conflicts": [list(c.rules) for c in self.conflicts],
            "conflict_details": [{"rules": list(c.rules), "output": c.output,
                                  "terms": list(c.terms)} for c in self.conflicts],
            "redundant": [{"rule": r.rule, "by": list(r.by), "reason": r.reason}
                          for r in self.redundant],
            "unused_terms": unused_terms,
            "unused_inputs": list(self.unused.inputs),
            "unused_outputs": list(self.unused.outputs),
            "dead_rules": [{"rule": d.rule, "modes": list(d.modes), "reason": d.reason}
                           for d in self.dead_rules],
            "board": {"fits": self.board.fits, "chips": self.board.chips,
                      "rules_per_chip": self.board.rules_per_chip,
                      "inputs_per_chip": self.board.inputs_per_chip,
                      "outputs_per_chip": self.board.outputs_per_chip,
                      "chip_rules": self.board.chip_rules,
                      "chips_needed": self.board.chips_needed,
                      "per_chip": list(self.board.per_chip),
                      "overflow_rules": list(self.board.overflow_rules),
                      "problems": list(self.board.problems)},
            "placement": self.board.placement_dict(),
            "quantization": None if self.quantization is None else {
                out: {"max_error": q.max_error, "mean_error": q.mean_error, "where": q.where,
                      "board_value": q.board_value, "float_value": q.float_value,
                      "default_disagreements": q.default_disagreements}
                for out, q in self.quantization.items()},
            "notes": list(self.notes),
        }


def default_grid(n_inputs: int) -> int:
    """Points per input of the default grid: about 3.2 million points, at most 101 a side."""
    return min(_MAX_DEFAULT_N, _largest_grid(_DEFAULT_POINTS, n_inputs))


def analyze(rb: RuleBase, *, mode: Mode | str | None = None, grid: int | None = None,
            pairs: Sequence[tuple[str, str]] | None = None,
            chunk_rows: int = CHUNK_ROWS) -> Analysis:
    """Analyze ``rb`` (see the module docstring).

    ``mode``: the arithmetic of the coverage figures (default: the rule base's); a board
    mode on a rule base that does not fit its board falls back to float, with a note.
    ``grid``: points per input (default `default_grid`). ``pairs``: input pairs for
    coverage maps (default none; ``"all"`` pairs are the caller's to list).
    """
    features = float_only(rb)
    if features:       # coverage, conflicts and redundancy are max-min notions here
        raise ParameterError(
            "analyze covers max-min rule bases (the chip's operators); this one uses "
            + "; ".join(f"{'.'.join(map(str, p))}: {why.split(' (')[0].removeprefix('use ')}"
                        for p, why in features))
    run_mode = _mode(mode if mode is not None else rb.mode)
    n = default_grid(len(rb.inputs)) if grid is None else grid
    _check_grid(n, len(rb.inputs))
    index_pairs = [_pair(rb, p) for p in pairs or ()]
    compiled = compile_rulebase(rb)
    fit = board_fit(rb, compiled)
    notes = []
    try:
        board_engine = rb.engine(Mode.BOARD)
    except BoardCapacityError:
        board_engine = None
        notes.append("the rule base does not fit its board: no quantization figures")
        if run_mode is Mode.BOARD:
            run_mode = Mode.FLOAT
            notes.append("coverage is computed in float mode")
    stats = run_grid(rb, n, run_mode, board=board_engine, pairs=index_pairs,
                     chunk_rows=chunk_rows)
    return Analysis(
        name=rb.name, mode=run_mode, grid=n, points=stats.total,
        uncovered_fraction=stats.uncovered / stats.total,
        uncovered_by_output={o: c / stats.total
                             for o, c in zip(rb.outputs, stats.uncovered_by_output, strict=True)},
        uncovered_examples=_examples(rb, stats),
        coverage_maps=tuple(_coverage_map(rb, stats, p) for p in index_pairs),
        conflicts=tuple(conflicts(compiled)), redundant=tuple(redundancies(compiled)),
        unused=unused(rb), dead_rules=tuple(dead_rules(rb, compiled)), board=fit,
        quantization=None if board_engine is None else _quantization(rb, stats),
        notes=tuple(notes))


def _mode(mode: Mode | str) -> Mode:
    if isinstance(mode, Mode):
        return mode
    choices = [m.value for m in Mode]
    if mode not in choices:
        raise ParameterError(f"mode: expected one of {', '.join(choices)}, but got "
                             f"{mode!r}{did_you_mean(str(mode), choices)}")
    return Mode(mode)


def _check_grid(n: int, n_inputs: int) -> None:
    if n < 2:
        raise ParameterError(f"grid: expected at least 2 points per input, but got {n}")
    total = n ** n_inputs
    if total > MAX_GRID_POINTS:
        raise ParameterError(
            f"grid: {n} points per input over {n_inputs} inputs is {total:,} points, more "
            f"than {MAX_GRID_POINTS:,}; use at most {_largest_grid(MAX_GRID_POINTS, n_inputs)}")


def _largest_grid(points: int, n_inputs: int) -> int:
    """The largest n >= 2 with n ** n_inputs <= points."""
    if n_inputs <= 0:
        return 2
    n = max(2, int(points ** (1 / n_inputs)))
    while n > 2 and n ** n_inputs > points:
        n -= 1
    while (n + 1) ** n_inputs <= points:
        n += 1
    return n


def _pair(rb: RuleBase, pair: tuple[str, str]) -> tuple[int, int]:
    names = list(rb.inputs)
    for name in pair:
        if name not in names:
            raise ParameterError(f"coverage map: unknown input '{name}'"
                                 + (did_you_mean(name, names)
                                    or f"; expected one of: {', '.join(names)}"))
    if pair[0] == pair[1]:
        raise ParameterError(f"coverage map: expected two different inputs, but got "
                             f"'{pair[0]}' twice")
    return names.index(pair[0]), names.index(pair[1])


def _point(rb: RuleBase, stats: GridStats, flat: int) -> dict[str, float]:
    values = grid_values(rb, stats.n)
    index = np.unravel_index(flat, stats.shape)
    return {name: float(values[i][index[i]]) for i, name in enumerate(rb.inputs)}


def _examples(rb: RuleBase, stats: GridStats) -> tuple[dict[str, float], ...]:
    firsts = stats.first_uncovered
    if not firsts:
        return ()
    picks = sorted({firsts[round(k)] for k in np.linspace(0, len(firsts) - 1,
                                                          min(_EXAMPLES, len(firsts)))})
    return tuple(_point(rb, stats, f) for f in picks)


def _coverage_map(rb: RuleBase, stats: GridStats, pair: tuple[int, int]) -> CoverageMap:
    values = grid_values(rb, stats.n)
    names = list(rb.inputs)
    per_cell = stats.total // (stats.n * stats.n)
    grid = stats.pair_counts[pair].reshape(stats.n, stats.n) / per_cell   # [a, b]
    return CoverageMap(names[pair[0]], names[pair[1]], values[pair[0]], values[pair[1]],
                       np.ascontiguousarray(grid.T))


def _quantization(rb: RuleBase, stats: GridStats) -> dict[str, Quantization]:
    return {out: Quantization(max_error=stats.err_max[o], mean_error=stats.err_sum[o] / stats.total,
                              where=_point(rb, stats, stats.err_where[o]),
                              board_value=stats.err_values[o][0],
                              float_value=stats.err_values[o][1],
                              default_disagreements=stats.flag_disagree[o])
            for o, out in enumerate(rb.outputs)}
