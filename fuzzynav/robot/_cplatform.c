/* The compiled loop-platform cycle: the 100 Hz cycle of `Platform.step_polar`.
 *
 * A twin of the scalar Python cycle in fuzzynav/robot/platform.py (`Platform.step`,
 * `_advance`, `_advance_split` with contacts.split_cycle, first_exit and crossing_time,
 * and `_sense_and_reckon`), for the platforms that `Platform` hands it: longitudinal
 * assemblies with loop switch timing (no prediction, no pre-emphasis, no edge stamps),
 * photosensors without window error and tachometers (not encoders): the navigation
 * default, `RunConfig().platform`. It runs every cycle, split at the true contact
 * switches or not, with the tachometer noise already drawn (the platform's block of its
 * own Generator has three values left); when the block is used up it changes nothing and
 * says so, and the platform runs its Python cycle (which draws the next block). The same
 * statements in the same order, plain IEEE double compiled without contraction to fused
 * multiply-adds (-ffp-contract=off, setup.py), cos, sin, exp, expm1 and log1p from the C
 * library as Python's math module takes them: equal to the bit to the Python cycle
 * (tests/robot/test_cplatform.py runs both over thousands of cycles, switches, reversals,
 * saturation and noise blocks included); change both together.
 *
 * The state stays where the Python cycle keeps it (the platform's lists `_tv`, `_ev`,
 * `_detected`, its `_bounds`, `_noise`, `_noise_at`, `command`, the truth's `state`), so
 * everything else that reads a platform is unchanged; the constants come packed in the
 * platform's `_kconst` (bytes of KCONST doubles, `fuzzynav.robot.platform._kernel_constants`).
 * `step_polar_many` steps a lockstep batch's platforms in one call.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

/* _kconst: forward and inverse tables (8 contact states x 3 x 3), the drives' constants,
 * the sensing's constants (platform.py `_cycle_constants`) */
#define FWD_NOM 0
#define INV_TRUE 72
#define INV_NOM 144
#define DRIVE 216 /* w_max, 1/g0, 1/g1, 1/g2, h, decay, lag integral */
#define SENSE 223 /* g0, g1, g2, noise std, h, chord?, reading weights r0, r1 */
#define SWITCH 231 /* tau [s]; contacts' FIRST_BOUNDARY_RAD, SECTOR_RAD, the window's
                   * offset and span (sector_window), CROSSING_TOLERANCE_S, _ITERATIONS */
#define KCONST 238
#define SMALL_HALF 1e-4 /* odometry._SMALL_HALF_ANGLE */

static PyObject *s_kconst, *s_truth, *s_state, *s_sectors, *s_tv, *s_ev, *s_detected, *s_bounds,
    *s_noise, *s_noise_at, *s_command;

static int read_doubles(PyObject *seq, Py_ssize_t n, double *out, const char *what) {
    if (!PyList_Check(seq) && !PyTuple_Check(seq)) {
        PyErr_Format(PyExc_TypeError, "%s: expected a list or tuple", what);
        return -1;
    }
    if (PySequence_Fast_GET_SIZE(seq) < n) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd values", what, n);
        return -1;
    }
    PyObject **items = PySequence_Fast_ITEMS(seq);
    for (Py_ssize_t i = 0; i < n; i++) {
        out[i] = PyFloat_AsDouble(items[i]);
        if (out[i] == -1.0 && PyErr_Occurred()) return -1;
    }
    return 0;
}

static int write_doubles(PyObject *list, const double *v, Py_ssize_t n) {
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *f = PyFloat_FromDouble(v[i]);
        if (f == NULL) return -1;
        PyList_SET_ITEM(list, i, f) ; /* the old item is released below */
    }
    return 0;
}

/* A small int attribute (a contact state 0..7, a noise cursor). */
static int int_attr(PyObject *obj, PyObject *name, long *out) {
    PyObject *v = PyObject_GetAttr(obj, name);
    if (v == NULL) return -1;
    *out = PyLong_AsLong(v);
    Py_DECREF(v);
    return (*out == -1 && PyErr_Occurred()) ? -1 : 0;
}

