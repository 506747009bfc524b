/*
 * curve_gltf.c -- glTF 2.0 rotation samplers: rot_curve_create_gltf and the
 * GLTF_CUBICSPLINE curve kind.
 *
 * Reference: The Khronos Group, "glTF 2.0 Specification", Appendix C
 * "Animation Sampler Interpolation Modes" (sections "Step Interpolation",
 * "Spherical Linear Interpolation", "Cubic Spline Interpolation"), and
 * section 3.11 "Animations" (before the first and after the last input the
 * output is clamped to the nearest end).
 *
 *   LINEAR       the SLERP kind. The spec's slerp on segment k is
 *                v_t = sin(a (1 - t))/sin(a) v_k + s sin(a t)/sin(a) v_{k+1},
 *                a = arccos|v_k . v_{k+1}|, s = sign(v_k . v_{k+1}): the
 *                short arc from v_k to s v_{k+1}. rotkit's keys are sign
 *                aligned in sequence (q_{k+1} = +-v_{k+1} with
 *                q_k . q_{k+1} >= 0), so segment k runs from q_k = sigma_k
 *                v_k to q_{k+1} = sigma_k s v_{k+1}: sigma_k times the
 *                spec's v_t, the same rotation at every t (the sign
 *                sigma_k keeps rotkit's output continuous where the spec's
 *                jumps to -q at a key). At exactly 180 degrees (v_k . v_{k+1}
 *                = 0, where the spec's s is 0/0) rotkit takes s = +1.
 *   STEP         the STEP kind (curve_step.c): v_k on [t_k, t_{k+1}).
 *   CUBICSPLINE  this file's kind:
 *                p(t) = (2s^3 - 3s^2 + 1) v_k + h (s^3 - 2s^2 + s) b_k
 *                     + (-2s^3 + 3s^2) v_{k+1} + h (s^3 - s^2) a_{k+1},
 *                s = (t - t_k)/h, h = t_{k+1} - t_k, component-wise, then
 *                q = p/|p|. The keys and tangents are used exactly as given
 *                (no sign alignment, no normalisation of the values before
 *                the cubic).
 *
 * Rates of the normalised cubic (q = p/|p|, body frame omega = 2 vec(q^*
 * dq/dt)): with q' = p'/|p| - p (p.p')/|p|^3 and q^* p = |p| (real),
 *   omega = 2 vec(p^* p') / |p|^2,
 *   alpha = d omega/dt = 2 vec(p^* p'') / |p|^2 - 2 (p.p')/|p|^2 omega
 * (vec(p'^* p') = 0), with p' = (dp/ds)/h and p'' = (d^2p/ds^2)/h^2 from
 * the differentiated basis.
 *
 * Zeros of p. Wild tangents (or v_{k+1} = -v_k, which the spec tells
 * exporters to avoid) can make p(t) vanish. Where the computed p is within
 * rounding of zero (max_j |p_j| <= 64 eps max_j S_j, S_j = the sum of the
 * four terms' magnitudes in component j, so p's direction is noise), the
 * curve returns the limit direction instead: near a simple zero
 * p ~ p'(t_z) (t - t_z), so q -> +-p'/|p'|, the same rotation from both
 * sides; q is p'/|p'| (or p''/|p''|, p'''/|p'''| where the lower derivative
 * vanishes too, and v_k/|v_k| if all do), with omega = alpha = 0 there. The
 * same values are returned wherever the rates would overflow (p tiny
 * against p'). rot_curve_eval never returns a non-finite value with
 * ROT_OK.
 *
 * Scale: the cubic is homogeneous in its inputs, and q, omega and alpha are
 * invariant under p -> c p, so a segment whose inputs lie outside
 * [2^-500, 2^500] in magnitude is evaluated with all four vectors scaled by
 * one power of two (exact): no overflow or underflow for any finite input.
 * Inside that range the arithmetic is the spec's formula as written.
 *
 * Evaluation cost: p from the four terms (16 products); p' only when
 * omega or alpha is asked for, p'' only for alpha. The near-zero test
 * needs the sizes S_j of the terms (16 more products): a curve-wide bound
 * B (the largest |component| of any segment's four terms, kept at
 * creation) gives S_j <= (sum_i |f_i|) B, so max_j |p_j| > 64 eps times
 * that bound (with a 2^-40 margin over the rounding of the exact sums)
 * accepts p without the sums; only where it fails are the exact sums
 * formed, so the decision is the exact test's. A curve with any segment
 * beyond 2^+-500 (the scaling above) takes the exact sums everywhere.
 * rot_curve_eval_n runs the same inline evaluator over the sorted samples
 * of a segment (gltf_run): eval's bits.
 *
 * Storage: 12 doubles per key (key_data, 96 bytes) besides the generic
 * knots and keys; no segment data. The build folds the segment lengths
 * into the tangents (the products h b_k, h a_{k+1} the formula forms, so
 * the same bits): key k keeps (h_{k-1} a_k, v_k, h_k b_k). Key 0's
 * in-tangent slot, which no segment reads, holds the curve-wide bound B
 * and the scaling flag (GLTF_P_BOUND, GLTF_P_SCALE). The keys c->q are
 * v_k / |v_k| without sign alignment (the build rewrites them): the values
 * CLAMP holds at the ends are v_0/|v_0| and v_{n-1}/|v_{n-1}| as given.
 */
