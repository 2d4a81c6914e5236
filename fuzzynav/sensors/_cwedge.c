/* The compiled wedge (honest cone) echo model: the algorithm of _wedge.py, one call a pose.
 *
 * _wedge.py (numpy) is the reference and defines the model; this file computes the same
 * nearest echo of each transducer, only faster:
 *
 *   - a wall is tested only by the transducers whose wedge can reach its bearing arc as
 *     seen from the platform centre (a radial transducer's wedge covers exactly the
 *     bearings axis +- half-angle), and a wall with the whole ring on its obstacle side is
 *     skipped (it faces away from every transducer);
 *   - a corner is tested only by the transducers whose wedge covers its bearing;
 *   - the line of sight of the nearest echo source is checked only when something of the
 *     walls lies nearer inside the wedge (else nothing can block it), and only against the
 *     walls found in that wedge; a blocked source gives way to the next nearest;
 *   - walls and corners beyond `reach` of the centre are skipped (their echoes would read
 *     beyond the maximum range: no echo either way).
 *
 * Plain IEEE double, compiled without contraction (-ffp-contract=off). Tables are copied
 * into the object at construction; a cast touches no Python object but its buffers.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#define SEEN_TOL 1e-9 /* as _wedge.SEEN_TOL */
#define MAX_ITEMS ((Py_ssize_t)1 << 28)
#define TWO_PI 6.283185307179586476925

typedef struct { double x, y; } V2;

static inline V2 v2(double x, double y) { V2 r = {x, y}; return r; }
static inline V2 sub(V2 a, V2 b) { return v2(a.x - b.x, a.y - b.y); }
/* a * conj(u): a in the frame whose +x is the unit vector u */
static inline V2 into(V2 a, V2 u) { return v2(a.x * u.x + a.y * u.y, a.y * u.x - a.x * u.y); }
static inline double cross(V2 a, V2 b) { return a.x * b.y - a.y * b.x; }

typedef struct {
    PyObject_HEAD
    Py_ssize_t n_walls, n_corners;
    double *start, *edge;             /* (S, 2) */
    double *vertex, *in, *out, *turn; /* (V, 2), (V, 2), (V, 2), (V) */
    int64_t *corner_at;               /* (S): the corner at each wall's start, or -1 */
} WedgeWallsObject;

static void walls_dealloc(WedgeWallsObject *self) {
    PyMem_Free(self->start);
    PyMem_Free(self->edge);
    PyMem_Free(self->vertex);
    PyMem_Free(self->in);
    PyMem_Free(self->out);
    PyMem_Free(self->turn);
    PyMem_Free(self->corner_at);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Copy a C-contiguous buffer of `count` complex128 ('Z') or float64 ('d') items. */
static void *copy_buffer(PyObject *obj, Py_ssize_t count, char kind, const char *name) {
    const Py_ssize_t itemsize = kind == 'Z' ? 16 : 8;
    Py_buffer view;
    if (PyObject_GetBuffer(obj, &view, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) return NULL;
    const char *f = view.format ? view.format : "B";
    if (*f == '=' || *f == '@' || *f == '<') f++;
    const int ok = kind == 'Z'   ? (view.itemsize == 16 && !strcmp(f, "Zd"))
                   : kind == 'q' ? (view.itemsize == 8 && (!strcmp(f, "l") || !strcmp(f, "q")))
                                 : (view.itemsize == 8 && !strcmp(f, "d"));
    void *out = NULL;
    if (!ok || view.len != count * itemsize) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd %s values", name, count,
                     kind == 'Z' ? "complex128" : kind == 'q' ? "int64" : "float64");
    } else {
        out = PyMem_Malloc(count > 0 ? (size_t)(count * itemsize) : 1);
        if (out == NULL) PyErr_NoMemory();
        else memcpy(out, view.buf, (size_t)(count * itemsize));
    }
    PyBuffer_Release(&view);
    return out;
}

/* WedgeWalls(n_walls, n_corners, start, edge, vertex, incoming, outgoing, turn,
 *            corner_at (int64 (S): the corner whose vertex starts each wall, or -1)) */