typedef struct {
    PyObject *kconst, *truth, *tv, *ev, *detected, *bounds, *noise, *sectors;
} Refs;

static void refs_release(Refs *r) {
    Py_XDECREF(r->kconst);
    Py_XDECREF(r->truth);
    Py_XDECREF(r->tv);
    Py_XDECREF(r->ev);
    Py_XDECREF(r->detected);
    Py_XDECREF(r->bounds);
    Py_XDECREF(r->noise);
    Py_XDECREF(r->sectors);
}

/* Replace the first n items of list by v (the old ones released after: none is freed
 * while another is still read). */
static int replace_items(PyObject *list, const double *v, Py_ssize_t n) {
    PyObject *old[10];
    for (Py_ssize_t i = 0; i < n; i++) old[i] = PyList_GET_ITEM(list, i);
    if (write_doubles(list, v, n) < 0) {
        /* a float could not be made: keep the list whole (the old items back) */
        for (Py_ssize_t i = 0; i < n; i++) {
            PyObject *now = PyList_GET_ITEM(list, i);
            if (now != old[i]) {
                Py_XDECREF(now);
                PyList_SET_ITEM(list, i, old[i]);
                old[i] = NULL;
            }
        }
        return -1;
    }
    for (Py_ssize_t i = 0; i < n; i++) Py_XDECREF(old[i]);
    return 0;
}

/* ---- the cycle split at the true contact switches (contacts.split_cycle) ---- */

typedef struct {
    double tau, first, sector, offset, span, tol;
    long iterations;
} Switch;

static double decay(double t, double tau) { return tau > 0.0 ? exp(-t / tau) : 0.0; }

static double lag_integral(double t, double tau) {
    return tau > 0.0 ? tau * -expm1(-t / tau) : 0.0;
}

/* Python's max(a, lo) then min(., hi): the first argument kept on ties */
static double clamp(double a, double lo, double hi) {
    const double m = lo > a ? lo : a;
    return hi < m ? hi : m;
}

/* contacts.crossing_time */
static double crossing_time(const Switch *sw, double phi0, double w0, double target,
                            double boundary, double lo, double hi, int up) {
    const double tau = sw->tau, offset = phi0 - boundary, gap = w0 - target;
    if (tau <= 0.0) return clamp(-offset / target, lo, hi);
    double t = (up == (target > w0)) ? hi : lo;
    const double inv_tau = 1.0 / tau;
    for (long k = 0; k < sw->iterations; k++) {
        const double e = exp(-t * inv_tau);
        const double g = offset + target * t + gap * (tau * (1.0 - e));
        const double slope = target + gap * e;
        const double den = 2.0 * slope * slope + g * gap * inv_tau * e;
        if (den == 0.0) return t;
        const double nxt = clamp(t - 2.0 * g * slope / den, lo, hi);
        if (fabs(nxt - t) <= sw->tol) return nxt;
        t = nxt;
    }
    return t;
}

/* contacts.first_exit: the first instant in (t_from, t_to] the shaft leaves sector, and
 * the sector step (+1, -1; 0 with INFINITY when it stays) */
static double first_exit(const Switch *sw, double phi0, double w0, double target,
                         long sector, double t_from, double t_to, int *step) {
    const double tau = sw->tau;
    const double low = sw->first + (double)sector * sw->sector, high = low + sw->sector;
    const double out_low = (double)sector * sw->sector + sw->offset,
                 out_high = out_low + sw->span;
    /* drives.turning_time */
    const double turn = (tau <= 0.0 || w0 * target >= 0.0) ? INFINITY
                                                           : tau * log1p(-w0 / target);
    double starts[2] = {t_from, turn}, ends[2] = {turn, t_to};
    int pieces = 2;
    if (!(t_from < turn && turn < t_to)) {
        ends[0] = t_to;
        pieces = 1;
    }
    const double gap = w0 - target;
    for (int k = 0; k < pieces; k++) {
        const double start = starts[k], end = ends[k];
        const double moving = target + gap * decay(0.5 * (start + end), tau);
        const double phi_end = phi0 + target * end + gap * lag_integral(end, tau);
        if (moving > 0.0 && phi_end > out_high) {
            *step = 1;
            return crossing_time(sw, phi0, w0, target, high, start, end, 1);
        }
        if (moving < 0.0 && phi_end < out_low) {
            *step = -1;
            return crossing_time(sw, phi0, w0, target, low, start, end, 0);
        }
    }
    *step = 0;
    return INFINITY;
}

