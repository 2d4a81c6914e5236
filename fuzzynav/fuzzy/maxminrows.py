"""The front of a float max-min batch in one compiled pass (`_cfuzzy.front_batch`).

From clipped input columns to each row's strongest rule and the output terms' activations:
what `FloatArithmetic.literals_batch`, `RulePlan.strengths_batch`, `rule_firing_batch`,
`activations_batch` and the engine's `_strongest` compute with numpy, row by row, so none
of their (literals, rows), (rules, rows) blocks is made. Triangles and trapezoids are
evaluated in the kernel by `Trapezoid.__call__`'s operations (numpy's clip and NaN -> 0
included); every other term is evaluated by numpy and handed in. The same bits as the
numpy path (tests/fuzzy/test_cfuzzy.py), which stays the fallback.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import ModuleType

import numpy as np
import numpy.typing as npt

from fuzzynav._types import FloatArray, IntArray
from fuzzynav.fuzzy.compile import CompiledRuleBase
from fuzzynav.fuzzy.membership import MembershipFunction, Trapezoid, Triangle
from fuzzynav.fuzzy.rules import RulePlan

try:
    from fuzzynav.fuzzy import _cfuzzy as cfuzzy
except ImportError:  # a source tree without its build step: the numpy batch
    cfuzzy = None  # type: ignore[assignment]

__all__ = ["MaxMinRows", "compiled_front"]

_TRAPEZOID, _NEGATED, _GIVEN = range(3)


def _parameters(mf: MembershipFunction) -> list[float] | None:
    """(a, b - a, d, d - c, b > a, d > c) of a triangle or trapezoid, else None."""
    if type(mf) is Triangle:
        a, b, c, d = mf.a, mf.b, mf.b, mf.c
    elif type(mf) is Trapezoid:
        a, b, c, d = mf.a, mf.b, mf.c, mf.d
    else:
        return None
    return [a, b - a, d, d - c, float(b > a), float(d > c)]


def _offsets(lists: Sequence[Sequence[int]]) -> tuple[IntArray, IntArray]:
    start = np.cumsum([0, *(len(x) for x in lists)]).astype(np.int64)
    flat = np.array([i for x in lists for i in x], dtype=np.int64)
    return start, flat


def compiled_front(lits: Sequence[tuple[MembershipFunction, bool]], lit_input: Sequence[int],
                   compiled: CompiledRuleBase, plan: RulePlan) -> MaxMinRows | None:
    """The compiled front where the kernel was built (and the rule base has rules)."""
    if cfuzzy is None or not compiled.chip_rules:
        return None
    return MaxMinRows(cfuzzy, lits, lit_input, compiled, plan)


class MaxMinRows:
    """The tables of `_cfuzzy.front_batch` for one compiled rule base."""

    def __init__(self, kernel: ModuleType, lits: Sequence[tuple[MembershipFunction, bool]],
                 lit_input: Sequence[int], compiled: CompiledRuleBase, plan: RulePlan
                 ) -> None:
        self._kernel = kernel
        kinds, rows, pars = [], [], []
        #: (literal, input, negated) of the terms numpy evaluates
        self._given: list[tuple[MembershipFunction, int, bool]] = []
        for (mf, negated), i in zip(lits, lit_input, strict=True):
            par = _parameters(mf)
            if par is None:
                kinds.append(_GIVEN)
                rows.append(len(self._given))
                self._given.append((mf, i, negated))
                par = [0.0] * 6
            else:
                kinds.append(_NEGATED if negated else _TRAPEZOID)
                rows.append(0)
            pars.append(par)
        self._kind = np.array(kinds, dtype=np.int64)
        self._input = np.array(lit_input, dtype=np.int64)
        self._row = np.array(rows, dtype=np.int64)
        self._par = np.array(pars, dtype=np.float64).reshape(len(kinds), 6)
        # A chip rule's literals padded with its last (min(m, l) = m when m <= l: the same
        # bits); an output term's chip rules and, where numpy pads them, one zero (numpy's
        # repeated max with 0 is the first one's).
        width = max(len(conj) for conj in compiled.chip_rules)
        self._chip_lit = np.array([[*conj, *[conj[-1]] * (width - len(conj))]
                                   for conj in compiled.chip_rules], dtype=np.int64)
        self._weight = np.array([1.0 if w is None else w for w in plan.chip_weights])
        self._rules = _offsets(compiled.rule_chips)
        n_chips, pad = len(compiled.chip_rules), max([len(c) for c in plan.slot_chips] + [1])
        self._slots = _offsets([[*c, n_chips] if len(c) < pad else c for c in plan.slot_chips])
        self.n_slots = plan.n_slots

    def batch(self, xs: Sequence[FloatArray]) -> tuple[FloatArray, npt.NDArray[np.int64]] | None:
        """(activations (slots, N), strongest rule (N)) for clipped input columns, or None
        where numpy must decide (no rows, or a NaN grade from a term numpy evaluates)."""
        n_rows = xs[0].shape[0] if xs else 0
        if n_rows == 0:
            return None
        cols = np.empty((len(xs), n_rows))
        for i, x in enumerate(xs):
            cols[i] = x
        given = np.empty((max(1, len(self._given)), n_rows))
        for g, (mf, i, negated) in enumerate(self._given):
            mu = mf(xs[i])
            given[g] = 1.0 - mu if negated else mu
        acts = np.empty((self.n_slots, n_rows))
        strongest = np.empty(n_rows, dtype=np.int64)
        if self._kernel.front_batch(cols, self._kind, self._input, self._row, self._par, given,
                                    self._chip_lit, self._weight, *self._rules, *self._slots,
                                    acts, strongest) < 0:
            return None
        return acts, strongest