static PyObject *walls_new(PyTypeObject *type, PyObject *args, PyObject *kwds) {
    Py_ssize_t s, v;
    PyObject *start, *edge, *vertex, *in, *out, *turn, *corner_at;
    if (kwds != NULL && PyDict_GET_SIZE(kwds) > 0) {
        PyErr_SetString(PyExc_TypeError, "WedgeWalls takes positional arguments only");
        return NULL;
    }
    if (!PyArg_ParseTuple(args, "nnOOOOOOO", &s, &v, &start, &edge, &vertex, &in, &out, &turn,
                          &corner_at))
        return NULL;
    if (s < 0 || s > MAX_ITEMS || v < 0 || v > MAX_ITEMS) {
        PyErr_Format(PyExc_ValueError, "WedgeWalls: expected 0 to %zd walls and corners",
                     MAX_ITEMS);
        return NULL;
    }
    WedgeWallsObject *self = (WedgeWallsObject *)type->tp_alloc(type, 0);
    if (self == NULL) return NULL;
    self->n_walls = s;
    self->n_corners = v;
    self->start = copy_buffer(start, s, 'Z', "start");
    self->edge = self->start ? copy_buffer(edge, s, 'Z', "edge") : NULL;
    self->vertex = self->edge ? copy_buffer(vertex, v, 'Z', "vertex") : NULL;
    self->in = self->vertex ? copy_buffer(in, v, 'Z', "incoming") : NULL;
    self->out = self->in ? copy_buffer(out, v, 'Z', "outgoing") : NULL;
    self->turn = self->out ? copy_buffer(turn, v, 'd', "turn") : NULL;
    self->corner_at = self->turn ? (int64_t *)copy_buffer(corner_at, s, 'q', "corner_at")
                                 : NULL;
    if (self->corner_at == NULL) {
        Py_DECREF(self);
        return NULL;
    }
    for (Py_ssize_t i = 0; i < s; i++) /* every corner index checked once, here */
        if (self->corner_at[i] < -1 || self->corner_at[i] >= v) {
            PyErr_SetString(PyExc_ValueError, "corner_at: expected -1 or corner indices");
            Py_DECREF(self);
            return NULL;
        }
    return (PyObject *)self;
}

static PyTypeObject WedgeWallsType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "fuzzynav.sensors._cwedge.WedgeWalls",
    .tp_doc = PyDoc_STR("Walls and corners for the wedge model (see _wedge.WedgeWalls)."),
    .tp_basicsize = sizeof(WedgeWallsObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_new = walls_new,
    .tp_dealloc = (destructor)walls_dealloc,
};

/* ------------------------------------------------------------------ the model */

typedef struct {
    double half, tan_h, edge_range, min_turn, near, reach;
    int diffuse;
} Params;

typedef struct {  /* one cast: the transducers read, in the world frame */
    Py_ssize_t n_ring, n_read;
    const int64_t *members;  /* (n_read) ring indices */
    int64_t *slot;           /* (n_ring): position in members, or -1 */
    V2 *o, *u;               /* (n_read + 1) origins and unit axes; o[n_read]: the centre */
    double spacing;          /* [rad] between ring neighbours */
    double ring_radius, psi;
} Ring;

typedef struct { int32_t k; double d; V2 pt; } Candidate;  /* an echo source for k */
typedef struct { int32_t k, wall; } Occluder;              /* a wall in k's wedge */

typedef struct {  /* growable lists, reused pose after pose */
    Candidate *cand;
    Occluder *occ;
    Py_ssize_t n_cand, cap_cand, n_occ, cap_occ;
    double *near;        /* (n_read) nearest point of the walls in each wedge */
    double *best;        /* (n_read) */
    Py_ssize_t *first;   /* (n_read + 1) bucket starts, then */
    Py_ssize_t *order;   /* candidates by transducer */
    Py_ssize_t *ofirst;  /* (n_read + 1) */
    Py_ssize_t *oorder;  /* occluders by transducer */
    Py_ssize_t cap_order, cap_oorder;
    int failed;
} Lists;