/* contacts._may_switch */
static int may_switch(const Switch *sw, long sector, double w_from, double w_end,
                      double phi_end) {
    const double low = (double)sector * sw->sector + sw->offset, high = low + sw->span;
    return w_from * w_end < 0.0 || !(low <= phi_end && phi_end <= high);
}

static long state_of(const long *sectors) { /* contacts.contact_state_scalar */
    return ((sectors[0] & 1) ? 0 : 1) | ((sectors[1] & 1) ? 0 : 2) | ((sectors[2] & 1) ? 0 : 4);
}

/* contacts._arc: pose (x, y, psi) along the exact arc of shaft increments d */
static void arc(double *pose, const double *m, const double *d) {
    const double dxb = m[0] * d[0] + m[1] * d[1] + m[2] * d[2];
    const double dyb = m[3] * d[0] + m[4] * d[1] + m[5] * d[2];
    const double dpsi = m[6] * d[0] + m[7] * d[1] + m[8] * d[2];
    const double half = 0.5 * dpsi;
    const double f = fabs(half) < SMALL_HALF ? 1.0 - half * half / 6.0 : sin(half) / half;
    const double mid = pose[2] + 0.5 * dpsi;
    const double c = cos(mid), s = sin(mid);
    pose[0] = pose[0] + f * (dxb * c - dyb * s);
    pose[1] = pose[1] + f * (dxb * s + dyb * c);
    pose[2] = pose[2] + dpsi;
}

/* contacts.split_cycle with no event log: pose moved piece by piece, sectors updated; the
 * contact state at the end */
static long split_cycle(const Switch *sw, const double *tables, double *pose, long *sectors,
                        const double *phi0, const double *w_start, const double *target,
                        const double *w_end, const double *phi_end, double h,
                        double lag_h) {
    long state = state_of(sectors);
    double exit_t[3];
    int exit_step[3], has[3];
    for (int i = 0; i < 3; i++) {
        has[i] = may_switch(sw, sectors[i], w_start[i], w_end[i], phi_end[i]);
        if (has[i])
            exit_t[i] = first_exit(sw, phi0[i], w_start[i], target[i], sectors[i], 0.0, h,
                                   &exit_step[i]);
    }
    double t = 0.0, lag_at = 0.0;
    for (;;) {
        double t_next = h;
        int i = -1;
        for (int k = 0; k < 3; k++) /* min of (time, shaft): the lower shaft on ties */
            if (has[k] && (i < 0 || exit_t[k] < t_next)) {
                t_next = exit_t[k];
                i = k;
            }
        if (t_next >= h) {
            t_next = h;
            i = -1;
        }
        const double lag_next = i >= 0 ? lag_integral(t_next, sw->tau) : lag_h;
        double d[3];
        for (int k = 0; k < 3; k++)
            d[k] = target[k] * (t_next - t) + (w_start[k] - target[k]) * (lag_next - lag_at);
        arc(pose, tables + 9 * state, d);
        if (i < 0) return state;
        sectors[i] += exit_step[i];
        state = state_of(sectors);
        const double w_now = target[i] + (w_start[i] - target[i]) * decay(t_next, sw->tau);
        has[i] = may_switch(sw, sectors[i], w_now, w_end[i], phi_end[i]);
        if (has[i])
            exit_t[i] = first_exit(sw, phi0[i], w_start[i], target[i], sectors[i], t_next, h,
                                   &exit_step[i]);
        t = t_next;
        lag_at = lag_next;
    }
}

