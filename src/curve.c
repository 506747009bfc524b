/*
 * curve.c -- curves through key rotations: the public API, the storage and
 * the generic parts (option checks, key normalisation and sign alignment,
 * the extrapolation policy, the eval_n loop). The kinds are rows of the
 * table below, each in its own file (curve_kind.h): curve_slerp.c,
 * curve_bezier.c (BEZIER, SQUAD), curve_spline.c (SPLINE,
 * SPLINE_RECURSIVE); the knot times are knots.c's.
 *
 * Storage: one allocation: the header, then the knots (n times and n
 * time-index entries, knots.h), the n sign-aligned unit keys (32 bytes
 * each), the (n-1) segments' data and the per-key data of the kind, if
 * any: at most 120 bytes per key, 168 for HERMITE and 144 for
 * GLTF_CUBICSPLINE (their per-key data).
 */
#include "curve_kind.h"

#include "options.h"

/* The kinds, indexed by their public value. */
static const rot_i_curve_kind *const kind_table[] = {
    [ROT_CURVE_SLERP] = &rot_i_curve_slerp,
    [ROT_CURVE_BEZIER] = &rot_i_curve_bezier,
    [ROT_CURVE_SQUAD] = &rot_i_curve_squad,
    [ROT_CURVE_SPLINE] = &rot_i_curve_spline,
    [ROT_CURVE_SPLINE_RECURSIVE] = &rot_i_curve_spline_recursive,
    [ROT_CURVE_STEP] = &rot_i_curve_step,
    [ROT_CURVE_HERMITE] = &rot_i_curve_hermite,
    [ROT_CURVE_GLTF_CUBICSPLINE] = &rot_i_curve_gltf_cubicspline,
};
_Static_assert(sizeof kind_table / sizeof kind_table[0] == ROT_CURVE_KIND_COUNT,
               "one row of kind_table per rot_curve_kind (ROT_CURVE_KIND_COUNT)");

const rot_i_curve_kind *rot_i_curve_kind_row(rot_curve_kind kind)
{
    /* through unsigned: a negative value is out of range too */
    if ((unsigned int)kind >= (unsigned int)ROT_CURVE_KIND_COUNT)
        return NULL;
    return kind_table[(unsigned int)kind];
}

/* ======================================================================
 * Evaluation
 * ==================================================================== */

static void eval_pos(const rot_curve *c, const rot_i_knot_pos *pos, rot_quat *q,
                     rot_vec3 *omega, rot_vec3 *alpha)
{
    if (pos->clamped) {
        *q = c->q[pos->key];
        if (omega)
            *omega = rot_i_vec3(0.0, 0.0, 0.0);
        if (alpha)
            *alpha = rot_i_vec3(0.0, 0.0, 0.0);
        return;
    }
    c->ops->eval(c, pos->seg, pos->tau, pos->h, q, omega, alpha);
}

rot_status rot_curve_eval(const rot_curve *curve, double t, rot_quat *q, rot_vec3 *omega,
                          rot_vec3 *alpha)
{
    if (!curve || !q)
        return ROT_EINVAL;
    rot_i_knot_pos pos;
    rot_status st = rot_i_knots_locate(&curve->k, t, &pos);
    if (st != ROT_OK)
        return st;
    rot_quat qq;
    rot_vec3 w, a;
    eval_pos(curve, &pos, &qq, omega ? &w : NULL, alpha ? &a : NULL);
    *q = qq;
    if (omega)
        *omega = w;
    if (alpha)
        *alpha = a;
    return ROT_OK;
}

rot_status rot_curve_eval_n(const rot_curve *curve, const double *t, size_t n, rot_quat *q,
                            rot_vec3 *omega, rot_vec3 *alpha)
{
    if (n == 0)
        return ROT_OK;
    if (!curve || !t || !q || !rot_i_size_ok(n, sizeof(rot_quat)))
        return ROT_EINVAL;
    rot_status st = rot_i_knots_check_n(&curve->k, t, n);
    if (st != ROT_OK)
        return st;
    rot_i_curve_eval_n_checked(curve, t, n, q, omega, alpha);
    return ROT_OK;
}

