/* The compiled kernels of float max-min inference (optional).
 *
 * Each computes what a numpy or Python path computes, the reference and the fallback, with
 * the same operations in the same order, plain IEEE double compiled without contraction to
 * FMA (-ffp-contract=off): the same bits (tests/fuzzy/test_cfuzzy.py, test_cfront.py).
 * Row by row instead of column by column, so the batch makes no (terms or rules, rows)
 * temporaries (their page faults were most of the batch's time).
 *
 * centroid_batch: `ExactCentroid.batch` (exact.py) in its tabulated case: the stable
 * descending sort of the activations (numpy's argsort of -a, kind="stable"), the break
 * interval (searchsorted "left": the count of breaks below a), x = (a - lower[i]) * inv[i],
 * the Horner forms of G and H, and numpy's pairwise summation of the (n_cols) differences
 * per row (numpy's `add.reduce` along a contiguous axis: a plain loop from 0.0 below 8
 * items, else 8 accumulators in blocks of <= 128, halves above).
 * centroid_row: `ExactCentroid.scalar`, its own order (Python's sort of the pairs).
 * front_batch: literals to activations (maxminrows.py: numpy's min, max and clip copied,
 * ties and the sign of zero included).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#define MAX_TERMS 30   /* a subset is an int bitmask; tabulation stops far below this */

/* A contiguous buffer of `count` items of `itemsize` bytes (writable if asked), or an error. */
static int get(PyObject *obj, Py_buffer *view, Py_ssize_t itemsize, Py_ssize_t count,
               int writable, const char *name) {
    int flags = PyBUF_C_CONTIGUOUS | (writable ? PyBUF_WRITABLE : 0);
    if (PyObject_GetBuffer(obj, view, flags) < 0) return -1;
    if (view->itemsize != itemsize || (count >= 0 && view->len != count * itemsize)) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd items of %zd bytes, got %zd bytes",
                     name, count, itemsize, view->len);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

/* numpy's pairwise_sum of n doubles (numpy/_core/src/umath/loops_utils.h.src). */
static double pairwise(const double *a, Py_ssize_t n) {
    if (n < 8) {
        double res = 0.0;
        for (Py_ssize_t i = 0; i < n; i++) res += a[i];
        return res;
    }
    if (n <= 128) {
        double r[8];
        Py_ssize_t i;
        for (int j = 0; j < 8; j++) r[j] = a[j];
        for (i = 8; i < n - (n % 8); i += 8)
            for (int j = 0; j < 8; j++) r[j] += a[i + j];
        double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for (; i < n; i++) res += a[i];
        return res;
    }
    Py_ssize_t n2 = n / 2;
    n2 -= n2 % 8;
    return pairwise(a, n2) + pairwise(a + n2, n - n2);
}

typedef struct {
    const double *coef;     /* (subsets * n_breaks, 8): G in 0..2, H in 4..7 */
    const int64_t *below;   /* per bucket: breaks below its start */
    const double *padded;   /* breaks, then +inf */
    const double *lower, *inv;
    double scale;           /* buckets over [0, 1] */
    Py_ssize_t n_breaks;
    int depth;              /* comparisons after the bucket */
} Table;

/* The break interval of level a (0 <= a <= 1): the count of breaks below a, as
 * `_BucketSearch.left` counts it (a bucket, then `depth` comparisons without branches). */
static inline Py_ssize_t interval(const Table *tb, double a) {
    const Py_ssize_t first = (Py_ssize_t)tb->below[(Py_ssize_t)(a * tb->scale)];
    Py_ssize_t i = first;
    for (int m = 0; m < tb->depth; m++) i += tb->padded[first + m] < a;
    return i < tb->n_breaks ? i : tb->n_breaks - 1;   /* only for tables not from exact.py */
}

/* G and H of subset `subset` at a level in interval i, x along it: `ExactCentroid._levels`. */
static inline void level(const Table *tb, Py_ssize_t subset, Py_ssize_t i, double x,
                         double *g, double *h) {
    const double *t = tb->coef + (subset * tb->n_breaks + i) * 8;
    *g = t[0] + x * (t[1] + x * t[2]);
    *h = t[4] + x * (t[5] + x * (t[6] + x * t[7]));
}

