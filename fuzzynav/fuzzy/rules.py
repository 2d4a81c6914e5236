"""Max-min rule evaluation over literal values, precompiled to index lists.

Works on floats (float arithmetic) and integers (board grades) alike: a chip rule's strength is
the min of its literals, a rule's the max of its chip rules (then weighed), a term's activation
the max over the rules that conclude it. The scalar path uses ``operator.itemgetter`` over
Python sequences (CPython's fastest way to pick k items); the batch path uses numpy rows.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from operator import itemgetter
from typing import Any

import numpy as np
import numpy.typing as npt

from fuzzynav.fuzzy.compile import CompiledRuleBase

__all__ = ["RulePlan"]

_Getter = Callable[[Sequence[Any]], tuple[Any, ...]]
_Weigh = Callable[[Any, float], Any]
_WeighBatch = Callable[[npt.NDArray[Any], float], npt.NDArray[Any]]


_Chip = tuple[_Getter, float | None, tuple[int, ...]]   # getter, weight or None, slots
_MASK_MEMO = 4096


def _getter(indices: Sequence[int]) -> _Getter:
    """An itemgetter that always returns a tuple (a single index is repeated)."""
    if len(indices) == 1:
        return itemgetter(indices[0], indices[0])
    return itemgetter(*indices)


def _padded(lists: Sequence[Sequence[int]], pad: int) -> npt.NDArray[np.intp]:
    width = max([len(x) for x in lists] + [1])
    return np.array([list(x) + [pad] * (width - len(x)) for x in lists],
                    dtype=np.intp).reshape(len(lists), width)


class RulePlan:
    """Index tables for evaluating all rules of a compiled rule base.

    Output terms are numbered as *slots*: outputs in order, each output's terms in order.
    A rule's weight is applied to each of its chip rules' strengths (weighing is monotone,
    so this equals weighing the max over its OR terms).
    """

    def __init__(self, compiled: CompiledRuleBase) -> None:
        self.n_rules = len(compiled.rule_chips)
        self._rule_chips = compiled.rule_chips
        starts = np.cumsum([0] + [len(t) for t in compiled.output_terms]).tolist()
        self.output_slices = [(starts[o], starts[o + 1]) for o in range(len(starts) - 1)]
        self.slot_rules: list[list[int]] = [[] for _ in range(starts[-1])]
        for r, cons in enumerate(compiled.rule_consequents):
            for o, t in cons:
                if r not in self.slot_rules[starts[o] + t]:
                    self.slot_rules[starts[o] + t].append(r)
        self.slot_chips = [[c for r in rs for c in compiled.rule_chips[r]]
                           for rs in self.slot_rules]
        self.n_slots = len(self.slot_rules)
        weights = [None if w == 1.0 else w for w in compiled.rule_weights]
        self.chip_weights = [weights[r] for r in compiled.chip_rule_owner]
        slots_of_chip: list[list[int]] = [[] for _ in compiled.chip_rules]
        for slot, chips in enumerate(self.slot_chips):
            for c in chips:
                slots_of_chip[c].append(slot)
        self._by_mask: dict[int, tuple[_Chip, ...]] = {}
        self._chips: list[_Chip] = [(_getter(conj), self.chip_weights[c], tuple(slots_of_chip[c]))
                       for c, conj in enumerate(compiled.chip_rules)]
        # Batch tables: chip rules grouped by literal count; activations padded with a zero row.
        by_size: dict[int, list[int]] = {}
        for c, conj in enumerate(compiled.chip_rules):
            by_size.setdefault(len(conj), []).append(c)
        self._size_groups = [(np.array(cs, dtype=np.intp),
                              np.array([compiled.chip_rules[c] for c in cs], dtype=np.intp)
                              .reshape(len(cs), size))
                             for size, cs in sorted(by_size.items())]
        self._weight_groups: dict[float, list[int]] = {}
        for c, w in enumerate(self.chip_weights):
            if w is not None:
                self._weight_groups.setdefault(w, []).append(c)
        self._act_index = _padded(self.slot_chips, pad=len(compiled.chip_rules))

    # ---- one row ----
    def evaluate(self, literals: Sequence[Any], alive: int, weigh: _Weigh | None, zero: Any
                 ) -> list[Any]:
        """Per slot activation for one row (`strengths` gives the chip rules' strengths).

        ``alive`` has bit c set for every chip rule that may fire (no literal known to be
        zero); the others have strength 0 and are skipped, which is where the speed comes from.
        ``weigh`` None: a weight multiplies (float mode).
        """
        acts = [zero] * self.n_slots
        entries = self._by_mask.get(alive)
        if entries is None:
            entries = self._entries(alive)
        for getter, weight, slots in entries:
            s = min(getter(literals))
            if weight is not None:
                s = s * weight if weigh is None else weigh(s, weight)
            for j in slots:
                if s > acts[j]:  # noqa: PLR1730 (faster than max() here)
                    acts[j] = s
        return acts

    def _entries(self, alive: int) -> tuple[_Chip, ...]:
        """The chip rules of an alive mask, remembered for the next row with the same mask
        (a bounded memo of index lists: it changes no result, only skips bit twiddling)."""
        entries = []
        mask = alive
        while mask:
            low = mask & -mask
            mask ^= low
            entries.append(self._chips[low.bit_length() - 1])
        if len(self._by_mask) >= _MASK_MEMO:
            self._by_mask.clear()
        self._by_mask[alive] = found = tuple(entries)
        return found

    def strengths(self, literals: Sequence[Any], weigh: _Weigh) -> list[Any]:
        """Every chip rule's weighed strength (no shortcut; for introspection)."""
        return [min(g(literals)) if w is None else weigh(min(g(literals)), w)
                for g, w, _ in self._chips]

    def rule_firing(self, strengths: Sequence[Any]) -> list[Any]:
        """Per rule: the max over its chip rules (its OR terms)."""
        return [max([strengths[c] for c in chips]) for chips in self._rule_chips]

    # ---- many rows ----
    def strengths_batch(self, literals: npt.NDArray[Any], weigh: _WeighBatch
                        ) -> npt.NDArray[Any]:
        """(chip rules, N) weighed strengths from literal rows (L, N)."""
        strengths = np.zeros((len(self._chips), literals.shape[1]), dtype=literals.dtype)
        for rows, idx in self._size_groups:
            block = literals[idx[:, 0]]
            for j in range(1, idx.shape[1]):
                np.minimum(block, literals[idx[:, j]], out=block)
            strengths[rows] = block
        for w, chips in self._weight_groups.items():
            strengths[chips] = weigh(strengths[chips], w)
        return strengths

    def rule_firing_batch(self, strengths: npt.NDArray[Any]) -> npt.NDArray[Any]:
        """(rules, N) firing: the max over each rule's chip rules."""
        if strengths.shape[0] == self.n_rules:
            return strengths            # no OR expanded: chip rule c is rule c
        firing = strengths[[chips[0] for chips in self._rule_chips]]
        for r, chips in enumerate(self._rule_chips):
            if len(chips) > 1:
                firing[r] = strengths[list(chips)].max(axis=0)
        return firing

    def activations_batch(self, strengths: npt.NDArray[Any]) -> npt.NDArray[Any]:
        """(slots, N) activations from (chip rules, N) strengths."""
        padded = np.concatenate([strengths, np.zeros((1, strengths.shape[1]), strengths.dtype)])
        acts = padded[self._act_index[:, 0]]
        for j in range(1, self._act_index.shape[1]):
            np.maximum(acts, padded[self._act_index[:, j]], out=acts)
        return acts
