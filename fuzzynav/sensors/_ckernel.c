/* The compiled ray-casting kernel: the algorithm of _kernel.py in one call a pose.
 *
 * _kernel.py (numpy) is the reference; this file casts the same fan against the same
 * wall tables with the same steps:
 *
 *   1. vertices into the platform frame (z = (v - c) * exp(-i psi)), their bearing bins;
 *   2. per segment: back-face / junction culling and the arc orientation from
 *      w = Im(e * conj(c)), hence a contiguous range of candidate entries of the fan;
 *   3. each candidate (segment, ray) pair intersected in closed form in the ray's frame,
 *      each ray keeping its nearest hit (and, with specular loss, whether that hit is
 *      grazing).
 *
 * Arithmetic is plain IEEE double, written out (no complex type) and compiled without
 * contraction to FMA (-ffp-contract=off), so a pose gives the same bits whatever the CPU
 * offers; only atan2, cos and sin come from the platform's maths library. numpy may fuse
 * multiply-adds where the CPU has them, so the two kernels agree to rounding (~1e-15 m),
 * not bit for bit (a run's summary says which one cast).
 *
 * Tables are copied into the objects at construction (sizes bounded, formats checked),
 * so a cast touches no Python object but its pose and output buffers; Fan and Walls are
 * immutable after that and each cast has its own scratch memory. Every index read from
 * a table is checked when the table is built; bins computed at cast time are clamped, so
 * no input reads out of bounds.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

/* a segment end within SIDE_TOL * (1 m + |x| + |y| of the segment's ends in the platform
 * frame) of a ray's line is on it: a ray through a vertex hits it despite rounding */
#define SIDE_TOL 0x1p-46
#define PARALLEL 1e-9   /* |sin| between ray and edge below which the edge runs along it */
#define TILES 3         /* bins offset into [0.5, 2.5) * n_bins, as in _tables.py */
#define MAX_ITEMS ((Py_ssize_t)1 << 28) /* table sizes: far above any world, no overflow */
#define HALF_TURN 3.14159265358979323846 /* [rad] */

/* ------------------------------------------------------------------ Fan */

typedef struct {
    PyObject_HEAD
    Py_ssize_t n_bins, n_rays, n_entries;
    double scale;          /* [bins/rad] */
    double pad_lo, pad_hi; /* offsets of the lower and upper padded bin */
    int64_t *offsets;      /* (TILES * n_bins + 1) */
    int64_t *rays;         /* (n_entries) */
    int64_t *count_of;     /* (2 * n_bins + 2) */
    double *frame;         /* (n_entries, 4): Re, Im of exp(-i heading); origin x, y */
} FanObject;

static void fan_dealloc(FanObject *self) {
    PyMem_Free(self->offsets);
    PyMem_Free(self->rays);
    PyMem_Free(self->count_of);
    PyMem_Free(self->frame);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Does a buffer's struct format describe `kind` items: 'i' int64, 'd' double, 'Z' complex? */
static int format_is(const Py_buffer *view, char kind) {
    const char *f = view->format ? view->format : "B";
    if (*f == '=' || *f == '@' || *f == '<') f++; /* native order on the machines we build */
    if (kind == 'i') return view->itemsize == 8 && (!strcmp(f, "l") || !strcmp(f, "q"));
    if (kind == 'd') return view->itemsize == 8 && !strcmp(f, "d");
    return view->itemsize == 16 && !strcmp(f, "Zd");
}

/* Copy a contiguous buffer of `count` items of kind `kind` (see format_is), or set an error. */
static void *copy_buffer(PyObject *obj, Py_ssize_t count, char kind, const char *name) {
    const Py_ssize_t itemsize = kind == 'Z' ? 16 : 8;
    if (count < 0 || count > MAX_ITEMS) {
        PyErr_Format(PyExc_ValueError, "%s: expected 0 to %zd items, got %zd", name,
                     MAX_ITEMS, count);
        return NULL;
    }
    Py_buffer view;
    if (PyObject_GetBuffer(obj, &view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) return NULL;
    void *out = NULL;
    if (!format_is(&view, kind)) {
        PyErr_Format(PyExc_ValueError, "%s: expected %s values", name,
                     kind == 'i' ? "int64" : kind == 'd' ? "float64" : "complex128");
    } else if (view.len != count * itemsize) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd bytes, got %zd", name,
                     count * itemsize, view.len);
    } else {
        out = PyMem_Malloc(count > 0 ? (size_t)(count * itemsize) : 1);
        if (out == NULL) PyErr_NoMemory();
        else memcpy(out, view.buf, (size_t)(count * itemsize));
    }
    PyBuffer_Release(&view);
    return out;
}

