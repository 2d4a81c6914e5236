"""Types of the compiled float max-min kernels (fuzzynav/fuzzy/_cfuzzy.c).

Array arguments are C-contiguous: float64 values, int64 tables.
"""

from collections.abc import Sequence
from typing import Any

import numpy.typing as npt

_Array = npt.NDArray[Any]

def centroid_batch(acts: _Array, n_terms: int, coef: _Array, below: _Array, padded: _Array,
                   lower: _Array, inv: _Array, scale: float, depth: int, den: _Array,
                   num: _Array, /) -> int: ...
def row_table(n_terms: int, coef: _Array, breaks: _Array, lower: _Array, inv: _Array,
              /) -> object: ...
def centroid_row(table: object, acts: Sequence[float], /) -> tuple[float, float]: ...
def front_batch(xs: _Array, kind: _Array, input: _Array, row: _Array, par: _Array,
                given: _Array, chip_lit: _Array, weight: _Array, rule_start: _Array,
                rule_chip: _Array, slot_start: _Array, slot_chip: _Array, acts: _Array,
                strongest: _Array, /) -> int: ...
