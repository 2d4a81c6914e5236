"""A vector field histogram (VFH+) on the sonar ring: a classic, non-fuzzy baseline.

After Borenstein & Koren, "The Vector Field Histogram: fast obstacle avoidance for mobile
robots" (IEEE T-RA 7(3), 1991) and Ulrich & Borenstein's VFH+ (ICRA 1998), reduced to what
the 24 latest readings give (no certainty grid: the ring's own memory is its readings):

1. **Polar histogram.** Each echo (a reading below max range) puts an obstacle on its
   transducer's axis at d = range + ring radius from the centre [m]; its weight is
   ((window - d) / (window - footprint))^2, clipped to [0, 1] (1 at contact, 0 beyond the
   window). It fills every sector within the enlargement angle asin((footprint + safety)
   / d) of its axis (VFH+: the robot's radius); a sector's density is its largest weight.
2. **Binary histogram with hysteresis.** A sector is blocked above ``high``, free below
   ``low``, and keeps its previous state in between (no flicker).
3. **Direction.** The free runs (valleys) give candidates: the centre of a narrow valley;
   for a wide one (``wide_sectors`` or more) a direction ``wide_sectors`` / 2 in from each
   border, and the goal's direction if it lies between them. The candidate with the least
   cost ``goal_weight`` x (angle to the goal) + ``previous_weight`` x (angle to the last
   direction) wins. No valley: stop.
4. **Speed.** V_max, scaled down linearly from ``slow_m`` to ``stop_m`` by the nearest echo
   within ``speed_cone_deg`` of the chosen direction, and within ``goal_slow_m`` of the goal.

The platform is holonomic: the body does not turn (psidot = 0), the direction is a body
direction theta. Like the fuzzy navigator it decides when new readings arrive (the sonar
rate), holds its command in between, and stands still until every transducer has reported.
It knows no trap: a dead end whose mouth faces away from the goal can hold it (an honest
baseline, not a planner). Use it as ``--controller fuzzynav.control.vfh:make_vfh``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from fuzzynav.control.protocol import ControllerSettings
from fuzzynav.errors import ParameterError

__all__ = ["VFHController", "VFHParams", "make_vfh"]

Command = tuple[float, float, float]
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class VFHParams:
    """The tuning of `VFHController` (module docstring); lengths from the centre [m].

    Chosen among a few sets on 12 worlds of suites/train.yaml (seeds 0 and 1 of each
    family), never on the test or ci suites."""

    sectors: int = 72               # histogram sectors (5 deg each)
    window_m: float = 1.6           # echoes farther than this weigh nothing
    safety_m: float = 0.1           # clearance kept beyond the footprint (enlargement)
    high: float = 0.4               # density above which a free sector becomes blocked
    low: float = 0.25               # density below which a blocked sector becomes free
    wide_sectors: int = 16          # a valley this wide is wide (80 deg)
    goal_weight: float = 5.0
    previous_weight: float = 4.0
    stop_m: float = 0.55            # nearest echo ahead at which the speed is zero
    slow_m: float = 1.2             # ... and from which it is V_max
    speed_cone_deg: float = 30.0    # half-width of "ahead" for the speed
    goal_slow_m: float = 0.8        # distance to the goal below which V scales down

    def __post_init__(self) -> None:
        problems = [f"{n}: expected > 0, but got {getattr(self, n)}" for n in (
            "sectors", "window_m", "wide_sectors", "slow_m", "goal_slow_m")
            if not getattr(self, n) > 0]
        if not 0.0 <= self.low <= self.high <= 1.0:
            problems.append(f"low, high: expected 0 <= low <= high <= 1, but got "
                            f"{self.low}, {self.high}")
        if not 0.0 <= self.stop_m < self.slow_m:
            problems.append(f"stop_m: expected 0 <= stop_m < slow_m, but got {self.stop_m}")
        if problems:
            raise ParameterError("VFHParams: " + "; ".join(problems))


class VFHController:
    """VFH+ on the ring's latest readings (module docstring): a `Controller`."""

    def __init__(self, goal_xy: tuple[float, float], config: ControllerSettings,
                 params: VFHParams | None = None) -> None:
        self.goal_xy = (float(goal_xy[0]), float(goal_xy[1]))
        self.params = params or VFHParams()
        sonar = config.sonar
        self.n_transducers = sonar.n_transducers
        self.ring_radius_m = sonar.ring_radius_m
        self.max_range_m = sonar.max_range_m
        self.footprint_m = config.footprint_radius_m
        self.v_max_m_s = config.platform.v_max_m_s
        k = self.params.sectors
        self._axes_rad = np.arange(self.n_transducers) * (_TWO_PI / self.n_transducers)
        self._sector_rad = _TWO_PI / k
        self._centres_rad = (np.arange(k) + 0.5) * self._sector_rad
        self.reset()

    def reset(self) -> None:
        """Forget the readings, the histogram's state and the last direction."""
        self.readings = np.full(self.n_transducers, np.nan)
        self._unread = set(range(self.n_transducers))
        self._fresh = False
        self.blocked = np.zeros(self.params.sectors, dtype=bool)
        self.direction_rad: float | None = None
        self.command: Command = (0.0, 0.0, 0.0)

    def sense(self, indices: Sequence[int], ranges_m: Sequence[float]) -> None:
        """New readings [m] of the transducers ``indices``."""
        self.readings[list(indices)] = ranges_m
        self._unread.difference_update(indices)
        self._fresh = True

    def act(self, t_s: float, x_m: float, y_m: float, psi_rad: float) -> Command:
        """A new command when readings arrived (and the ring has reported), else the held."""
        if self._fresh and not self._unread:
            self._fresh = False
            self.command = self._decide(x_m, y_m, psi_rad)
        return self.command

    def density(self) -> npt.NDArray[np.float64]:
        """The polar obstacle density of each sector (step 1), in [0, 1]."""
        p = self.params
        echo = self.readings < self.max_range_m
        d = self.readings[echo] + self.ring_radius_m
        weight = np.clip((p.window_m - d) / (p.window_m - self.footprint_m), 0.0, 1.0) ** 2
        spread = np.arcsin(np.clip((self.footprint_m + p.safety_m) / d, 0.0, 1.0))
        # angle of every sector centre from every echo's axis, in [0, pi]
        off = np.abs(np.remainder(self._centres_rad[None, :] - self._axes_rad[echo][:, None]
                                  + math.pi, _TWO_PI) - math.pi)
        cover = off <= spread[:, None] + self._sector_rad / 2.0
        density: npt.NDArray[np.float64] = np.max(np.where(cover, weight[:, None], 0.0),
                                                   axis=0, initial=0.0)
        return density

    def _decide(self, x_m: float, y_m: float, psi_rad: float) -> Command:
        dx, dy = self.goal_xy[0] - x_m, self.goal_xy[1] - y_m
        goal_rad = math.atan2(dy, dx) - psi_rad
        h = self.density()
        p = self.params
        self.blocked = np.where(h > p.high, True, np.where(h < p.low, False, self.blocked))
        direction = self._direction(goal_rad % _TWO_PI)
        if direction is None:
            return (0.0, 0.0, 0.0)
        self.direction_rad = direction
        return (self._speed(direction, math.hypot(dx, dy)),
                math.remainder(direction, _TWO_PI), 0.0)

    def _direction(self, goal_rad: float) -> float | None:
        """The cheapest candidate direction [rad, 0..2 pi) (step 3), None if all blocked."""
        k = self.params.sectors
        if not self.blocked.any():
            return goal_rad
        candidates = []
        for first, length in _valleys(self.blocked):
            if length >= self.params.wide_sectors:
                half = self.params.wide_sectors / 2.0
                low, high = first + half, first + length - half  # in sectors
                candidates += [low, high]
                g = goal_rad / self._sector_rad
                g += k if g < first else 0.0
                if low <= g <= high:
                    candidates.append(g)
            else:
                candidates.append(first + length / 2.0)
        if not candidates:
            return None
        return min((c * self._sector_rad % _TWO_PI for c in candidates),
                   key=lambda c: self._cost(c, goal_rad))

    def _cost(self, direction: float, goal_rad: float) -> float:
        cost = self.params.goal_weight * _gap(direction, goal_rad)
        if self.direction_rad is not None:
            cost += self.params.previous_weight * _gap(direction, self.direction_rad)
        return cost

    def _speed(self, direction: float, goal_distance_m: float) -> float:
        """V_max scaled by the nearest echo ahead and the goal's distance (step 4)."""
        p = self.params
        off = np.abs(np.remainder(self._axes_rad - direction + math.pi, _TWO_PI) - math.pi)
        ahead = self.readings[off <= math.radians(p.speed_cone_deg)] + self.ring_radius_m
        nearest = float(ahead.min()) if ahead.size else math.inf
        scale = min(1.0, max(0.0, (nearest - p.stop_m) / (p.slow_m - p.stop_m)),
                    goal_distance_m / p.goal_slow_m)
        return self.v_max_m_s * scale


def _gap(a: float, b: float) -> float:
    """The angle between two directions [rad], in [0, pi]."""
    return abs(math.remainder(a - b, _TWO_PI))


def _valleys(blocked: npt.NDArray[np.bool_]) -> list[tuple[int, int]]:
    """The free runs of a circular histogram: (first sector, length), a run through the
    last sector continuing at sector 0 (first then counts past the end)."""
    k = len(blocked)
    start = int(np.argmax(blocked))          # a blocked sector: runs do not wrap past it
    runs, first = [], None
    for step in range(1, k + 1):
        i = (start + step) % k
        if not blocked[i] and first is None:
            first = start + step
        elif blocked[i] and first is not None:
            runs.append((first % k, start + step - first))
            first = None
    return runs


def make_vfh(goal_xy: tuple[float, float], config: ControllerSettings,
             rng: np.random.Generator, /) -> VFHController:
    """The VFH+ baseline with its default `VFHParams` (a controller factory)."""
    return VFHController(goal_xy, config)
