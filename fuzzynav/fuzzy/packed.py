"""Board mode, one row: all rules at once in a few big-integer operations.

Board grades are small integers. Written as a *thermometer code* (grade g = the lowest g bits
set, in a lane of ``max_grade`` bits), min is a bitwise AND and max a bitwise OR. Every
(output term, concluding chip rule) pair gets a lane in one Python integer; the lanes of a term
are side by side. For each input and each of its elements a packed table holds, per
lane, the code of the min of that chip rule's literals on the input (``max_grade`` when the
rule does not test the input), with the rule weight already applied: weighing is monotone, so
``weigh(min_i g_i) == min_i weigh(g_i)``.

A row is then: AND over the inputs of their packed entries (every chip rule's strength), OR of
the lanes of each term folded in log2 steps, masked at the term's edge (max aggregation, OR
terms included), and one
``bit_length`` per term. This is the chip's "all rules in parallel" in software.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from operator import itemgetter

import numpy as np

from fuzzynav._types import IntArray

__all__ = ["MAX_PACKED_GRADE", "PackedBoardRules"]

MAX_PACKED_GRADE = 63      # beyond this, lanes get wide; the engine uses the generic path


class PackedBoardRules:
    """Activations of every output term for one row of element indices.

    ``lane_grades[i]`` is an (elements, chips) array: per element of input i, the weighed min
    of each chip rule's literals on input i (the weighed max grade when it ignores input i).
    ``slot_chips[j]`` lists the chip rules concluding output term j (outputs, then terms).
    """

    def __init__(self, lane_grades: Sequence[IntArray], slot_chips: Sequence[Sequence[int]],
                 max_grade: int) -> None:
        self.lane_bits = next(b for b in (8, 16, 32, 64) if max_grade <= b)
        self._dtype = np.dtype(f"<u{self.lane_bits // 8}")
        self._codes = np.array([(1 << g) - 1 for g in range(max_grade + 1)], dtype=self._dtype)
        # Lanes: each term's chip rules side by side (a term with no rule gets one empty lane).
        lane_chip: list[int] = []
        firsts: list[int] = []
        for chips in slot_chips:
            firsts.append(len(lane_chip))
            lane_chip += list(chips) or [-1]
        ends = [*firsts[1:], len(lane_chip)]
        self._n_lanes = len(lane_chip)
        self._tables = [self._pack(grades, np.asarray(lane_chip, dtype=np.intp))
                        for grades in lane_grades]
        # Fold step s: lane p takes lane p + 2^s when both belong to the same term.
        self._steps: list[tuple[int, int]] = []
        width = max(e - f for f, e in zip(firsts, ends, strict=True)) if firsts else 1
        span = 1
        while span < width:
            keep = np.zeros(self._n_lanes, dtype=bool)
            for f, e in zip(firsts, ends, strict=True):
                keep[f:max(f, e - span)] = True
            self._steps.append((self.lane_bits * span, self._as_int(
                np.where(keep, np.iinfo(self._dtype).max, 0).astype(self._dtype))))
            span *= 2
        self._firsts = firsts
        self._getter = itemgetter(*firsts, *firsts)        # always a tuple
        self._n_slots = len(firsts)
        self._n_bytes = self._n_lanes * self.lane_bits // 8
        self._view = "BHIQ"[(self.lane_bits // 8).bit_length() - 1]
        self._mask = (1 << self.lane_bits) - 1

    @staticmethod
    def _as_int(lanes: IntArray) -> int:
        return int.from_bytes(lanes.tobytes(), "little")

    def _pack(self, grades: IntArray, lane_chip: IntArray) -> list[int]:
        """One packed integer per element: each lane the thermometer code of its grade."""
        if grades.shape[1] == 0:
            return [0] * grades.shape[0]
        lanes = np.where(lane_chip >= 0, self._codes[grades[:, np.maximum(lane_chip, 0)]], 0)
        return [self._as_int(row) for row in lanes.astype(self._dtype)]

    @property
    def codes(self) -> list[int]:
        """The code of each grade (grade g: the lowest g bits set)."""
        return [int(c) for c in self._codes]

    @property
    def term_lanes(self) -> list[int]:
        """Per output term, the lane (an index into `view`) that holds its activation code."""
        return list(self._firsts)

    def view(self, xs: Sequence[float], quantizer: Sequence[tuple[float, float]],
             last: float) -> Sequence[int]:
        """Lane codes after min over inputs and max per term, for clipped inputs ``xs``.

        ``quantizer[i] = (lo, span)``: element k = floor((x - lo) * last / span + 0.5).
        """
        v = -1
        for x, (lo, span), table in zip(xs, quantizer, self._tables, strict=True):
            v &= table[int((x - lo) * last / span + 0.5)]
        if not self._tables:
            v = 0
        for shift, keep in self._steps:
            v |= (v >> shift) & keep
        if _LITTLE:
            return memoryview(v.to_bytes(self._n_bytes, "little")).cast(self._view)  # type: ignore[call-overload, no-any-return]
        mask, bits = self._mask, self.lane_bits      # pragma: no cover (big-endian hosts)
        return [(v >> (bits * lane)) & mask for lane in range(self._n_lanes)]

    def decode(self, view: Sequence[int]) -> list[int]:
        """Per output term, its activation grade from a `view`."""
        return [view[f].bit_length() for f in self._firsts]

    def activations(self, elements: Sequence[int]) -> list[int]:
        """Per output term, the max firing grade of the rules concluding it."""
        tables = self._tables
        v = tables[0][elements[0]] if tables else 0
        for k in range(1, len(tables)):
            v &= tables[k][elements[k]]            # min over the inputs, every lane at once
        for shift, keep in self._steps:
            v |= (v >> shift) & keep               # max over each term's lanes
        if _LITTLE:
            view = memoryview(v.to_bytes(self._n_bytes, "little"))
            codes = self._getter(view.cast(self._view))  # type: ignore[call-overload]
            return [c.bit_length() for c in codes[:self._n_slots]]
        mask, bits = self._mask, self.lane_bits      # pragma: no cover (big-endian hosts)
        return [((v >> (bits * f)) & mask).bit_length() for f in self._firsts]


_LITTLE = sys.byteorder == "little"
