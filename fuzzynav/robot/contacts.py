"""Which wheel touches, the lever arms it gives, and the exact instants it changes.

Longitudinal assembly (SPEC section 2): the shaft angle φ is split into sectors of π/2,
sector k = floor((φ - π/4) / (π/2)); wheel A touches in even sectors ((φ mod π) ∈ [π/4, 3π/4)),
wheel B in odd ones: four switches a revolution. Wheel A is the inner wheel (params.py).
The platform's contact *state* packs the three assemblies in three bits: bit i set when
wheel A of assembly i touches (0..7). A lateral assembly has the same lever arm in every state.

This module is the one home of the contact boundary: `sector_low` (the boundaries a shaft
crosses), `sector_window` (its sector widened by the switch tolerance: where a switch is
taken), the sector of an angle and the state of three sectors. The per-step code of
`Platform` and the arrays of `PlatformBatch` call these or name them where they inline one.

``contact_tables`` builds, once per geometry, the forward matrix (w = F v) and its inverse
(v = F⁻¹ w, i.e. R A⁻¹ of eq. 13 in general form) for all 8 states, so the 100 Hz loop never
inverts anything. ``first_exit`` finds a shaft's next switch instant in closed-form drive
motion, ``split_cycle`` moves a pose over a cycle piece by piece between those instants (the
single platform's code, also the batch's fallback), and ``detected_state`` is what
miscalibrated photosensors report (`SensorParams.contact_window_error_rad`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from fuzzynav._types import ArrayLike, FloatArray, IntArray
from fuzzynav.robot import drives
from fuzzynav.robot.kinematics import ASSEMBLY_DIRECTIONS_RAD
from fuzzynav.robot.odometry import advance_pose
from fuzzynav.robot.params import AssemblyKind, PlatformGeometry, wheels_of_state

__all__ = [
    "CROSSING_ITERATIONS",
    "CROSSING_TOLERANCE_S",
    "FIRST_BOUNDARY_RAD",
    "INV_SECTOR_RAD",
    "N_STATES",
    "SECTOR_RAD",
    "SWITCH_TOLERANCE_RAD",
    "WINDOW_SPAN_RAD",
    "contact_sector",
    "contact_sector_scalar",
    "contact_state",
    "contact_state_scalar",
    "contact_tables",
    "crossing_time",
    "detected_state",
    "detected_state_arrays",
    "first_exit",
    "lever_arms",
    "sector_low",
    "sector_window",
    "split_cycle",
    "state_of_sectors",
    "wheels_of_state",
]

SECTOR_RAD = math.pi / 2.0  # one contact window [rad]
FIRST_BOUNDARY_RAD = math.pi / 4.0  # φ at which wheel B hands over to wheel A [rad]
Triple = tuple[float, float, float]
N_STATES = 8
#: A switch is taken only once φ is past the boundary by this much [rad]: it keeps rounding
#: from switching back and forth at a boundary (it delays a switch by < 1e-10 s at 1 rad/s).
SWITCH_TOLERANCE_RAD = 1e-10
#: Width of a sector widened by the switch tolerance on both sides [rad] (`sector_window`).
WINDOW_SPAN_RAD = SECTOR_RAD + 2.0 * SWITCH_TOLERANCE_RAD
_WINDOW_OFFSET = FIRST_BOUNDARY_RAD - SWITCH_TOLERANCE_RAD
#: 1 / SECTOR_RAD: the sector of an angle by a product (a division costs ~40 ns more in the
#: per-step code of a lateral platform)
INV_SECTOR_RAD = 2.0 / math.pi
#: Halley's iteration for a switch instant (`crossing_time`) stops after a step of at most
#: this [s] (cubic convergence: after a step δ the error is ~C δ³, far below 1e-15 s) ...
CROSSING_TOLERANCE_S = 1e-9
#: ... or after this many iterations (3 are typical).
CROSSING_ITERATIONS = 30


def sector_low(sector: Any) -> Any:
    """φ of the lower boundary of contact sector ``sector`` [rad]; the upper one is
    ``sector_low(k) + SECTOR_RAD``. On an int or an int array (the same arithmetic)."""
    return FIRST_BOUNDARY_RAD + sector * SECTOR_RAD


def sector_window(sector: Any) -> tuple[Any, Any]:
    """(low, high) [rad] of ``sector`` widened by `SWITCH_TOLERANCE_RAD` on both sides: a
    shaft ending a cycle within [low, high] has not switched for good. On an int or an int
    array (the same arithmetic); ``high - low`` is `WINDOW_SPAN_RAD` up to rounding."""
    low = sector * SECTOR_RAD + _WINDOW_OFFSET
    return low, low + WINDOW_SPAN_RAD


def contact_sector_scalar(phi_rad: float) -> int:
    """Sector index of shaft angle φ; even sectors are wheel A. The ``math`` twin of
    `contact_sector` (the same arithmetic: equal to the bit, tests/robot/test_twins.py)."""
    return math.floor((phi_rad - FIRST_BOUNDARY_RAD) * INV_SECTOR_RAD)


def contact_sector(phi_rad: ArrayLike) -> IntArray:
    """`contact_sector_scalar` on arrays."""
    phi = np.asarray(phi_rad, dtype=np.float64)
    return np.floor((phi - FIRST_BOUNDARY_RAD) * INV_SECTOR_RAD).astype(np.int64)


def state_of_sectors(sectors: IntArray) -> IntArray:
    """Contact state from sectors (3, ...): bit i set when wheel A (even sector) touches."""
    even = 1 - (sectors & 1)
    return np.asarray(even[0] + 2 * even[1] + 4 * even[2], dtype=np.int64)


def contact_state(sectors: ArrayLike) -> IntArray:
    """Contact state (..., ) in 0..7 from sector indices (..., 3): bit i = wheel A at i
    (`state_of_sectors` with the assemblies last)."""
    return state_of_sectors(np.moveaxis(np.asarray(sectors, dtype=np.int64), -1, 0))


def detected_state(phi_rad: tuple[float, float, float], window_error_rad: tuple[
        float, float, float]) -> int:
    """Contact state the photosensors report at shaft angles φ when their wheel-A window is
    [π/4 - ε/2, 3π/4 + ε/2) (mod π) instead of the true [π/4, 3π/4) (`SensorParams`)."""
    state = 0
    for i in range(3):
        eps = window_error_rad[i]
        if (phi_rad[i] - (FIRST_BOUNDARY_RAD - 0.5 * eps)) % math.pi < SECTOR_RAD + eps:
            state |= 1 << i
    return state


def detected_state_arrays(phi_rad: FloatArray, window_error_rad: FloatArray) -> IntArray:
    """`detected_state` for shaft angles (3, N) and window errors (3, 1): states (N,); the
    same arithmetic, equal to the bit (test_twins.py)."""
    eps = np.asarray(window_error_rad, dtype=np.float64)
    a_window = (phi_rad - (FIRST_BOUNDARY_RAD - 0.5 * eps)) % math.pi < SECTOR_RAD + eps
    return np.asarray(a_window[0] + 2 * a_window[1].astype(np.int64) + 4 * a_window[2],
                      dtype=np.int64)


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


def crossing_time(
    phi0: float, w0: float, target: float, tau_s: float, *, boundary: float, lo: float,
    hi: float, up: bool,
) -> float:
    """Time in [lo, hi] at which φ(t), monotone there, meets ``boundary`` (crossed upward
    when ``up``), by Halley's iteration. Its array twin, `switching.crossing_times` (the
    batch's), repeats this arithmetic and stopping rule: equal to the bit
    (tests/robot/test_twins.py), and so does the compiled platform cycle
    (robot/_cplatform.c, with `first_exit` and `split_cycle`; tests/robot/test_cplatform.py);
    change them together.

    φ is convex or concave over a whole cycle (φ'' has the sign of s - w0), so iterating from
    the endpoint where g g'' > 0 (Fourier's condition, g = φ - boundary) converges
    monotonically, never from a turning point. It works on φ - boundary (small), so that the
    residual is exact to rounding however far the shaft has turned; one exp per iteration.
    """
    offset = phi0 - boundary
    gap = w0 - target
    if tau_s <= 0.0:  # an ideal drive: φ is linear, φ(t) = φ0 + s t
        return min(max(-offset / target, lo), hi)
    t = hi if up == (target > w0) else lo
    inv_tau = 1.0 / tau_s
    for _ in range(CROSSING_ITERATIONS):
        e = math.exp(-t * inv_tau)
        g = offset + target * t + gap * (tau_s * (1.0 - e))
        slope = target + gap * e
        den = 2.0 * slope * slope + g * gap * inv_tau * e  # 2 g'^2 - g g''
        if den == 0.0:  # only at a root on a turning point
            return t
        nxt = min(max(t - 2.0 * g * slope / den, lo), hi)
        # cubic convergence: after a step δ the error is ~C δ³, far below 1e-15 s
        if abs(nxt - t) <= CROSSING_TOLERANCE_S:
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
    low = sector_low(sector)
    high = low + SECTOR_RAD
    out_low, out_high = sector_window(sector)  # past these, the switch is taken
    turn = drives.turning_time(w0, target, tau_s)
    pieces = ((t_from, turn), (turn, t_to)) if t_from < turn < t_to else ((t_from, t_to),)
    gap = w0 - target
    for start, end in pieces:
        moving = target + gap * drives.decay(0.5 * (start + end), tau_s)
        phi_end = phi0 + target * end + gap * drives.lag_integral(end, tau_s)
        if moving > 0.0 and phi_end > out_high:
            return crossing_time(phi0, w0, target, tau_s, boundary=high, lo=start, hi=end,
                                 up=True), 1
        if moving < 0.0 and phi_end < out_low:
            return crossing_time(phi0, w0, target, tau_s, boundary=low, lo=start, hi=end,
                                 up=False), -1
    return math.inf, 0


def contact_state_scalar(sectors: Sequence[int]) -> int:
    """`contact_state` of three sector indices: bit i set when wheel A (even sector) touches
    (the scalar twin of `state_of_sectors`, for `TrueState`; test_twins.py)."""
    return (0 if sectors[0] & 1 else 1) | (0 if sectors[1] & 1 else 2) | (
        0 if sectors[2] & 1 else 4)


def _arc(v: list[float], m: Sequence[float], d0: float, d1: float, d2: float) -> None:
    """Move pose v[0:3] along the exact arc for shaft increments Δφ (d0, d1, d2) [rad]."""
    body = (m[0] * d0 + m[1] * d1 + m[2] * d2, m[3] * d0 + m[4] * d1 + m[5] * d2,
            m[6] * d0 + m[7] * d1 + m[8] * d2)
    v[0], v[1], v[2] = advance_pose((v[0], v[1], v[2]), body, exact=True)


def _may_switch(sector: int, w_from: float, w_end: float, phi_end: float) -> bool:
    """Whether a shaft can leave ``sector`` before the cycle ends: it reverses, or it ends
    the cycle outside the sector."""
    low, high = sector_window(sector)
    return w_from * w_end < 0.0 or not low <= phi_end <= high


def split_cycle(
    pose: list[float], sectors: list[int], tables: Sequence[Sequence[float]], *, phi0: Triple,
    shafts: tuple[Triple, Triple, Triple, Triple], drive: Triple,
    events: list[tuple[float, int]] | None = None,
) -> int:
    """Move ``pose`` (x, y, ψ first) over one cycle with contact switches, piece by piece
    between their exact instants; returns the contact state at the end.

    ``sectors`` (updated in place) are the start sectors, ``tables`` the true inverse
    matrices (v = F⁻¹ Δφ) by contact state, ``shafts`` the start speeds, targets, end speeds
    and end angles, ``drive`` (tau [s], period h [s], tau (1 - e^(-h/tau)) [s]). The shafts
    run independently of the contacts, so each shaft's next switch is found once and looked
    for again only after it switched and can still switch back or on. ``events``, when
    given, gets (instant [s], shaft) of every switch: the photosensor edges' time stamps.
    """
    w_start, target, w_end, phi_end = shafts
    tau, h, lag_h = drive
    state = contact_state_scalar(sectors)
    exits: dict[int, tuple[float, int]] = {}
    for i in range(3):
        if _may_switch(sectors[i], w_start[i], w_end[i], phi_end[i]):
            exits[i] = first_exit(phi0[i], w_start[i], target[i], tau, sector=sectors[i],
                                  t_from=0.0, t_to=h)
    t = lag_at = 0.0  # start of the current piece and its lag integral
    while True:
        t_next, i = min([(te, i) for i, (te, _) in exits.items()], default=(h, -1))
        if t_next >= h:  # an exit exactly at the end is left to the next cycle
            t_next, i = h, -1
        lag_next = drives.lag_integral(t_next, tau) if i >= 0 else lag_h
        d = [target[k] * (t_next - t) + (w_start[k] - target[k]) * (lag_next - lag_at)
             for k in range(3)]
        _arc(pose, tables[state], d[0], d[1], d[2])
        if i < 0:
            return state
        sectors[i] += exits[i][1]
        state = contact_state_scalar(sectors)
        if events is not None:
            events.append((t_next, i))
        w_now = target[i] + (w_start[i] - target[i]) * drives.decay(t_next, tau)
        if _may_switch(sectors[i], w_now, w_end[i], phi_end[i]):
            exits[i] = first_exit(phi0[i], w_start[i], target[i], tau, sector=sectors[i],
                                  t_from=t_next, t_to=h)
        else:
            del exits[i]
        t, lag_at = t_next, lag_next
