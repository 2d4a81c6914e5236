"""The compiled loop-platform cycle (`_cplatform.c`), where it was built, and its constants.

`Platform.step_polar` hands its cycle to `compiled_step` for the default platform of the
navigation (longitudinal assemblies, loop switch timing, tachometers, photosensors without
window error): every cycle, split at contact switches or not, but those that draw the next
block of tachometer noise (one in 2,048: Python draws it from the platform's Generator).
The compiled cycle is a twin of the Python one (`Platform.step`, ``_advance``,
``_advance_split`` with `contacts.split_cycle`, ``_sense_and_reckon``), equal to the bit
(tests/robot/test_cplatform.py): change both together. Without a C compiler the module is
missing, `kernel_constants` gives None and every cycle is Python's. `step_many` steps a
lockstep batch's platforms in one call (`fuzzynav.sim.lockstep`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from fuzzynav.robot.contacts import (
    CROSSING_ITERATIONS,
    CROSSING_TOLERANCE_S,
    FIRST_BOUNDARY_RAD,
    SECTOR_RAD,
    WINDOW_SPAN_RAD,
    sector_window,
)

if TYPE_CHECKING:
    from fuzzynav.robot.platform import Platform

try:
    from fuzzynav.robot import _cplatform
except ImportError:  # pragma: no cover - built by setup.py where a compiler is
    _cplatform = None  # type: ignore[assignment]

__all__ = ["COMPILED", "compiled_step", "kernel_constants", "step_many"]

#: Whether the compiled cycle was built (else every cycle runs in Python).
COMPILED = _cplatform is not None
Command = tuple[float, float, float]


def kernel_constants(platform: Any) -> bytes | None:
    """The constants of the compiled cycle for ``platform``, packed (the layout of
    `_cplatform.c`: the nominal forward, true inverse and nominal inverse tables by
    contact state, the drives' and the sensing's constants); None without the kernel."""
    if _cplatform is None:
        return None
    values = [v for table in (platform._fwd_nom, platform._inv_true, platform._inv_nom)
              for row in table for v in row]
    values += [*platform._drive, *(float(v) for v in platform._sense)]
    values += [platform._tau, FIRST_BOUNDARY_RAD, SECTOR_RAD, sector_window(0)[0],
               WINDOW_SPAN_RAD, CROSSING_TOLERANCE_S, float(CROSSING_ITERATIONS)]
    packed = np.array(values, dtype=np.float64)
    assert packed.size == _cplatform.KCONST, "the kernel's layout changed"
    return packed.tobytes()


def compiled_step(platform: Platform, speed_m_s: float, theta_rad: float,
                  psidot_rad_s: float) -> bool:
    """One common cycle in the compiled kernel; False (nothing changed) when the cycle is
    the Python one's."""
    return bool(_cplatform.step_polar(platform, speed_m_s, theta_rad, psidot_rad_s))


def step_many(platforms: list[Platform], commands: list[Command]) -> None:
    """``platforms[i].step_polar(*commands[i])`` for each i: the common cycles in one
    compiled call, the others in Python."""
    if _cplatform is None:
        left: Sequence[int] = range(len(platforms))
    else:
        left = _cplatform.step_polar_many(platforms, commands)
    for i in left:
        platforms[i].step_python(*commands[i])
