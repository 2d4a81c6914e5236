"""Which wheel touches, the lever arms it gives, and the exact instants it changes.

Longitudinal assembly (SPEC section 2): the shaft angle φ is split into sectors of π/2,
sector k = floor((φ - π/4) / (π/2)); wheel A touches in even sectors ((φ mod π) ∈ [π/4, 3π/4)),
wheel B in odd ones: four switches a revolution. Wheel A is the inner wheel (params.py).
The platform's contact *state* packs the three assemblies in three bits: bit i set when
wheel A of assembly i touches (0..7). A lateral assembly has the same lever arm in every state.

``contact_tables`` builds, once per geometry, the forward matrix (w = F v) and its inverse
(v = F⁻¹ w, i.e. R A⁻¹ of eq. 13 in general form) for all 8 states, so the 100 Hz loop never
inverts anything.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray, IntArray
from fuzzynav.robot import drives
from fuzzynav.robot.kinematics import ASSEMBLY_DIRECTIONS_RAD
from fuzzynav.robot.params import AssemblyKind, PlatformGeometry, Wheel

__all__ = [
    "N_STATES",
    "SECTOR_RAD",
    "contact_sector",
    "contact_sector_scalar",
    "contact_state",
    "contact_tables",
    "first_exit",
    "lever_arms",
    "wheels_of_state",
]

SECTOR_RAD = math.pi / 2.0  # one contact window [rad]
_FIRST_BOUNDARY = math.pi / 4.0  # φ at which wheel B hands over to wheel A [rad]
N_STATES = 8
#: A switch is taken only once φ is past the boundary by this much [rad]: it keeps rounding
#: from switching back and forth at a boundary (it delays a switch by < 1e-10 s at 1 rad/s).
SWITCH_TOLERANCE_RAD = 1e-10


def contact_sector_scalar(phi_rad: float) -> int:
    """Sector index of shaft angle φ; even sectors are wheel A."""
    return math.floor((phi_rad - _FIRST_BOUNDARY) / SECTOR_RAD)


def contact_sector(phi_rad: ArrayLike) -> IntArray:
    """`contact_sector_scalar` on arrays."""
    phi = np.asarray(phi_rad, dtype=np.float64)
    return np.floor((phi - _FIRST_BOUNDARY) / SECTOR_RAD).astype(np.int64)


def contact_state(sectors: ArrayLike) -> IntArray:
    """Contact state (..., ) in 0..7 from sector indices (..., 3): bit i = wheel A at i."""
    even = (1 - (np.asarray(sectors, dtype=np.int64) & 1)).astype(np.int64)
    return np.asarray(even[..., 0] + 2 * even[..., 1] + 4 * even[..., 2], dtype=np.int64)


def wheels_of_state(state: int) -> tuple[Wheel, Wheel, Wheel]:
    """The touching wheel of assemblies 1, 2, 3 in a contact state."""
    a, b = Wheel.A, Wheel.B
    return (a if state & 1 else b, a if state & 2 else b, a if state & 4 else b)


def lever_arms(
    geometry: PlatformGeometry, kind: AssemblyKind, state: int
) -> tuple[float, float, float]:
    """Lever arms ℓ_i [m] of the touching wheels: Lc cos δ, minus d/2 for A, plus d/2 for B."""
    arms = []
    for i in range(3):
        lc = geometry.centre_distance_m[i] * math.cos(geometry.direction_error_rad[i])
        if kind is AssemblyKind.LONGITUDINAL:
            half = geometry.wheel_spacing_m[i] / 2.0
            lc += -half if state & (1 << i) else half
        arms.append(lc)
    return (arms[0], arms[1], arms[2])


def contact_tables(
    geometry: PlatformGeometry, kind: AssemblyKind
) -> tuple[FloatArray, FloatArray]:
    """Forward (8, 3, 3) and inverse (8, 3, 3) matrices, w = F[s] v and v = F⁻¹[s] w."""
    forward = np.empty((N_STATES, 3, 3))
    for state in range(N_STATES):
        arms = lever_arms(geometry, kind, state)
        for i in range(3):
            angle = ASSEMBLY_DIRECTIONS_RAD[i] + geometry.direction_error_rad[i]
            row = (math.cos(angle), math.sin(angle), arms[i])
            forward[state, i] = np.asarray(row) / geometry.wheel_radius_m[i]
    return forward, np.asarray(np.linalg.inv(forward), dtype=np.float64)


def _angle(phi0: float, w0: float, target: float, tau_s: float, t_s: float) -> float:
    lag = tau_s * -math.expm1(-t_s / tau_s) if tau_s > 0.0 else 0.0  # drives.lag_integral
    return phi0 + target * t_s + (w0 - target) * lag


def _speed(w0: float, target: float, tau_s: float, t_s: float) -> float:
    return target + (w0 - target) * (math.exp(-t_s / tau_s) if tau_s > 0.0 else 0.0)


def _solve(
    phi0: float, w0: float, target: float, tau_s: float, *, boundary: float, lo: float, hi: float
) -> float:
    """Time in [lo, hi] at which the monotone φ(t) meets ``boundary`` (safeguarded Newton).

    Works on φ - boundary (small) so that the residual is exact to rounding however far
    the shaft has turned.
    """
    offset = phi0 - boundary
    g_lo = _angle(offset, w0, target, tau_s, lo)
    g_hi = _angle(offset, w0, target, tau_s, hi)
    t = lo + (hi - lo) * g_lo / (g_lo - g_hi) if g_lo != g_hi else 0.5 * (lo + hi)
    for _ in range(100):
        g = _angle(offset, w0, target, tau_s, t)
        if g == 0.0:
            return t
        if (g > 0.0) == (g_hi > 0.0):
            hi, g_hi = t, g
        else:
            lo, g_lo = t, g
        slope = _speed(w0, target, tau_s, t)
        nxt = t - g / slope if slope != 0.0 else lo - 1.0
        if lo < nxt < hi:
            # quadratic convergence: after a Newton step δ the error is ~C δ² < 1e-15 s
            if abs(nxt - t) <= 1e-9:
                return nxt
        else:
            nxt = 0.5 * (lo + hi)  # bisection when Newton leaves the bracket
        if hi - lo <= 1e-15:
            return nxt
        t = nxt
    return t


def first_exit(
    phi0: float, w0: float, target: float, tau_s: float, *, sector: int, t_from: float,
    t_to: float,
) -> tuple[float, int]:
    """First instant in (t_from, t_to] at which shaft angle φ(t) leaves ``sector``.

    φ(t) = φ0 + s t + (w0 - s) tau (1 - e^(-t/tau)) over the control period (t from its
    start). Returns (time [s], +1 or -1 the sector step), or (inf, 0) when it stays.
    """
    low = _FIRST_BOUNDARY + sector * SECTOR_RAD
    high = low + SECTOR_RAD
    turn = drives.turning_time(w0, target, tau_s)
    pieces = ((t_from, turn), (turn, t_to)) if t_from < turn < t_to else ((t_from, t_to),)
    for start, end in pieces:
        moving = _speed(w0, target, tau_s, 0.5 * (start + end))
        phi_end = _angle(phi0, w0, target, tau_s, end)
        if moving > 0.0 and phi_end > high + SWITCH_TOLERANCE_RAD:
            return _solve(phi0, w0, target, tau_s, boundary=high, lo=start, hi=end), 1
        if moving < 0.0 and phi_end < low - SWITCH_TOLERANCE_RAD:
            return _solve(phi0, w0, target, tau_s, boundary=low, lo=start, hi=end), -1
    return math.inf, 0
