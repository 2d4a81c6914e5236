"""The two arithmetics of SPEC section 5, as strategies injected into the engine.

An arithmetic turns clipped crisp inputs into literal values (a grade per ``X is [not] T``),
weighs rule strengths, and turns per-term activations into a crisp output. Min and max over
literals are the same code for both (Python/numpy min and max on floats or integers).

* `FloatArithmetic`: literal = the membership function at the input, exactly; NOT = 1 - mu;
  weight multiplies; output universes sampled at ``resolution`` points (numpy.linspace).
* `fuzzynav.fuzzy.board.BoardArithmetic`: the chip's fixed point (see that module).

For one row, float mode splits each input's axis into classes between the break points of its
membership functions: in a class, each literal is known to be exactly zero or is evaluated by
the very formula of its ``scalar`` (a rise, a fall, a constant), and the rules with a zero
literal are skipped.
"""

from __future__ import annotations

from bisect import bisect_left
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from fuzzynav._types import FloatArray, IntArray
from fuzzynav.errors import ParameterError
from fuzzynav.fuzzy.compile import CompiledRuleBase
from fuzzynav.fuzzy.defuzzify import FloatCentroid
from fuzzynav.fuzzy.exact import ExactCentroid
from fuzzynav.fuzzy.maxminrows import compiled_front
from fuzzynav.fuzzy.membership import MembershipFunction, Trapezoid, Triangle
from fuzzynav.fuzzy.model import Integration, Mode, RuleBase
from fuzzynav.fuzzy.rules import RulePlan
from fuzzynav.fuzzy.sampled import midpoints

__all__ = ["FloatArithmetic", "output_centroid", "round_half_up"]


_Eval = tuple[int, int, Any, float]     # literal id, piece kind, p, q
_FloatState = tuple[list[float], list[float]]           # literal values, slot activations


def round_half_up(values: FloatArray) -> IntArray:
    """floor(v + 0.5) as int64: the rounding the board uses everywhere."""
    return np.floor(np.asarray(values, dtype=np.float64) + 0.5).astype(np.int64)


def output_centroid(rb: RuleBase, output: int, *, compiled: bool = True
                    ) -> FloatCentroid | ExactCentroid:
    """The float centroid of output number ``output``: exact integration (the default),
    the midpoint rule at the output's resolution (fuzzylite's), or MATLAB's sums over
    points that include both ends (see `Integration`). ``compiled``: exact integration's
    batch may run the compiled kernel (the same bits)."""
    out = list(rb.outputs.values())[output]
    n = out.resolution or rb.resolution
    terms = list(out.terms.values())
    if rb.integration is Integration.EXACT:
        return ExactCentroid(terms, out.lo, out.hi, n, compiled=compiled)
    if rb.integration is Integration.SAMPLES:
        xs = np.linspace(out.lo, out.hi, n)
    else:
        xs = midpoints(out.lo, out.hi, n)
    grades = np.stack([mf(xs) for mf in terms])
    centroid = FloatCentroid(np.clip(grades, 0.0, 1.0), xs)
    centroid.lo, centroid.hi = out.lo, out.hi
    return centroid


def _literal_mfs(rb: RuleBase, compiled: CompiledRuleBase) -> list[MembershipFunction]:
    inputs = list(rb.inputs.values())
    return [inputs[i].terms[compiled.input_terms[i][t]]
            for i, t in zip(compiled.literal_input, compiled.literal_term, strict=True)]


def _literals_by_input(compiled: CompiledRuleBase) -> list[list[int]]:
    per_input: list[list[int]] = [[] for _ in compiled.input_names]
    for lit, i in enumerate(compiled.literal_input):
        per_input[i].append(lit)
    return per_input


def _chip_masks(compiled: CompiledRuleBase) -> list[int]:
    """Per literal: bitmask of the chip rules that contain it."""
    masks = [0] * compiled.n_literals
    for c, conj in enumerate(compiled.chip_rules):
        for lit in conj:
            masks[lit] |= 1 << c
    return masks


def _alive(all_chips: int, lit_masks: Sequence[int], zero_literals: Sequence[int]) -> int:
    """The chip rules none of whose literals is known to be zero."""
    dead = 0
    for lit in zero_literals:
        dead |= lit_masks[lit]
    return all_chips & ~dead


def _breakpoints(mf: MembershipFunction) -> tuple[float, ...]:
    """Where a literal can change between zero and nonzero (for ``not``: between 1 and < 1)."""
    return mf.breakpoints()


