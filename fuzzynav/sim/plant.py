"""The robot's `Platform` as the loop's plant: estimate out, polar command in, trace row.

This is the one place where the loop touches the platform's API. The controller gets
`PlatformPlant.estimate` only; the trace row (for the recorder, never for a controller)
carries the truth beside the estimate.
"""

from __future__ import annotations

from collections.abc import Callable

from fuzzynav.robot.platform import Platform

__all__ = ["PLANT_COLUMNS", "PlatformPlant"]

#: Trace columns of a plant: true pose, estimate, commanded / actual / measured shaft
#: speeds, and the contact state the photosensors reported (bit i set: wheel A of
#: assembly i + 1 touches; 0..7; constant meaning for lateral assemblies).
PLANT_COLUMNS = (
    "x_m", "y_m", "psi_rad",
    "est_x_m", "est_y_m", "est_psi_rad",
    "w1_cmd_rad_s", "w2_cmd_rad_s", "w3_cmd_rad_s",
    "w1_rad_s", "w2_rad_s", "w3_rad_s",
    "w1_meas_rad_s", "w2_meas_rad_s", "w3_meas_rad_s",
    "contact_state",
)  # fmt: skip


class PlatformPlant:
    """Adapts a `Platform` to the loop's `Plant` and `Traceable` protocols."""

    trace_columns: tuple[str, ...] = PLANT_COLUMNS
    trace_int_columns: frozenset[str] = frozenset({"contact_state"})

    def __init__(self, platform: Platform) -> None:
        self.platform = platform
        self.dt_s = platform.params.loop_period_s
        self._est = platform.estimate
        self._step = platform.step_polar
        self._saturation = platform.saturation_factor_polar
        #: Values in `PLANT_COLUMNS` order (the recorder's `Traceable.trace_row`): the
        #: platform's `Platform.state_row`, bound here so a step costs one call, not two.
        self.trace_row: Callable[[], tuple[float, ...]] = platform.state_row

    def estimate(self) -> tuple[float, float, float]:
        """Dead-reckoned (x [m], y [m], psi [rad]); psi is not wrapped."""
        return self._est.pose

    def step(self, speed_mps: float, theta_rad: float, psidot_radps: float) -> None:
        """One control cycle under the target speeds (|V|, theta, psidot)."""
        self._step(speed_mps, theta_rad, psidot_radps)

    def saturation_factor(self, speed_mps: float, theta_rad: float,
                          psidot_radps: float) -> float:
        """The factor the platform's saturation will apply to this command right now
        (`Platform.saturation_factor_polar`), so a follower can ramp from what is really
        commanded (`fuzzynav.control.follower.SaturationLimit`)."""
        return self._saturation(speed_mps, theta_rad, psidot_radps)

