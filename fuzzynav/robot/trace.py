"""A cheap per-cycle record of one `Platform`: one tuple appended per call, arrays at the end."""

from __future__ import annotations

import numpy as np

from fuzzynav._types import FloatArray
from fuzzynav.robot.platform import Platform

__all__ = ["TRACE_COLUMNS", "PlatformTrace"]

#: Column names of `PlatformTrace.to_arrays`, in record order (truth, estimate, command, contacts).
TRACE_COLUMNS: tuple[str, ...] = (
    "x_m", "y_m", "psi_rad", "t_s",
    "phi1_rad", "phi2_rad", "phi3_rad", "w1_rad_s", "w2_rad_s", "w3_rad_s",
    "est_x_m", "est_y_m", "est_psi_rad", "est_t_s",
    "meas_w1_rad_s", "meas_w2_rad_s", "meas_w3_rad_s",
    "cmd_w1_rad_s", "cmd_w2_rad_s", "cmd_w3_rad_s",
    "true_contact_state", "detected_contact_state",
)  # fmt: skip


class PlatformTrace:
    """Records a platform after each cycle: call `record` once per step (about 1 us).

    It reads the truth, so it belongs to the simulator side, never to a controller.
    """

    __slots__ = ("_platform", "_rows")

    def __init__(self, platform: Platform) -> None:
        self._platform = platform
        self._rows: list[tuple[float, ...]] = []

    def record(self) -> None:
        """Append the platform's current state (truth, estimate, last command, contacts)."""
        p = self._platform
        self._rows.append(
            (*p.truth._v, *p.estimate._v, *p.command, p.truth.state, p.estimate._c[0])
        )

    def __len__(self) -> int:
        return len(self._rows)

    def to_arrays(self) -> dict[str, FloatArray]:
        """Every column (`TRACE_COLUMNS`) as a float64 array of one value per record."""
        table = np.array(self._rows, dtype=np.float64).reshape(-1, len(TRACE_COLUMNS))
        return {name: table[:, i].copy() for i, name in enumerate(TRACE_COLUMNS)}