/* The activations of row k, min(a, 1), sorted down (stable: ties keep term order), by
 * rank: the terms before t are the greater ones and the equal ones of lower index
 * (branch-free: the values are in random order, and a mispredicted branch costs more). */
static void sorted_row(const double *acts, Py_ssize_t n_rows, int n_terms, Py_ssize_t k,
                       double *val, int *ord) {
    double v[MAX_TERMS];
    for (int t = 0; t < n_terms; t++) {
        const double a = acts[t * n_rows + k];
        v[t] = a > 1.0 ? 1.0 : a;
    }
    for (int t = 0; t < n_terms; t++) {
        int rank = 0;
        for (int u = 0; u < t; u++) rank += v[u] >= v[t];
        for (int u = t + 1; u < n_terms; u++) rank += v[u] > v[t];
        val[rank] = v[t];
        ord[rank] = t;
    }
}

/* centroid_batch(acts (T, N), n_terms, coef, below, padded, lower, inv, scale, depth,
 *                den, num):
 * `ExactCentroid.batch` (tabulated) into den and num (N). Returns the columns summed
 * (max(1, most active terms of a row)), or -1 without writing where an activation is
 * NaN or negative (the numpy path then decides). */
static PyObject *py_centroid_batch(PyObject *mod, PyObject *args) {
    PyObject *o[8];
    int n_terms, depth;
    double scale;
    if (!PyArg_ParseTuple(args, "OiOOOOOdiOO", &o[0], &n_terms, &o[1], &o[2], &o[3], &o[4],
                          &o[5], &scale, &depth, &o[6], &o[7]))
        return NULL;
    if (n_terms < 1 || n_terms > MAX_TERMS) {
        PyErr_Format(PyExc_ValueError, "n_terms: expected 1 to %d, got %d", MAX_TERMS, n_terms);
        return NULL;
    }
    Py_buffer v[8];
    int held = 0;
    Py_ssize_t result = -2;
    if (get(o[6], &v[held], 8, -1, 1, "den") < 0) goto done;
    const Py_ssize_t n_rows = v[held++].len / 8;
    if (get(o[7], &v[held++], 8, n_rows, 1, "num") < 0) { held--; goto done; }
    if (get(o[0], &v[held++], 8, n_terms * n_rows, 0, "acts") < 0) { held--; goto done; }
    if (get(o[4], &v[held++], 8, -1, 0, "lower") < 0) { held--; goto done; }
    const Py_ssize_t n_breaks = v[held - 1].len / 8;
    if (get(o[5], &v[held++], 8, n_breaks, 0, "inv") < 0) { held--; goto done; }
    if (get(o[1], &v[held++], 8, ((Py_ssize_t)1 << n_terms) * n_breaks * 8, 0, "coef") < 0) {
        held--;
        goto done;
    }
    if (get(o[2], &v[held++], 8, (Py_ssize_t)scale + 2, 0, "below") < 0) { held--; goto done; }
    if (get(o[3], &v[held++], 8, -1, 0, "padded") < 0) { held--; goto done; }
    Table tb = {v[5].buf, v[6].buf, v[7].buf, v[3].buf, v[4].buf, scale, n_breaks, depth};
    const int64_t *below = tb.below;
    const Py_ssize_t n_padded = v[7].len / 8;
    for (Py_ssize_t b = 0; b < (Py_ssize_t)scale + 2; b++) {
        if (below[b] < 0 || below[b] > n_breaks) {
            PyErr_SetString(PyExc_ValueError, "below: expected bucket counts of the breaks");
            goto done;
        }
    }
    /* Every level is <= 1 <= the last break: the search stays inside the tables. */
    if (n_breaks < 1 || depth < 0 || n_padded <= n_breaks + depth
        || !isinf(tb.padded[n_padded - 1])
        || !(tb.padded[n_breaks - 1] >= 1.0)) {
        PyErr_SetString(PyExc_ValueError, "padded: expected the breaks up to 1, then +inf");
        goto done;
    }
    const double *acts = v[2].buf;
    double *den = v[0].buf, *num = v[1].buf;
    int n_cols = 1;
    for (Py_ssize_t k = 0; k < n_rows; k++) {
        int active = 0;
        for (int t = 0; t < n_terms; t++) {
            const double a = acts[t * n_rows + k];
            if (!(a >= 0.0)) {
                result = -1;
                goto done;
            }
            active += a > 0.0;
        }
        if (active > n_cols) n_cols = active;
    }
    double val[MAX_TERMS + 1], xs[MAX_TERMS + 1], d_den[MAX_TERMS], d_num[MAX_TERMS];
    Py_ssize_t ivl[MAX_TERMS + 1];
    int ord[MAX_TERMS];
    for (Py_ssize_t k = 0; k < n_rows; k++) {
        sorted_row(acts, n_rows, n_terms, k, val, ord);
        val[n_cols] = 0.0;      /* the level after the last column */
        for (int j = 0; j <= n_cols; j++) {   /* a level's interval and x, once for both */
            ivl[j] = interval(&tb, val[j]);
            xs[j] = (val[j] - tb.lower[ivl[j]]) * tb.inv[ivl[j]];
        }
        Py_ssize_t subset = 0;
        for (int j = 0; j < n_cols; j++) {
            subset |= (Py_ssize_t)1 << ord[j];
            double gc, hc, gn, hn;
            level(&tb, subset, ivl[j], xs[j], &gc, &hc);
            level(&tb, subset, ivl[j + 1], xs[j + 1], &gn, &hn);
            d_den[j] = gc - gn;
            d_num[j] = hc - hn;
        }
        den[k] = pairwise(d_den, n_cols);
        num[k] = pairwise(d_num, n_cols);
    }
    result = n_cols;
done:
    for (int i = 0; i < held; i++) PyBuffer_Release(&v[i]);
    if (result == -2) return NULL;
    return PyLong_FromSsize_t(result);
}

