"""The inference engine: a compiled rule base plus an arithmetic (board or float).

``Engine(rb, mode)`` compiles once (names to indices, DNF, tables); ``infer`` runs one row in
plain Python, ``infer_batch`` many rows with numpy. Both apply one policy per row:

* an output whose aggregate is empty (no rule concluding it fired) takes its declared
  ``default`` and is flagged in ``no_rule_fired``; never NaN (infinite only where a
  Tsukamoto sigmoid consequent is at grade 1, as in fuzzylite);
* an input outside its range is clipped to it and flagged in ``clipped``;
* a NaN or infinite input raises `InferenceInputError` naming the input (and the row);
* a missing or unknown input name raises `InferenceInputError` listing the valid names.

An output declared ``relative_to`` an input is that input's crisp value as given (before
clipping or quantizing) plus the centroid; its default is relative too.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from fuzzynav._types import BoolArray, FloatArray
from fuzzynav.errors import BoardCapacityError, InferenceInputError, ParameterError, did_you_mean
from fuzzynav.fuzzy.arithmetic import FloatArithmetic, output_centroid
from fuzzynav.fuzzy.board import BoardArithmetic
from fuzzynav.fuzzy.compile import CompiledRuleBase, compile_outline, compile_rulebase
from fuzzynav.fuzzy.defuzzify import Centroid
from fuzzynav.fuzzy.features import float_only
from fuzzynav.fuzzy.general import GeneralArithmetic
from fuzzynav.fuzzy.model import Mode, RuleBase
from fuzzynav.fuzzy.placement import Placement, check_board_capacity, place_rules
from fuzzynav.fuzzy.result import BatchResult, InferenceResult
from fuzzynav.fuzzy.rules import RulePlan

__all__ = ["BatchResult", "Engine", "InferenceResult"]

Arithmetic = FloatArithmetic | BoardArithmetic | GeneralArithmetic
_NOTHING: frozenset[str] = frozenset()
_OutPlan = tuple[str, tuple[int, int], Centroid, float, int | None]
_CHUNK_ROWS = 4096      # batch rows per pass: keeps the (rules, rows) blocks in cache


_INF = math.inf
_NEG_INF = -math.inf


class _NonFiniteError(Exception):
    """Raised inside the clipping pass; turned into an `InferenceInputError` naming the input."""


def _non_finite() -> float:
    raise _NonFiniteError


def _forward_fill(values: FloatArray, empty: BoolArray, first: float) -> None:
    """values[k] = the last value where not empty before k (``first`` before any)."""
    index = np.where(empty, -1, np.arange(values.shape[0]))
    last = np.maximum.accumulate(index)
    filled = np.where(last >= 0, values[np.maximum(last, 0)], first)
    values[:] = np.where(empty, filled, values)


def _dotted(path: Sequence[str | int]) -> str:
    return "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path).lstrip(".")


def _parse_mode(mode: Mode | str) -> Mode:
    if isinstance(mode, Mode):
        return mode
    choices = [m.value for m in Mode]
    if isinstance(mode, str) and mode in choices:
        return Mode(mode)
    hint = did_you_mean(mode, choices) if isinstance(mode, str) else ""
    raise ParameterError(f"mode: expected one of {', '.join(choices)}, but got {mode!r}{hint}")


def _strongest(firing: npt.NDArray[Any]) -> npt.NDArray[np.int64]:
    """Per column of (rules, N) ``firing``: the first rule of maximal strength, -1 if none.

    (``argmax(axis=0)`` is strided and ~10x slower than these contiguous reductions.)
    """
    n_rules, n_rows = firing.shape
    if n_rules == 0:
        return np.full(n_rows, -1, dtype=np.int64)
    if firing.dtype.kind == "u" and firing.dtype.itemsize <= 2 and n_rules < 1 << 16:
        # Integer grades: pack (grade, -rule) into one word and take a plain max.
        key = (firing.astype(np.uint32) << np.uint32(16)) | (
            np.uint32(0xFFFF) - np.arange(n_rules, dtype=np.uint32))[:, None]
        top = key.max(axis=0)
        best = 0xFFFF - (top & np.uint32(0xFFFF)).astype(np.int64)
        return np.where(top > 0xFFFF, best, -1)
    strongest = firing.max(axis=0)
    best = np.full(n_rows, -1, dtype=np.int64)
    for r in range(n_rules - 1, -1, -1):
        best[(firing[r] == strongest) & (strongest > 0)] = r
    return best


class Engine:
    """A rule base compiled for one arithmetic; holds tables, not per-call state."""

    def __init__(self, rulebase: RuleBase, mode: Mode | str | None = None, *,
                 compiled: bool = True) -> None:
        """``compiled``: float max-min runs the compiled kernels where built (the same bits;
        `fuzzynav.fuzzy._cfuzzy`): batches' literals to centroids, a row's centroid."""
        self._rulebase = rulebase
        self._mode = _parse_mode(rulebase.mode if mode is None else mode)
        general = float_only(rulebase)
        if general and self._mode is Mode.BOARD:
            where = f"{rulebase.file}: " if rulebase.file else ""
            raise BoardCapacityError([f"{where}{_dotted(path)}: board mode cannot {why} "
                                      "(it runs in float mode)" for path, why in general])
        self._compiled = compile_outline(rulebase) if general else compile_rulebase(rulebase)
        self._plan = RulePlan(self._compiled)
        arith: Arithmetic
        self._placement: Placement | None = None
        if self._mode is Mode.BOARD:
            self._placement = check_board_capacity(self._compiled, rulebase.board)
            arith = BoardArithmetic(rulebase, self._compiled, self._plan)
        elif general:
            arith = GeneralArithmetic(
                rulebase, lambda o: output_centroid(rulebase, o, compiled=compiled))
        else:
            arith = FloatArithmetic(rulebase, self._compiled, self._plan, kernel=compiled)
        self._arith = arith
        self._lock = [o.lock_previous for o in rulebase.outputs.values()]
        self._names = self._compiled.input_names
        self._lo = [v.lo for v in rulebase.inputs.values()]
        self._hi = [v.hi for v in rulebase.inputs.values()]
        outs = list(rulebase.outputs.values())
        self._defaults = [o.default for o in outs]
        self._relative = self._compiled.relative_to
        self._out_plan: list[_OutPlan] = list(zip(
            self._compiled.output_names, self._plan.output_slices, arith.centroids,
            self._defaults, self._relative, strict=True))
        # One row: value = base + step * (num / den), then kept in [vmin, vmax].
        self._row_plan = [(name, default, rel, *arith.crisp_map(o))
                          for o, (name, _, _, default, rel) in enumerate(self._out_plan)]

    # ---- introspection ----
    @property
    def mode(self) -> Mode:
        return self._mode

    @property
    def rulebase(self) -> RuleBase:
        return self._rulebase

    @property
    def input_names(self) -> tuple[str, ...]:
        return self._compiled.input_names

    @property
    def output_names(self) -> tuple[str, ...]:
        return self._compiled.output_names

    @property
    def compiled(self) -> CompiledRuleBase:
        """The name-resolved, OR-expanded form of the rule base."""
        return self._compiled

    @property
    def placement(self) -> Placement:
        """The rules placed onto chips (`fuzzynav.fuzzy.placement`; float mode: where they
        would go, even when that takes more chips than the board has)."""
        if self._placement is None:
            self._placement = place_rules(self._compiled, self._rulebase.board)
        return self._placement

    @property
    def chip_layout(self) -> tuple[tuple[int, ...], ...]:
        """The rule index of each rule slot, chip by chip."""
        p = self.placement
        return tuple(p.rules_of_chip(c) for c in range(len(p.chips)))

    @property
    def chips_used(self) -> int:
        """Chips the rule base occupies on the board (at least one)."""
        return self.placement.chips_needed

    def __repr__(self) -> str:
        rb = self._rulebase
        return (f"Engine({rb.name!r}, mode={self._mode.value}, inputs={len(rb.inputs)}, "
                f"outputs={len(rb.outputs)}, rules={len(rb.rules)})")

    # ---- one row ----
    def infer(self, inputs: Mapping[str, float],
              previous: Mapping[str, float] | None = None) -> InferenceResult:
        """Infer one row; see the module docstring for the policy. ``previous``: the last
        outputs, kept by a ``lock_previous`` output when no rule fires."""
        try:
            raw = [float(inputs[n]) for n in self._names]
        except (KeyError, TypeError, ValueError):
            self._check_names(inputs)
            raise self._not_numbers(inputs) from None
        if len(inputs) != len(raw):
            self._check_names(inputs)
        if previous is None:
            return self._infer_raw(raw)
        return self._locked(self._infer_raw(raw, self._kept(previous)), previous)

    def infer_row(self, values: Sequence[float]) -> InferenceResult:
        """Infer one row given positionally, in `input_names` order (no name look-ups:
        the per-step form for a controller that computes its inputs in that order)."""
        if len(values) != len(self._names):
            raise InferenceInputError(
                f"inputs: expected {len(self._names)} values ({', '.join(self._names)}), "
                f"but got {len(values)}", input_name=None)
        try:
            raw = [float(v) for v in values]
        except (TypeError, ValueError):
            raise self._not_numbers(dict(zip(self._names, values, strict=True))) from None
        return self._infer_raw(raw)

    def _kept(self, previous: Mapping[str, float] | None) -> list[float] | None:
        """What each lock-previous output keeps (NaN: nothing yet) for the general engine,
        whose functions read the kept value inside the inference; None: nothing to keep."""
        if not isinstance(self._arith, GeneralArithmetic) or not any(self._lock):
            return None
        return [float((previous or {}).get(name, math.nan)) for name, *_ in self._out_plan]

    def _locked(self, result: InferenceResult, previous: Mapping[str, float]
                ) -> InferenceResult:
        """Outputs that lock their previous value take it where no rule fired."""
        for (name, *_), lock in zip(self._out_plan, self._lock, strict=True):
            if lock and name in result.no_rule_fired and name in previous:
                result.outputs[name] = float(previous[name])
        return result

    def _infer_raw(self, raw: list[float], kept: list[float] | None = None
                   ) -> InferenceResult:
        # Clipping costs what the in-range path costs: one pass of comparisons, NaN and the
        # infinities fail them all and end in _non_finite. (strict=False: every list here
        # has one entry per input or output by construction, and the check costs ~0.5 us.)
        try:
            xs = [x if lo <= x <= hi else lo if _NEG_INF < x < lo else
                  hi if hi < x < _INF else _non_finite()
                  for x, lo, hi in zip(raw, self._lo, self._hi, strict=False)]
        except _NonFiniteError:
            self._check_finite(raw)
            raise   # pragma: no cover (_check_finite raises)
        arith = self._arith
        if kept is None:
            sums, state = arith.row(xs)
        else:                               # only the general engine keeps values (`_kept`)
            assert isinstance(arith, GeneralArithmetic)
            sums, state = arith.row(xs, kept)
        outputs: dict[str, float] = {}
        empty = _NOTHING
        for (name, default, rel, base, step, vmin, vmax), (den, num) in zip(
                self._row_plan, sums, strict=False):
            if den > 0:
                value = base + step * (num / den)
                if value < vmin:            # rounding guard (float mode only)
                    value = vmin
                elif value > vmax:
                    value = vmax
            else:
                value = default
                empty = empty | {name}
            outputs[name] = value if rel is None else raw[rel] + value
        return InferenceResult(outputs, empty, (self._names, raw, xs), self._mode,
                               arith.full_scale, self._compiled, arith, state)

    def _check_finite(self, raw: Sequence[float]) -> None:
        for k, x in enumerate(raw):
            if not math.isfinite(x):
                raise InferenceInputError(
                    f"input '{self._names[k]}' is {x}: expected a finite number in "
                    f"[{self._lo[k]}, {self._hi[k]}]", input_name=self._names[k], row=None)

    def _check_names(self, inputs: Mapping[str, Any]) -> None:
        valid = ", ".join(self._names)
        unknown = [k for k in inputs if k not in self._names]
        missing = [n for n in self._names if n not in inputs]
        problems = [f"unknown input '{k}'{did_you_mean(str(k), missing or self._names)}"
                    for k in unknown]
        problems += [f"missing input '{n}'" for n in missing]
        if problems:
            raise InferenceInputError("; ".join(problems) + f" (inputs: {valid})",
                                      input_name=(unknown or missing)[0])

    def _not_numbers(self, inputs: Mapping[str, Any]) -> InferenceInputError:
        for n in self._names:
            try:
                float(inputs[n])
            except (TypeError, ValueError):
                return InferenceInputError(
                    f"input '{n}': expected a number, but got {inputs[n]!r}", input_name=n)
        return InferenceInputError("inputs: expected numbers")   # pragma: no cover

    # ---- many rows ----
    def infer_batch(self, inputs: Mapping[str, npt.ArrayLike],
                    previous: Mapping[str, float] | None = None) -> BatchResult:
        """Infer every row of equally long input columns (scalars broadcast). An output
        that locks its previous value reads the rows as consecutive calls: where no rule
        fired it keeps the last row's value (``previous``, else its default, before the
        first)."""
        self._check_names(inputs)
        raw = self._columns(inputs)
        n_rows = raw[0].shape[0] if raw else 1
        clipped_flags: dict[str, BoolArray] = {}
        xs: list[FloatArray] = []
        for k, col in enumerate(raw):
            outside = (col < self._lo[k]) | (col > self._hi[k])
            clipped_flags[self._names[k]] = outside
            xs.append(np.clip(col, self._lo[k], self._hi[k]) if outside.any() else col)
        values = [np.empty(n_rows) for _ in self._out_plan]
        empty = [np.empty(n_rows, dtype=bool) for _ in self._out_plan]
        strongest = np.empty(n_rows, dtype=np.int64)
        kept = self._kept(previous)
        for start in range(0, n_rows, _CHUNK_ROWS):
            rows = slice(start, min(start + _CHUNK_ROWS, n_rows))
            self._batch_chunk([x[rows] for x in xs], rows, values, empty, strongest, kept=kept)
        for o, (_, _, _, default, rel) in enumerate(self._out_plan):
            values[o][empty[o]] = default
            if rel is not None:
                values[o] += raw[rel]
            if self._lock[o] and empty[o].any():
                _forward_fill(values[o], empty[o],
                              (previous or {}).get(self._out_plan[o][0], default))
        names = self._compiled.output_names
        return BatchResult(dict(zip(names, values, strict=True)),
                           dict(zip(names, empty, strict=True)), clipped_flags, strongest,
                           self._mode)

    def firing_batch(self, inputs: Mapping[str, npt.ArrayLike]) -> FloatArray:
        """Per row and rule, shape (N, rules): the firing strength after its weight, in
        [0, 1], as `InferenceResult.firing` gives it for one row (inputs clipped first)."""
        self._check_names(inputs)
        raw = self._columns(inputs)
        xs = [np.clip(c, lo, hi) for c, lo, hi in zip(raw, self._lo, self._hi, strict=True)]
        n_rows = raw[0].shape[0] if raw else 1
        out = np.empty((n_rows, len(self._rulebase.rules)))
        for start in range(0, n_rows, _CHUNK_ROWS):
            rows = slice(start, min(start + _CHUNK_ROWS, n_rows))
            if isinstance(self._arith, GeneralArithmetic):
                out[rows] = self._arith.batch([x[rows] for x in xs], activations=False)[1].T
                continue
            strengths = self._arith.strengths_batch([x[rows] for x in xs])
            out[rows] = self._plan.rule_firing_batch(strengths).T / self._arith.full_scale
        return out

    def _batch_chunk(self, xs: Sequence[FloatArray], rows: slice, values: list[FloatArray],
                     empty: list[BoolArray], strongest: npt.NDArray[np.int64], *,
                     kept: list[float] | None = None) -> None:
        """One chunk of `infer_batch`; ``kept`` (see `_kept`) is carried to the next chunk:
        each lock-previous output's last value with a rule fired."""
        if isinstance(self._arith, GeneralArithmetic):
            sums, general_firing, _ = self._arith.batch(xs, kept, activations=False)
            strongest[rows] = _strongest(general_firing)
            for o, (gden, gnum) in enumerate(sums):
                empty[o][rows] = none = ~(gden > 0)
                values[o][rows] = self._arith.crisp_batch(o, gden, gnum)
                if kept is not None and not none.all():
                    kept[o] = float(values[o][rows][np.flatnonzero(~none)[-1]])
            return
        acts = self._activations(xs, rows, strongest)
        for o, (_, (lo, hi), centroid, _, _) in enumerate(self._out_plan):
            assert centroid is not None
            den, num = centroid.batch(acts[lo:hi])
            none = ~(den > 0)
            empty[o][rows] = none
            values[o][rows] = self._arith.crisp_batch(o, den, num)

    def _activations(self, xs: Sequence[FloatArray], rows: slice,
                     strongest: npt.NDArray[np.int64]) -> npt.NDArray[Any]:
        """(slots, N) activations of a chunk (or the board's grades), its strongest rules
        into ``strongest[rows]``: the compiled front where built (the same bits), or numpy."""
        front = self._arith.front if isinstance(self._arith, FloatArithmetic) else None
        fast = front.batch(xs) if front is not None else None
        if fast is not None:
            strongest[rows] = fast[1]
            return fast[0]
        assert not isinstance(self._arith, GeneralArithmetic)
        strengths = self._arith.strengths_batch(xs)
        strongest[rows] = _strongest(self._plan.rule_firing_batch(strengths))
        return self._plan.activations_batch(strengths)

    def _columns(self, inputs: Mapping[str, npt.ArrayLike]) -> list[FloatArray]:
        cols: list[FloatArray] = []
        for n in self._names:
            try:
                cols.append(np.asarray(inputs[n], dtype=np.float64))
            except (TypeError, ValueError):
                raise InferenceInputError(f"input '{n}': expected numbers, but got "
                                          f"{inputs[n]!r}", input_name=n) from None
            if cols[-1].ndim > 1:
                raise InferenceInputError(f"input '{n}': expected a scalar or a 1-d array, "
                                          f"but got shape {cols[-1].shape}", input_name=n)
        lengths = {c.shape[0] for c in cols if c.ndim == 1}
        if len(lengths) > 1:
            found = ", ".join(f"{n}: {c.shape[0]}" for n, c in zip(self._names, cols,
                                                                   strict=True) if c.ndim)
            raise InferenceInputError(f"inputs: expected columns of one length, but got {found}")
        n_rows = lengths.pop() if lengths else 1
        cols = [np.full(n_rows, float(c)) if c.ndim == 0 else c for c in cols]
        for k, col in enumerate(cols):
            bad = ~np.isfinite(col)
            if bad.any():
                row = int(np.argmax(bad))
                more = int(bad.sum()) - 1
                extra = f" (and {more} more rows)" if more else ""
                raise InferenceInputError(
                    f"input '{self._names[k]}' is {col[row]} at row {row}{extra}: expected "
                    f"finite numbers", input_name=self._names[k], row=row)
        return cols