void rot_i_curve_eval_n_checked(const rot_curve *curve, const double *t, size_t n, rot_quat *q,
                                rot_vec3 *omega, rot_vec3 *alpha)
{
    const rot_i_knots *kn = &curve->k;
    size_t nk = kn->n, seg = 0, last = nk > 1 ? nk - 2 : 0;
    rot_i_curve_run_fn run = nk > 1 ? curve->ops->run : NULL;
    /* LOOP wraps every time before the cursor sees it: always the cursor */
    int walk = nk > 1 && kn->extrapolate != ROT_CURVE_EXTRAPOLATE_LOOP;
    rot_i_knots_cursor cur;
    rot_i_knots_cursor_init(&cur);
    for (size_t k = 0; k < n; k++) {
        double tk = t[k];
        if (walk && tk >= cur.prev && (seg == last || tk < kn->t[seg + 1])) {
            cur.prev = tk; /* the same segment: what the cursor would find */
        } else if (walk && tk >= cur.prev && tk >= kn->t[seg + 1] &&
                   (seg + 1 == last || tk < kn->t[seg + 2])) {
            seg++; /* the next one (after a run, the common case), likewise */
            rot_i_knots_cursor_set(&cur, seg, tk);
        } else if (nk > 1) {
            seg = rot_i_knots_cursor_seek(kn, &cur, tk);
        }
        if (run) {
            /* the segment is [lo, lim): the samples that follow in it, in
             * one go (lim as rot_i_knots_seg_limit, inline but for the
             * last segment) */
            double lo = kn->t[seg],
                   lim = seg < last ? kn->t[seg + 1] : rot_i_knots_seg_limit(kn, seg);
            if (tk >= lo && tk < lim) {
                /* runs end at multiples of ROT_I_CURVE_RUN_BLOCK samples
                 * (where the batch path restarts exactly), as in
                 * rot_pose_curve_eval_n: the same run calls, the same
                 * rotations */
                size_t m = ROT_I_CURVE_RUN_BLOCK - k % ROT_I_CURVE_RUN_BLOCK;
                if (m > n - k)
                    m = n - k;
                size_t e = run(curve, seg, lim, t + k, m, q + k, omega ? omega + k : NULL,
                               alpha ? alpha + k : NULL);
                if (e > 0) {
                    k += e - 1;
                    rot_i_knots_cursor_set(&cur, seg, t[k]);
                    continue;
                }
            }
        }
        rot_i_knot_pos pos;
        rot_i_knots_pos(kn, seg, tk, &pos);
        eval_pos(curve, &pos, &q[k], omega ? &omega[k] : NULL, alpha ? &alpha[k] : NULL);
    }
}

/* ======================================================================
 * Construction
 * ==================================================================== */

static const rot_curve_options curve_defaults = ROT_CURVE_OPTIONS_INIT;
/* sizes[v]: bytes of rot_curve_options at version v (sizes[0] unused) */
static const size_t curve_options_sizes[] = {0, offsetof(rot_curve_options, periodic_tolerance),
                                             sizeof(rot_curve_options)};
_Static_assert(sizeof curve_options_sizes / sizeof curve_options_sizes[0] ==
                   ROT_CURVE_OPTIONS_VERSION + 1,
               "one size per options version");
static const rot_i_options_layout curve_options_layout = {&curve_defaults, curve_options_sizes,
                                                          ROT_CURVE_OPTIONS_VERSION};

rot_status rot_curve_options_init(rot_curve_options *opt, unsigned int version)
{
    return rot_i_options_init(opt, version, &curve_options_layout);
}

rot_status rot_i_curve_options_copy(const rot_curve_options *in, rot_curve_options *out)
{
    return rot_i_options_read(in, out, &curve_options_layout);
}

static int end_valid(rot_curve_end e)
{
    switch (e) {
    case ROT_CURVE_END_NATURAL:
    case ROT_CURVE_END_CLAMPED:
    case ROT_CURVE_END_PERIODIC:
        return 1;
    }
    return 0;
}

static int tangent_valid(rot_curve_tangent t)
{
    switch (t) {
    case ROT_CURVE_TANGENT_CATMULL_ROM:
    case ROT_CURVE_TANGENT_SHOEMAKE:
    case ROT_CURVE_TANGENT_TCB:
        return 1;
    }
    return 0;
}

static int extrapolate_valid(rot_curve_extrapolate x)
{
    switch (x) {
    case ROT_CURVE_EXTRAPOLATE_CLAMP:
    case ROT_CURVE_EXTRAPOLATE_EXTEND:
    case ROT_CURVE_EXTRAPOLATE_ERROR:
    case ROT_CURVE_EXTRAPOLATE_LOOP:
        return 1;
    }
    return 0;
}