#include "curve_kind.h"

/* ---- the CUBICSPLINE kind ------------------------------------------------ */

/* Curve-wide parameters, kept in key 0's in-tangent slot (which no segment
 * reads: segment k reads a_{k+1}). */
#define GLTF_P_BOUND 0 /* largest |component| of every segment's four terms */
#define GLTF_P_SCALE 1 /* 1.0: some segment needs the power-of-two scaling */

/* Relative headroom of the cheap bound of the four terms' size over the
 * exact sum's rounding (a few eps): see gltf_eval_seg. */
#define GLTF_BOUND_PAD (1.0 + 0x1p-40)

static double gltf_qmax(rot_quat q)
{
    return fmax(fmax(fabs(q.x), fabs(q.y)), fmax(fabs(q.z), fabs(q.w)));
}

static rot_status gltf_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                             double *work, const void *key_data)
{
    (void)o;
    (void)phi;
    (void)work;
    (void)key_data; /* copied into c->key_data */
    size_t n = c->k.n;
    double *kd = c->key_data;
    for (size_t i = 0; i < n; i++) {
        /* the values as given (checked non-zero and finite by the caller) */
        const double *v = kd + 12 * i + 4;
        (void)rot_i_quat_normalize(rot_i_quat(v[0], v[1], v[2], v[3]), &c->q[i]);
    }
    for (size_t i = 0; i + 1 < n; i++) {
        /* the scaled tangents h b_k and h a_{k+1} must be finite */
        double h = c->k.t[i + 1] - c->k.t[i];
        const double *b = kd + 12 * i + 8, *a = kd + 12 * (i + 1);
        for (int j = 0; j < 4; j++)
            if (!isfinite(h * b[j]) || !isfinite(h * a[j]))
                return ROT_ERANGE;
    }
    /* Fold the segment lengths into the tangents: key k keeps
     * (h_{k-1} a_k, v_k, h_k b_k); the bound and the scaling flag of the
     * four terms of every segment. */
    double bound = 0.0, scale = 0.0;
    for (size_t i = 0; i + 1 < n; i++) {
        double h = c->k.t[i + 1] - c->k.t[i];
        double *b = kd + 12 * i + 8, *a = kd + 12 * (i + 1);
        for (int j = 0; j < 4; j++) {
            b[j] *= h;
            a[j] *= h;
        }
        double xm = 0.0;
        for (int j = 0; j < 4; j++) {
            const double *x = j == 0 ? kd + 12 * i + 4 : j == 1 ? b : j == 2 ? a + 4 : a;
            xm = fmax(xm, gltf_qmax(rot_i_quat(x[0], x[1], x[2], x[3])));
        }
        bound = fmax(bound, xm);
        if (xm > 0x1p500 || xm < 0x1p-500)
            scale = 1.0;
    }
    kd[GLTF_P_BOUND] = bound;
    kd[GLTF_P_SCALE] = scale;
    kd[2] = kd[3] = 0.0;
    return ROT_OK;
}

/* q = d/|d| if d is well above its rounding (|d|_max > 64 eps smax);
 * returns 0 otherwise. */
static int gltf_direction(rot_quat d, double smax, rot_quat *q)
{
    double m = gltf_qmax(d);
    if (!(m > 64.0 * DBL_EPSILON * smax))
        return 0;
    return rot_i_quat_normalize(d, q);
}

/* sum_j |f_j| |X_j| component-wise, the largest component */
static double gltf_terms(const double f[4], const rot_quat X[4])
{
    double m = 0.0;
    for (int c = 0; c < 4; c++) {
        double s = 0.0;
        for (int j = 0; j < 4; j++) {
            const double *x = &X[j].x;
            s += fabs(f[j] * x[c]);
        }
        m = fmax(m, s);
    }
    return m;
}