/* numpy's minimum and maximum on doubles without NaN (none gets here): a tie gives the
 * second operand, as numpy does (so even a zero's sign is numpy's). These forms compile to
 * minsd / maxsd, no branches (the values are in random order). */
static inline double np_min(double a, double b) { return a < b ? a : b; }
static inline double np_max(double a, double b) { return a > b ? a : b; }

/* `Trapezoid.__call__` at x (a triangle is the trapezoid a, b, b, c): p = (a, b - a, d,
 * d - c, b > a, d > c); clip(min(rise, fall), 0, 1) as numpy clips (x < 0: +0, x > 1: 1,
 * else x, NaN kept), then NaN -> 0 (nan_to_num). */
static inline double trapezoid(const double *p, double x) {
    const double rise = p[4] != 0.0 ? (x - p[0]) / p[1] : (x >= p[0] ? INFINITY : -INFINITY);
    const double fall = p[5] != 0.0 ? (p[2] - x) / p[3] : (x <= p[2] ? INFINITY : -INFINITY);
    if (rise != rise || fall != fall) return 0.0;   /* numpy's minimum keeps a NaN */
    const double m = np_min(rise, fall);
    return np_min(1.0, np_max(0.0, m));   /* m < 0: +0, m > 1: 1, else m (-0 too) */
}

typedef struct {
    Py_buffer v[14];
    int held;
} Views;

static const void *view(Views *vs, PyObject *obj, Py_ssize_t count, int writable,
                        const char *name) {
    if (get(obj, &vs->v[vs->held], 8, count, writable, name) < 0) return NULL;
    return vs->v[vs->held++].buf;
}

/* Every index of `idx` (n) in [0, bound), else an error. */
static int indices_in(const int64_t *idx, Py_ssize_t n, Py_ssize_t bound, const char *name) {
    for (Py_ssize_t i = 0; i < n; i++) {
        if (idx[i] < 0 || idx[i] >= bound) {
            PyErr_Format(PyExc_ValueError, "%s: expected indices in [0, %zd), got %lld",
                         name, bound, (long long)idx[i]);
            return -1;
        }
    }
    return 0;
}

