"""Types of the compiled kernel of the float max-min batch (fuzzynav/fuzzy/_cfuzzy.c).

Array arguments are C-contiguous: float64 values, int64 tables.
"""

from typing import Any

import numpy.typing as npt

_Array = npt.NDArray[Any]

def centroid_batch(acts: _Array, n_terms: int, coef: _Array, below: _Array, padded: _Array,
                   lower: _Array, inv: _Array, scale: float, depth: int, den: _Array,
                   num: _Array, /) -> int: ...
