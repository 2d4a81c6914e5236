"""The paper's via-point follower (SPEC section 4), as a pure controller on the estimate.

Each cycle the follower compares its current target configuration (x, y, psi) with the
dead-reckoned estimate and returns a body command (|V|, theta, psidot):

- direction of motion ``theta = atan2(e_y, e_x) - psi`` (platform frame), optionally
  with the heading a short lead ahead (``heading_lead_s``, 0 = the paper's law);
- |V| and |psidot| ramp up linearly at preset accelerations to preset maxima;
- within ``r_slow`` of the target position |V| ramps down linearly with the distance,
  within ``psi_slow`` of the target heading |psidot| ramps down linearly with the error;
- once both errors are inside ``r_new`` and ``psi_new`` the next via point becomes the
  target, or the follower stops (command 0) when the list is exhausted;
- optionally, the paper's saturation: a ``limit`` callable returns the factor (<= 1) by
  which |V| and psidot are scaled together so that no shaft exceeds its maximum.

Headings are *unwrapped*: a target of 360 deg after 0 deg means one full turn CCW, and a
target of 720 deg two turns, which may be commanded while translating. The follower keeps
its own continuous copy of the estimated heading, so it works whether the odometry wraps
its heading or not.

The ramps remember what was last commanded (after saturation), so a speed never jumps up:
after a via-point switch, |V| climbs again from the speed it had. A change of turning
direction restarts the |psidot| ramp from zero.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray
from fuzzynav.errors import ParameterError

__all__ = ["BodyCommand", "Follower", "FollowerParams", "SaturationLimit"]

#: (|V| [m/s], theta [rad], psidot [rad/s]) in the platform frame.
BodyCommand = tuple[float, float, float]

#: ``limit(speed_mps, theta_rad, psidot_radps) -> factor`` in (0, 1]: the paper's
#: saturation, scaling |V| and psidot together so no shaft exceeds w_max.
SaturationLimit = Callable[[float, float, float], float]

_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class FollowerParams:
    """Preset maxima, accelerations and the slow/switch zones of the follower (SI units).

    Defaults (no source in the paper, documented assumptions): 0.3 m/s, 45 deg/s,
    0.5 m/s^2, 90 deg/s^2, r_slow 0.10 m, psi_slow 10 deg, r_new 0.01 m, psi_new 2 deg.
    """

    speed_max_mps: float = 0.3
    turn_rate_max_radps: float = math.radians(45.0)
    accel_mps2: float = 0.5
    turn_accel_radps2: float = math.radians(90.0)
    r_slow_m: float = 0.10
    psi_slow_rad: float = math.radians(10.0)
    r_new_m: float = 0.01
    psi_new_rad: float = math.radians(2.0)
    #: Aim with the heading expected ``heading_lead_s`` ahead, psi + psidot * lead [s].
    #: 0 is the paper's law; the drives' lag plus half a period (~0.025 s) cancels the
    #: sideways drift of spinning while translating (the body turns under a held command).
    heading_lead_s: float = 0.0

    def __post_init__(self) -> None:
        bad = [
            f"{name} = {value!r}"
            for name, value in vars(self).items()
            if not (isinstance(value, int | float) and math.isfinite(value)
                    and (value > 0 or (value == 0 and name == "heading_lead_s")))
        ]
        if bad:
            raise ParameterError(
                "FollowerParams: expected finite numbers > 0 (heading_lead_s >= 0), but got "
                + ", ".join(bad)
            )


class Follower:
    """Run state of the via-point follower over one list of targets.

    ``via_points`` is an (N, 3) array of (x [m], y [m], psi [rad]) with unwrapped headings.
    Call `step` once per control cycle with the current estimate; read `finished`.
    """

    def __init__(
        self,
        via_points: ArrayLike,
        params: FollowerParams | None = None,
        *,
        limit: SaturationLimit | None = None,
    ) -> None:
        points = np.array(via_points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 3 or len(points) == 0:
            raise ParameterError(
                f"via_points: expected an (N, 3) array of (x, y, psi) with N >= 1, "
                f"but got shape {points.shape}"
            )
        if not np.all(np.isfinite(points)):
            raise ParameterError("via_points: expected finite numbers, but got NaN or inf")
        self.params = p = params if params is not None else FollowerParams()
        self._k = (p.speed_max_mps, p.turn_rate_max_radps, p.accel_mps2, p.turn_accel_radps2,
                   p.r_slow_m, p.psi_slow_rad, p.r_new_m, p.psi_new_rad, p.heading_lead_s)
        self._limit = limit
        # Plain Python floats for the per-step path: no numpy scalars in the loop.
        self._targets: list[tuple[float, float, float]] = [
            (float(x), float(y), float(p)) for x, y, p in points
        ]
        self.via_points: FloatArray = points
        self.via_points.setflags(write=False)
        self.reset()

    def reset(self) -> None:
        """Back to the first target, at rest."""
        self.index = 0                 # current target in the list
        self.finished = False
        self._speed_mps = 0.0          # last commanded |V|
        self._rate_radps = 0.0         # last commanded psidot (signed)
        self._psi_cont: float | None = None  # continuous copy of the estimated heading
        self._psi_seen = 0.0

    @property
    def target(self) -> tuple[float, float, float]:
        """The current target (x [m], y [m], psi [rad]); the last one once finished."""
        return self._targets[min(self.index, len(self._targets) - 1)]

    def heading(self, psi_rad: float) -> float:
        """Track the estimated heading continuously (unwrap against the last call)."""
        if self._psi_cont is None:
            self._psi_cont = psi_rad
        else:
            d = psi_rad - self._psi_seen
            if d > math.pi or d < -math.pi:  # the odometry wrapped: take the short way
                d = (d + math.pi) % _TWO_PI - math.pi
            self._psi_cont += d
        self._psi_seen = psi_rad
        return self._psi_cont

    def step(self, x_m: float, y_m: float, psi_rad: float, dt_s: float) -> BodyCommand:
        """One control cycle: the body command for the estimate (x, y, psi)."""
        psi = self.heading(psi_rad)
        if self.finished:
            return (0.0, 0.0, 0.0)
        v_max, rate_max, accel, turn_accel, r_slow, psi_slow, r_new, psi_new, lead = self._k
        tx, ty, tpsi = self._targets[self.index]
        ex, ey, epsi = tx - x_m, ty - y_m, tpsi - psi
        dist = math.hypot(ex, ey)
        while dist <= r_new and -psi_new <= epsi <= psi_new:
            self.index += 1
            if self.index == len(self._targets):
                self.finished = True
                self._speed_mps = self._rate_radps = 0.0
                return (0.0, 0.0, 0.0)
            tx, ty, tpsi = self._targets[self.index]
            ex, ey, epsi = tx - x_m, ty - y_m, tpsi - psi
            dist = math.hypot(ex, ey)
        speed = min(self._speed_mps + accel * dt_s, v_max, v_max * dist / r_slow)
        rate = self._rate_radps
        if epsi >= 0.0:
            rate = min((rate if rate > 0.0 else 0.0) + turn_accel * dt_s, rate_max,
                       rate_max * epsi / psi_slow)
        else:  # turning clockwise: the same ramp on the magnitude
            rate = -min((-rate if rate < 0.0 else 0.0) + turn_accel * dt_s, rate_max,
                        -rate_max * epsi / psi_slow)
        theta = math.atan2(ey, ex) - (psi + rate * lead) if dist > 0.0 else 0.0
        theta = (theta + math.pi) % _TWO_PI - math.pi
        if self._limit is not None:
            factor = self._limit(speed, theta, rate)
            speed *= factor
            rate *= factor
        self._speed_mps = speed
        self._rate_radps = rate
        return (speed, theta, rate)
