"""The grid pass of `fuzzynav.rulebase.analysis`: batch inference over a product grid.

The input space is sampled at ``n`` points per input (``numpy.linspace(lo, hi, n)``), row
after row of the product grid in C order, in chunks so that memory stays bounded. Board
values come from the engine itself (``Engine.infer_batch``). Float values come from
`FloatGrid`, the engine's float arithmetic with what a product grid allows: memberships
are evaluated once at the ``n`` grid values of each input and rule strengths are built from
per-input tables by broadcasting (the rest is the engine's own `RulePlan` and
`FloatCentroid`, so the values are the engine's; a test checks it bit for bit).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from fuzzynav._types import BoolArray, FloatArray, IntArray
from fuzzynav.fuzzy.arithmetic import output_centroid
from fuzzynav.fuzzy.compile import compile_rulebase
from fuzzynav.fuzzy.engine import Engine
from fuzzynav.fuzzy.model import Mode, RuleBase
from fuzzynav.fuzzy.rules import RulePlan

__all__ = ["CHUNK_ROWS", "FloatGrid", "GridStats", "grid_values", "run_grid"]

CHUNK_ROWS = 8192          # rows per chunk: the (rules, rows) blocks stay in cache (measured)


def grid_values(rb: RuleBase, n: int) -> list[FloatArray]:
    """Per input, its ``n`` grid values (both ends included)."""
    return [np.linspace(v.lo, v.hi, n) for v in rb.inputs.values()]


class FloatGrid:
    """Float-mode inference on blocks of the grid (see the module docstring).

    A chip rule's strength is a min over inputs, and the grid is a product: per chip rule,
    the min over the last ``inner_dims`` inputs is tabulated once over their ``inner_size``
    combinations, the min over the other inputs per block, and a block's strengths are one
    broadcast min of the two. Min is exact in any order and the weights multiply as in the
    engine, so the strengths are bit for bit the engine's.
    """

    def __init__(self, rb: RuleBase, values: Sequence[FloatArray],
                 chunk_rows: int = CHUNK_ROWS) -> None:
        compiled = compile_rulebase(rb)
        self._plan = RulePlan(compiled)
        inputs = list(rb.inputs.values())
        n = len(values[0])
        n_chips = len(compiled.chip_rules)
        lanes = np.ones((len(values), n_chips, n))    # min of chip c's literals on input i
        for c, conj in enumerate(compiled.chip_rules):
            for lit in conj:
                i, t = compiled.literal_input[lit], compiled.literal_term[lit]
                mu = inputs[i].terms[compiled.input_terms[i][t]](values[i])
                np.minimum(lanes[i, c], 1.0 - mu if compiled.literal_negated[lit] else mu,
                           out=lanes[i, c])
        # Two inner inputs, fewer when their table would outgrow a chunk.
        self.inner_dims = max([m for m in range(min(len(values), 2) + 1)
                               if n ** m <= max(chunk_rows, 1)])
        self.inner_size = n ** self.inner_dims
        inner = np.ones((n_chips, 1))
        for i in range(len(values) - self.inner_dims, len(values)):
            inner = np.minimum(inner[:, :, None], lanes[i][:, None, :]).reshape(n_chips, -1)
        self._inner = inner
        self._outer_lanes = lanes[:len(values) - self.inner_dims]
        self._outer_shape = (n,) * len(self._outer_lanes)
        weights: dict[float, list[int]] = {}
        for c, w in enumerate(self._plan.chip_weights):
            if w is not None:
                weights.setdefault(w, []).append(c)
        self._weights = [(np.asarray(cs, dtype=np.intp), w) for w, cs in weights.items()]
        self._values = values
        self._outputs = []
        for k, (out, rel) in enumerate(zip(rb.outputs.values(), compiled.relative_to,
                                           strict=True)):
            self._outputs.append((output_centroid(rb, k), out.default, rel))

    @property
    def outer_size(self) -> int:
        return math.prod(self._outer_shape)

    def strengths(self, outer_lo: int, outer_hi: int) -> FloatArray:
        """(chip rules, rows) weighed strengths of the grid rows of outer blocks
        ``outer_lo:outer_hi`` (rows in C order: flat = outer * inner_size + inner)."""
        if not self._outer_shape:
            strengths = self._inner.copy()
        else:
            where = np.unravel_index(np.arange(outer_lo, outer_hi), self._outer_shape)
            outer = self._outer_lanes[0][:, where[0]]
            for lane, idx in zip(self._outer_lanes[1:], where[1:], strict=True):
                np.minimum(outer, lane[:, idx], out=outer)
            strengths = np.minimum(outer[:, :, None], self._inner[:, None, :]).reshape(
                outer.shape[0], -1)
        for chips, weight in self._weights:
            strengths[chips] = strengths[chips] * weight
        return strengths

    def infer(self, outer_lo: int, outer_hi: int, index: IntArray
              ) -> tuple[list[FloatArray], list[BoolArray], BoolArray]:
        """For the rows of outer blocks ``outer_lo:outer_hi`` (grid indices ``index``,
        inputs x rows): per output the values and the no-rule-fired flags, and per row
        whether any rule fired."""
        strengths = self.strengths(outer_lo, outer_hi)
        acts = self._plan.activations_batch(strengths)
        any_fired: BoolArray = np.asarray((strengths > 0.0).any(axis=0))
        values, empty = [], []
        for (centroid, default, rel), (lo, hi) in zip(self._outputs, self._plan.output_slices,
                                                      strict=True):
            den, num = centroid.batch(acts[lo:hi])
            none = ~(den > 0)
            with np.errstate(invalid="ignore", divide="ignore"):
                value = np.clip(num / den, centroid.lo, centroid.hi)
            value[none] = default
            if rel is not None:
                value += self._values[rel][index[rel]]
            values.append(value)
            empty.append(none)
        return values, empty, any_fired


@dataclass
class GridStats:
    """What one pass over the grid found (counts; the analysis turns them into fractions)."""

    n: int                                   # points per input
    shape: tuple[int, ...]
    uncovered: int = 0                       # rows where no rule fired at all
    uncovered_by_output: list[int] = field(default_factory=list)
    first_uncovered: list[int] = field(default_factory=list)   # flat index, one per chunk
    pair_counts: dict[tuple[int, int], IntArray] = field(default_factory=dict)
    err_sum: list[float] = field(default_factory=list)
    err_max: list[float] = field(default_factory=list)
    err_where: list[int] = field(default_factory=list)          # flat index of the max
    err_values: list[tuple[float, float]] = field(default_factory=list)  # (board, float)
    flag_disagree: list[int] = field(default_factory=list)      # no-rule flags differ

    @property
    def total(self) -> int:
        return math.prod(self.shape)


def run_grid(rb: RuleBase, n: int, mode: Mode, *, board: Engine | None,
             pairs: Sequence[tuple[int, int]], chunk_rows: int = CHUNK_ROWS) -> GridStats:
    """One chunked pass: coverage in ``mode``, board-vs-float error when ``board`` is given.

    ``mode`` BOARD needs ``board``. ``pairs`` are input index pairs for coverage maps.
    """
    values = grid_values(rb, n)
    names = list(rb.inputs)
    n_out = len(rb.outputs)
    stats = GridStats(n, (n,) * len(names), uncovered_by_output=[0] * n_out,
                      err_sum=[0.0] * n_out, err_max=[-1.0] * n_out, err_where=[0] * n_out,
                      err_values=[(0.0, 0.0)] * n_out, flag_disagree=[0] * n_out)
    stats.pair_counts = {p: np.zeros(n * n, dtype=np.int64) for p in pairs}
    floats = FloatGrid(rb, values, chunk_rows)
    step = max(1, chunk_rows // floats.inner_size)       # outer blocks per chunk
    for outer in range(0, floats.outer_size, step):
        outer_hi = min(outer + step, floats.outer_size)
        flat = np.arange(outer * floats.inner_size, outer_hi * floats.inner_size)
        index = np.array(np.unravel_index(flat, stats.shape), dtype=np.intp).reshape(
            len(names), flat.size)
        f_vals, f_empty, f_any = floats.infer(outer, outer_hi, index)
        b_vals: list[FloatArray] = []
        b_empty: list[BoolArray] = []
        if board is not None:
            out = board.infer_batch({name: values[i][index[i]] for i, name in enumerate(names)})
            b_vals = [out.outputs[o] for o in rb.outputs]
            b_empty = [out.no_rule_fired[o] for o in rb.outputs]
            b_none = out.strongest_rule < 0
        if mode is Mode.BOARD:
            _coverage(stats, flat, index, b_none, b_empty)
        else:
            _coverage(stats, flat, index, ~f_any, f_empty)
        if board is not None:
            _errors(stats, flat, board=b_vals, floats=f_vals, b_empty=b_empty, f_empty=f_empty)
    return stats


def _coverage(stats: GridStats, flat: IntArray, index: IntArray, none: BoolArray,
              empty: Sequence[BoolArray]) -> None:
    count = int(none.sum())
    stats.uncovered += count
    if count:
        stats.first_uncovered.append(int(flat[int(np.argmax(none))]))
    for o, e in enumerate(empty):
        stats.uncovered_by_output[o] += int(e.sum())
    for (a, b), counts in stats.pair_counts.items():
        if count:
            cells = index[a][none] * stats.n + index[b][none]
            np.add(counts, np.bincount(cells, minlength=counts.size), out=counts)


def _errors(stats: GridStats, flat: IntArray, *, board: Sequence[FloatArray],
            floats: Sequence[FloatArray], b_empty: Sequence[BoolArray],
            f_empty: Sequence[BoolArray]) -> None:
    for o, (vb, vf) in enumerate(zip(board, floats, strict=True)):
        err = np.abs(vb - vf)
        stats.err_sum[o] += float(err.sum())
        k = int(np.argmax(err))
        if err[k] > stats.err_max[o]:
            stats.err_max[o] = float(err[k])
            stats.err_where[o] = int(flat[k])
            stats.err_values[o] = (float(vb[k]), float(vf[k]))
        stats.flag_disagree[o] += int((b_empty[o] != f_empty[o]).sum())
