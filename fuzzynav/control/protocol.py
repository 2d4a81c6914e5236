"""The Controller protocol: your own controller in the navigation loop, beside ours.

A controller is made per run by a *factory*, ``factory(goal_xy, config, rng)``:

- ``goal_xy``: the goal (x [m], y [m]) in the frame of the estimate (the world frame:
  the dead reckoning starts from the known start pose);
- ``config``: the run's settings (a `fuzzynav.RunConfig`; what a controller may read of it
  is `ControllerSettings`: the sonar ring's geometry, the platform's limits and period,
  the goal and footprint radii);
- ``rng``: a `numpy.random.Generator` of its own (a third stream of the run's seed, apart
  from the platform's and the sonar's), for a controller that draws random numbers.

The object it returns gets, in the loop of `fuzzynav.sim.navigation` (one step = 10 ms):

- ``sense(indices, ranges_m)``: the readings [m] of one firing group (the transducers
  ``indices``, index 0 facing the platform's +x, counter-clockwise, 2 pi / n apart) when
  their echoes are back, between two steps; 4 of the 24 about every 62 ms;
- ``act(t_s, x_m, y_m, psi_rad)``: every step, the time [s] and the dead-reckoned
  estimate of the pose; it returns the body command (|V| [m/s], theta [rad], psidot
  [rad/s]) as a tuple of three floats: speed of travel, its direction in the platform
  frame (0 = +x, counter-clockwise positive) and the turn rate.

A controller sees the estimate and the readings, never the world or the true pose. The
loop clips a command beyond the platform's limits (|V| <= V_max, |psidot| <= psidot_max)
and counts it (summary ``clipped_commands``); a command that is not three finite numbers
is an error naming the controller. The fuzzy navigator (`Navigator`) is one such
controller; `fuzzynav.control.vfh` is a classic non-fuzzy one.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

import numpy as np

__all__ = [
    "Controller",
    "ControllerFactory",
    "ControllerSettings",
    "PlatformLimits",
    "SonarGeometry",
    "navigator_geometry",
]


class SonarGeometry(Protocol):
    """What a controller may read of the sonar ring (a `fuzzynav.SonarRing`)."""

    @property
    def n_transducers(self) -> int: ...
    @property
    def ring_radius_m(self) -> float: ...
    @property
    def beam_width_deg(self) -> float: ...
    @property
    def min_range_m(self) -> float: ...
    @property
    def max_range_m(self) -> float: ...


class PlatformLimits(Protocol):
    """What a controller may read of the platform (a `fuzzynav.PlatformParams`)."""

    @property
    def v_max_m_s(self) -> float: ...
    @property
    def psidot_max_rad_s(self) -> float: ...
    @property
    def loop_period_s(self) -> float: ...


class ControllerSettings(Protocol):
    """What a controller may read of the run's settings (a `fuzzynav.RunConfig`)."""

    @property
    def sonar(self) -> SonarGeometry: ...
    @property
    def platform(self) -> PlatformLimits: ...
    @property
    def goal_radius_m(self) -> float: ...
    @property
    def footprint_radius_m(self) -> float: ...


@runtime_checkable
class Controller(Protocol):
    """Readings in, a body command out (module docstring)."""

    def sense(self, indices: Sequence[int], ranges_m: Sequence[float]) -> None:
        """New readings [m] of the transducers ``indices`` (one firing group)."""
        ...

    def act(self, t_s: float, x_m: float, y_m: float,
            psi_rad: float) -> tuple[float, float, float]:
        """The body command (|V| [m/s], theta [rad], psidot [rad/s]) for the estimate."""
        ...


class ControllerFactory(Protocol):
    """Makes a run's controller: ``factory(goal_xy, config, rng)`` (module docstring)."""

    def __call__(self, goal_xy: tuple[float, float], config: ControllerSettings,
                 rng: np.random.Generator, /) -> Controller: ...


def navigator_geometry(settings: ControllerSettings) -> dict[str, float]:
    """The ring and footprint a navigator is built with for a run's settings (a run keeps
    them in its trace, so that `fuzzynav.replay` builds the same navigator)."""
    sonar = settings.sonar
    return {"ring_radius_m": sonar.ring_radius_m, "half_cone_deg": sonar.beam_width_deg / 2.0,
            "footprint_radius_m": settings.footprint_radius_m, "max_range_m": sonar.max_range_m}
