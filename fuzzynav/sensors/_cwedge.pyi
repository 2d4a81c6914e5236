"""Types of the compiled wedge echo model (fuzzynav/sensors/_cwedge.c)."""

from typing import Any

import numpy.typing as npt

_Array = npt.NDArray[Any]

class WedgeWalls:
    def __init__(self, n_walls: int, n_corners: int, start: _Array, edge: _Array,
                 vertex: _Array, incoming: _Array, outgoing: _Array, turn: _Array,
                 corner_at: _Array, /) -> None: ...

def cast(walls: WedgeWalls, poses: _Array, ring_radius: float, n_ring: int, members: _Array,
         half: float, edge_range: float, min_turn: float, diffuse: bool, near: float,
         reach: float, out: _Array, /) -> None: ...