/* After a split cycle: the truth's sectors and state, the platform's sector bounds
 * (truth.sector_bounds: each sector's window) */
static int write_split(Refs *r, PyObject *p, const double *W, const long *sectors,
                       long state, long state_before) {
    for (int i = 0; i < 3; i++) {
        PyObject *k = PyLong_FromLong(sectors[i]);
        if (k == NULL || PyList_SetItem(r->sectors, i, k) < 0) return -1;
    }
    if (state != state_before) {
        PyObject *s = PyLong_FromLong(state);
        if (s == NULL) return -1;
        const int bad = PyObject_SetAttr(r->truth, s_state, s);
        Py_DECREF(s);
        if (bad < 0) return -1;
    }
    PyObject *bounds = PyTuple_New(6);
    if (bounds == NULL) return -1;
    for (int i = 0; i < 3; i++) {
        const double low = (double)sectors[i] * W[2] + W[3];
        PyObject *lo = PyFloat_FromDouble(low), *hi = PyFloat_FromDouble(low + W[4]);
        if (lo == NULL || hi == NULL) {
            Py_XDECREF(lo);
            Py_XDECREF(hi);
            Py_DECREF(bounds);
            return -1;
        }
        PyTuple_SET_ITEM(bounds, 2 * i, lo);
        PyTuple_SET_ITEM(bounds, 2 * i + 1, hi);
    }
    const int bad = PyObject_SetAttr(p, s_bounds, bounds);
    Py_DECREF(bounds);
    return bad;
}

/* One cycle of platform p under (|V| [m/s], theta [rad], psidot [rad/s]): 1 stepped, 0 not
 * this kernel's cycle (nothing changed: the caller runs the Python cycle), -1 error. */