static int grow(void **data, Py_ssize_t *cap, Py_ssize_t need, size_t item) {
    if (need <= *cap) return 0;
    Py_ssize_t cap2 = *cap ? 2 * *cap : 256;
    while (cap2 < need) cap2 *= 2;
    void *p = PyMem_Realloc(*data, (size_t)cap2 * item);
    if (p == NULL) return -1;
    *data = p;
    *cap = cap2;
    return 0;
}

static inline void add_candidate(Lists *l, Py_ssize_t k, double d, V2 pt) {
    if (grow((void **)&l->cand, &l->cap_cand, l->n_cand + 1, sizeof(Candidate)) < 0) {
        l->failed = 1;
        return;
    }
    Candidate c = {(int32_t)k, d, pt};
    l->cand[l->n_cand++] = c;
}

static inline void add_occluder(Lists *l, Py_ssize_t k, Py_ssize_t wall) {
    if (grow((void **)&l->occ, &l->cap_occ, l->n_occ + 1, sizeof(Occluder)) < 0) {
        l->failed = 1;
        return;
    }
    Occluder o = {(int32_t)k, (int32_t)wall};
    l->occ[l->n_occ++] = o;
}

static inline int in_wedge(V2 q, double tan_h) { return q.x > 0.0 && fabs(q.y) <= tan_h * q.x; }
static inline double norm(V2 a) { return sqrt(a.x * a.x + a.y * a.y); }

/* Nearest point of a + s b (s in [0, 1]) inside |y| <= tan_h x: its distance, or +inf. */
static double nearest_in_wedge(V2 a, V2 b, double tan_h) {
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 2; k++) {
        const double sign = k == 0 ? 1.0 : -1.0;
        const double g0 = tan_h * a.x + sign * a.y, dg = tan_h * b.x + sign * b.y;
        const double root = -g0 / dg;
        if (dg > 0.0) lo = root > lo ? root : lo;
        else if (dg < 0.0) hi = root < hi ? root : hi;
        else if (g0 < 0.0) hi = -1.0;
    }
    if (!(hi >= lo)) return INFINITY;
    double s = -(a.x * b.x + a.y * b.y) / (b.x * b.x + b.y * b.y);
    if (s != s) s = 0.0;
    s = s < lo ? lo : (s > hi ? hi : s);
    return norm(v2(a.x + s * b.x, a.y + s * b.y));
}

/* atan2 to within 0.0039 rad (|atan z - (pi/4 z + 0.273 z (1 - |z|))| <= 0.0038 on
 * [-1, 1]): bearings only choose which transducers test a wall, with BEARING_PAD of
 * slack, never a reading. */
#define BEARING_PAD 0.01
static inline double rough_atan2(double y, double x) {
    const double ax = fabs(x), ay = fabs(y);
    if (ax == 0.0 && ay == 0.0) return 0.0;
    const int swap = ay > ax;
    const double z = swap ? ax / ay : ay / ax; /* in [0, 1] */
    double a = z * (0.7853981633974483 + 0.273 * (1.0 - z));
    if (swap) a = 1.5707963267948966 - a;
    if (x < 0.0) a = 3.141592653589793 - a;
    return y < 0.0 ? -a : a;
}

/* Run `body` with k = each read transducer whose axis lies within half of the bearing arc
 * [b0, b1] (platform frame, b0 <= b1 < b0 + 2 pi): those whose wedge reaches the arc. */
#define FOR_RING(r, b0, b1, half, k, body)                                              \
    do {                                                                                \
        int64_t k0_ = (int64_t)ceil(((b0) - (half) - BEARING_PAD) / (r)->spacing);      \
        int64_t k1_ = (int64_t)floor(((b1) + (half) + BEARING_PAD) / (r)->spacing);     \
        if (k1_ - k0_ >= (r)->n_ring) { k0_ = 0; k1_ = (r)->n_ring - 1; }               \
        for (int64_t kk_ = k0_; kk_ <= k1_; kk_++) {                                    \
            int64_t m_ = kk_ % (r)->n_ring;                                             \
            if (m_ < 0) m_ += (r)->n_ring;                                              \
            const int64_t k = (r)->slot[m_];                                            \
            if (k >= 0) { body }                                                        \
        }                                                                               \
    } while (0)