def _class_points(breaks: list[float]) -> list[float | None]:
    """A representative x per class: (-inf, b0), b0, (b0, b1), b1, ...; None: no float in it."""
    reps: list[float | None] = [breaks[0] - 1.0] if breaks else [0.0]
    for k, b in enumerate(breaks):
        reps.append(b)
        nxt = breaks[k + 1] if k + 1 < len(breaks) else b + 2.0
        mid = 0.5 * (b + nxt)
        reps.append(mid if b < mid < nxt else None)
    return reps


def _class_value(mf: MembershipFunction, rep: float | None, at_break: bool, lo: float,
                 hi: float) -> float | None:
    """The grade of ``mf`` on a whole class when provably one value there, else None: at a
    break point its value; a piecewise-linear term on an open interval between its break
    points is linear there, so a grade of 0 or 1 at one inner point (its extremes) holds on
    the whole interval; a curve only where its formula is constant (``constant_on``).
    Never judged from one sample of a curve (``not gaussian(0, 1e9)`` rounds to 0 at 1 but
    is 5e-11 at 1e4)."""
    if rep is None:
        return None
    if at_break:
        return mf.scalar(rep)
    if mf.linear:
        return mf.scalar(rep)
    return mf.constant_on(lo, hi)


_RISE, _FALL, _CONST, _CALL = range(4)      # + 4: negated (a constant is stored negated)


def _piece(mf: MembershipFunction, rep: float, value: float) -> tuple[int, Any, float]:
    """How ``mf`` is evaluated on the open class interval around ``rep``: the very formula of
    its ``scalar`` (so the value is bit-identical), a constant, or a call."""
    if isinstance(mf, Triangle):
        mf = Trapezoid(mf.a, mf.b, mf.b, mf.c)      # same formulas off the peak
    if not isinstance(mf, Trapezoid):
        return _CALL, mf.scalar, 0.0
    if mf.a < rep < mf.b:
        return _RISE, mf.a, mf.b - mf.a
    if mf.c < rep < mf.d:
        return _FALL, mf.d, mf.d - mf.c
    return _CONST, value, 0.0