/* A CSR list: start (n + 1) rising (every list non-empty) from 0 to n_items. */
static int csr(const int64_t *start, Py_ssize_t n, Py_ssize_t n_items, const char *name) {
    if (start[0] != 0 || start[n] != n_items) goto bad;
    for (Py_ssize_t i = 0; i < n; i++)
        if (start[i + 1] <= start[i]) goto bad;
    return 0;
bad:
    PyErr_Format(PyExc_ValueError, "%s: expected rising offsets from 0 to %zd", name, n_items);
    return -1;
}

typedef struct {
    Py_ssize_t n_rows, n_inputs, n_lits, n_chips, chip_width, n_rules, n_slots;
    const double *xs, *given, *par, *weight;
    const int64_t *kind, *input, *row, *chip_lit, *rule_start, *rule_chip, *slot_start;
    const int64_t *slot_chip;
} Plan;

/* One row k: literals, chip strengths, the strongest rule, the slots' activations. The
 * plan's fields are read into locals: the stores into lit and str could alias them. */
static int front_row(const Plan *pl, Py_ssize_t k, double *restrict lit,
                     double *restrict str, double *restrict acts, int64_t *strongest) {
    const Py_ssize_t n = pl->n_rows, n_lits = pl->n_lits, n_chips = pl->n_chips;
    const Py_ssize_t width = pl->chip_width, n_rules = pl->n_rules, n_slots = pl->n_slots;
    const int64_t *restrict kind = pl->kind;
    const double *restrict xs = pl->xs + k;
    for (Py_ssize_t l = 0; l < n_lits; l++) {
        double mu;
        if (kind[l] == 2) {
            mu = pl->given[pl->row[l] * n + k];     /* numpy's, negated there if need be */
            if (mu != mu) return -1;
        } else {
            mu = trapezoid(pl->par + 6 * l, xs[pl->input[l] * n]);
            if (kind[l] == 1) mu = 1.0 - mu;
        }
        lit[l] = mu;
    }
    const int64_t *restrict ids = pl->chip_lit;
    const double *restrict weight = pl->weight;
    for (Py_ssize_t c = 0; c < n_chips; c++) {      /* `RulePlan.strengths_batch` */
        double s = lit[ids[0]];
        for (Py_ssize_t j = 1; j < width; j++) s = np_min(s, lit[ids[j]]);
        str[c] = s * weight[c];                      /* a weight of 1 changes no bit */
        ids += width;
    }
    double top = 0.0;                               /* `rule_firing_batch`, `_strongest` */
    int64_t best = -1;
    if (pl->rule_chip == NULL) {                    /* rule r is chip rule r */
        for (Py_ssize_t r = 0; r < n_rules; r++) {
            const double f = str[r];
            best = f > top ? r : best;      /* the first of the greatest (no branch) */
            top = f > top ? f : top;
        }
    } else {
        const int64_t *restrict start = pl->rule_start, *restrict chips = pl->rule_chip;
        for (Py_ssize_t r = 0; r < n_rules; r++) {
            double f = str[chips[start[r]]];
            for (int64_t j = start[r] + 1; j < start[r + 1]; j++) f = np_max(f, str[chips[j]]);
            best = f > top ? r : best;
            top = f > top ? f : top;
        }
    }
    strongest[k] = best;
    str[n_chips] = 0.0;                             /* the padding row */
    const int64_t *restrict start = pl->slot_start, *restrict chips = pl->slot_chip;
    for (Py_ssize_t s = 0; s < n_slots; s++) {       /* `activations_batch` */
        double a = str[chips[start[s]]];
        for (int64_t j = start[s] + 1; j < start[s + 1]; j++) a = np_max(a, str[chips[j]]);
        acts[s * n + k] = a;
    }
    return 0;
}

/* front_batch(xs (I, N), kind (L), input (L), row (L), par (L, 6), given (G, N),
 *             chip_lit (C, W), weight (C), rule_start (R + 1), rule_chip, slot_start
 *             (S + 1), slot_chip, acts (S, N), strongest (N)):
 * the float max-min front of a batch: literal values (kind 0: a trapezoid of par, 1: its
 * negation, 2: row `row` of `given`), chip rule strengths (the min of its W literals
 * (the last one repeated to pad: no bit changes), then the weight), the strongest rule
 * (first of the greatest firing, -1 if none > 0; a rule's firing is the max over its chip
 * rules) and per output term slot the max over its chip rules (index C: a zero). 0, or -1
 * (acts and strongest partly written) if a given literal is NaN (numpy then decides). */
