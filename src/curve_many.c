/*
 * curve_many.c -- curves evaluated the way an engine plays them: many
 * curves at one time (every bone at t), with per-curve segment cursors and
 * strided outputs that land in the caller's own structs; the strided
 * eval_n; and the float32 entry points (creation from float times and keys,
 * eval_n with float times and results). Double inside throughout: every
 * result is the one of the double functions (rot_curve_eval,
 * rot_curve_eval_n, rot_curve_create_ex), bit for bit, or its rounding to
 * float.
 *
 * Evaluation goes through the kind's row (curve_kind.h) and the knots
 * (knots.h) exactly as rot_curve_eval does: inside [t_0, t_{n-1}) the
 * segment (from the cursor when it still holds t, else the time index) and
 * the row's eval; elsewhere (the end knot, outside the domain, one-key
 * curves) rot_curve_eval itself, so the extrapolation policy has one owner.
 */
#include "curve_kind.h"

/* A stride (bytes) for k elements of size bytes aligned to align: at least
 * one element, a multiple of the alignment, and (k - 1) strides plus one
 * element within size_t; the base pointer aligned too. */
static int stride_ok(const void *base, size_t k, size_t stride, size_t size, size_t align)
{
    if (stride < size || stride % align != 0 || (uintptr_t)base % align != 0)
        return 0;
    return k == 0 || k - 1 <= (SIZE_MAX - size) / stride;
}

/* The time check of one curve (rot_i_knots_time_ok), the domain's inside
 * first. */
static rot_status many_time_ok(const rot_curve *c, double t)
{
    const rot_i_knots *kn = &c->k;
    if (t >= kn->t[0] && t <= kn->t[kn->n - 1])
        return ROT_OK;
    return rot_i_knots_time_ok(kn, t);
}

/* Curve c at t (already checked), as rot_curve_eval(c, t, q, omega, NULL);
 * *cursor (may be NULL) is the segment hint, updated when t is inside
 * [t_0, t_{n-1}). */
static void many_eval_one(const rot_curve *c, double t, size_t *cursor, rot_quat *q,
                          rot_vec3 *omega)
{
    const rot_i_knots *kn = &c->k;
    size_t n = kn->n;
    const double *tk = kn->t;
    if (n >= 2 && t >= tk[0] && t < tk[n - 1]) {
        size_t last = n - 2, s;
        if (cursor) {
            /* the cached segment, or the next one (monotone playback), else
             * the index: s is the one segment with t_s <= t < t_{s+1} */
            s = *cursor;
            if (!(s <= last && tk[s] <= t && t < tk[s + 1])) {
                if (s < last && tk[s + 1] <= t && t < tk[s + 2])
                    s++;
                else
                    s = rot_i_knots_segment(kn, t);
            }
            *cursor = s;
        } else {
            s = rot_i_knots_segment(kn, t);
        }
        rot_i_knot_pos pos;
        rot_i_knots_at(kn, s, t, &pos);
        c->ops->eval(c, s, pos.tau, pos.h, q, omega, NULL);
        return;
    }
    (void)rot_curve_eval(c, t, q, omega, NULL); /* checked: cannot fail */
}

/* The checks of rot_curve_eval_many and _f32: pointers, then every curve's
 * time. */
static rot_status many_check(const rot_curve *const *curves, size_t k, double t)
{
    if (!curves)
        return ROT_EINVAL;
    for (size_t i = 0; i < k; i++)
        if (!curves[i])
            return ROT_EINVAL;
    for (size_t i = 0; i < k; i++) {
        rot_status st = many_time_ok(curves[i], t);
        if (st != ROT_OK)
            return st;
    }
    return ROT_OK;
}

rot_status rot_curve_eval_many(const rot_curve *const *curves, size_t k, double t,
                               size_t *cursor, rot_quat *q, size_t q_stride, rot_vec3 *omega,
                               size_t omega_stride)
{
    if (k == 0)
        return ROT_OK;
    if (!q || !stride_ok(q, k, q_stride, sizeof(rot_quat), _Alignof(rot_quat)) ||
        (omega && !stride_ok(omega, k, omega_stride, sizeof(rot_vec3), _Alignof(rot_vec3))))
        return ROT_EINVAL;
    rot_status st = many_check(curves, k, t);
    if (st != ROT_OK)
        return st;
    unsigned char *qb = (unsigned char *)q, *wb = (unsigned char *)omega;
    for (size_t i = 0; i < k; i++) {
        rot_quat *qi = (rot_quat *)(void *)(qb + i * q_stride);
        rot_vec3 *wi = omega ? (rot_vec3 *)(void *)(wb + i * omega_stride) : NULL;
        many_eval_one(curves[i], t, cursor ? &cursor[i] : NULL, qi, wi);
    }
    return ROT_OK;
}