static inline rot_quat gltf_comb(const double f[4], const rot_quat X[4])
{
    rot_quat r;
    r.x = f[0] * X[0].x + f[1] * X[1].x + f[2] * X[2].x + f[3] * X[3].x;
    r.y = f[0] * X[0].y + f[1] * X[1].y + f[2] * X[2].y + f[3] * X[3].y;
    r.z = f[0] * X[0].z + f[1] * X[1].z + f[2] * X[2].z + f[3] * X[3].z;
    r.w = f[0] * X[0].w + f[1] * X[1].w + f[2] * X[2].w + f[3] * X[3].w;
    return r;
}

static rot_quat gltf_scaled(rot_quat q, int e)
{
    return rot_i_quat(ldexp(q.x, e), ldexp(q.y, e), ldexp(q.z, e), ldexp(q.w, e));
}

/* vec(p^* d) */
static inline rot_vec3 gltf_vec_conj_mul(rot_quat p, rot_quat d)
{
    return rot_i_qvec(rot_i_qmul(rot_i_qconj(p), d));
}

/* Rarely taken: within rounding of a zero of p, or the rates overflow: the
 * limit direction (file comment), rates zero. */
static rot_quat gltf_limit(const rot_curve *c, size_t seg, const double f1[4],
                           const double f2[4], const rot_quat X[4])
{
    const double f3[4] = {12.0, 6.0, -12.0, 6.0};
    rot_quat qq;
    if (!gltf_direction(gltf_comb(f1, X), gltf_terms(f1, X), &qq) &&
        !gltf_direction(gltf_comb(f2, X), gltf_terms(f2, X), &qq) &&
        !gltf_direction(gltf_comb(f3, X), gltf_terms(f3, X), &qq))
        qq = c->q[seg];
    return qq;
}

/* The common case of the rotation alone, shared by gltf_eval_seg and the
 * value-only loop of gltf_run (the same operations, so the same bits): a
 * curve within 2^+-500 (bound finite), p accepted by the cheap bound and
 * |p|^2 a safe square. Returns 0 (q untouched) otherwise. */
static inline int gltf_fast_q(const rot_quat X[4], double bound, double s, rot_quat *q)
{
    double s2 = s * s, s3 = s2 * s;
    const double f0[4] = {2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2,
                          s3 - s2};
    rot_quat p = gltf_comb(f0, X);
    double fs = fabs(f0[0]) + fabs(f0[1]) + fabs(f0[2]) + fabs(f0[3]);
    if (!(gltf_qmax(p) > 64.0 * DBL_EPSILON * (fs * bound * GLTF_BOUND_PAD)))
        return 0;
    double pp = rot_i_qdot(p, p);
    if (!rot_i_sq_safe(pp))
        return 0;
    double inv = 1.0 / sqrt(pp);
    *q = rot_i_quat(p.x * inv, p.y * inv, p.z * inv, p.w * inv);
    return 1;
}

/* X = (v_k, h b_k, v_{k+1}, h a_{k+1}) of segment seg: the spec's four
 * terms (h folded in at creation) */
static inline void gltf_terms_of(const rot_curve *c, size_t seg, rot_quat X[4])
{
    const double *ka = c->key_data + 12 * seg, *kb = ka + 12;
    X[0] = rot_i_quat(ka[4], ka[5], ka[6], ka[7]);
    X[1] = rot_i_quat(ka[8], ka[9], ka[10], ka[11]);
    X[2] = rot_i_quat(kb[4], kb[5], kb[6], kb[7]);
    X[3] = rot_i_quat(kb[0], kb[1], kb[2], kb[3]);
}

/* The evaluator of gltf_eval and gltf_run (inline in both, so that eval_n
 * is rot_curve_eval bit for bit). */