static PyObject *py_front_batch(PyObject *mod, PyObject *args) {
    PyObject *o[14];
    if (!PyArg_ParseTuple(args, "OOOOOOOOOOOOOO", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5],
                          &o[6], &o[7], &o[8], &o[9], &o[10], &o[11], &o[12], &o[13]))
        return NULL;
    Views vs = {.held = 0};
    Plan pl;
    int status = -2;
    double *lit = NULL;
    int64_t *strongest = (int64_t *)view(&vs, o[13], -1, 1, "strongest");
    if (!strongest) goto done;
    pl.n_rows = vs.v[0].len / 8;
    if (!(pl.kind = view(&vs, o[1], -1, 0, "kind"))) goto done;
    pl.n_lits = vs.v[1].len / 8;
    if (!(pl.input = view(&vs, o[2], pl.n_lits, 0, "input"))) goto done;
    if (!(pl.row = view(&vs, o[3], pl.n_lits, 0, "row"))) goto done;
    if (!(pl.par = view(&vs, o[4], 6 * pl.n_lits, 0, "par"))) goto done;
    if (!(pl.xs = view(&vs, o[0], -1, 0, "xs"))) goto done;
    if (!(pl.given = view(&vs, o[5], -1, 0, "given"))) goto done;
    if (!(pl.weight = view(&vs, o[7], -1, 0, "weight"))) goto done;
    pl.n_chips = vs.v[7].len / 8;
    if (!(pl.chip_lit = view(&vs, o[6], -1, 0, "chip_lit"))) goto done;
    if (!(pl.rule_start = view(&vs, o[8], -1, 0, "rule_start"))) goto done;
    pl.n_rules = vs.v[9].len / 8 - 1;
    if (!(pl.rule_chip = view(&vs, o[9], -1, 0, "rule_chip"))) goto done;
    if (!(pl.slot_start = view(&vs, o[10], -1, 0, "slot_start"))) goto done;
    pl.n_slots = vs.v[11].len / 8 - 1;
    if (!(pl.slot_chip = view(&vs, o[11], -1, 0, "slot_chip"))) goto done;
    double *acts = (double *)view(&vs, o[12], pl.n_slots * pl.n_rows, 1, "acts");
    if (!acts) goto done;
    if (pl.n_rows < 1 || pl.n_chips < 1 || pl.n_rules < 0 || pl.n_slots < 0) {
        PyErr_SetString(PyExc_ValueError, "expected rows, chip rules, rule_start and "
                        "slot_start");
        goto done;
    }
    pl.n_inputs = vs.v[5].len / 8 / pl.n_rows;
    const Py_ssize_t n_given = vs.v[6].len / 8 / pl.n_rows;
    pl.chip_width = vs.v[8].len / 8 / pl.n_chips;
    if (pl.n_inputs * pl.n_rows * 8 != vs.v[5].len || n_given * pl.n_rows * 8 != vs.v[6].len
        || pl.chip_width < 1 || pl.chip_width * pl.n_chips * 8 != vs.v[8].len) {
        PyErr_SetString(PyExc_ValueError, "xs, given, chip_lit: expected (inputs, rows), "
                        "(given, rows), (chip rules, width >= 1) items");
        goto done;
    }
    const Py_ssize_t n_rule_chips = vs.v[10].len / 8, n_slot_chips = vs.v[12].len / 8;
    if (csr(pl.rule_start, pl.n_rules, n_rule_chips, "rule_start") < 0
        || csr(pl.slot_start, pl.n_slots, n_slot_chips, "slot_start") < 0
        || indices_in(pl.chip_lit, pl.n_chips * pl.chip_width, pl.n_lits, "chip_lit") < 0
        || indices_in(pl.rule_chip, n_rule_chips, pl.n_chips, "rule_chip") < 0
        || indices_in(pl.slot_chip, n_slot_chips, pl.n_chips + 1, "slot_chip") < 0
        || indices_in(pl.input, pl.n_lits, pl.n_inputs, "input") < 0)
        goto done;
    int identity = pl.n_rules == pl.n_chips;    /* then rule r alone may be chip rule r */
    for (Py_ssize_t r = 0; r < pl.n_rules && identity; r++)
        identity = pl.rule_start[r] == r && pl.rule_chip[r] == r;
    if (identity) pl.rule_chip = NULL;
    for (Py_ssize_t l = 0; l < pl.n_lits; l++) {
        if (pl.kind[l] < 0 || pl.kind[l] > 2 || (pl.kind[l] == 2 && (pl.row[l] < 0
                                                                    || pl.row[l] >= n_given))) {
            PyErr_SetString(PyExc_ValueError, "kind, row: expected 0, 1, or 2 with a row "
                            "of given");
            goto done;
        }
    }
    lit = PyMem_Malloc(sizeof(double) * (pl.n_lits + pl.n_chips + 1));
    if (!lit) {
        PyErr_NoMemory();
        goto done;
    }
    status = 0;
    for (Py_ssize_t k = 0; k < pl.n_rows && status == 0; k++)
        status = front_row(&pl, k, lit, lit + pl.n_lits, acts, strongest);
