"""The first-order velocity loop of one motor, integrated exactly (SPEC section 3).

Over a control period the command is constant; the shaft speed relaxes toward its target s
from w0 with time constant tau:

    w(t) = s + (w0 - s) e^(-t/tau)
    φ(t) - φ(0) = s t + (w0 - s) tau (1 - e^(-t/tau))

``tau = 0`` is an ideal drive: w(t) = s for t > 0. The hard limit w_max clips the target, and
the response then never leaves [-w_max, w_max].
"""

from __future__ import annotations

import math

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray

__all__ = ["decay", "drive_response", "drive_target", "lag_integral", "turning_time"]


def decay(t_s: float, tau_s: float) -> float:
    """e^(-t/tau), 0 for an ideal drive (tau = 0)."""
    return math.exp(-t_s / tau_s) if tau_s > 0.0 else 0.0


def lag_integral(t_s: float, tau_s: float) -> float:
    """∫0^t e^(-u/tau) du = tau (1 - e^(-t/tau)), 0 for an ideal drive [s]."""
    return tau_s * -math.expm1(-t_s / tau_s) if tau_s > 0.0 else 0.0


def drive_target(w_cmd: ArrayLike, scale_bias: ArrayLike, w_max: float) -> FloatArray:
    """Speed the loop settles at: the command over the tachometer gain, clipped to ±w_max.

    The loop regulates the tachometer reading (1 + b) w, so it settles at w_cmd / (1 + b).
    """
    target = np.asarray(w_cmd, dtype=np.float64) / (1.0 + np.asarray(scale_bias, np.float64))
    return np.asarray(np.clip(target, -w_max, w_max))


def drive_response(
    w0: ArrayLike, target: ArrayLike, t_s: float, tau_s: float
) -> tuple[FloatArray, FloatArray]:
    """(w(t), φ(t) - φ(0)) of the first-order loop after ``t_s`` seconds (arrays broadcast)."""
    w_start = np.asarray(w0, dtype=np.float64)
    s = np.asarray(target, dtype=np.float64)
    gap = w_start - s
    return (
        np.asarray(s + gap * decay(t_s, tau_s)),
        np.asarray(s * t_s + gap * lag_integral(t_s, tau_s)),
    )


def turning_time(w0: float, target: float, tau_s: float) -> float:
    """Time at which w(t) passes through 0 [s], ``inf`` when it does not (sign kept or tau=0)."""
    if tau_s <= 0.0 or w0 * target >= 0.0:
        return math.inf
    return tau_s * math.log1p(-w0 / target)