static int cycle(PyObject *p, double speed, double theta, double rate) {
    Refs r = {NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL};
    int done = -1;
    r.kconst = PyObject_GetAttr(p, s_kconst);
    if (r.kconst == NULL) goto out;
    if (r.kconst == Py_None) {
        done = 0;
        goto out;
    }
    if (!PyBytes_Check(r.kconst) ||
        PyBytes_GET_SIZE(r.kconst) != (Py_ssize_t)(KCONST * sizeof(double))) {
        PyErr_SetString(PyExc_TypeError, "_kconst: expected the packed cycle constants");
        goto out;
    }
    const double *K = (const double *)PyBytes_AS_STRING(r.kconst);
    long detected, state, at = 0;
    if ((r.detected = PyObject_GetAttr(p, s_detected)) == NULL ||
        (r.truth = PyObject_GetAttr(p, s_truth)) == NULL ||
        (r.tv = PyObject_GetAttr(p, s_tv)) == NULL ||
        (r.ev = PyObject_GetAttr(p, s_ev)) == NULL ||
        (r.bounds = PyObject_GetAttr(p, s_bounds)) == NULL)
        goto out;
    if (!PyList_Check(r.detected) || PyList_GET_SIZE(r.detected) < 1 ||
        !PyList_Check(r.tv) || PyList_GET_SIZE(r.tv) < 10 || !PyList_Check(r.ev) ||
        PyList_GET_SIZE(r.ev) < 7) {
        PyErr_SetString(PyExc_TypeError, "platform: unexpected state lists");
        goto out;
    }
    detected = PyLong_AsLong(PyList_GET_ITEM(r.detected, 0));
    if ((detected == -1 && PyErr_Occurred()) || int_attr(r.truth, s_state, &state) < 0)
        goto out;
    if (detected < 0 || detected > 7 || state < 0 || state > 7) {
        PyErr_SetString(PyExc_ValueError, "platform: contact state outside 0..7");
        goto out;
    }
    double tv[10], ev[7], bounds[6];
    if (read_doubles(r.tv, 10, tv, "_tv") < 0 || read_doubles(r.ev, 7, ev, "_ev") < 0 ||
        read_doubles(r.bounds, 6, bounds, "_bounds") < 0)
        goto out;

    /* Platform.step_polar and step: the body command into shaft speeds (nominal
     * geometry, the reported contacts), the paper's saturation */
    const double vx = speed * cos(theta), vy = speed * sin(theta);
    const double *f = K + FWD_NOM + 9 * detected;
    double c0 = f[0] * vx + f[1] * vy + f[2] * rate;
    double c1 = f[3] * vx + f[4] * vy + f[5] * rate;
    double c2 = f[6] * vx + f[7] * vy + f[8] * rate;
    const double *D = K + DRIVE;
    const double lim = D[0], h = D[4], e = D[5], lag = D[6];
    if (c0 > lim || c0 < -lim || c1 > lim || c1 < -lim || c2 > lim || c2 < -lim) {
        double peak = fabs(c0);
        if (fabs(c1) > peak) peak = fabs(c1);
        if (fabs(c2) > peak) peak = fabs(c2);
        const double k = lim / peak;
        c0 *= k;
        c1 *= k;
        c2 *= k;
    }
    /* _advance: the drives' exact response over the cycle */
    double s0 = c0 * D[1];
    s0 = s0 > lim ? lim : (s0 < -lim ? -lim : s0);
    double s1 = c1 * D[2];
    s1 = s1 > lim ? lim : (s1 < -lim ? -lim : s1);
    double s2 = c2 * D[3];
    s2 = s2 > lim ? lim : (s2 < -lim ? -lim : s2);
    const double w0 = tv[7], w1 = tv[8], w2 = tv[9];
    const double d0 = s0 * h + (w0 - s0) * lag;
    const double d1 = s1 * h + (w1 - s1) * lag;
    const double d2 = s2 * h + (w2 - s2) * lag;
    const double q0 = tv[4] + d0, q1 = tv[5] + d1, q2 = tv[6] + d2;
    const double we0 = s0 + (w0 - s0) * e;
    const double we1 = s1 + (w1 - s1) * e;
    const double we2 = s2 + (w2 - s2) * e;
    const int split = w0 * we0 < 0.0 || w1 * we1 < 0.0 || w2 * we2 < 0.0 ||
                      !(bounds[0] <= q0 && q0 <= bounds[1]) ||
                      !(bounds[2] <= q1 && q1 <= bounds[3]) ||
                      !(bounds[4] <= q2 && q2 <= bounds[5]);
    long sectors[3];
    if (split) { /* a contact may switch or a shaft reverses: the truth's sectors */
        if ((r.sectors = PyObject_GetAttr(r.truth, s_sectors)) == NULL) goto out;
        if (!PyList_Check(r.sectors) || PyList_GET_SIZE(r.sectors) != 3) {
            PyErr_SetString(PyExc_TypeError, "truth.sectors: expected a list of 3 ints");
            goto out;
        }
        for (int i = 0; i < 3; i++) {
            sectors[i] = PyLong_AsLong(PyList_GET_ITEM(r.sectors, i));
            if (sectors[i] == -1 && PyErr_Occurred()) goto out;
            /* far past any run (2^40 quarter turns): the float sums stay exact */
            if (sectors[i] > (1L << 40) || sectors[i] < -(1L << 40)) {
                done = 0;
                goto out;
            }
        }
    }
    /* _sense_and_reckon's tachometer readings, with this cycle's noise */
    const double *S = K + SENSE;
    double m0 = S[0] * we0, m1 = S[1] * we1, m2 = S[2] * we2;
    if (S[3] > 0.0) {
        if ((r.noise = PyObject_GetAttr(p, s_noise)) == NULL ||
            int_attr(p, s_noise_at, &at) < 0)
            goto out;
        if (!PyList_Check(r.noise)) {
            PyErr_SetString(PyExc_TypeError, "_noise: expected a list");
            goto out;
        }
        if (at < 0 || at + 3 > PyList_GET_SIZE(r.noise)) {
            done = 0; /* the block is used up: Python draws the next one */
            goto out;
        }
        double n[3];
        for (int i = 0; i < 3; i++) {
            n[i] = PyFloat_AsDouble(PyList_GET_ITEM(r.noise, at + i));
            if (n[i] == -1.0 && PyErr_Occurred()) goto out;
        }
        m0 += n[0];
        m1 += n[1];
        m2 += n[2];
    }
    /* the truth along its exact arc (true geometry, true contacts) */
    double t_new[10] = {tv[0], tv[1], tv[2], tv[3] + h, q0, q1, q2, we0, we1, we2};
    const long state_before = state;
    double dxb, dyb, dpsi, half, fc, mid, c, sn;
    if (split) { /* Platform._advance_split: piece by piece between the switches */
        const double *W = K + SWITCH;
        const Switch sw = {W[0], W[1], W[2], W[3], W[4], W[5], (long)W[6]};
        const double phi0[3] = {tv[4], tv[5], tv[6]}, ws[3] = {w0, w1, w2},
                     target[3] = {s0, s1, s2}, wend[3] = {we0, we1, we2},
                     qend[3] = {q0, q1, q2};
        state = split_cycle(&sw, K + INV_TRUE, t_new, sectors, phi0, ws, target, wend, qend,
                            h, lag);
    } else {
        const double *m = K + INV_TRUE + 9 * state;
        dxb = m[0] * d0 + m[1] * d1 + m[2] * d2;
        dyb = m[3] * d0 + m[4] * d1 + m[5] * d2;
        dpsi = m[6] * d0 + m[7] * d1 + m[8] * d2;
        half = 0.5 * dpsi;
        fc = (-SMALL_HALF < half && half < SMALL_HALF) ? 1.0 - half * half / 6.0
                                                       : sin(half) / half;
        mid = tv[2] + half;
        c = cos(mid);
        sn = sin(mid);
        t_new[0] = tv[0] + fc * (dxb * c - dyb * sn);
        t_new[1] = tv[1] + fc * (dxb * sn + dyb * c);
        t_new[2] = tv[2] + dpsi;
    }
    /* the dead reckoning (nominal geometry, the contacts read now: the true ones) */
    const double hs = S[4], r0 = S[6], r1 = S[7];
    const double e0 = r0 * ev[4] + r1 * m0;
    const double e1 = r0 * ev[5] + r1 * m1;
    const double e2 = r0 * ev[6] + r1 * m2;
    const double *a = K + INV_NOM + 9 * state;
    dxb = a[0] * e0 + a[1] * e1 + a[2] * e2;
    dyb = a[3] * e0 + a[4] * e1 + a[5] * e2;
    dpsi = a[6] * e0 + a[7] * e1 + a[8] * e2;
    fc = 1.0;
    if (S[5] != 0.0) { /* odometry.chord_factor */
        half = 0.5 * dpsi;
        fc = fabs(half) < SMALL_HALF ? 1.0 - half * half / 6.0 : sin(half) / half;
    }
    mid = ev[2] + 0.5 * dpsi;
    c = cos(mid);
    sn = sin(mid);
    const double e_new[7] = {ev[0] + fc * (dxb * c - dyb * sn),
                             ev[1] + fc * (dxb * sn + dyb * c),
                             ev[2] + dpsi, ev[3] + hs, m0, m1, m2};

    /* write back: nothing above can fail past this point but an allocation */
    PyObject *command = Py_BuildValue("(ddd)", c0, c1, c2);
    if (command == NULL) goto out;
    int bad = PyObject_SetAttr(p, s_command, command);
    Py_DECREF(command);
    if (bad < 0 || replace_items(r.tv, t_new, 10) < 0 || replace_items(r.ev, e_new, 7) < 0)
        goto out;
    if (split && write_split(&r, p, K + SWITCH, sectors, state, state_before) < 0) goto out;
    if (detected != state) {
        PyObject *s = PyLong_FromLong(state);
        if (s == NULL || PyList_SetItem(r.detected, 0, s) < 0) goto out;
    }
    if (S[3] > 0.0) {
        PyObject *next = PyLong_FromLong(at + 3);
        if (next == NULL) goto out;
        bad = PyObject_SetAttr(p, s_noise_at, next);
        Py_DECREF(next);
        if (bad < 0) goto out;
    }
    done = 1;
out:
    refs_release(&r);
    return done;
}