done:
    PyMem_Free(lit);
    for (int i = 0; i < vs.held; i++) PyBuffer_Release(&vs.v[i]);
    if (status == -2) return NULL;
    return PyLong_FromLong(status);
}

/* ---- one row: `ExactCentroid.scalar` ---- */

typedef struct {
    Py_ssize_t n_terms, n_breaks;
    double *coef, *breaks, *lower, *inv;    /* copies, in one block */
} RowTable;

static void row_table_free(PyObject *capsule) {
    PyMem_Free(PyCapsule_GetPointer(capsule, "fuzzynav.fuzzy._cfuzzy.RowTable"));
}

/* row_table(n_terms, coef (2^T * B, 8), breaks (B), lower (B), inv (B)): a capsule holding
 * copies of the tables for `centroid_row`. */
static PyObject *py_row_table(PyObject *mod, PyObject *args) {
    PyObject *o[4];
    int n_terms;
    if (!PyArg_ParseTuple(args, "iOOOO", &n_terms, &o[0], &o[1], &o[2], &o[3])) return NULL;
    if (n_terms < 1 || n_terms > MAX_TERMS) {
        PyErr_Format(PyExc_ValueError, "n_terms: expected 1 to %d, got %d", MAX_TERMS, n_terms);
        return NULL;
    }
    Views vs = {.held = 0};
    PyObject *result = NULL;
    if (!view(&vs, o[1], -1, 0, "breaks")) goto done;
    const Py_ssize_t nb = vs.v[0].len / 8, n_coef = ((Py_ssize_t)1 << n_terms) * nb * 8;
    if (nb < 1 || !view(&vs, o[0], n_coef, 0, "coef") || !view(&vs, o[2], nb, 0, "lower")
        || !view(&vs, o[3], nb, 0, "inv"))
        goto done;
    RowTable *tb = PyMem_Malloc(sizeof(RowTable) + sizeof(double) * (n_coef + 3 * nb));
    if (!tb) {
        PyErr_NoMemory();
        goto done;
    }
    tb->n_terms = n_terms;
    tb->n_breaks = nb;
    tb->coef = (double *)(tb + 1);
    tb->breaks = tb->coef + n_coef;
    tb->lower = tb->breaks + nb;
    tb->inv = tb->lower + nb;
    memcpy(tb->coef, vs.v[1].buf, sizeof(double) * n_coef);
    memcpy(tb->breaks, vs.v[0].buf, sizeof(double) * nb);
    memcpy(tb->lower, vs.v[2].buf, sizeof(double) * nb);
    memcpy(tb->inv, vs.v[3].buf, sizeof(double) * nb);
    result = PyCapsule_New(tb, "fuzzynav.fuzzy._cfuzzy.RowTable", row_table_free);
    if (!result) PyMem_Free(tb);
done:
    for (int i = 0; i < vs.held; i++) PyBuffer_Release(&vs.v[i]);
    return result;
}

