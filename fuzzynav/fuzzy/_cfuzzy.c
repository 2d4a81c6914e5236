/* The compiled kernel of the float max-min batch (optional).
 *
 * exact.py holds the numpy version, the reference: `ExactCentroid.batch` in its tabulated
 * case. This loop computes the same values with the same operations in the same order,
 * row by row instead of column by column, so no (rows, terms) temporaries are made (their
 * page faults were most of the batch's time): the stable descending sort of the
 * activations (numpy's argsort of -a, kind="stable"), the break interval (searchsorted
 * "left": the count of breaks below a), x = (a - lower[i]) * inv[i], the Horner forms of
 * G and H, and numpy's pairwise summation of the (n_cols) differences per row (numpy's
 * `add.reduce` along a contiguous axis: a plain loop from 0.0 below 8 items, else 8
 * accumulators in blocks of <= 128, halves above), plain IEEE double compiled without
 * contraction to FMA (-ffp-contract=off): the same bits (tests/fuzzy/test_cfuzzy.py).
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>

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

static PyMethodDef methods[] = {
    {"centroid_batch", py_centroid_batch, METH_VARARGS,
     "ExactCentroid.batch (tabulated) row by row: the same bits."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_cfuzzy",
    "The compiled kernel of the float max-min batch (fuzzynav/fuzzy/_cfuzzy.c).",
    -1, methods,
};

PyMODINIT_FUNC PyInit__cfuzzy(void) { return PyModule_Create(&module); }