static int command_of(PyObject *row, double *v) {
    if (read_doubles(row, 3, v, "command") < 0) return -1;
    if (PySequence_Fast_GET_SIZE(row) != 3) {
        PyErr_SetString(PyExc_ValueError, "command: expected (|V|, theta, psidot)");
        return -1;
    }
    return 0;
}

/* step_polar(platform, speed, theta, psidot) -> bool */
static PyObject *py_step_polar(PyObject *mod, PyObject *const *args, Py_ssize_t nargs) {
    (void)mod;
    if (nargs != 4) {
        PyErr_SetString(PyExc_TypeError, "step_polar expects 4 arguments");
        return NULL;
    }
    double v[3];
    for (int i = 0; i < 3; i++) {
        v[i] = PyFloat_AsDouble(args[1 + i]);
        if (v[i] == -1.0 && PyErr_Occurred()) return NULL;
    }
    const int done = cycle(args[0], v[0], v[1], v[2]);
    if (done < 0) return NULL;
    return PyBool_FromLong(done);
}

/* step_polar_many(platforms, commands) -> list of the indices left to the Python cycle */
static PyObject *py_step_polar_many(PyObject *mod, PyObject *const *args, Py_ssize_t nargs) {
    (void)mod;
    if (nargs != 2 || !PyList_Check(args[0]) || !PyList_Check(args[1]) ||
        PyList_GET_SIZE(args[0]) != PyList_GET_SIZE(args[1])) {
        PyErr_SetString(PyExc_TypeError,
                        "step_polar_many expects two lists of equal length");
        return NULL;
    }
    PyObject *left = PyList_New(0);
    if (left == NULL) return NULL;
    const Py_ssize_t n = PyList_GET_SIZE(args[0]);
    for (Py_ssize_t i = 0; i < n; i++) {
        double v[3];
        if (command_of(PyList_GET_ITEM(args[1], i), v) < 0) goto fail;
        const int done = cycle(PyList_GET_ITEM(args[0], i), v[0], v[1], v[2]);
        if (done < 0) goto fail;
        if (!done) {
            PyObject *k = PyLong_FromSsize_t(i);
            if (k == NULL) goto fail;
            const int bad = PyList_Append(left, k);
            Py_DECREF(k);
            if (bad < 0) goto fail;
        }
    }
    return left;
fail:
    Py_DECREF(left);
    return NULL;
}