/* One wall against transducer k: nearest point in the wedge, occluder, plane echo. */
static void wall_pair(const Params *p, const Ring *r, Py_ssize_t k, Py_ssize_t i, V2 s0, V2 e,
                      Lists *l) {
    const V2 a = into(sub(s0, r->o[k]), r->u[k]), b = into(e, r->u[k]);
    if (!(cross(a, b) > 0.0)) return; /* the transducer is on its obstacle side */
    const double d_near = nearest_in_wedge(a, b, p->tan_h);
    if (!(d_near < INFINITY)) return; /* misses the wedge */
    if (d_near < l->near[k]) l->near[k] = d_near;
    if (p->diffuse) {
        if (d_near >= p->near && d_near < l->best[k]) l->best[k] = d_near;
        return;
    }
    add_occluder(l, k, i);
    const double s = -(a.x * b.x + a.y * b.y) / (b.x * b.x + b.y * b.y);
    if (!(s >= 0.0 && s <= 1.0)) return;
    const V2 foot = v2(a.x + s * b.x, a.y + s * b.y);
    if (!in_wedge(foot, p->tan_h)) return;
    const double d = norm(foot);
    if (d >= p->near) add_candidate(l, k, d, v2(s0.x + s * e.x, s0.y + s * e.y));
}

/* One corner against transducer k. */
static void corner_pair(const Params *p, const Ring *r, Py_ssize_t k, V2 v, V2 in, V2 out,
                        double turn, Lists *l) {
    const V2 to_o = sub(r->o[k], v);
    const int left_in = cross(in, to_o) > 0.0, left_out = cross(out, to_o) > 0.0;
    const V2 q = into(sub(v, r->o[k]), r->u[k]);
    const double d = norm(q);
    int echo; /* turn > 0: concave corner; < 0: convex vertex (|turn| >= min_turn here) */
    if (turn > 0.0) echo = left_in && left_out;
    else if (turn < 0.0) echo = (left_in || left_out) && d <= p->edge_range;
    else return;
    if (echo && in_wedge(q, p->tan_h) && d >= p->near) add_candidate(l, k, d, v);
}

static inline V2 to_platform(V2 d, double rc, double rs) {
    return v2(d.x * rc + d.y * rs, d.y * rc - d.x * rs);
}

/* Every wall and corner against the transducers whose wedge reaches it. Corner i is the
 * start of wall corner_wall[i] (WedgeWalls.corner_of in the walls' numbering): the wall
 * loop handles it, one bearing for both. */
static void gather(const WedgeWallsObject *w, const Params *p, const Ring *r, Lists *l) {
    const double rc = cos(r->psi), rs = sin(r->psi), reach2 = p->reach * p->reach;
    const V2 c = r->o[r->n_read];
    const int corners = !p->diffuse;
    for (Py_ssize_t i = 0; i < w->n_walls; i++) {
        const V2 s0 = v2(w->start[2 * i], w->start[2 * i + 1]);
        const V2 e = v2(w->edge[2 * i], w->edge[2 * i + 1]);
        const V2 d0 = sub(s0, c);
        const int64_t ci = corners ? w->corner_at[i] : -1;
        const int corner = ci >= 0 && fabs(w->turn[ci]) >= p->min_turn &&
                           d0.x * d0.x + d0.y * d0.y <= reach2;
        const double ee = e.x * e.x + e.y * e.y, side = cross(d0, e);
        int wall = !(side * side > reach2 * ee || side < -r->ring_radius * sqrt(ee));
        if (wall) { /* its line within reach, facing some of the ring: its nearest point */
            double t = -(d0.x * e.x + d0.y * e.y) / ee;
            t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
            const V2 q = v2(d0.x + t * e.x, d0.y + t * e.y);
            wall = q.x * q.x + q.y * q.y <= reach2;
        }
        if (!wall && !corner) continue;
        const V2 z0 = to_platform(d0, rc, rs);
        const double b0 = rough_atan2(z0.y, z0.x);
        if (corner) {
            const V2 in = v2(w->in[2 * ci], w->in[2 * ci + 1]);
            const V2 out = v2(w->out[2 * ci], w->out[2 * ci + 1]);
            FOR_RING(r, b0, b0, p->half, k, {
                corner_pair(p, r, k, s0, in, out, w->turn[ci], l);
            });
        }
        if (!wall) continue;
        const V2 z1 = to_platform(v2(d0.x + e.x, d0.y + e.y), rc, rs);
        const double turn = remainder(rough_atan2(z1.y, z1.x) - b0, TWO_PI);
        const double lo = turn < 0.0 ? b0 + turn : b0, hi = turn < 0.0 ? b0 : b0 + turn;
        FOR_RING(r, lo, hi, p->half, k, { wall_pair(p, r, k, i, s0, e, l); });
    }
}