rot_status rot_i_curve_options_check(const rot_curve_options *o)
{
    if (o->version == 0)
        return ROT_ENOTINIT;
    if (o->version > ROT_CURVE_OPTIONS_VERSION || !end_valid(o->end) ||
        !tangent_valid(o->tangent) || !extrapolate_valid(o->extrapolate))
        return ROT_EINVAL;
    /* version 2 fields (a version-1 caller's copy holds their defaults),
     * checked where they apply: the tolerance with PERIODIC ends, the TCB
     * parameters with the TCB rule */
    if (o->end == ROT_CURVE_END_PERIODIC &&
        (!(o->periodic_tolerance >= 0.0) || !isfinite(o->periodic_tolerance)))
        return ROT_EDOM;
    if (o->tangent == ROT_CURVE_TANGENT_TCB &&
        (!(fabs(o->tension) <= 1.0) || !(fabs(o->continuity) <= 1.0) || !(fabs(o->bias) <= 1.0)))
        return ROT_EDOM;
    return ROT_OK;
}

rot_status rot_curve_create(rot_curve_kind kind, const double *times, const rot_quat *keys,
                            size_t n, rot_curve **out)
{
    return rot_i_curve_create(kind, times, keys, NULL, n, NULL, out);
}

rot_status rot_curve_create_ex(rot_curve_kind kind, const double *times, const rot_quat *keys,
                               size_t n, const rot_curve_options *opt, rot_curve **out)
{
    return rot_i_curve_create(kind, times, keys, NULL, n, opt, out);
}

/* EXTEND continues an end segment's formula for up to ROT_CURVE_EXTEND_MAX
 * segment lengths. With extreme rates (e.g. clamped rates of 1e300 rad/s)
 * the continued cubic overflows long before that, and inf - inf would give
 * NaN rotations: probe the reach (the value and both rates), halving it
 * until everything is finite, and keep that reach (ROT_ERANGE beyond).
 * The formulas grow monotonically with |tau| far out, so a finite probe
 * means finite evaluation everywhere nearer. */
static void limit_extension(rot_curve *c, int side)
{
    size_t n = c->k.n, seg = side ? n - 2 : 0;
    double h = c->k.t[seg + 1] - c->k.t[seg];
    double d = ROT_CURVE_EXTEND_MAX;
    for (int i = 0; i < 64; i++, d *= 0.5) {
        rot_quat q;
        rot_vec3 w, a;
        c->ops->eval(c, seg, side ? 1.0 + d : -d, h, &q, &w, &a);
        if (isfinite(q.x + q.y + q.z + q.w) && isfinite(w.x + w.y + w.z) &&
            isfinite(a.x + a.y + a.z)) {
            if (d < ROT_CURVE_EXTEND_MAX)
                rot_i_knots_limit_extension(&c->k, side, d);
            return;
        }
    }
    rot_i_knots_limit_extension(&c->k, side, 0.0);
}

int rot_i_curve_size_ok(const rot_i_curve_kind *ops, size_t n)
{
    size_t head = (sizeof(rot_curve) + 7) / 8 * 8;
    size_t per_key = sizeof(double) * (1 + 4 + ops->seg_doubles + ops->key_doubles) +
                     sizeof(size_t);
    return n > 0 && rot_i_size_ok(n, per_key) && n * per_key <= SIZE_MAX - head;
}