static int fan_check(FanObject *f) {
    Py_ssize_t n_off = TILES * f->n_bins + 1;
    if (f->offsets[0] != 0 || f->offsets[n_off - 1] != f->n_entries) goto bad;
    for (Py_ssize_t i = 1; i < n_off; i++)
        if (f->offsets[i] < f->offsets[i - 1]) goto bad;
    for (Py_ssize_t j = 0; j < f->n_entries; j++)
        if (f->rays[j] < 0 || f->rays[j] >= f->n_rays) goto bad;
    for (Py_ssize_t d = 0; d < 2 * f->n_bins + 2; d++)
        if (f->count_of[d] < 1 || f->count_of[d] > f->n_bins) goto bad;
    /* the padded bins of any bearing must land in the tiled range (see frame_vertices) */
    const double nb = (double)f->n_bins;
    const int scale_ok = f->scale > 0.0 && f->scale * HALF_TURN <= 0.5 * nb * (1.0 + 1e-12);
    const int lo_ok = f->pad_lo > 0.5 * nb && f->pad_lo <= nb;
    const int hi_ok = f->pad_hi >= 2.0 * nb && f->pad_hi < 2.0 * nb + 0.5;
    if (!(scale_ok && lo_ok && hi_ok)) goto bad;
    return 0;
bad:
    PyErr_SetString(PyExc_ValueError, "Fan: inconsistent tables");
    return -1;
}

/* Fan(n_bins, n_rays, n_entries, scale, pad_lo, pad_hi, offsets, rays, count_of, frame) */
static PyObject *fan_new(PyTypeObject *type, PyObject *args, PyObject *kwds) {
    Py_ssize_t n_bins, n_rays, n_entries;
    double scale, pad_lo, pad_hi;
    PyObject *offsets, *rays, *count_of, *frame;
    if (kwds != NULL && PyDict_GET_SIZE(kwds) > 0) {
        PyErr_SetString(PyExc_TypeError, "Fan takes positional arguments only");
        return NULL;
    }
    if (!PyArg_ParseTuple(args, "nnndddOOOO", &n_bins, &n_rays, &n_entries, &scale,
                          &pad_lo, &pad_hi, &offsets, &rays, &count_of, &frame))
        return NULL;
    if (n_bins < 1 || n_bins > MAX_ITEMS / TILES || n_rays < 1 || n_rays > MAX_ITEMS ||
        n_entries < 0 || n_entries > MAX_ITEMS) {
        PyErr_Format(PyExc_ValueError, "Fan: expected 1 <= n_bins, n_rays and 0 <= n_entries, "
                     "each at most %zd", MAX_ITEMS / TILES);
        return NULL;
    }
    FanObject *self = (FanObject *)type->tp_alloc(type, 0);
    if (self == NULL) return NULL;
    self->n_bins = n_bins;
    self->n_rays = n_rays;
    self->n_entries = n_entries;
    self->scale = scale;
    self->pad_lo = pad_lo;
    self->pad_hi = pad_hi;
    self->offsets = copy_buffer(offsets, TILES * n_bins + 1, 'i', "offsets");
    self->rays = self->offsets ? copy_buffer(rays, n_entries, 'i', "rays") : NULL;
    self->count_of = self->rays ? copy_buffer(count_of, 2 * n_bins + 2, 'i', "count_of")
                                : NULL;
    self->frame = self->count_of ? copy_buffer(frame, 2 * n_entries, 'Z', "frame") : NULL;
    if (self->frame == NULL || fan_check(self) < 0) {
        Py_DECREF(self);
        return NULL;
    }
    return (PyObject *)self;
}