/* Does wall i cross the open line of sight from transducer k to pt (distance d)? */
static int blocks(const WedgeWallsObject *w, const Ring *r, Py_ssize_t k, Py_ssize_t i,
                  V2 pt, double d) {
    const V2 dir = v2((pt.x - r->o[k].x) / d, (pt.y - r->o[k].y) / d);
    const V2 a = into(sub(v2(w->start[2 * i], w->start[2 * i + 1]), r->o[k]), dir);
    const V2 b = into(v2(w->edge[2 * i], w->edge[2 * i + 1]), dir);
    const double ey = a.y + b.y;
    const double lo = a.y < ey ? a.y : ey, hi = a.y < ey ? ey : a.y;
    if (!(lo < 0.0 && hi > 0.0)) return 0;
    const double x = a.x - a.y * b.x / b.y;
    return x > SEEN_TOL && x < d - SEEN_TOL * (1.0 + d);
}

/* Bucket `n` items by transducer: first (n_read + 1) starts, order (n) item indices. */
static void bucket(const int32_t *key, size_t stride, Py_ssize_t n, Py_ssize_t n_read,
                   Py_ssize_t *first, Py_ssize_t *order) {
    for (Py_ssize_t k = 0; k <= n_read; k++) first[k] = 0;
    for (Py_ssize_t j = 0; j < n; j++) first[*(const int32_t *)((const char *)key + j * stride) + 1]++;
    for (Py_ssize_t k = 0; k < n_read; k++) first[k + 1] += first[k];
    for (Py_ssize_t j = 0; j < n; j++) {
        const int32_t k = *(const int32_t *)((const char *)key + j * stride);
        order[first[k]++] = j;
    }
    for (Py_ssize_t k = n_read; k > 0; k--) first[k] = first[k - 1];
    first[0] = 0;
}

/* The nearest candidate of transducer k in sight (its bucket of candidates, occluders). */
static double nearest_seen(const WedgeWallsObject *w, const Ring *r, Lists *l, Py_ssize_t k) {
    const Py_ssize_t c0 = l->first[k], c1 = l->first[k + 1];
    const double clear = l->near[k] + SEEN_TOL * (1.0 + l->near[k]);
    double floor_d = -INFINITY;
    for (;;) {
        Py_ssize_t pick = -1;
        double d = INFINITY;
        for (Py_ssize_t j = c0; j < c1; j++) { /* the nearest not yet refused */
            const Candidate *c = l->cand + l->order[j];
            if (c->d > floor_d && c->d < d) {
                d = c->d;
                pick = l->order[j];
            }
        }
        if (pick < 0) return INFINITY;
        if (d <= clear) return d; /* nothing of the walls is nearer in the wedge */
        int seen = 1;
        for (Py_ssize_t j = l->ofirst[k]; j < l->ofirst[k + 1] && seen; j++)
            seen = !blocks(w, r, k, l->occ[l->oorder[j]].wall, l->cand[pick].pt, d);
        if (seen) return d;
        floor_d = d;
    }
}