class FloatArithmetic:
    """Floating point: exact membership of the input, sampled output universes."""

    mode = Mode.FLOAT
    full_scale = 1.0            # firing strengths are already in [0, 1]
    zero = 0.0                  # a strength that did not fire

    def __init__(self, rb: RuleBase, compiled: CompiledRuleBase, plan: RulePlan, *,
                 kernel: bool = True) -> None:
        self._plan = plan
        if rb.resolution < 2:
            raise ParameterError(f"engine.resolution: expected at least 2 samples, "
                                 f"but got {rb.resolution}")
        mfs = _literal_mfs(rb, compiled)
        self._lits = [(mfs[lit], compiled.literal_negated[lit]) for lit in range(len(mfs))]
        self._lit_input = compiled.literal_input
        self._n_literals = len(mfs)
        self._all_chips = (1 << len(compiled.chip_rules)) - 1
        lit_masks = _chip_masks(compiled)
        self._classes = [self._input_classes(lits, mfs, compiled, lit_masks)
                         for lits in _literals_by_input(compiled)]
        self.centroids = [output_centroid(rb, o, compiled=kernel)
                          for o in range(len(rb.outputs))]
        #: literals to activations of a batch in one compiled pass (None: numpy's)
        self.front = compiled_front(self._lits, compiled.literal_input, compiled,
                                    plan) if kernel else None
        self._bounds = [(o.lo, o.hi) for o in rb.outputs.values()]
        self._outs = [(c.scalar, lo, hi)
                      for c, (lo, hi) in zip(self.centroids, plan.output_slices, strict=True)]

    def _input_classes(self, lits: list[int], mfs: list[MembershipFunction],
                       compiled: CompiledRuleBase, lit_masks: list[int]
                       ) -> tuple[list[float], list[tuple[int, tuple[_Eval, ...]]]]:
        """Split an input's axis where its literals can become zero; per class the chip rules
        that may fire and the literals to evaluate (the others are exactly 0 there)."""
        breaks = sorted({b for lit in lits for b in _breakpoints(mfs[lit])})
        classes = []
        points = _class_points(breaks)
        for k, rep in enumerate(points):
            evals, zero = [], []
            # The class's open interval (breaks[j - 1], breaks[j]) for k = 2j.
            lo = breaks[k // 2 - 1] if k % 2 == 0 and k > 0 else -np.inf
            hi = breaks[k // 2] if k % 2 == 0 and k // 2 < len(breaks) else np.inf
            for lit in lits:
                mf, negated = mfs[lit], compiled.literal_negated[lit]
                value = _class_value(mf, rep, k % 2 == 1, lo, hi)
                if value is not None:
                    value = 1.0 - value if negated else value
                if value == 0.0:
                    zero.append(lit)
                    continue
                if rep is None or k % 2 == 1 or value is None:   # a breakpoint, or a curve
                    kind, p, q = _CALL, mf.scalar, 0.0
                else:
                    kind, p, q = _piece(mf, rep, value)
                evals.append((lit, kind + 4 if negated and kind != _CONST else kind, p, q))
            classes.append((_alive(self._all_chips, lit_masks, zero), tuple(evals)))
        return [*breaks, np.inf], classes

    def literals(self, xs: Sequence[float]) -> tuple[list[float], int]:
        """Literal values for clipped inputs ``xs`` (input order), and the chip rules that
        may fire (the others have a literal that is exactly zero)."""
        values = [0.0] * self._n_literals
        alive = self._all_chips
        for x, (breaks, classes) in zip(xs, self._classes, strict=True):
            j = bisect_left(breaks, x)
            mask, evals = classes[2 * j + 1 if breaks[j] == x else 2 * j]
            alive &= mask
            for lit, kind, p, q in evals:
                # Kinds (int literals: cheaper than names here): 0 rise, 1 fall, 2 constant,
                # 3 call; 4, 5, 7 the same negated.
                if kind == 0:
                    values[lit] = (x - p) / q
                elif kind == 1:
                    values[lit] = (p - x) / q
                elif kind == 2:
                    values[lit] = p
                elif kind == 4:
                    values[lit] = 1.0 - (x - p) / q
                elif kind == 5:
                    values[lit] = 1.0 - (p - x) / q
                elif kind == 3:
                    values[lit] = p(x)
                else:
                    values[lit] = 1.0 - p(x)
        return values, alive

    def row(self, xs: Sequence[float]) -> tuple[list[tuple[float, float]], _FloatState]:
        """Per output (sum agg, sum x agg) for one row of clipped inputs, and a state from
        which `firing` and `activations` are computed when asked for."""
        literals, alive = self.literals(xs)
        acts = self._plan.evaluate(literals, alive, None, 0.0)
        return [centroid(acts[lo:hi]) for centroid, lo, hi in self._outs], (literals, acts)

    def firing(self, state: _FloatState) -> list[float]:
        """Per rule firing strengths."""
        return self._plan.rule_firing(self._plan.strengths(state[0], self.weigh))

    @staticmethod
    def activations(state: _FloatState) -> list[float]:
        """Per output term (outputs, then terms) activations."""
        return state[1]

    def strengths_batch(self, xs: Sequence[FloatArray]) -> FloatArray:
        """(chip rules, N) weighed strengths for clipped input columns."""
        return self._plan.strengths_batch(self.literals_batch(xs), self.weigh_batch)

    def literals_batch(self, xs: Sequence[FloatArray]) -> FloatArray:
        """Literal values (L, N) for clipped input columns ``xs``."""
        n_rows = xs[0].shape[0] if xs else 0
        out = np.empty((len(self._lits), n_rows))
        for lit, (mf, negated) in enumerate(self._lits):
            mu = mf(xs[self._lit_input[lit]])
            out[lit] = 1.0 - mu if negated else mu
        return out

    @staticmethod
    def weigh(strength: float, weight: float) -> float:
        return strength * weight

    @staticmethod
    def weigh_batch(strength: FloatArray, weight: float) -> FloatArray:
        return strength * weight

    def crisp_map(self, output: int) -> tuple[float, float, float, float]:
        """(base, step, vmin, vmax): centroid = base + step * num / den kept in [vmin, vmax]
        (here num / den itself, kept inside the universe against rounding)."""
        lo, hi = self._bounds[output]
        return 0.0, 1.0, lo, hi

    def crisp_batch(self, output: int, den: npt.NDArray[Any], num: npt.NDArray[Any]
                    ) -> FloatArray:
        lo, hi = self._bounds[output]
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.clip(np.asarray(num / den, dtype=np.float64), lo, hi)