rot_status rot_curve_eval_many_f32(const rot_curve *const *curves, size_t k, double t,
                                   size_t *cursor, float *q, size_t q_stride, float *omega,
                                   size_t omega_stride)
{
    if (k == 0)
        return ROT_OK;
    if (!q || !stride_ok(q, k, q_stride, 4 * sizeof(float), _Alignof(float)) ||
        (omega && !stride_ok(omega, k, omega_stride, 3 * sizeof(float), _Alignof(float))))
        return ROT_EINVAL;
    rot_status st = many_check(curves, k, t);
    if (st != ROT_OK)
        return st;
    unsigned char *qb = (unsigned char *)q, *wb = (unsigned char *)omega;
    for (size_t i = 0; i < k; i++) {
        rot_quat r;
        rot_vec3 w;
        many_eval_one(curves[i], t, cursor ? &cursor[i] : NULL, &r, omega ? &w : NULL);
        float *qi = (float *)(void *)(qb + i * q_stride);
        qi[0] = (float)r.x;
        qi[1] = (float)r.y;
        qi[2] = (float)r.z;
        qi[3] = (float)r.w;
        if (omega) {
            float *wi = (float *)(void *)(wb + i * omega_stride);
            wi[0] = (float)w.x;
            wi[1] = (float)w.y;
            wi[2] = (float)w.z;
        }
    }
    return ROT_OK;
}

/* ======================================================================
 * eval_n with strided or float outputs: rot_curve_eval_n over blocks of
 * ROT_I_CURVE_RUN_BLOCK samples (its runs end at the multiples of that
 * many samples of the call, and a block starts at one, so the blocks make
 * the same run calls as one call over all samples: the same results), into
 * stack buffers, then scattered. All times are checked first, once: the
 * blocks run rot_curve_eval_n's loop without its checks
 * (rot_i_curve_eval_n_checked).
 * ==================================================================== */

#define BLOCK ROT_I_CURVE_RUN_BLOCK

rot_status rot_curve_eval_n_strided(const rot_curve *curve, const double *t, size_t n,
                                    rot_quat *q, size_t q_stride, rot_vec3 *omega,
                                    size_t omega_stride, rot_vec3 *alpha, size_t alpha_stride)
{
    if (n == 0)
        return ROT_OK;
    if (!curve || !t || !q || !rot_i_size_ok(n, sizeof(rot_quat)) ||
        !stride_ok(q, n, q_stride, sizeof(rot_quat), _Alignof(rot_quat)) ||
        (omega && !stride_ok(omega, n, omega_stride, sizeof(rot_vec3), _Alignof(rot_vec3))) ||
        (alpha && !stride_ok(alpha, n, alpha_stride, sizeof(rot_vec3), _Alignof(rot_vec3))))
        return ROT_EINVAL;
    if (q_stride == sizeof(rot_quat) && (!omega || omega_stride == sizeof(rot_vec3)) &&
        (!alpha || alpha_stride == sizeof(rot_vec3)))
        return rot_curve_eval_n(curve, t, n, q, omega, alpha); /* packed */
    rot_status st = rot_i_knots_check_n(&curve->k, t, n);
    if (st != ROT_OK)
        return st;
    rot_quat qs[BLOCK];
    rot_vec3 ws[BLOCK], as[BLOCK];
    unsigned char *qb = (unsigned char *)q, *wb = (unsigned char *)omega,
                  *ab = (unsigned char *)alpha;
    for (size_t k0 = 0; k0 < n; k0 += BLOCK) {
        size_t m = n - k0 < BLOCK ? n - k0 : BLOCK;
        rot_i_curve_eval_n_checked(curve, t + k0, m, qs, omega ? ws : NULL, alpha ? as : NULL);
        for (size_t j = 0; j < m; j++) {
            size_t i = k0 + j;
            *(rot_quat *)(void *)(qb + i * q_stride) = qs[j];
            if (omega)
                *(rot_vec3 *)(void *)(wb + i * omega_stride) = ws[j];
            if (alpha)
                *(rot_vec3 *)(void *)(ab + i * alpha_stride) = as[j];
        }
    }
    return ROT_OK;
}

