"""One simulated platform: drives, true motion, contact model, sensors and dead reckoning.

Each call to a ``step*`` method is one 100 Hz control cycle [t_k, t_k + h]:

1. At t_k the controller turns the body command into shaft speeds with the *nominal*
   geometry and the contacts the photosensors reported at t_k, scaled by the paper's
   saturation (`kinematics.saturate`).
2. The drives follow their first-order response exactly; the shaft angles, and so the true
   contact switch instants, are known in closed form. The cycle is split at every true switch
   and each piece moves the true pose along its exact arc with the *true* geometry.
3. At t_k + h the tachometers (or encoders) and the photosensors are read, and the dead
   reckoning advances the estimate with the nominal geometry.

The truth (`TrueState`) and the estimate (`odometry.Estimate`) are separate objects: hand a
controller ``platform.estimate`` only. Per-step code is plain floats and ``math``: a numpy call
costs more than the whole 3x3 product for one platform.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzynav.errors import ParameterError
from fuzzynav.robot import drives
from fuzzynav.robot.contacts import (
    FIRST_BOUNDARY_RAD,
    INV_SECTOR_RAD,
    contact_state_scalar,
    contact_tables,
    detected_state,
    split_cycle,
)
from fuzzynav.robot.cycle_kernel import compiled_step, kernel_constants
from fuzzynav.robot.odometry import Estimate, chord_factor
from fuzzynav.robot.params import (
    AssemblyKind,
    OdometryScheme,
    PlatformParams,
    SwitchTiming,
)
from fuzzynav.robot.platform_read import Flat9, PlatformReadout
from fuzzynav.robot.switch_timing import (
    Split,
    advance_timed,
    boost_steps,
    drive_weights,
    predict_switches,
    split_reckoning,
    stamped_split,
    switched_targets,
)
from fuzzynav.robot.truth import TrueState, sector_bounds

__all__ = ["Platform", "TrueState"]

#: tachometer noise is drawn in blocks: one Generator call per 2048 cycles (PlatformBatch
#: draws the same blocks from one Generator per platform)
NOISE_BLOCK = 3 * 2048
Triple = tuple[float, float, float]


def _flat(table: np.ndarray) -> tuple[Flat9, ...]:
    return tuple(tuple(float(v) for v in m.ravel()) for m in table)  # type: ignore[misc]


def _cycle_constants(p: PlatformParams, *, stamped: bool) -> tuple[
        tuple[float, float, float, float, float, float, float],
        tuple[float, float, float, float, float, bool, float, float]]:
    """The constants of the cycle's two halves, each unpacked there from one tuple: the
    drives' (w_max, 1 / tachometer gains, h, decay, lag integral) and the sensing's
    (tachometer gains, noise std, h, whether the reckoning takes the arc's chord, the
    reading weights of a cycle's integral)."""
    bias = p.sensors.tach_scale_bias
    h, tau = p.loop_period_s, p.drives.tau_s
    drive = (
        p.drives.w_max_rad_s, 1.0 / (1.0 + bias[0]), 1.0 / (1.0 + bias[1]),
        1.0 / (1.0 + bias[2]), h, drives.decay(h, tau), drives.lag_integral(h, tau),
    )
    # the reading weights of a cycle's integral (stamped: along the drive's response)
    quad = drive_weights(h, tau) if stamped else (0.0, h)
    sense = (
        1.0 + bias[0], 1.0 + bias[1], 1.0 + bias[2], p.sensors.tach_noise_std_rad_s, h,
        p.odometry is OdometryScheme.ARC, quad[0], quad[1],
    )
    return drive, sense


class Platform(PlatformReadout):
    """A simulated orthogonal-wheel platform, stepped at the control rate (what callers read
    of it: `PlatformReadout`).

    ``rng`` feeds the tachometer noise; it may be None only when the noise is 0. ``pose`` is
    the start pose (known to the dead reckoning), ``shaft_speeds_rad_s`` the start speeds (a
    steady-state start), ``shaft_angles_rad`` the start shaft angles (they set the contacts).
    """

    __slots__ = (
        "_boost", "_bounds", "_counts", "_cpr_scale", "_detected", "_drive", "_ev", "_fwd_nom",
        "_gain", "_h", "_inv_cpr", "_inv_nom", "_inv_true", "_kconst", "_longitudinal", "_noise",
        "_noise_at", "_pending", "_predictive", "_rng", "_sense", "_stamped", "_tau",
        "_tv", "_w_max", "_window", "command", "estimate", "params", "truth",
    )  # fmt: skip

    def __init__(
        self,
        params: PlatformParams | None = None,
        rng: np.random.Generator | None = None,
        *,
        pose: Triple = (0.0, 0.0, 0.0),
        shaft_speeds_rad_s: Triple = (0.0, 0.0, 0.0),
        shaft_angles_rad: Triple = (0.0, 0.0, 0.0),
    ) -> None:
        self.params = p = PlatformParams() if params is None else params
        sensors = p.sensors
        if sensors.tach_noise_std_rad_s > 0.0 and not isinstance(rng, np.random.Generator):
            raise ParameterError(
                f"rng: expected a numpy.random.Generator for the tachometer noise, but got {rng!r}"
            )
        self._rng = rng
        self._longitudinal = p.kind is AssemblyKind.LONGITUDINAL
        forward, inverse = contact_tables(p.nominal, p.kind)
        self._fwd_nom = _flat(forward)  # w = F v: commands, nominal geometry
        self._inv_nom = _flat(inverse)  # v = F⁻¹ w: dead reckoning, nominal geometry
        self._inv_true = _flat(contact_tables(p.true_geometry, p.kind)[1])  # the truth
        self._predictive = (self._longitudinal
                            and p.switch_timing is not SwitchTiming.LOOP)
        self._stamped = self._predictive and p.switch_timing is SwitchTiming.STAMPED
        self._boost = p.switch_boost * p.drives.tau_s if self._predictive else 0.0
        self._pending = (0.0, 0.0, 0.0)  # the boost's next-cycle extra [rad/s, targets]
        bias = sensors.tach_scale_bias
        self._gain = (1.0 + bias[0], 1.0 + bias[1], 1.0 + bias[2])
        self._w_max = p.drives.w_max_rad_s
        self._tau = p.drives.tau_s
        self._h = p.loop_period_s
        self._drive, self._sense = _cycle_constants(p, stamped=self._stamped)
        self._noise: list[float] = []
        self._noise_at = 0
        cpr = sensors.encoder_counts_per_rev
        self._cpr_scale = 0.0 if cpr is None else 2.0 * math.pi / cpr  # [rad/count]
        self._inv_cpr = 0.0 if cpr is None else cpr / (2.0 * math.pi)  # [count/rad]
        self.truth = TrueState(pose, shaft_angles_rad, shaft_speeds_rad_s)
        self._bounds = sector_bounds(self.truth.sectors)
        self._counts = tuple(self._count(v) for v in self.truth.phi_rad)
        reading = tuple((1.0 + b) * w for b, w in zip(bias, shaft_speeds_rad_s, strict=True))
        window = sensors.contact_window_error_rad
        self._window = window if any(window) else None  # photosensor window calibration
        self.estimate = Estimate(pose, reading, self._photosensors())  # type: ignore[arg-type]
        # direct references to the state lists for the per-step code
        self._tv = self.truth._v
        self._ev = self.estimate._v
        self._detected = self.estimate._c
        self.command: Triple = tuple(shaft_speeds_rad_s)  # type: ignore[assignment]
        #: the compiled cycle's constants, None where it does not run this platform
        self._kconst = kernel_constants(self) if (
            self._longitudinal and not self._predictive and self._window is None
            and not self._cpr_scale) else None

    # -- commands ---------------------------------------------------------------------------
    def step(self, vx_m_s: float, vy_m_s: float, psidot_rad_s: float) -> None:
        """One control cycle with body command (Vx, Vy [m/s], ψ̇ [rad/s]) (teleoperation)."""
        f0, f1, f2, f3, f4, f5, f6, f7, f8 = self._fwd_nom[self._detected[0]]
        c0 = f0 * vx_m_s + f1 * vy_m_s + f2 * psidot_rad_s
        c1 = f3 * vx_m_s + f4 * vy_m_s + f5 * psidot_rad_s
        c2 = f6 * vx_m_s + f7 * vy_m_s + f8 * psidot_rad_s
        lim = self._w_max
        if c0 > lim or c0 < -lim or c1 > lim or c1 < -lim or c2 > lim or c2 < -lim:
            k = lim / max(abs(c0), abs(c1), abs(c2))  # the paper's saturation: |V|, ψ̇ together
            c0 *= k
            c1 *= k
            c2 *= k
        else:
            k = 1.0
        if self._boost:  # the rest of the last cycle's pre-emphasis, in command units
            e0, e1, e2 = self._pending
            self._pending = (0.0, 0.0, 0.0)
            g = self._gain
            c0, c1, c2 = c0 + e0 * g[0], c1 + e1 * g[1], c2 + e2 * g[2]
        if self._predictive:
            due = predict_switches(self._tv[4:7], self.truth.sectors, readings=self._ev[4:7],
                                   commands=(c0, c1, c2), tach_gain=self._gain,
                                   tau_s=self._tau, horizon_s=self._h)
            if min(due) < self._h:
                self._advance_predicted((c0, c1, c2), due,
                                        (vx_m_s * k, vy_m_s * k, psidot_rad_s * k))
                return
        self._advance(c0, c1, c2)

    def step_polar(self, speed_m_s: float, theta_rad: float, psidot_rad_s: float) -> None:
        """One control cycle with target speeds (|V| [m/s], θ [rad], ψ̇ [rad/s]), eqs. 8-9.
        The common cycle of the default platform runs compiled (`cycle_kernel`: the same
        bits), any other in Python."""
        if self._kconst is not None and compiled_step(self, speed_m_s, theta_rad,
                                                      psidot_rad_s):
            return
        self.step(speed_m_s * math.cos(theta_rad), speed_m_s * math.sin(theta_rad), psidot_rad_s)

    def step_python(self, speed_m_s: float, theta_rad: float, psidot_rad_s: float) -> None:
        """`step_polar` in Python only (the compiled cycle's reference and fallback)."""
        self.step(speed_m_s * math.cos(theta_rad), speed_m_s * math.sin(theta_rad), psidot_rad_s)

    def step_shaft_speeds(self, w1: float, w2: float, w3: float) -> None:
        """One control cycle with raw shaft-speed commands [rad/s] (clipped by the drives)."""
        self._pending = (0.0, 0.0, 0.0)  # raw commands: no pre-emphasis
        self._advance(w1, w2, w3)

    # -- the cycle ---------------------------------------------------------------------------
    # Twinned in C: robot/_cplatform.c repeats `step`'s, `_advance`'s, `_advance_split`'s and
    # `_sense_and_reckon`'s arithmetic for the loop platform (`cycle_kernel`), equal to the
    # bit (tests/robot/test_cplatform.py): change both together.
    # One flat function per half of the cycle with the constants unpacked from one tuple: at
    # ~40 ns per attribute access, splitting further would cost more than the arithmetic.
    def _advance(self, c0: float, c1: float, c2: float) -> None:
        self.command = (c0, c1, c2)
        lim, g0, g1, g2, h, e, lag = self._drive
        s0 = c0 * g0
        s0 = lim if s0 > lim else (-lim if s0 < -lim else s0)
        s1 = c1 * g1
        s1 = lim if s1 > lim else (-lim if s1 < -lim else s1)
        s2 = c2 * g2
        s2 = lim if s2 > lim else (-lim if s2 < -lim else s2)
        v = self._tv
        p0, p1, p2, w0, w1, w2 = v[4:10]
        d0 = s0 * h + (w0 - s0) * lag
        d1 = s1 * h + (w1 - s1) * lag
        d2 = s2 * h + (w2 - s2) * lag
        q0 = p0 + d0  # shaft angles at the cycle end
        q1 = p1 + d1
        q2 = p2 + d2
        we0 = s0 + (w0 - s0) * e
        we1 = s1 + (w1 - s1) * e
        we2 = s2 + (w2 - s2) * e
        tr = self.truth
        if self._longitudinal:
            lo0, hi0, lo1, hi1, lo2, hi2 = self._bounds
            if (
                w0 * we0 < 0.0 or w1 * we1 < 0.0 or w2 * we2 < 0.0  # a shaft reverses
                or not lo0 <= q0 <= hi0 or not lo1 <= q1 <= hi1 or not lo2 <= q2 <= hi2
            ):
                self._advance_split(((w0, w1, w2), (s0, s1, s2), (we0, we1, we2),
                                     (q0, q1, q2)), phi0=(p0, p1, p2))
                return
            m = self._inv_true[tr.state]
        else:  # lateral: contacts leave the kinematics alone, but are kept for the record
            m = self._inv_true[0]
            k = tr.sectors  # contacts.contact_sector_scalar, inlined (tests/robot/test_twins.py)
            k[0] = math.floor((q0 - FIRST_BOUNDARY_RAD) * INV_SECTOR_RAD)
            k[1] = math.floor((q1 - FIRST_BOUNDARY_RAD) * INV_SECTOR_RAD)
            k[2] = math.floor((q2 - FIRST_BOUNDARY_RAD) * INV_SECTOR_RAD)
            tr.state = contact_state_scalar(k)
        # the exact arc: odometry.advance_pose(exact=True) of the body step F⁻¹ d, inlined
        # for the common case (as contacts._arc calls it); equal to the bit, test_twins.py
        m0, m1, m2, m3, m4, m5, m6, m7, m8 = m
        dxb = m0 * d0 + m1 * d1 + m2 * d2
        dyb = m3 * d0 + m4 * d1 + m5 * d2
        dpsi = m6 * d0 + m7 * d1 + m8 * d2
        x, y, psi, t = v[0:4]
        half = 0.5 * dpsi
        f = 1.0 - half * half / 6.0 if -1e-4 < half < 1e-4 else math.sin(half) / half
        mid = psi + half
        c = math.cos(mid)
        sn = math.sin(mid)
        v[0:10] = (x + f * (dxb * c - dyb * sn), y + f * (dxb * sn + dyb * c), psi + dpsi,
                   t + h, q0, q1, q2, we0, we1, we2)
        self._sense_and_reckon(we0, we1, we2)

    def _advance_split(self, shafts: tuple[Triple, Triple, Triple, Triple], *,
                       phi0: Triple) -> None:
        """The rest of `_advance` for a cycle in which a contact switches or a shaft
        reverses (longitudinal): cut at the true switches (`contacts.split_cycle`).
        ``shafts``: the speeds at the start, the drive targets, the speeds and the shaft
        angles at the end; ``phi0``: the shaft angles at the start."""
        (w0, w1, w2), (s0, s1, s2), (we0, we1, we2), (q0, q1, q2) = shafts
        _, _, _, _, h, _, lag = self._drive
        v = self._tv
        tr = self.truth
        old = self._detected[0]
        events: list[tuple[float, int]] | None = [] if self._stamped else None
        tr.state = split_cycle(v, tr.sectors, self._inv_true, phi0=phi0, shafts=shafts,
                               drive=(self._tau, h, lag), events=events)
        v[3:10] = (v[3] + h, q0, q1, q2, we0, we1, we2)
        self._bounds = sector_bounds(tr.sectors)
        split = None  # stamped: a switch not predicted still has its edge's stamp
        if events:
            held = (s0, s1, s2)
            split = stamped_split(old, events, (w0, w1, w2), targets=(held, held, (
                h, h, h)), gain=self._gain, tau_s=self._tau, h_s=h)
        self._sense_and_reckon(we0, we1, we2, split=split)

    def _advance_predicted(self, before: Triple, due: Triple, body: Triple) -> None:
        """A cycle in which the commands of the shafts predicted to switch step at the
        predicted instants ``due`` to the rows of the new contact state (`switch_timing`),
        all scaled down together if a new row would exceed w_max."""
        lim, g0, g1, g2, h, _, _ = self._drive
        detected = self._detected[0]
        scale, clip, clip_after = switched_targets(self._fwd_nom, detected, before, due, body,
                                                   gains=(g0, g1, g2), w_max=lim, h_s=h)
        if self._boost:
            clip_after, self._pending = boost_steps(clip, clip_after, due, area_s=self._boost,
                                                    h_s=h, w_max=lim)
        self.command = (before[0] * scale, before[1] * scale, before[2] * scale)
        v = self._tv
        tr = self.truth
        # stamped: `stamped_split` reads the speeds at the steps and the edges itself (in
        # closed form, `speeds_at`), so the truth's pass samples none
        samples = [] if self._stamped else sorted(t for t in due if t < h)
        targets = ((clip[0], clip[1], clip[2]), (clip_after[0], clip_after[1], clip_after[2]),
                   due)
        w_start = (v[7], v[8], v[9])
        events: list[tuple[float, int]] | None = [] if self._stamped else None
        tr.state, speeds = advance_timed(
            v, tr.sectors, self._inv_true, before=targets[0], after=targets[1], steps=due,
            samples=samples, tau_s=self._tau, h_s=h, events=events)
        v[3] += h
        self._bounds = sector_bounds(tr.sectors)
        g = self._gain
        if events is not None:  # stamped: cut where the edges were, not where predicted
            split = stamped_split(detected, events, w_start, targets=targets, gain=g,
                                  tau_s=self._tau, h_s=h)
        else:
            split = (detected, due, [(t, (g[0] * w[0], g[1] * w[1], g[2] * w[2]))
                                     for t, w in zip(samples, speeds, strict=True)])
        self._sense_and_reckon(v[7], v[8], v[9], split=split)

    def _photosensors(self) -> int:
        """The contact state the photosensors report now (the true one unless miscalibrated)."""
        if self._window is None:
            return self.truth.state
        return detected_state(self.truth.phi_rad, self._window)

    def _count(self, phi_rad: float) -> int:
        return math.floor(phi_rad * self._inv_cpr) if self._cpr_scale else 0

    def _sense_and_reckon(self, we0: float, we1: float, we2: float,
                          split: Split | None = None) -> None:
        """Read the sensors at the loop instant and advance the dead reckoning.

        ``split`` (predictive switch timing): the contact state the cycle began with and
        the predicted (stamped: observed) switch instants; a shaft whose reported contact
        changed is reckoned with its old lever arm up to its instant, with the new one after
        it.
        """
        b0, b1, b2, sigma, h, chord, r0, r1 = self._sense
        m0 = b0 * we0
        m1 = b1 * we1
        m2 = b2 * we2
        if sigma > 0.0:
            at = self._noise_at
            n = self._noise
            if at >= len(n):
                rng: np.random.Generator = self._rng  # type: ignore[assignment]
                self._noise = n = (rng.standard_normal(NOISE_BLOCK) * sigma).tolist()
                at = 0
            m0 += n[at]
            m1 += n[at + 1]
            m2 += n[at + 2]
            self._noise_at = at + 3
        ev = self._ev
        # the photosensors, at the loop instant
        self._detected[0] = state = self._photosensors() if self._window else self.truth.state
        if self._cpr_scale:  # encoders: count differences of the true shaft angles
            inv = self._inv_cpr
            _, _, _, _, q0, q1, q2 = self._tv[0:7]
            k0, k1, k2 = self._counts
            n0 = math.floor(q0 * inv)
            n1 = math.floor(q1 * inv)
            n2 = math.floor(q2 * inv)
            scale = self._cpr_scale
            d0 = (n0 - k0) * scale
            d1 = (n1 - k1) * scale
            d2 = (n2 - k2) * scale
            self._counts = (n0, n1, n2)
        else:  # reading weights (r0, r1): (0, h) for the paper's end reading
            d0 = r0 * ev[4] + r1 * m0
            d1 = r0 * ev[5] + r1 * m1
            d2 = r0 * ev[6] + r1 * m2
        if split is None:
            a0, a1, a2, a3, a4, a5, a6, a7, a8 = self._inv_nom[state]
            dxb = a0 * d0 + a1 * d1 + a2 * d2
            dyb = a3 * d0 + a4 * d1 + a5 * d2
            dpsi = a6 * d0 + a7 * d1 + a8 * d2
        else:
            dxb, dyb, dpsi = split_reckoning(
                self._inv_nom, state, split, increments=(d0, d1, d2), start=ev[4:7],
                end=(m0, m1, m2), h_s=h, encoders=bool(self._cpr_scale),
                tau_s=self._tau if self._stamped else None)
        # odometry.advance_pose(exact=chord), inlined: equal to the bit, test_twins.py
        x, y, psi, t = ev[0:4]
        f = chord_factor(dpsi) if chord else 1.0
        mid = psi + 0.5 * dpsi
        c = math.cos(mid)
        s = math.sin(mid)
        ev[0:7] = (x + f * (dxb * c - dyb * s), y + f * (dxb * s + dyb * c), psi + dpsi,
                   t + h, m0, m1, m2)