/* centroid_row(table, acts): `ExactCentroid.scalar` for one row of T activations (a
 * sequence of floats): the active terms (a > 0) sorted down by (a, term) as Python sorts
 * the pairs (ties: the higher term first), then per term, with a = min(act, 1), its
 * interval (bisect_left), x = (a - lower) * inv and the Horner forms of the differences of
 * the subset's coefficients with and without the term, summed in that order. */
static PyObject *py_centroid_row(PyObject *mod, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 2) {
        PyErr_SetString(PyExc_TypeError, "centroid_row: expected (table, acts)");
        return NULL;
    }
    const RowTable *tb = PyCapsule_GetPointer(args[0], "fuzzynav.fuzzy._cfuzzy.RowTable");
    if (!tb) return NULL;
    PyObject *seq = PySequence_Fast(args[1], "acts: expected a sequence of floats");
    if (!seq) return NULL;
    if (PySequence_Fast_GET_SIZE(seq) != tb->n_terms) {
        PyErr_Format(PyExc_ValueError, "acts: expected %zd activations, got %zd",
                     tb->n_terms, PySequence_Fast_GET_SIZE(seq));
        Py_DECREF(seq);
        return NULL;
    }
    PyObject **items = PySequence_Fast_ITEMS(seq);
    double val[MAX_TERMS];
    int ord[MAX_TERMS], n_active = 0;
    for (int t = 0; t < tb->n_terms; t++) {
        const double a = PyFloat_AsDouble(items[t]);
        if (a == -1.0 && PyErr_Occurred()) {
            Py_DECREF(seq);
            return NULL;
        }
        if (!(a > 0.0)) continue;
        int j = n_active++;              /* insertion: down by a, then by term */
        while (j > 0 && (val[j - 1] < a || (val[j - 1] == a && ord[j - 1] < t))) {
            val[j] = val[j - 1];
            ord[j] = ord[j - 1];
            j--;
        }
        val[j] = a;
        ord[j] = t;
    }
    Py_DECREF(seq);
    const Py_ssize_t nb = tb->n_breaks;
    double den = 0.0, num = 0.0;
    Py_ssize_t subset = 0;
    for (int j = 0; j < n_active; j++) {
        const double a = val[j] < 1.0 ? val[j] : 1.0;      /* Python's min(act, 1.0) */
        Py_ssize_t lo = 0, hi = nb;                         /* bisect_left(breaks, a) */
        while (lo < hi) {
            const Py_ssize_t mid = (lo + hi) / 2;
            if (tb->breaks[mid] < a) lo = mid + 1; else hi = mid;
        }
        const Py_ssize_t i = lo < nb ? lo : nb - 1;
        const Py_ssize_t with = subset | (Py_ssize_t)1 << ord[j];
        const double *c1 = tb->coef + (with * nb + i) * 8, *c0 = tb->coef + (subset * nb + i) * 8;
        double d[8];
        for (int m = 0; m < 8; m++) d[m] = c1[m] - c0[m];   /* `ExactCentroid._row` */
        const double x = (a - tb->lower[i]) * tb->inv[i];
        den += d[0] + x * (d[1] + x * d[2]);
        num += d[4] + x * (d[5] + x * (d[6] + x * d[7]));
        subset = with;
    }
    return Py_BuildValue("(dd)", den, num);
}

static PyMethodDef methods[] = {
    {"centroid_batch", py_centroid_batch, METH_VARARGS,
     "ExactCentroid.batch (tabulated) row by row: the same bits."},
    {"row_table", py_row_table, METH_VARARGS, "The tables of centroid_row, copied."},
    {"centroid_row", (PyCFunction)(void (*)(void))py_centroid_row, METH_FASTCALL,
     "ExactCentroid.scalar for one row: the same bits."},
    {"front_batch", py_front_batch, METH_VARARGS,
     "Literals, strengths, strongest rule and activations of a float max-min batch."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_cfuzzy",
    "The compiled kernel of the float max-min batch (fuzzynav/fuzzy/_cfuzzy.c).",
    -1, methods,
};

PyMODINIT_FUNC PyInit__cfuzzy(void) { return PyModule_Create(&module); }