static inline void gltf_eval_seg(const rot_curve *c, size_t seg, double tau, double h,
                                 rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    const double *kd = c->key_data;
    rot_quat X[4];
    gltf_terms_of(c, seg, X);
    double bound = kd[GLTF_P_BOUND];
    if (!omega && !alpha && kd[GLTF_P_SCALE] == 0.0 && gltf_fast_q(X, bound, tau, q))
        return;
    if (kd[GLTF_P_SCALE] != 0.0) {
        /* a curve with inputs beyond 2^+-500: this segment's own scale, and
         * the exact size test below */
        double xm = fmax(fmax(gltf_qmax(X[0]), gltf_qmax(X[1])),
                         fmax(gltf_qmax(X[2]), gltf_qmax(X[3])));
        if (xm > 0x1p500 || xm < 0x1p-500) {
            int e;
            (void)frexp(xm, &e);
            for (int j = 0; j < 4; j++)
                X[j] = gltf_scaled(X[j], -e);
        }
        bound = (double)INFINITY;
    }
    double s = tau, s2 = s * s, s3 = s2 * s;
    const double f0[4] = {2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2,
                          s3 - s2};
    const double f1[4] = {6.0 * s2 - 6.0 * s, 3.0 * s2 - 4.0 * s + 1.0, -6.0 * s2 + 6.0 * s,
                          3.0 * s2 - 2.0 * s};
    const double f2[4] = {12.0 * s - 6.0, 6.0 * s - 4.0, -12.0 * s + 6.0, 6.0 * s - 2.0};
    rot_quat p = gltf_comb(f0, X);
    double pm = gltf_qmax(p);
    /* p is its own direction unless within rounding of zero:
     * max_j |p_j| > 64 eps max_j S_j (S_j the j-th sum of the four terms'
     * magnitudes). The cheap test first: S_j <= sum |f_i| * bound, with
     * GLTF_BOUND_PAD above the exact sum's rounding, so it never accepts
     * what the exact sum would refuse; the exact sum only when it fails. */
    double fs = fabs(f0[0]) + fabs(f0[1]) + fabs(f0[2]) + fabs(f0[3]);
    int ok = pm > 64.0 * DBL_EPSILON * (fs * bound * GLTF_BOUND_PAD) ||
             pm > 64.0 * DBL_EPSILON * gltf_terms(f0, X);
    rot_vec3 zero = {0.0, 0.0, 0.0}, w = zero, a = zero;
    rot_quat qq = p;
    double pp = rot_i_qdot(p, p);
    if (ok) {
        if (rot_i_sq_safe(pp)) {
            double inv = 1.0 / sqrt(pp);
            qq = rot_i_quat(p.x * inv, p.y * inv, p.z * inv, p.w * inv);
        } else {
            ok = rot_i_quat_normalize(p, &qq);
        }
    }
    if (ok && (omega || alpha)) {
        /* omega = 2 vec(p^* p')/|p|^2, alpha = 2 vec(p^* p'')/|p|^2
         * - 2 (p.p')/|p|^2 omega; p'' only for alpha. Unless |p| is within
         * 2^+-8 of 1, p, p', p'' are scaled by one power of two first (the
         * rates are invariant; h^2 |p|^2 then stays a normal number down to
         * ROT_CURVE_MIN_SPACING). */
        rot_quat d1 = gltf_comb(f1, X);
        int e = 0;
        if (!(pm >= 0x1p-8 && pm <= 0x1p8)) {
            (void)frexp(pm, &e);
            p = gltf_scaled(p, -e);
            d1 = gltf_scaled(d1, -e);
            pp = rot_i_qdot(p, p);
        }
        double k1 = 2.0 / (h * pp);
        w = rot_i_scale(gltf_vec_conj_mul(p, d1), k1);
        if (alpha) {
            rot_quat d2 = gltf_comb(f2, X);
            if (e != 0)
                d2 = gltf_scaled(d2, -e);
            double k2 = 2.0 / (h * h * pp);
            rot_vec3 v2 = rot_i_scale(gltf_vec_conj_mul(p, d2), k2);
            a = rot_i_sub(v2, rot_i_scale(w, rot_i_qdot(p, d1) * k1));
        }
        if (!rot_i_isfinite_vec3(&w) || !rot_i_isfinite_vec3(&a))
            ok = 0; /* rates overflow: p tiny against p' */
    }
    if (!ok) {
        w = a = zero;
        qq = gltf_limit(c, seg, f1, f2, X);
    }
    *q = qq;
    if (omega)
        *omega = w;
    if (alpha)
        *alpha = a;
}

static void gltf_eval(const rot_curve *c, size_t seg, double tau, double h, rot_quat *q,
                      rot_vec3 *omega, rot_vec3 *alpha)
{
    gltf_eval_seg(c, seg, tau, h, q, omega, alpha);
}

/* Runs of sorted samples inside one segment (rot_curve_eval_n): the samples
 * of rot_curve_eval, bit for bit (the same tau = (t - t_k)/h and the same
 * inline evaluator), without the per-sample search, policy and indirect
 * call of the generic loop; one loop per set of outputs, so the compiler
 * specialises each. */