static int cast_pose(const WedgeWallsObject *w, const Params *p, Ring *r, Lists *l,
                     double *out) {
    l->n_cand = l->n_occ = 0;
    for (Py_ssize_t k = 0; k < r->n_read; k++) {
        l->near[k] = INFINITY;
        l->best[k] = INFINITY;
    }
    gather(w, p, r, l);
    if (l->failed) return -1;
    if (p->diffuse) {
        for (Py_ssize_t k = 0; k < r->n_read; k++) out[k] = l->best[k];
        return 0;
    }
    if (grow((void **)&l->order, &l->cap_order, l->n_cand + 1, sizeof(Py_ssize_t)) < 0 ||
        grow((void **)&l->oorder, &l->cap_oorder, l->n_occ + 1, sizeof(Py_ssize_t)) < 0)
        return -1;
    bucket(&l->cand[0].k, sizeof(Candidate), l->n_cand, r->n_read, l->first, l->order);
    bucket(&l->occ[0].k, sizeof(Occluder), l->n_occ, r->n_read, l->ofirst, l->oorder);
    for (Py_ssize_t k = 0; k < r->n_read; k++) out[k] = nearest_seen(w, r, l, k);
    return 0;
}

static void lists_free(Lists *l) {
    PyMem_Free(l->cand);
    PyMem_Free(l->occ);
    PyMem_Free(l->near);
    PyMem_Free(l->best);
    PyMem_Free(l->first);
    PyMem_Free(l->order);
    PyMem_Free(l->ofirst);
    PyMem_Free(l->oorder);
}

/* The transducers of one pose into r (world frame). */
static void place(Ring *r, double x, double y, double psi) {
    r->psi = psi;
    for (Py_ssize_t k = 0; k < r->n_read; k++) {
        const double angle = psi + (double)r->members[k] * r->spacing;
        r->u[k] = v2(cos(angle), sin(angle));
        r->o[k] = v2(x + r->ring_radius * r->u[k].x, y + r->ring_radius * r->u[k].y);
    }
    r->o[r->n_read] = v2(x, y); /* the centre, after the transducers */
}

static int read_params(PyObject *const *args, Params *p) {
    p->half = PyFloat_AsDouble(args[0]);
    p->edge_range = PyFloat_AsDouble(args[1]);
    p->min_turn = PyFloat_AsDouble(args[2]);
    p->diffuse = PyObject_IsTrue(args[3]);
    p->near = PyFloat_AsDouble(args[4]);
    p->reach = PyFloat_AsDouble(args[5]);
    if (PyErr_Occurred()) return -1;
    if (!(p->half >= 0.0 && p->half < 1.5707963267948966) || !(p->reach > 0.0)) {
        PyErr_SetString(PyExc_ValueError, "expected 0 <= half < pi / 2 and reach > 0");
        return -1;
    }
    p->tan_h = tan(p->half);
    return 0;
}

/* cast(walls, poses (P, 3) float64, ring_radius, n_ring, members (int64), half, edge_range,
 *      min_turn, diffuse, near, reach, out (P, len(members)) float64) */
