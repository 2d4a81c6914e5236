"""Contact-switch instants of many shafts at once (the array twin of `contacts.first_exit`).

Every array has shape (M,) (one shaft each); tau and the cycle end ``t_to`` are scalars.
The root is found by Halley's iteration on the monotone piece of φ(t), run until every
element has converged.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzynav._types import BoolArray, FloatArray, IntArray
from fuzzynav.robot.contacts import SECTOR_RAD, SWITCH_TOLERANCE_RAD

__all__ = ["crossing_times", "first_exit_arrays", "lag_arrays"]

_FIRST_BOUNDARY = np.pi / 4.0
_MAX_ITERATIONS = 30
# Halley's iteration converges cubically (Newton's quadratically, error ~C δ² after a step δ
# with C = |φ''| / 2|φ'| < 1e3 /s here): stopping at δ <= 1e-9 s leaves < 1e-15 s.
_TIME_TOLERANCE_S = 1e-9


def lag_arrays(t: FloatArray, tau: float) -> FloatArray:
    """tau (1 - e^(-t/tau)) on arrays (0 for an ideal drive) [s]."""
    return np.asarray(tau * -np.expm1(-t / tau)) if tau > 0.0 else np.zeros(t.shape)


def _solve(
    phi0: FloatArray, w0: FloatArray, s: FloatArray, tau: float,
    *, boundary: FloatArray, lo: FloatArray, hi: FloatArray, up: BoolArray,
) -> FloatArray:
    """Times in [lo, hi] at which the monotone φ(t) meets ``boundary`` (crossed upward
    where ``up``, so g = φ - boundary is < 0 at ``lo`` there and > 0 elsewhere).

    φ is convex or concave over a whole cycle (φ'' has the sign of s - w0), so iterating from
    the endpoint where g g'' > 0 (Fourier's condition) converges monotonically; that endpoint
    has the larger |slope|, never a turning point. Halley's step (cubic convergence, g'' is
    free here) needs about 3 iterations where Newton's needs 5.
    """
    gap = w0 - s
    offset = phi0 - boundary  # small: keeps g exact to rounding whatever φ has grown to
    t = np.where(up != (s > w0), lo, hi)  # g(lo) > 0 exactly where the crossing is downward
    if tau <= 0.0:  # an ideal drive: φ is linear in t
        return np.asarray(np.minimum(np.maximum(-offset / s, lo), hi))
    # g = φ - boundary = offset + gap tau + s t - gap tau e, g' = s + gap e, and
    # -g'' = (gap / tau) e, with e = e^(-t/tau): few operations per iteration (each numpy
    # call costs microseconds on a few hundred shafts)
    lag_full = gap * tau
    base = offset + lag_full
    bend = gap / tau
    rate = -1.0 / tau
    for k in range(_MAX_ITERATIONS):
        e = np.exp(t * rate)
        g = s * t
        g += base
        g -= lag_full * e
        slope = gap * e
        slope += s
        # the slope is 0 only where the root sits on a turning point (g = 0 too): no step then
        den = 2.0 * slope * slope + g * (bend * e)
        den[den == 0.0] = np.inf
        t_new = np.minimum(np.maximum(t - 2.0 * g * slope / den, lo), hi)
        if k >= 2 and not (abs(t_new - t) > _TIME_TOLERANCE_S).any():  # never before 3
            return t_new
        t = t_new
    return np.asarray(t)


def crossing_times(
    phi0: FloatArray, w0: FloatArray, s: FloatArray, tau: float, *, boundary: FloatArray,
    up: BoolArray, lo: FloatArray, hi: FloatArray,
) -> FloatArray:
    """Instants in [lo, hi] at which shafts meet ``boundary`` (upward where ``up``), each on
    a monotone piece [lo, hi] of its cycle that holds the crossing."""
    return _solve(phi0, w0, s, tau, boundary=boundary, lo=lo, hi=hi, up=up)


def _exits_in_piece(
    phi0: FloatArray, w0: FloatArray, s: FloatArray, tau: float, *, bounds: tuple[
        FloatArray, FloatArray], piece: tuple[FloatArray, FloatArray], phi_end: FloatArray,
    moving: FloatArray, pending: BoolArray, out: tuple[FloatArray, IntArray],
) -> BoolArray:
    """Solve the exits on one monotone piece (start, end), on which the shaft moves with the
    sign of ``moving`` to ``phi_end``; returns the shafts that exit."""
    low, high = bounds
    start, end = piece
    live = pending & (end > start)
    up = live & (moving > 0.0) & (phi_end > high + SWITCH_TOLERANCE_RAD)
    hit = up | (live & (moving < 0.0) & (phi_end < low - SWITCH_TOLERANCE_RAD))
    if hit.any():
        rising = up[hit]
        out[0][hit] = _solve(phi0[hit], w0[hit], s[hit], tau,
                             boundary=np.where(rising, high[hit], low[hit]),
                             lo=start[hit], hi=end[hit], up=rising)
        out[1][hit] = np.where(rising, 1, -1)
    return np.asarray(hit)


def first_exit_arrays(
    phi0: FloatArray, w0: FloatArray, s: FloatArray, tau: float, *, sector: IntArray,
    t_from: FloatArray, t_to: float,
) -> tuple[FloatArray, IntArray]:
    """First instants in (t_from, t_to] at which each φ(t) leaves its sector.

    Returns (times [s], sector steps ±1), with (inf, 0) where a shaft stays. Before its
    turning point (if any) a shaft moves with the sign of w0, after it with the sign of s.
    """
    low = np.asarray(_FIRST_BOUNDARY + sector * SECTOR_RAD, dtype=np.float64)
    bounds = (low, low + SECTOR_RAD)
    out = (np.full(phi0.shape, np.inf), np.zeros(phi0.shape, dtype=np.int64))
    end = np.full(phi0.shape, t_to)
    pending = np.ones(phi0.shape, dtype=bool)
    gap = w0 - s
    lag_to = tau * -math.expm1(-t_to / tau) if tau > 0.0 else 0.0
    phi_to = phi0 + s * t_to + gap * lag_to
    # an ideal drive (tau = 0) runs at s from the start
    moving = np.where(w0 != 0.0, w0, s) if tau > 0.0 else s
    opposite = w0 * s < 0.0
    if tau > 0.0 and opposite.any():  # a shaft may reverse: two monotone pieces
        with np.errstate(divide="ignore", invalid="ignore"):
            turn = np.where(opposite, tau * np.log1p(-w0 / np.where(opposite, s, 1.0)), np.inf)
        moving = np.where(turn > t_from, moving, s)  # already past its turning point
        two = (t_from < turn) & (turn < t_to)
        if two.any():
            turn_or_end = np.where(two, turn, t_to)
            phi_turn = phi0 + s * turn_or_end + gap * lag_arrays(turn_or_end, tau)
            hit = _exits_in_piece(phi0, w0, s, tau, bounds=bounds, piece=(t_from, turn_or_end),
                                  phi_end=phi_turn, moving=moving, pending=pending, out=out)
            pending &= ~hit
            t_from = turn_or_end
            moving = np.where(two, s, moving)  # after the turning point: the sign of s
    _exits_in_piece(phi0, w0, s, tau, bounds=bounds, piece=(t_from, end), phi_end=phi_to,
                    moving=moving, pending=pending, out=out)
    return out