static PyMethodDef methods[] = {
    {"step_polar", (PyCFunction)(void (*)(void))py_step_polar, METH_FASTCALL,
     PyDoc_STR("step_polar(platform, speed, theta, psidot): one common cycle; False when "
               "it is the Python cycle's (nothing changed).")},
    {"step_polar_many", (PyCFunction)(void (*)(void))py_step_polar_many, METH_FASTCALL,
     PyDoc_STR("step_polar_many(platforms, commands): step_polar of each; the indices "
               "left to the Python cycle.")},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_cplatform",
    PyDoc_STR("The compiled loop-platform cycle (reference: fuzzynav.robot.platform)."), -1,
    methods,
};

PyMODINIT_FUNC PyInit__cplatform(void) {
    PyObject **names[] = {&s_kconst, &s_truth, &s_state, &s_sectors, &s_tv, &s_ev,
                          &s_detected, &s_bounds, &s_noise, &s_noise_at, &s_command};
    const char *text[] = {"_kconst", "truth", "state", "sectors", "_tv", "_ev", "_detected",
                          "_bounds", "_noise", "_noise_at", "command"};
    for (int i = 0; i < 11; i++)
        if ((*names[i] = PyUnicode_InternFromString(text[i])) == NULL) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL) return NULL;
    if (PyModule_AddIntConstant(m, "KCONST", KCONST) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
