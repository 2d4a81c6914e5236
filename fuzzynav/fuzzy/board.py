"""The board arithmetic (SPEC section 5): the chip's fixed point, behind the engine.

The input is quantized to the nearest of ``elements`` points,
``k = floor((x - lo) * (elements - 1) / (hi - lo) + 0.5)``; grades are
``floor(mu * max_grade + 0.5)`` tabulated per term at the element values
(``numpy.linspace(lo, hi, elements)``); NOT = max_grade - g; AND/OR = integer min/max.
A weight acts on the integer firing grade as ``floor(g * w + 0.5)`` (weight 1 changes nothing,
and a weighted rule still fires with a grade the chip can hold). The centroid is computed on the
host from the integer aggregate: ``lo + step * sum(k agg) / sum(agg)``,
``step = (hi - lo) / (elements - 1)``. One row runs on `PackedBoardRules` (all rules in a few
big-integer operations) and the code-keyed centroid tables; many rows on numpy.

How far board mode is from float mode (with float ``resolution`` = ``elements``, so both
aggregates live on the same samples): quantizing an input moves it by at most h/2 (h its
element step), so an L-Lipschitz membership moves by at most L h / 2; each rounding to a grade
adds at most 1 / (2 max_grade) (literal, weight). min and max are 1-Lipschitz in the sup norm,
so the aggregates differ by at most ``delta = max(L h / 2) + 1 / max_grade`` everywhere, and
since ``c1 - c2 = sum((x - c2)(a1 - a2)) / sum(a1)``, the centroids by at most
``span * delta / mean(aggregate)`` (tests/fuzzy/test_properties.py checks exactly this).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from fuzzynav._types import FloatArray, IntArray
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.arithmetic import _literal_mfs, _literals_by_input, round_half_up
from fuzzynav.fuzzy.compile import CompiledRuleBase
from fuzzynav.fuzzy.defuzzify import BoardCentroid
from fuzzynav.fuzzy.model import BoardConfig, Mode, RuleBase
from fuzzynav.fuzzy.packed import MAX_PACKED_GRADE, PackedBoardRules
from fuzzynav.fuzzy.rules import RulePlan

__all__ = ["BoardArithmetic"]

_BoardState = tuple[Sequence[float], Sequence[int]]      # clipped inputs, lane view or acts


class BoardArithmetic:
    """The chip's fixed point: quantized inputs, integer grades, host centroid."""

    mode = Mode.BOARD
    zero = 0

    def __init__(self, rb: RuleBase, compiled: CompiledRuleBase, plan: RulePlan) -> None:
        self._plan = plan
        board = rb.board
        _check_board(board)
        self.max_grade = board.max_grade
        self.full_scale = float(board.max_grade)
        self.grade_dtype = np.uint8 if board.max_grade <= 255 else np.uint16
        n = board.elements
        self._lo = [v.lo for v in rb.inputs.values()]
        self._last = float(n - 1)
        self._span = [v.hi - v.lo for v in rb.inputs.values()]
        self._tables = self._literal_tables(rb, compiled)
        # Introspection path: per input, per element, the tuple of its literal grades.
        self._rows = [[tuple(col) for col in table.T.tolist()] for table in self._tables]
        self._batch_tables = [t.astype(self.grade_dtype) for t in self._tables]
        self._weights: dict[float, list[int]] = {}
        self._packed = (PackedBoardRules(self._lane_grades(compiled), plan.slot_chips,
                                         self.max_grade)
                        if self.max_grade <= MAX_PACKED_GRADE else None)
        self._all_chips = (1 << len(compiled.chip_rules)) - 1
        self._quantizer = list(zip(self._lo, self._span, strict=True))
        self.centroids = []
        self._out_lo, self._out_step = [], []
        for out in rb.outputs.values():
            xs = np.linspace(out.lo, out.hi, n)
            grades = np.stack([self.grades(mf(xs)) for mf in out.terms.values()])
            self.centroids.append(BoardCentroid(grades, self.max_grade))
            self._out_lo.append(out.lo)
            self._out_step.append((out.hi - out.lo) / (n - 1))
        # The centroid tables keyed by lane codes are built on the first row (they are the
        # largest part of compiling, and batch-only users never need them).
        self._fast = self._packed is not None and all(c.tabulated for c in self.centroids)
        self._code_tables: list[tuple[list[Any], int, int]] | None = None

    def _literal_tables(self, rb: RuleBase, compiled: CompiledRuleBase) -> list[IntArray]:
        """Per input: the grade of each of its literals (rows) at each element (columns)."""
        mfs = _literal_mfs(rb, compiled)
        n = rb.board.elements
        tables = []
        for var, lits in zip(rb.inputs.values(), _literals_by_input(compiled), strict=True):
            xs = np.linspace(var.lo, var.hi, n)
            rows = [self.grades(mfs[lit](xs)) for lit in lits]
            rows = [self.max_grade - g if compiled.literal_negated[lit] else g
                    for g, lit in zip(rows, lits, strict=True)]
            tables.append(np.array(rows, dtype=np.int64).reshape(len(lits), n))
        return tables

    def grades(self, mu: FloatArray) -> IntArray:
        """Membership values to board grades 0..max_grade."""
        return np.clip(round_half_up(np.asarray(mu) * self.max_grade), 0, self.max_grade)

    def element(self, input_index: int, x: float) -> int:
        """The nearest element of a clipped input value."""
        return int((x - self._lo[input_index]) * self._last / self._span[input_index] + 0.5)

    def elements_batch(self, input_index: int, x: FloatArray) -> IntArray:
        u = (x - self._lo[input_index]) * self._last / self._span[input_index] + 0.5
        return u.astype(np.intp)      # u >= 0.5: truncation is floor

    def _centroid_code_tables(self) -> list[tuple[list[Any], int, int]]:
        """Per output: the centroid's group tables keyed by lane codes."""
        assert self._packed is not None
        lanes, codes = self._packed.term_lanes, self._packed.codes
        out = []
        for c, (lo, hi) in zip(self.centroids, self._plan.output_slices, strict=True):
            mask, bits = c.unpack_params
            out.append((c.code_tables(lanes[lo:hi], codes), mask, bits))
        self._code_tables = out
        return out

    def _lane_grades(self, compiled: CompiledRuleBase) -> list[IntArray]:
        """Per input (elements, chip rules): the weighed min of each chip's literals on it."""
        n_chips = len(compiled.chip_rules)
        row_of = {lit: row for lits in _literals_by_input(compiled) for row, lit in enumerate(lits)}
        weights = self._plan.chip_weights
        lanes = []
        for i, table in enumerate(self._tables):
            # Padded (chips, width) rows into the table; the extra last row is max_grade.
            ext = np.vstack([table, np.full((1, table.shape[1]), self.max_grade)])
            rows = [[row_of[lit] for lit in conj if compiled.literal_input[lit] == i]
                    for conj in compiled.chip_rules]
            width = max([len(r) for r in rows] + [1])
            idx = np.array([r + [table.shape[0]] * (width - len(r)) for r in rows],
                           dtype=np.intp).reshape(n_chips, width)
            grades = ext[idx].min(axis=1).T                 # (elements, chips)
            for weight in {w for w in weights if w is not None}:
                cols = [c for c, w in enumerate(weights) if w == weight]
                grades[:, cols] = np.asarray(self.weight_table(weight))[grades[:, cols]]
            lanes.append(np.ascontiguousarray(grades))
        return lanes

    def row(self, xs: Sequence[float]) -> tuple[list[tuple[int, int]], _BoardState]:
        """Per output exact (sum agg, sum k agg) for one row of clipped inputs, and a state
        from which `firing` and `activations` are computed when asked for."""
        if self._fast:
            assert self._packed is not None
            view = self._packed.view(xs, self._quantizer, self._last)
            sums = []
            for groups, mask, bits in self._code_tables or self._centroid_code_tables():
                total = 0
                for getter, table in groups:
                    total += table[getter(view)]
                sums.append((total & mask, total >> bits))
            return sums, (xs, view)
        acts = self._slot_activations(xs)
        sums = [c.scalar(acts[lo:hi])
                for c, (lo, hi) in zip(self.centroids, self._plan.output_slices, strict=True)]
        return sums, (xs, acts)

    def _elements(self, xs: Sequence[float]) -> list[int]:
        last = self._last
        return [int((x - lo) * last / span + 0.5)
                for x, (lo, span) in zip(xs, self._quantizer, strict=True)]

    def _slot_activations(self, xs: Sequence[float]) -> list[int]:
        ks = self._elements(xs)
        if self._packed is not None:
            return self._packed.activations(ks)
        return self._plan.evaluate(self._literals(ks), self._all_chips, self.weigh, 0)

    def activations(self, state: _BoardState) -> list[int]:
        """Per output term (outputs, then terms) activation grades."""
        view = state[1]
        if self._fast:
            assert self._packed is not None
            return self._packed.decode(view)
        return list(view)

    def _literals(self, ks: Sequence[int]) -> tuple[int, ...]:
        literals: tuple[int, ...] = ()
        for rows, k in zip(self._rows, ks, strict=True):
            literals += rows[k]
        return literals

    def firing(self, state: _BoardState) -> list[int]:
        """Per rule firing grades."""
        literals = self._literals(self._elements(state[0]))
        return self._plan.rule_firing(self._plan.strengths(literals, self.weigh))

    def strengths_batch(self, xs: Sequence[FloatArray]) -> IntArray:
        """(chip rules, N) weighed strength grades for clipped input columns."""
        return self._plan.strengths_batch(self.literals_batch(xs), self.weigh_batch)

    def literals_batch(self, xs: Sequence[FloatArray]) -> IntArray:
        parts = [np.take(table, self.elements_batch(i, x), axis=1)   # (much faster than [:, k])
                 for i, (table, x) in enumerate(zip(self._batch_tables, xs, strict=True))]
        return np.concatenate(parts, axis=0) if parts else np.empty((0, 0), self.grade_dtype)

    def weight_table(self, weight: float) -> list[int]:
        """floor(g * weight + 0.5) for every grade g."""
        if weight not in self._weights:
            g = np.arange(self.max_grade + 1, dtype=np.float64)
            self._weights[weight] = round_half_up(g * weight).tolist()
        return self._weights[weight]

    def weigh(self, strength: int, weight: float) -> int:
        return self.weight_table(weight)[strength]

    def weigh_batch(self, strength: IntArray, weight: float) -> IntArray:
        table = np.asarray(self.weight_table(weight), dtype=strength.dtype)
        return np.take(table, strength)

    def crisp_map(self, output: int) -> tuple[float, float, float, float]:
        """(base, step, vmin, vmax): centroid = lo + step * (sum k agg / sum agg), unclamped."""
        return self._out_lo[output], self._out_step[output], -np.inf, np.inf

    def crisp_batch(self, output: int, den: npt.NDArray[Any], num: npt.NDArray[Any]
                    ) -> FloatArray:
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = np.asarray(num / den, dtype=np.float64)
        return self._out_lo[output] + self._out_step[output] * ratio


def _check_board(board: BoardConfig) -> None:
    checks = [("elements", board.elements, 2), ("grade_bits", board.grade_bits, 1),
              ("rules_per_chip", board.rules_per_chip, 1),
              ("inputs_per_chip", board.inputs_per_chip, 1),
              ("outputs_per_chip", board.outputs_per_chip, 1), ("chips", board.chips, 1)]
    for name, value, least in checks:
        if value < least:
            raise ParameterError(f"board.{name}: expected at least {least}, but got {value}")
    if board.grade_bits > 16:
        raise ParameterError(f"board.grade_bits: expected at most 16, but got {board.grade_bits}")