static PyTypeObject FanType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "fuzzynav.sensors._ckernel.Fan",
    .tp_doc = PyDoc_STR("A ray fan's lookup tables (see _tables.FanTables)."),
    .tp_basicsize = sizeof(FanObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = fan_new,
    .tp_dealloc = (destructor)fan_dealloc,
};

/* ------------------------------------------------------------------ Walls */

typedef struct {
    PyObject_HEAD
    Py_ssize_t n;    /* vertices; segment k joins k to k + 1; the last is padding */
    double *vertex;  /* (n, 2) world frame [m] */
    double *edge;    /* (n, 2) world frame [m] */
    double *cross0;  /* (n) */
    double *cull;    /* (n) */
    double *length;  /* (n) [m] */
} WallsObject;

/* One cast's work memory: vertices in the platform frame, their padded bins, and the
 * echo per ray (specular loss). Per call, so the objects stay immutable. */
typedef struct {
    double *z;         /* (n, 2) */
    int64_t *lo, *hi;  /* (n) */
    double *echo;      /* (n_rays) */
} Scratch;

static void walls_dealloc(WallsObject *self) {
    PyMem_Free(self->vertex);
    PyMem_Free(self->edge);
    PyMem_Free(self->cross0);
    PyMem_Free(self->cull);
    PyMem_Free(self->length);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Walls(n, vertices, edges, cross0, cull, length) */
static PyObject *walls_new(PyTypeObject *type, PyObject *args, PyObject *kwds) {
    Py_ssize_t n;
    PyObject *vertices, *edges, *cross0, *cull, *length;
    if (kwds != NULL && PyDict_GET_SIZE(kwds) > 0) {
        PyErr_SetString(PyExc_TypeError, "Walls takes positional arguments only");
        return NULL;
    }
    if (!PyArg_ParseTuple(args, "nOOOOO", &n, &vertices, &edges, &cross0, &cull, &length))
        return NULL;
    if (n < 1 || n > MAX_ITEMS) {
        PyErr_Format(PyExc_ValueError, "Walls: expected 1 <= n <= %zd", MAX_ITEMS);
        return NULL;
    }
    WallsObject *self = (WallsObject *)type->tp_alloc(type, 0);
    if (self == NULL) return NULL;
    self->n = n;
    self->vertex = copy_buffer(vertices, n, 'Z', "vertices");
    self->edge = self->vertex ? copy_buffer(edges, n, 'Z', "edges") : NULL;
    self->cross0 = self->edge ? copy_buffer(cross0, n, 'd', "cross0") : NULL;
    self->cull = self->cross0 ? copy_buffer(cull, n, 'd', "cull") : NULL;
    self->length = self->cull ? copy_buffer(length, n, 'd', "length") : NULL;
    if (self->length == NULL) {
        Py_DECREF(self);
        return NULL;
    }
    return (PyObject *)self;
}

static PyTypeObject WallsType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "fuzzynav.sensors._ckernel.Walls",
    .tp_doc = PyDoc_STR("A chain of wall segments (see _tables.WallTables)."),
    .tp_basicsize = sizeof(WallsObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = walls_new,
    .tp_dealloc = (destructor)walls_dealloc,
};

/* ------------------------------------------------------------------ the cast */

/* The vertices a cast sees: every vertex of the Walls (idx NULL), or a cell's list of
 * indices into them (runs of consecutive indices; two entries that are not consecutive
 * join two runs: a junction, never a wall). */
typedef struct {
    Py_ssize_t n;        /* vertices seen */
    const int32_t *idx;  /* (n) or NULL */
} View;

static inline Py_ssize_t vertex_of(const View *v, Py_ssize_t k) {
    return v->idx ? (Py_ssize_t)v->idx[k] : k;
}

/* Vertices into the platform frame and their padded bearing bins. */
static void frame_vertices(const FanObject *f, const WallsObject *w, const View *v,
                           Scratch *m, double x, double y, double rc, double rs) {
    const Py_ssize_t nb = f->n_bins;
    for (Py_ssize_t k = 0; k < v->n; k++) {
        const Py_ssize_t g = vertex_of(v, k);
        const double dx = w->vertex[2 * g] - x, dy = w->vertex[2 * g + 1] - y;
        const double zx = dx * rc - dy * rs, zy = dx * rs + dy * rc;
        m->z[2 * k] = zx;
        m->z[2 * k + 1] = zy;
        const double u = atan2(zy, zx) * f->scale; /* [bins] in [-nb/2, nb/2] */
        if (u >= -(double)nb && u <= (double)nb) {
            /* truncation is floor here: the padded values are > 0 */
            m->lo[k] = (int64_t)(u + f->pad_lo);
            m->hi[k] = (int64_t)(u + f->pad_hi);
        } else { /* not a number: every bin (never for a finite pose) */
            m->lo[k] = nb;
            m->hi[k] = 2 * nb - 1;
        }
    }
}

/* Nearest hits of one pose into best[n_rays] (echoes kept apart when min_cos > 0). */
static void cast_pose(const FanObject *f, const WallsObject *w, const View *v, Scratch *m,
                      double x, double y, double psi, double min_cos, double *best) {
    const double rc = cos(psi), rs = -sin(psi); /* exp(-i psi) */
    double *echo = min_cos > 0.0 ? m->echo : NULL;
    for (Py_ssize_t r = 0; r < f->n_rays; r++) best[r] = INFINITY;
    if (echo != NULL)
        for (Py_ssize_t r = 0; r < f->n_rays; r++) echo[r] = INFINITY;
    frame_vertices(f, w, v, m, x, y, rc, rs);
    const Py_ssize_t nb = f->n_bins, last_bin = TILES * nb;
    for (Py_ssize_t k = 0; k + 1 < v->n; k++) {
        const Py_ssize_t g = vertex_of(v, k); /* the segment in the Walls */
        if (vertex_of(v, k + 1) != g + 1) continue; /* a junction between two runs */
        /* w = Im(e * conj(c)): culling and orientation from the centre alone */
        const double ex = w->edge[2 * g], ey = w->edge[2 * g + 1];
        const double wk = ex * -y + ey * x;
        if (!(wk < w->cull[g])) continue; /* back face or junction */
        const int ccw = wk < w->cross0[g];
        const int64_t first = ccw ? m->lo[k] : m->lo[k + 1];
        const int64_t upper = ccw ? m->hi[k + 1] : m->hi[k];
        const int64_t d = upper - first;
        int64_t stop = first + (d >= 0 && d < 2 * nb + 2 ? f->count_of[d] : nb);
        if (first < 0 || first >= last_bin) continue; /* never: bins lie in [nb/2-1, 1.5nb] */
        if (stop > last_bin) stop = last_bin;
        const double ax0 = m->z[2 * k], ay0 = m->z[2 * k + 1];
        const double bx0 = m->z[2 * k + 2] - ax0, by0 = m->z[2 * k + 3] - ay0;
        const double graze = min_cos * w->length[g];
        const double tol = ((fabs(ax0) + fabs(ay0)) +
                            (fabs(m->z[2 * k + 2]) + fabs(m->z[2 * k + 3])) + 1.0) * SIDE_TOL;
        for (int64_t j = f->offsets[first]; j < f->offsets[stop]; j++) {
            const double *fr = f->frame + 4 * j; /* turn (Re, Im), origin (x, y) */
            const double px = ax0 - fr[2], py = ay0 - fr[3];
            const double ar = px * fr[0] - py * fr[1], ai = px * fr[1] + py * fr[0];
            const double br = bx0 * fr[0] - by0 * fr[1], bi = bx0 * fr[1] + by0 * fr[0];
            /* an edge along the ray (to rounding) gives t = 0/0-like noise: its near end is
             * the neighbouring edge's vertex, which that edge reports */
            if (!(fabs(bi) > PARALLEL * fabs(br))) continue;
            double t = ai * br;
            t /= bi;
            t = ar - t; /* where the segment crosses the ray's line */
            /* clamped to the segment's extent along the ray (NaN stays NaN, as in numpy):
             * an end within tol of the line reads as that end, not as the extended line */
            const double ex_ = ar + br;
            const double lo = ar < ex_ ? ar : ex_, hi = ar < ex_ ? ex_ : ar;
            t = t < lo ? lo : t;
            t = t > hi ? hi : t;
            const double ey_ = ai + bi; /* ends on both sides, or the nearer within tol */
            const double near = ai < ey_ ? ai : ey_, far = ai < ey_ ? ey_ : ai;
            if (!(near <= tol && far >= -tol && t >= 0.0)) continue;
            const int64_t ray = f->rays[j];
            if (t < best[ray]) best[ray] = t;
            if (echo != NULL && !(fabs(bi) < graze) && t < echo[ray]) echo[ray] = t;
        }
    }
    if (echo != NULL) /* a ray echoes only if its nearest surface is not grazed */
        for (Py_ssize_t r = 0; r < f->n_rays; r++)
            best[r] = echo[r] == best[r] ? best[r] : INFINITY;
}

static void scratch_free(Scratch *m) {
    PyMem_Free(m->z);
    PyMem_Free(m->lo);
    PyMem_Free(m->hi);
    PyMem_Free(m->echo);
}

static int scratch_alloc(Scratch *m, const FanObject *f, Py_ssize_t n) {
    m->z = PyMem_Malloc((size_t)(2 * n + 2) * sizeof(double));
    m->lo = PyMem_Malloc((size_t)(n + 1) * sizeof(int64_t));
    m->hi = PyMem_Malloc((size_t)(n + 1) * sizeof(int64_t));
    m->echo = PyMem_Malloc((size_t)f->n_rays * sizeof(double));
    if (m->z && m->lo && m->hi && m->echo) return 0;
    scratch_free(m);
    PyErr_NoMemory();
    return -1;
}

static int get_out(PyObject *obj, Py_buffer *view, Py_ssize_t count) {
    if (PyObject_GetBuffer(obj, view, PyBUF_C_CONTIGUOUS | PyBUF_WRITABLE | PyBUF_FORMAT) < 0)
        return -1;
    if (!format_is(view, 'd') || view->len != count * (Py_ssize_t)sizeof(double)) {
        PyErr_Format(PyExc_ValueError, "out: expected %zd float64 values", count);
        PyBuffer_Release(view);
        return -1;
    }
    return 0;
}

/* The optional vertex list (int32, every index in [0, n)) into v; buf holds it (release). */
static int get_view(PyObject *obj, const WallsObject *w, View *v, Py_buffer *buf) {
    buf->obj = NULL;
    v->n = w->n;
    v->idx = NULL;
    if (obj == NULL || obj == Py_None) return 0;
    if (PyObject_GetBuffer(obj, buf, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) return -1;
    const char *fmt = buf->format ? buf->format : "B";
    if (*fmt == '=' || *fmt == '@' || *fmt == '<') fmt++;
    if (buf->itemsize != 4 || strcmp(fmt, "i") != 0) {
        PyErr_SetString(PyExc_ValueError, "vertices: expected int32 values");
        goto bad;
    }
    v->n = buf->len / 4;
    v->idx = buf->buf;
    for (Py_ssize_t k = 0; k < v->n; k++)
        if (v->idx[k] < 0 || v->idx[k] >= w->n) {
            PyErr_Format(PyExc_ValueError, "vertices: expected indices in [0, %zd)", w->n);
            goto bad;
        }
    return 0;
bad:
    PyBuffer_Release(buf);
    buf->obj = NULL;
    return -1;
}

static void release(Py_buffer *buf) {
    if (buf->obj != NULL) PyBuffer_Release(buf);
}

static int check_args(PyObject *const *args, Py_ssize_t nargs, Py_ssize_t want) {
    if (nargs != want && nargs != want + 1) {
        PyErr_Format(PyExc_TypeError, "expected %zd arguments, got %zd", want, nargs);
        return -1;
    }
    if (!PyObject_TypeCheck(args[0], &FanType) || !PyObject_TypeCheck(args[1], &WallsType)) {
        PyErr_SetString(PyExc_TypeError, "expected a Fan and a Walls");
        return -1;
    }
    return 0;
}

/* cast(fan, walls, x, y, psi, min_cos, out[, vertices]): first hits of one pose into out */
static PyObject *py_cast(PyObject *mod, PyObject *const *args, Py_ssize_t nargs) {
    (void)mod;
    if (check_args(args, nargs, 7) < 0) return NULL;
    const FanObject *f = (FanObject *)args[0];
    const WallsObject *w = (WallsObject *)args[1];
    double v[4];
    for (int i = 0; i < 4; i++) {
        v[i] = PyFloat_AsDouble(args[2 + i]);
        if (v[i] == -1.0 && PyErr_Occurred()) return NULL;
    }
    View view;
    Py_buffer out, idx;
    if (get_view(nargs > 7 ? args[7] : NULL, w, &view, &idx) < 0) return NULL;
    if (get_out(args[6], &out, f->n_rays) < 0) {
        release(&idx);
        return NULL;
    }
    Scratch m;
    if (scratch_alloc(&m, f, view.n) < 0) {
        PyBuffer_Release(&out);
        release(&idx);
        return NULL;
    }
    cast_pose(f, w, &view, &m, v[0], v[1], v[2], v[3], (double *)out.buf);
    scratch_free(&m);
    PyBuffer_Release(&out);
    release(&idx);
    Py_RETURN_NONE;
}

/* cast_many(fan, walls, poses (P, 3), min_cos, out (P, n_rays)[, vertices]) */
static PyObject *py_cast_many(PyObject *mod, PyObject *const *args, Py_ssize_t nargs) {
    (void)mod;
    if (check_args(args, nargs, 5) < 0) return NULL;
    const FanObject *f = (FanObject *)args[0];
    const WallsObject *w = (WallsObject *)args[1];
    const double min_cos = PyFloat_AsDouble(args[3]);
    if (min_cos == -1.0 && PyErr_Occurred()) return NULL;
    View view;
    Py_buffer poses, out, idx;
    if (get_view(nargs > 5 ? args[5] : NULL, w, &view, &idx) < 0) return NULL;
    if (PyObject_GetBuffer(args[2], &poses, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) {
        release(&idx);
        return NULL;
    }
    const Py_ssize_t n_poses = poses.len / (Py_ssize_t)(3 * sizeof(double));
    if (!format_is(&poses, 'd') || poses.len != n_poses * (Py_ssize_t)(3 * sizeof(double)) ||
        n_poses > PY_SSIZE_T_MAX / (Py_ssize_t)sizeof(double) / f->n_rays) {
        PyErr_SetString(PyExc_ValueError, "poses: expected (P, 3) float64 values");
        PyBuffer_Release(&poses);
        release(&idx);
        return NULL;
    }
    if (get_out(args[4], &out, n_poses * f->n_rays) < 0) {
        PyBuffer_Release(&poses);
        release(&idx);
        return NULL;
    }
    Scratch m;
    if (scratch_alloc(&m, f, view.n) < 0) {
        PyBuffer_Release(&poses);
        PyBuffer_Release(&out);
        release(&idx);
        return NULL;
    }
    const double *p = poses.buf;
    double *o = out.buf;
    for (Py_ssize_t i = 0; i < n_poses; i++)
        cast_pose(f, w, &view, &m, p[3 * i], p[3 * i + 1], p[3 * i + 2], min_cos,
                  o + i * f->n_rays);
    scratch_free(&m);
    PyBuffer_Release(&poses);
    PyBuffer_Release(&out);
    release(&idx);
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"cast", (PyCFunction)(void (*)(void))py_cast, METH_FASTCALL,
     PyDoc_STR("cast(fan, walls, x, y, psi, min_cos, out[, vertices]): first hits of one "
               "pose (vertices: int32 indices of the vertices seen, default all).")},
    {"cast_many", (PyCFunction)(void (*)(void))py_cast_many, METH_FASTCALL,
     PyDoc_STR("cast_many(fan, walls, poses, min_cos, out[, vertices]): first hits of "
               "poses (P, 3).")},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_ckernel",
    PyDoc_STR("The compiled ray-casting kernel (reference: fuzzynav.sensors._kernel)."), -1,
    methods,
};

PyMODINIT_FUNC PyInit__ckernel(void) {
    if (PyType_Ready(&FanType) < 0 || PyType_Ready(&WallsType) < 0) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL) return NULL;
    if (PyModule_AddObjectRef(m, "Fan", (PyObject *)&FanType) < 0 ||
        PyModule_AddObjectRef(m, "Walls", (PyObject *)&WallsType) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
