"""N platforms stepped together with numpy: the same cycle as `Platform`, on arrays.

All platforms share one `PlatformParams` (sweep seeds, start states or commands; run several
batches to sweep geometry). Cycles without a contact switch are pure array arithmetic; the few
platforms with a switch in the cycle are split at the exact switch instants
(`switching.first_exit_arrays`). Truth (`BatchTruth`) and estimate (`BatchEstimate`) are
separate objects, as for `Platform`. Internally every per-assembly quantity is stored as
(3, N) so that each row is contiguous; the public properties show (N, 3) views.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from fuzzynav._types import ArrayLike, BoolArray, FloatArray, IntArray
from fuzzynav.errors import ParameterError
from fuzzynav.robot import drives
from fuzzynav.robot.contacts import SECTOR_RAD, SWITCH_TOLERANCE_RAD, contact_tables
from fuzzynav.robot.odometry import advance_pose_arrays
from fuzzynav.robot.params import AssemblyKind, OdometryScheme, PlatformParams
from fuzzynav.robot.switching import first_exit_arrays, lag_arrays

__all__ = ["BatchEstimate", "BatchTruth", "PlatformBatch"]

_Q = math.pi / 4.0


def _sectors(phi: FloatArray) -> IntArray:
    return np.floor((phi - _Q) / SECTOR_RAD).astype(np.int64)


def _state(sectors: IntArray) -> IntArray:
    """Contact state from sectors (3, ...): bit i set when wheel A (even sector) touches."""
    even = 1 - (sectors & 1)
    return np.asarray(even[0] + 2 * even[1] + 4 * even[2], dtype=np.int64)


class BatchTruth:
    """What only the simulator knows, for N platforms (rows: x, y, ψ or assemblies 1-3)."""

    __slots__ = ("_phi", "_pose", "_sectors", "_w", "state")

    def __init__(self, pose: FloatArray, phi: FloatArray, w: FloatArray) -> None:
        self._pose = pose
        self._phi = phi
        self._w = w
        self._sectors = _sectors(phi)
        self.state: IntArray = _state(self._sectors)  # (N,) true contact states

    @property
    def pose(self) -> FloatArray:
        """True poses (N, 3): x [m], y [m], ψ [rad] unwrapped (a view)."""
        return self._pose.T

    @property
    def phi_rad(self) -> FloatArray:
        """Shaft angles (N, 3) [rad] (a view)."""
        return self._phi.T

    @property
    def w_rad_s(self) -> FloatArray:
        """Actual shaft speeds (N, 3) [rad/s] (a view)."""
        return self._w.T

    @property
    def sectors(self) -> IntArray:
        """Contact sectors (N, 3) of the shafts (a view)."""
        return self._sectors.T


class BatchEstimate:
    """What the controllers may know: dead-reckoned poses, tachometer readings, contacts."""

    __slots__ = ("_pose", "_readings", "contact_state")

    def __init__(self, pose: FloatArray, readings: FloatArray, state: IntArray) -> None:
        self._pose = pose
        self._readings = readings
        self.contact_state: IntArray = state  # (N,) photosensor states at the last instant

    @property
    def pose(self) -> FloatArray:
        """Estimated poses (N, 3): x [m], y [m], ψ [rad] (a view)."""
        return self._pose.T

    @property
    def shaft_speeds_rad_s(self) -> FloatArray:
        """Tachometer readings (N, 3) [rad/s] at the last loop instant (a view)."""
        return self._readings.T


def _rows(value: ArrayLike | None, n: int, name: str) -> FloatArray:
    """(N, 3)-broadcastable input as a contiguous (3, N) array."""
    if value is None:
        return np.zeros((3, n))
    try:
        out = np.broadcast_to(np.asarray(value, dtype=np.float64), (n, 3)).T.copy()
    except ValueError:
        shape = np.shape(value)
        raise ParameterError(f"{name}: expected shape (3,) or ({n}, 3), but got {shape}") from None
    if not np.all(np.isfinite(out)):
        raise ParameterError(f"{name}: expected finite numbers")
    return out


def _matvec(tables: FloatArray, state: IntArray, d: FloatArray) -> FloatArray:
    """tables[state[n]] @ d[:, n] for every n; ``tables`` is (8, 9), ``d`` (3, N)."""
    m = tables.take(state, axis=0).T  # take along axis 0 is twice as fast as along 1
    d0, d1, d2 = d
    out = np.empty(d.shape)
    out[0] = m[0] * d0 + m[1] * d1 + m[2] * d2
    out[1] = m[3] * d0 + m[4] * d1 + m[5] * d2
    out[2] = m[6] * d0 + m[7] * d1 + m[8] * d2
    return out


def _exclusive_segment_sum(x: npt.NDArray[Any], first: IntArray, row: IntArray) -> Any:
    """Sum of the earlier elements of the same segment along the last axis (rows sorted)."""
    total = x.cumsum(axis=-1) - x
    return total - total[..., first][..., row]


def _by_state(table: FloatArray) -> FloatArray:
    return np.ascontiguousarray(table.reshape(8, 9))


class PlatformBatch:
    """``n`` platforms with the same parameters; start poses/speeds/angles broadcast to (n, 3)."""

    def __init__(
        self,
        params: PlatformParams | None,
        n: int,
        rng: np.random.Generator | None = None,
        *,
        poses: ArrayLike | None = None,
        shaft_speeds_rad_s: ArrayLike | None = None,
        shaft_angles_rad: ArrayLike | None = None,
    ) -> None:
        self.params = p = PlatformParams() if params is None else params
        if n < 1:
            raise ParameterError(f"n: expected at least 1 platform, but got {n}")
        if p.sensors.tach_noise_std_rad_s > 0.0 and not isinstance(rng, np.random.Generator):
            raise ParameterError(
                f"rng: expected a numpy.random.Generator for the tachometer noise, but got {rng!r}"
            )
        self._rng = rng
        self.n = n
        fwd_nom, inv_nom = contact_tables(p.nominal, p.kind)
        self._inv_nom = _by_state(inv_nom)
        self._trans_nom = fwd_nom[0, :, :2].copy()  # (3, 2): the translation columns
        self._rot_nom = np.ascontiguousarray(fwd_nom[:, :, 2].T)  # (3, 8): ψ̇ column per state
        self._inv_true = _by_state(contact_tables(p.true_geometry, p.kind)[1])
        self._longitudinal = p.kind is AssemblyKind.LONGITUDINAL
        bias = np.asarray(p.sensors.tach_scale_bias).reshape(3, 1)
        self._gain = 1.0 / (1.0 + bias)
        self._tach_gain = 1.0 + bias
        self._w_max = p.drives.w_max_rad_s
        self._h = h = p.loop_period_s
        self._tau = tau = p.drives.tau_s
        self._decay = drives.decay(h, tau)
        self._lag = drives.lag_integral(h, tau)
        self._sigma = p.sensors.tach_noise_std_rad_s
        self._chord = p.odometry is OdometryScheme.ARC
        cpr = p.sensors.encoder_counts_per_rev
        self._cpr_scale = 0.0 if cpr is None else 2.0 * math.pi / cpr
        pose = _rows(poses, n, "poses")
        speeds = _rows(shaft_speeds_rad_s, n, "shaft_speeds_rad_s")
        self.truth = BatchTruth(pose, _rows(shaft_angles_rad, n, "shaft_angles_rad"), speeds)
        self._counts = self._encoder_counts()
        self.estimate = BatchEstimate(pose.copy(), speeds * self._tach_gain,
                                      self.truth.state.copy())
        self._command = speeds.copy()
        self.t_s = 0.0

    @property
    def command(self) -> FloatArray:
        """Shaft-speed commands (N, 3) [rad/s] of the last cycle (a view)."""
        return self._command.T

    def step(self, vx_m_s: ArrayLike, vy_m_s: ArrayLike, psidot_rad_s: ArrayLike) -> None:
        """One cycle for all platforms with body commands (each broadcast to (n,))."""
        trans = np.empty((2, self.n))
        trans[0] = vx_m_s
        trans[1] = vy_m_s
        w = self._trans_nom @ trans
        w += self._rot_nom.take(self.estimate.contact_state, axis=1) * np.asarray(psidot_rad_s)
        peak = abs(w).max(axis=0)
        over = peak > self._w_max
        if over.any():  # the paper's saturation: |V| and ψ̇ scaled together
            w[:, over] *= self._w_max / peak[over]
        self._advance(w)

    def step_polar(
        self, speed_m_s: ArrayLike, theta_rad: ArrayLike, psidot_rad_s: ArrayLike
    ) -> None:
        """One cycle with target speeds (|V| [m/s], θ [rad], ψ̇ [rad/s]) for all platforms."""
        v = np.asarray(speed_m_s, dtype=np.float64)
        th = np.asarray(theta_rad, dtype=np.float64)
        self.step(v * np.cos(th), v * np.sin(th), psidot_rad_s)

    def step_shaft_speeds(self, w_rad_s: ArrayLike) -> None:
        """One cycle with raw shaft-speed commands (n, 3) or (3,) [rad/s]."""
        self._advance(_rows(w_rad_s, self.n, "w_rad_s"))

    def _advance(self, command: FloatArray) -> None:
        self._command = command
        tr = self.truth
        target = np.minimum(np.maximum(command * self._gain, -self._w_max), self._w_max)
        w0 = tr._w
        gap = w0 - target
        d = target * self._h + gap * self._lag
        w_end = target + gap * self._decay
        if self._longitudinal:
            self._move_longitudinal(w0, target, d, w_end)
        else:
            advance_pose_arrays(tr._pose, _matvec(self._inv_true, tr.state, d), exact=True)
        tr._phi += d
        tr._w = w_end
        if not self._longitudinal:
            tr._sectors = _sectors(tr._phi)
            tr.state = _state(tr._sectors)
        self.t_s += self._h
        self._sense_and_reckon(w_end)

    def _move_longitudinal(
        self, w0: FloatArray, target: FloatArray, d: FloatArray, w_end: FloatArray
    ) -> None:
        tr = self.truth
        low = (tr._sectors * SECTOR_RAD) + (_Q - SWITCH_TOLERANCE_RAD)
        excess = tr._phi + d - low  # in [0, π/2 + 2 tol] while the shaft stays in its sector
        movers = (w0 * w_end < 0.0) | (excess < 0.0) | (
            excess > SECTOR_RAD + 2.0 * SWITCH_TOLERANCE_RAD)
        cols = np.asarray(movers.any(axis=0)).nonzero()[0]
        start = tr._pose[:, cols]  # the few platforms with a switch: redone piece by piece
        advance_pose_arrays(tr._pose, _matvec(self._inv_true, tr.state, d), exact=True)
        if cols.size:
            self._split(cols, start, movers[:, cols], w0=w0[:, cols], target=target[:, cols],
                        w_end=w_end[:, cols])

    def _split(
        self, cols: IntArray, pose: FloatArray, movers: BoolArray, *, w0: FloatArray,
        target: FloatArray, w_end: FloatArray,
    ) -> None:
        """Advance the platforms ``cols`` from ``pose`` piece by piece between their switches.

        The shafts run independently of the contacts, so every switch instant is found first
        (`_switch_events`). All pieces of all platforms are then flat arrays sorted by
        (platform, time): each piece's heading is a segmented cumulative sum, so the arcs are
        computed at once and summed per platform, whatever the number of switches.
        """
        tr = self.truth
        h = self._h
        m = cols.size
        ev_col, ev_time, ev_shaft, ev_step = self._switch_events(
            tr._phi[:, cols], w0, target, w_end=w_end, sectors=tr._sectors[:, cols],
            movers=movers)
        # breakpoints: every switch, plus the cycle end of every platform
        row = np.concatenate((ev_col, np.arange(m)))
        t_end = np.concatenate((ev_time, np.full(m, h)))
        order = (row + t_end * (0.5 / h)).argsort()  # by (platform, time): cheaper than lexsort
        row, t_end = row[order], t_end[order]
        jump = np.zeros((3, row.size), dtype=np.int64)
        jump[ev_shaft, np.arange(ev_col.size)] = ev_step
        jump = jump[:, order]
        first = row.searchsorted(np.arange(m))
        t_start = np.concatenate(([0.0], t_end[:-1]))
        t_start[first] = 0.0
        lag_end = lag_arrays(t_end, self._tau)
        lag_start = np.concatenate(([0.0], lag_end[:-1]))  # each piece starts where one ends
        lag_start[first] = 0.0
        s, gap = target[:, row], (w0 - target)[:, row]
        d_phi = s * (t_end - t_start) + gap * (lag_end - lag_start)
        sectors = tr._sectors[:, cols[row]] + _exclusive_segment_sum(jump, first, row)
        body = _matvec(self._inv_true, _state(sectors), d_phi)
        heading = pose[2, row] + _exclusive_segment_sum(body[2], first, row)
        start = np.zeros((3, row.size))
        start[2] = heading
        advance_pose_arrays(start, body, exact=True)  # each piece from the origin
        moved = np.add.reduceat(start[:2], first, axis=1)
        pose[0] += moved[0]
        pose[1] += moved[1]
        last = first + np.bincount(row, minlength=m) - 1
        pose[2] = start[2, last]
        tr._pose[:, cols] = pose
        tr._sectors[:, cols] = sectors[:, last] + jump[:, last]
        tr.state[cols] = _state(tr._sectors[:, cols])

    def _switch_events(
        self, phi0: FloatArray, w0: FloatArray, target: FloatArray, *, w_end: FloatArray,
        sectors: IntArray, movers: BoolArray,
    ) -> tuple[IntArray, FloatArray, IntArray, IntArray]:
        """Every switch of the cycle as (column, time, shaft, ±1); an exit exactly at the
        cycle end is left to the next cycle, as `Platform` does."""
        shaft, col = movers.nonzero()
        p0, wa, sa = phi0[shaft, col], w0[shaft, col], target[shaft, col]
        sector = sectors[shaft, col]
        we = w_end[shaft, col]
        p_end = p0 + sa * self._h + (wa - sa) * self._lag
        t_from = np.zeros(shaft.size)
        pending = np.arange(shaft.size)
        found: list[tuple[IntArray, FloatArray, IntArray]] = []
        while pending.size:
            times, steps = first_exit_arrays(p0[pending], wa[pending], sa[pending], self._tau,
                                             sector=sector[pending], t_from=t_from[pending],
                                             t_to=self._h)
            hit = times < self._h
            pending = pending[hit]
            found.append((pending, times[hit], steps[hit]))
            sector[pending] += steps[hit]
            t_from[pending] = times[hit]
            # look again only where the shaft reverses later or ends beyond its new sector
            w_then = sa[pending] + (wa[pending] - sa[pending]) * np.exp(
                -t_from[pending] / self._tau) if self._tau > 0.0 else sa[pending]
            low = sector[pending] * SECTOR_RAD + (_Q - SWITCH_TOLERANCE_RAD)
            excess = p_end[pending] - low
            pending = pending[(w_then * we[pending] < 0.0) | (excess < 0.0)
                              | (excess > SECTOR_RAD + 2.0 * SWITCH_TOLERANCE_RAD)]
        idx = np.concatenate([f[0] for f in found])
        return (col[idx], np.concatenate([f[1] for f in found]), shaft[idx],
                np.concatenate([f[2] for f in found]))

    def _encoder_counts(self) -> IntArray:
        if not self._cpr_scale:
            return np.zeros((3, self.n), dtype=np.int64)
        return np.floor(self.truth._phi / self._cpr_scale).astype(np.int64)

    def _sense_and_reckon(self, w_end: FloatArray) -> None:
        est = self.estimate
        reading = w_end * self._tach_gain
        if self._sigma > 0.0:
            rng: np.random.Generator = self._rng  # type: ignore[assignment]
            # float32 draws are faster and ample for a noise of a few 0.01 rad/s
            reading += rng.standard_normal((3, self.n), dtype=np.float32) * self._sigma
        est._readings = reading
        est.contact_state = state = self.truth.state.copy()
        if self._cpr_scale:
            counts = self._encoder_counts()
            d = np.asarray((counts - self._counts) * self._cpr_scale, dtype=np.float64)
            self._counts = counts
        else:
            d = reading * self._h
        advance_pose_arrays(est._pose, _matvec(self._inv_nom, state, d), exact=self._chord)