static PyObject *py_cast(PyObject *mod, PyObject *const *args, Py_ssize_t nargs) {
    (void)mod;
    if (nargs != 12) {
        PyErr_Format(PyExc_TypeError, "expected 12 arguments, got %zd", nargs);
        return NULL;
    }
    if (!PyObject_TypeCheck(args[0], &WedgeWallsType)) {
        PyErr_SetString(PyExc_TypeError, "expected a WedgeWalls");
        return NULL;
    }
    const WedgeWallsObject *w = (WedgeWallsObject *)args[0];
    const double radius = PyFloat_AsDouble(args[2]);
    const Py_ssize_t n_ring = PyLong_AsSsize_t(args[3]);
    Params p;
    if (PyErr_Occurred() || read_params(args + 5, &p) < 0) return NULL;
    if (n_ring < 1 || n_ring > MAX_ITEMS || !isfinite(radius)) {
        PyErr_SetString(PyExc_ValueError, "expected n_ring >= 1 and a finite ring radius");
        return NULL;
    }
    Py_buffer poses, members, out;
    if (PyObject_GetBuffer(args[1], &poses, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0)
        return NULL;
    if (PyObject_GetBuffer(args[4], &members, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) {
        PyBuffer_Release(&poses);
        return NULL;
    }
    if (PyObject_GetBuffer(args[11], &out, PyBUF_C_CONTIGUOUS | PyBUF_WRITABLE | PyBUF_FORMAT)
        < 0) {
        PyBuffer_Release(&poses);
        PyBuffer_Release(&members);
        return NULL;
    }
    PyObject *result = NULL;
    const Py_ssize_t n_read = members.len / 8, n_poses = poses.len / 24;
    Ring r = {n_ring, n_read, members.buf, NULL, NULL, NULL, TWO_PI / (double)n_ring,
              radius, 0.0};
    Lists l;
    memset(&l, 0, sizeof l);
    if (members.itemsize != 8 || n_read * 8 != members.len || n_read > MAX_ITEMS ||
        poses.itemsize != 8 || n_poses * 24 != poses.len || out.itemsize != 8 ||
        n_poses > MAX_ITEMS || out.len != n_poses * n_read * 8) {
        PyErr_SetString(PyExc_ValueError, "expected poses (P, 3) float64, int64 members and "
                        "out (P, members) float64");
        goto done;
    }
    r.slot = PyMem_Malloc((size_t)n_ring * sizeof(int64_t));
    r.o = PyMem_Malloc((size_t)(n_read + 1) * sizeof(V2));
    r.u = PyMem_Malloc((size_t)(n_read + 1) * sizeof(V2));
    l.near = PyMem_Malloc((size_t)(n_read + 1) * sizeof(double));
    l.best = PyMem_Malloc((size_t)(n_read + 1) * sizeof(double));
    l.first = PyMem_Malloc((size_t)(n_read + 2) * sizeof(Py_ssize_t));
    l.ofirst = PyMem_Malloc((size_t)(n_read + 2) * sizeof(Py_ssize_t));
    if (!r.slot || !r.o || !r.u || !l.near || !l.best || !l.first || !l.ofirst) {
        PyErr_NoMemory();
        goto done;
    }
    for (Py_ssize_t m = 0; m < n_ring; m++) r.slot[m] = -1;
    for (Py_ssize_t k = 0; k < n_read; k++) {
        const int64_t m = r.members[k];
        if (m < 0 || m >= n_ring) {
            PyErr_SetString(PyExc_ValueError, "members: expected ring indices");
            goto done;
        }
        r.slot[m] = k;
    }
    const double *pose = poses.buf;
    for (Py_ssize_t i = 0; i < n_poses; i++) {
        if (!isfinite(pose[3 * i] + pose[3 * i + 1] + pose[3 * i + 2])) {
            PyErr_SetString(PyExc_ValueError, "poses: expected finite values");
            goto done;
        }
        place(&r, pose[3 * i], pose[3 * i + 1], pose[3 * i + 2]);
        if (cast_pose(w, &p, &r, &l, (double *)out.buf + i * n_read) < 0) {
            PyErr_NoMemory();
            goto done;
        }
    }
    result = Py_None;
    Py_INCREF(result);
done:
    PyMem_Free(r.slot);
    PyMem_Free(r.o);
    PyMem_Free(r.u);
    lists_free(&l);
    PyBuffer_Release(&poses);
    PyBuffer_Release(&members);
    PyBuffer_Release(&out);
    return result;
}

static PyMethodDef methods[] = {
    {"cast", (PyCFunction)(void (*)(void))py_cast, METH_FASTCALL,
     PyDoc_STR("cast(walls, poses, ring_radius, n_ring, members, half, edge_range, "
               "min_turn, diffuse, near, reach, out): nearest echo of each member "
               "transducer from each pose.")},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_cwedge",
    PyDoc_STR("The compiled wedge echo model (reference: fuzzynav.sensors._wedge)."), -1,
    methods,
};

PyMODINIT_FUNC PyInit__cwedge(void) {
    if (PyType_Ready(&WedgeWallsType) < 0) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL) return NULL;
    if (PyModule_AddObjectRef(m, "WedgeWalls", (PyObject *)&WedgeWallsType) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