rot_status rot_i_curve_create(rot_curve_kind kind, const double *times, const rot_quat *keys,
                              const double *key_data, size_t n, const rot_curve_options *opt,
                              rot_curve **out)
{
    if (!times || !keys || !out || n == 0)
        return ROT_EINVAL;
    const rot_i_curve_kind *ops = rot_i_curve_kind_row(kind);
    if (!ops || (ops->key_doubles > 0 && !key_data))
        return ROT_EINVAL;
    rot_curve_options o;
    rot_status ost = rot_i_options_read(opt, &o, &curve_options_layout);
    if (ost != ROT_OK)
        return ost;
    ost = rot_i_curve_options_check(&o);
    if (ost != ROT_OK)
        return ost;
    /* a kind whose segment reads more keys than the curve has */
    if (n > 1 && n < (size_t)ops->keys_per_segment)
        return ROT_EINVAL;
    if (!ops->uses_end)
        o.end = ROT_CURVE_END_NATURAL;
    if (o.end == ROT_CURVE_END_PERIODIC && n < 3)
        return ROT_EINVAL;
    if (o.end == ROT_CURVE_END_CLAMPED &&
        (!rot_i_isfinite_vec3(&o.omega_start) || !rot_i_isfinite_vec3(&o.omega_end)))
        return ROT_EDOM;
    /* Sizes first (before reading the arrays): header, knots, n keys,
     * (n-1) segments, n keys' extra data. */
    if (!rot_i_curve_size_ok(ops, n))
        return ROT_EINVAL;
    size_t head = (sizeof(rot_curve) + 7) / 8 * 8;
    size_t kbytes = rot_i_knots_bytes(n);
    size_t body = kbytes + n * sizeof(rot_quat) + (n - 1) * ops->seg_doubles * sizeof(double) +
                  n * ops->key_doubles * sizeof(double);
    /* Work space of the construction (freed before returning): the steps
     * phi (3 doubles per key) and the kind's own work. */
    size_t work_doubles = 3 + ops->work_doubles;
    if (!rot_i_size_ok(n, work_doubles * sizeof(double)))
        return ROT_EINVAL;
    /* ROT_EDOM from the times or the keys wins over ROT_ERANGE. */
    rot_status tst = rot_i_knots_check(times, n);
    if (tst == ROT_EDOM)
        return tst;
    for (size_t i = 0; i < n; i++) {
        /* exactly the keys rot_i_quat_normalize refuses (zero or not
         * finite); they are normalised once, below */
        const rot_quat *kq = &keys[i];
        if (!rot_i_isfinite_quat(kq) ||
            (kq->x == 0.0 && kq->y == 0.0 && kq->z == 0.0 && kq->w == 0.0))
            return ROT_EDOM;
    }
    if (tst != ROT_OK)
        return tst;
    unsigned char *mem = malloc(head + body);
    double *work = malloc(n * work_doubles * sizeof(double));
    if (!mem || !work) {
        free(mem);
        free(work);
        return ROT_ENOMEM;
    }
    rot_curve *c = (rot_curve *)(void *)mem;
    c->ops = ops;
    c->bytes = head + body;
    rot_i_knots_init(&c->k, times, n, o.extrapolate, mem + head);
    c->q = (rot_quat *)(void *)(mem + head + kbytes);
    c->seg = (double *)(void *)(c->q + n);
    c->key_data = ops->key_doubles > 0 ? c->seg + (n - 1) * ops->seg_doubles : NULL;
    if (c->key_data)
        memcpy(c->key_data, key_data, n * ops->key_doubles * sizeof(double));
    rot_vec3 *phi = (rot_vec3 *)(void *)work;
    for (size_t i = 0; i < n; i++) {
        rot_quat u = keys[i];
        (void)rot_i_quat_normalize(keys[i], &u);
        if (i > 0 && rot_i_qdot(c->q[i - 1], u) < 0.0)
            u = rot_i_qneg(u);
        c->q[i] = u;
        phi[i] = i > 0 ? rot_i_quat_log(rot_i_qmul(rot_i_qconj(c->q[i - 1]), u))
                       : rot_i_vec3(0.0, 0.0, 0.0);
    }
    rot_status st = ROT_OK;
    if (o.end == ROT_CURVE_END_PERIODIC && rot_quat_distance(&c->q[0], &c->q[n - 1]) >
                                               o.periodic_tolerance)
        st = ROT_EDOM;
    if (st == ROT_OK && n > 1)
        st = ops->build(c, &o, phi, work + 3 * n, key_data);
    free(work);
    if (st == ROT_OK) {
        /* Rates or coefficients that overflowed (extreme steps over tiny
         * spacings) make a curve that cannot be evaluated: refuse it. */
        size_t m = (n - 1) * ops->seg_doubles;
        for (size_t j = 0; j < m && st == ROT_OK; j++)
            if (!isfinite(c->seg[j]))
                st = ROT_ERANGE;
    }
    if (st != ROT_OK) {
        free(mem);
        return st;
    }
    if (n > 1 && o.extrapolate == ROT_CURVE_EXTRAPOLATE_EXTEND) {
        limit_extension(c, 0);
        limit_extension(c, 1);
    }
    *out = c;
    return ROT_OK;
}

void rot_curve_free(rot_curve *curve)
{
    free(curve);
}

rot_curve_kind rot_curve_get_kind(const rot_curve *curve)
{
    return curve ? curve->ops->kind : ROT_CURVE_SLERP;
}

size_t rot_curve_key_count(const rot_curve *curve)
{
    return curve ? curve->k.n : 0;
}

void rot_curve_domain(const rot_curve *curve, double *t0, double *t1)
{
    if (!curve)
        return;
    if (t0)
        *t0 = rot_i_knots_t0(&curve->k);
    if (t1)
        *t1 = rot_i_knots_t1(&curve->k);
}

size_t rot_curve_memory(const rot_curve *curve)
{
    return curve ? curve->bytes : 0;
}