_Static_assert(sizeof(rot_quat) == 4 * sizeof(double) && sizeof(rot_vec3) == 3 * sizeof(double),
              "rot_quat and rot_vec3 are plain arrays of doubles");

/* Flat conversion loops (the compiler may vectorise them). */
static void widen(const float *in, size_t m, double *out)
{
    for (size_t j = 0; j < m; j++)
        out[j] = (double)in[j];
}

static void narrow(const double *in, size_t m, float *out)
{
    for (size_t j = 0; j < m; j++)
        out[j] = (float)in[j];
}

/* Blocks of the float eval_n: a multiple of ROT_I_CURVE_RUN_BLOCK (so the
 * runs are those of one call), large enough that the call per block is
 * amortised; 256 samples take 20 KB of stack. */
#define F32_BLOCK (4 * ROT_I_CURVE_RUN_BLOCK)

rot_status rot_curve_eval_n_f32(const rot_curve *curve, const float *t, size_t n, float *q,
                                float *omega, float *alpha)
{
    if (n == 0)
        return ROT_OK;
    if (!curve || !t || !q || !rot_i_size_ok(n, sizeof(rot_quat)))
        return ROT_EINVAL;
    /* every time first: inside the domain in one pass, the rest through
     * the policy (the first refusal in order) */
    const rot_i_knots *kn = &curve->k;
    double lo = kn->t[0], hi = kn->t[kn->n - 1];
    int outside = 0;
    for (size_t j = 0; j < n; j++) {
        double x = (double)t[j];
        outside |= !(x >= lo && x <= hi);
    }
    if (outside) {
        for (size_t j = 0; j < n; j++) {
            rot_status st = rot_i_knots_time_ok(kn, (double)t[j]);
            if (st != ROT_OK)
                return st;
        }
    }
    double ts[F32_BLOCK];
    rot_quat qs[F32_BLOCK];
    rot_vec3 ws[F32_BLOCK], as[F32_BLOCK];
    for (size_t k0 = 0; k0 < n; k0 += F32_BLOCK) {
        size_t m = n - k0 < F32_BLOCK ? n - k0 : F32_BLOCK;
        widen(t + k0, m, ts);
        rot_i_curve_eval_n_checked(curve, ts, m, qs, omega ? ws : NULL, alpha ? as : NULL);
        narrow((const double *)(const void *)qs, 4 * m, q + 4 * k0);
        if (omega)
            narrow((const double *)(const void *)ws, 3 * m, omega + 3 * k0);
        if (alpha)
            narrow((const double *)(const void *)as, 3 * m, alpha + 3 * k0);
    }
    return ROT_OK;
}

/* ======================================================================
 * Creation from float data: the times and keys widened to double (exact)
 * in one temporary copy, then rot_curve_create_ex: the same curve.
 * ==================================================================== */

rot_status rot_curve_create_f32(rot_curve_kind kind, const float *times, const float *keys,
                                size_t n, const rot_curve_options *opt, rot_curve **out)
{
    const rot_i_curve_kind *row = rot_i_curve_kind_row(kind);
    /* the curve's own size (rot_curve_create_ex's EINVAL) before the copy */
    if (!times || !keys || !out || n == 0 || (row && !rot_i_curve_size_ok(row, n)) ||
        !rot_i_size_ok(n, 5 * sizeof(double)))
        return ROT_EINVAL;
    double *td = malloc(5 * n * sizeof(double));
    if (!td)
        return ROT_ENOMEM;
    rot_quat *kd = (rot_quat *)(void *)(td + n);
    for (size_t i = 0; i < n; i++) {
        td[i] = (double)times[i];
        kd[i] = rot_i_quat((double)keys[4 * i], (double)keys[4 * i + 1], (double)keys[4 * i + 2],
                           (double)keys[4 * i + 3]);
    }
    rot_status st = rot_curve_create_ex(kind, td, kd, n, opt, out);
    free(td);
    return st;
}
