"""Types of the compiled ray-casting kernel (fuzzynav/sensors/_ckernel.c).

Array arguments are C-contiguous: int64 tables, float64 (or complex128) values.
"""

from typing import Any

import numpy.typing as npt

_Array = npt.NDArray[Any]

class Fan:
    def __init__(self, n_bins: int, n_rays: int, n_entries: int, scale: float,
                 pad_lo: float, pad_hi: float, offsets: _Array, rays: _Array,
                 count_of: _Array, frame: _Array, /) -> None: ...

class Walls:
    def __init__(self, n: int, vertices: _Array, edges: _Array, cross0: _Array,
                 cull: _Array, length: _Array, /) -> None: ...

# vertices: int32 indices of the vertices a cast sees (a cell's list), default all
def cast(fan: Fan, walls: Walls, x: float, y: float, psi: float, min_cos: float,
         out: _Array, vertices: _Array | None = None, /) -> None: ...
def cast_many(fan: Fan, walls: Walls, poses: _Array, min_cos: float, out: _Array,
              vertices: _Array | None = None, /) -> None: ...