static size_t gltf_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                       rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    double t0 = c->k.t[seg], h = c->k.t[seg + 1] - t0;
    size_t k = 0;
    if (!omega && !alpha) {
        /* the segment's terms loaded once; the fast case inline, the rest
         * through the evaluator */
        rot_quat X[4];
        gltf_terms_of(c, seg, X);
        double bound = c->key_data[GLTF_P_SCALE] == 0.0 ? c->key_data[GLTF_P_BOUND]
                                                        : (double)INFINITY;
        for (; k < m && t[k] >= t0 && t[k] < lim; k++) {
            double tau = (t[k] - t0) / h;
            if (!gltf_fast_q(X, bound, tau, &q[k]))
                gltf_eval_seg(c, seg, tau, h, &q[k], NULL, NULL);
        }
    } else if (!alpha) {
        for (; k < m && t[k] >= t0 && t[k] < lim; k++)
            gltf_eval_seg(c, seg, (t[k] - t0) / h, h, &q[k], &omega[k], NULL);
    } else {
        for (; k < m && t[k] >= t0 && t[k] < lim; k++)
            gltf_eval_seg(c, seg, (t[k] - t0) / h, h, &q[k], omega ? &omega[k] : NULL,
                          &alpha[k]);
    }
    return k;
}

const rot_i_curve_kind rot_i_curve_gltf_cubicspline = {
    ROT_CURVE_GLTF_CUBICSPLINE, "gltf-cubicspline",
    0,  /* seg_doubles: evaluated from the key data */
    12, /* key_doubles: a_k, v_k, b_k (h folded into the tangents by the build) */
    0,  /* work_doubles */
    0,  /* uses_end */
    2,  /* keys_per_segment */
    ROT_POSE_TRANSLATION_HERMITE, /* pose_translation (pose curves of this kind are refused) */
    gltf_build, gltf_eval, gltf_run,
};

/* ---- rot_curve_create_gltf ------------------------------------------------ */

/* The kind and the doubles per key of a sampler; 0 for a value outside the
 * enum. */
static int gltf_layout(rot_gltf_interpolation interp, rot_curve_kind *kind, size_t *per)
{
    switch (interp) {
    case ROT_GLTF_LINEAR:
        *kind = ROT_CURVE_SLERP;
        *per = 4;
        return 1;
    case ROT_GLTF_STEP:
        *kind = ROT_CURVE_STEP;
        *per = 4;
        return 1;
    case ROT_GLTF_CUBICSPLINE:
        *kind = ROT_CURVE_GLTF_CUBICSPLINE;
        *per = 12;
        return 1;
    }
    return 0;
}

rot_status rot_curve_create_gltf(rot_gltf_interpolation interp, const double *times,
                                 const double *values, size_t n, rot_curve **out)
{
    rot_curve_kind kind = ROT_CURVE_SLERP;
    size_t per = 4;
    if (!times || !values || !out || n == 0 || !gltf_layout(interp, &kind, &per))
        return ROT_EINVAL;
    /* Sizes first, before either array is read: the caller's values
     * (per doubles a key), the temporary keys, and the storage and work of
     * the curve itself, counted as rot_i_curve_create counts them (curve.c:
     * header, then per key the time, a time-index entry, the key, the
     * segment and the per-key data; the steps and the row's work), which
     * for CUBICSPLINE is more than the values (144 against 96 bytes a key). */
    const rot_i_curve_kind *ops = rot_i_curve_kind_row(kind);
    if (!ops)
        return ROT_EINVAL;
    if (!rot_i_size_ok(n, per * sizeof(double)) || !rot_i_size_ok(n, sizeof(rot_quat)) ||
        !rot_i_curve_size_ok(ops, n) ||
        !rot_i_size_ok(n, (3 + ops->work_doubles) * sizeof(double)))
        return ROT_EINVAL;
    /* every ROT_EDOM before anything else (rot_i_curve_create repeats the
     * time and value checks and adds ROT_ERANGE for the spacing) */
    if (rot_i_knots_check(times, n) == ROT_EDOM)
        return ROT_EDOM;
    size_t off = per == 12 ? 4 : 0;
    for (size_t i = 0; i < n; i++) {
        const double *r = values + per * i;
        for (size_t j = 0; j < per; j++)
            if (!isfinite(r[j]))
                return ROT_EDOM;
        const double *v = r + off;
        if (v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0 && v[3] == 0.0)
            return ROT_EDOM;
    }
    rot_quat *keys = malloc(n * sizeof *keys);
    if (!keys)
        return ROT_ENOMEM;
    for (size_t i = 0; i < n; i++) {
        const double *v = values + per * i + off;
        keys[i] = rot_i_quat(v[0], v[1], v[2], v[3]);
    }
    rot_status st = rot_i_curve_create(kind, times, keys, per == 12 ? values : NULL, n, NULL, out);
    free(keys);
    return st;
}
