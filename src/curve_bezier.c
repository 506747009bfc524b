/*
 * curve_bezier.c -- the BEZIER, SQUAD and HERMITE curve kinds, their
 * tangent rules (non-uniform Catmull-Rom, Shoemake's uniform rule,
 * Kochanek-Bartels TCB), and the public rot_curve_create_hermite and
 * rot_curve_tangents.
 *
 * Every construction keeps its control offsets as rotation vectors, so a
 * segment matches its end rates exactly at any knot spacing and any rate
 * size (a quaternion control point cannot hold an offset beyond 2 pi, which
 * is what broke the De Casteljau / slerp forms of earlier versions).
 *
 * Segment k-1 -> k (knots.h's segment k-1), tau in [0, 1], step
 * phi = log(q_{k-1}^* q_k), length h, knot rates w_out = rate leaving key
 * k-1, w_in = rate arriving at key k (body frame, per time unit):
 *
 * BEZIER and HERMITE: the cumulative cubic Bezier on SO(3) (M.-J. Kim,
 * M.-S. Kim, S. Y. Shin, "A general construction scheme for unit
 * quaternion curves with simple high order derivatives", SIGGRAPH 1995,
 * eq. (9) with the cumulative Bernstein basis of their section 4):
 *   R(tau) = q_{k-1} Exp(b1 v1) Exp(b2 v2) Exp(b3 v3),
 *   b1 = 1 - (1 - tau)^3,  b2 = 3 tau^2 - 2 tau^3,  b3 = tau^3,
 *   v1 = h w_out / 3,  v3 = h w_in / 3 (any size),
 *   v2 = the arc from q_{k-1} Exp(v1) to q_k Exp(-v3) as given (no sign
 *        flip: rot_i_no_flip_step, |v2| <= 2 pi), so that R(1) = q_k with
 *        its sign (the curve's quaternions are continuous across knots).
 * The control points are Shoemake's (q_{k-1}, q_{k-1} Exp(v1),
 * q_k Exp(-v3), q_k). Each factor turns about a fixed axis, so the body
 * rate in tau is the chain (R = A B: omega_R = B^T omega_A + omega_B,
 * alpha_R = B^T alpha_A - omega_B x (B^T omega_A) + alpha_B), with
 * omega_j = b_j' v_j, alpha_j = b_j'' v_j:
 *   omega(0) = b1'(0) v1 = 3 v1 = h w_out,  omega(1) = 3 v3 = h w_in.
 *
 * SQUAD: Shoemake's squad (1987) slerp(slerp(q_{k-1}, q_k; tau),
 * slerp(s_{k-1}^+, s_k^-; tau); 2 tau (1 - tau)) with the relative rotation
 * of its outer slerp, slerp(q,q)^-1 slerp(s,s), replaced by the exponential
 * of the linear interpolation of its end values:
 *   R(tau) = q_{k-1} Exp(tau phi) Exp(u L),  u = 2 tau (1 - tau),
 *   L(tau) = (1 - tau) a^+ + tau a^-,
 *   a^+ = (h w_out - phi)/2,  a^- = (phi - h w_in)/2 (rotation vectors),
 * (s^+ = q_{k-1} Exp(a^+), s^- = q_k Exp(a^-): Shoemake's inner points).
 * Body rate in tau (Park-Ravani's J_r for the second factor, r = u L):
 *   omega = Exp(r)^T phi + J_r(r) r',  r' = u' L + u (a^- - a^+),
 *   alpha = -omega_B x (Exp(r)^T phi) + J_r(r) r'' + Q_r(r'),
 *   r'' = -4 L + 2 u' (a^- - a^+),
 * so omega(0) = phi + 2 a^+ = h w_out and omega(1) = phi - 2 a^- = h w_in.
 *
 * References:
 *   K. Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985.
 *   K. Shoemake, "Quaternion calculus and fast animation", SIGGRAPH course
 *     notes 1987 (squad).
 *   D. Kochanek, R. Bartels, "Interpolating splines with local tension,
 *     continuity, and bias control", SIGGRAPH 1984 (TCB).
 *   Non-uniform Catmull-Rom tangents: the derivation in the documentation of
 *     the `splines` Python package (M. Geier), "Catmull-Rom, non-uniform".
 *
 * Segment data (9 doubles): BEZIER/HERMITE v1, v2, v3; SQUAD phi, a^+, a^-.
 * Key data (HERMITE): rate_in, rate_out (6 doubles per key).
 * Build work: the knot rates in and out (6 doubles per key).
 */
#include "curve_kind.h"
#include "so3_coefs.h"

#include "options.h"
#include "simd/quat4.h"
#include "simd/trig_lanes.h"

/* ======================================================================
 * Tangent rules: knot rates in and out (body, per time unit)
 * ==================================================================== */

/* Non-uniform Catmull-Rom rate at a key between steps (hl, pl), (hr, pr). */
static rot_vec3 catmull_rom(double hl, rot_vec3 pl, double hr, rot_vec3 pr)
{
    /* as the chord rates pl/hl, pr/hr weighted by hr/(hl+hr), hl/(hl+hr):
     * weights in [0, 1], so no ratio of spacings overflows (hl/hr did at
     * spacing ratios beyond DBL_MAX, giving 0 * inf = NaN for still keys) */
    double hs = hl + hr;
    double wl = isfinite(hs) ? hr / hs : (0.5 * hr) / (0.5 * hl + 0.5 * hr);
    double wr = isfinite(hs) ? hl / hs : (0.5 * hl) / (0.5 * hl + 0.5 * hr);
    return rot_i_add(rot_i_scale(rot_i_scale(pl, 1.0 / hl), wl),
                     rot_i_scale(rot_i_scale(pr, 1.0 / hr), wr));
}

/* Tension, continuity, bias of key k (the per-key array, else the global
 * three). */
static void key_tcb(const rot_curve_options *o, size_t k, double *tn, double *cn, double *bs)
{
    if (o->tcb) {
        *tn = o->tcb[3 * k];
        *cn = o->tcb[3 * k + 1];
        *bs = o->tcb[3 * k + 2];
    } else {
        *tn = o->tension;
        *cn = o->continuity;
        *bs = o->bias;
    }
}

/* The rates at a key between the step (hl, pl) arriving and (hr, pr)
 * leaving, by the rule of o (key k's TCB parameters). */
static void key_rates(const rot_curve_options *o, size_t k, double hl, rot_vec3 pl, double hr,
                      rot_vec3 pr, rot_vec3 *win, rot_vec3 *wout)
{
    switch (o->tangent) {
    case ROT_CURVE_TANGENT_CATMULL_ROM:
        *win = *wout = catmull_rom(hl, pl, hr, pr);
        return;
    case ROT_CURVE_TANGENT_SHOEMAKE: {
        /* (phi_k + phi_{k+1})/2 per unit of each side's tau */
        rot_vec3 tg = rot_i_scale(rot_i_add(pl, pr), 0.5);
        *win = rot_i_scale(tg, 1.0 / hl);
        *wout = rot_i_scale(tg, 1.0 / hr);
        return;
    }
    case ROT_CURVE_TANGENT_TCB: {
        /* Kochanek-Bartels (1984), eqs. (8)-(9) (source and destination
         * derivatives) with their adjustment for unequal intervals (the
         * factors 2 N_i/(N_{i-1} + N_i), section 5), in rate form: */
        double tn, cn, bs;
        key_tcb(o, k, &tn, &cn, &bs);
        double s = (1.0 - tn) / (hl + hr);
        *wout = rot_i_add(rot_i_scale(pl, s * (1.0 + cn) * (1.0 + bs)),
                          rot_i_scale(pr, s * (1.0 - cn) * (1.0 - bs)));
        *win = rot_i_add(rot_i_scale(pl, s * (1.0 - cn) * (1.0 + bs)),
                         rot_i_scale(pr, s * (1.0 + cn) * (1.0 - bs)));
        return;
    }
    }
    *win = *wout = rot_i_vec3(0.0, 0.0, 0.0); /* not reached: validated enum */
}

/* Per-key TCB values: finite and in [-1, 1] (ROT_EDOM otherwise). */
static rot_status tcb_check(const rot_curve_options *o, size_t n)
{
    if (o->tangent != ROT_CURVE_TANGENT_TCB || !o->tcb)
        return ROT_OK;
    for (size_t j = 0; j < 3 * n; j++)
        if (!(fabs(o->tcb[j]) <= 1.0))
            return ROT_EDOM;
    return ROT_OK;
}

/* The knot rates of BEZIER and SQUAD (rot_curve_tangents' definition), and
 * of the pose curves' HERMITE translation (cubic.c, with displacements for
 * steps and the clamped velocities): rot_i_tangent_rates in curve_kind.h. */
void rot_i_tangent_rates(const double *t, const rot_vec3 *phi, size_t n,
                         const rot_curve_options *o, rot_vec3 start, rot_vec3 end,
                         rot_vec3 *win, rot_vec3 *wout)
{
    for (size_t k = 1; k + 1 < n; k++)
        key_rates(o, k, t[k] - t[k - 1], phi[k], t[k + 1] - t[k], phi[k + 1], &win[k], &wout[k]);
    double h1 = t[1] - t[0], hn = t[n - 1] - t[n - 2];
    switch (o->end) {
    case ROT_CURVE_END_PERIODIC:
        /* key 0 = key n-1: the step arriving is phi_{n-1}, leaving phi_1 */
        key_rates(o, 0, hn, phi[n - 1], h1, phi[1], &win[n - 1], &wout[0]);
        win[0] = win[n - 1];
        wout[n - 1] = wout[0];
        return;
    case ROT_CURVE_END_CLAMPED:
        win[0] = wout[0] = start;
        win[n - 1] = wout[n - 1] = end;
        return;
    case ROT_CURVE_END_NATURAL:
        break;
    }
    if (n == 2) {
        wout[0] = win[1] = rot_i_scale(phi[1], 1.0 / h1);
    } else {
        /* the Euclidean natural-end rule of a cubic Hermite segment */
        wout[0] = rot_i_scale(rot_i_sub(rot_i_scale(phi[1], 3.0 / h1), win[1]), 0.5);
        win[n - 1] = rot_i_scale(rot_i_sub(rot_i_scale(phi[n - 1], 3.0 / hn), wout[n - 2]), 0.5);
    }
    win[0] = wout[0];
    wout[n - 1] = win[n - 1];
}

/* ======================================================================
 * Segment data
 * ==================================================================== */

/* sinc and cos of the half angle of the rotation vector b v, given
 * Z = |v|^2 / 4 (per segment, off the sample's critical path): numerics.h's
 * table at z = b^2 Z while the factor turns by at most pi, else
 * rot_i_half_sinc_cos of b v itself (libm; also for a |v| whose square
 * would overflow, or NaN). The build calls it with b = +-1 for the inner
 * control points, so R(1) meets q_k to rounding. */
/* Rare paths kept out of line, so that the evaluation's hot code stays
 * small enough to inline (a hint only: no effect on results). */
#if defined(__GNUC__) || defined(__clang__)
#define BZ_COLD __attribute__((noinline, cold))
#define BZ_INLINE __attribute__((always_inline)) inline
#else
#define BZ_COLD
#define BZ_INLINE inline
#endif

/* The libm side of factor_sinc_cos (rare: a factor turning by more than
 * pi). */
BZ_COLD static void factor_sinc_cos_big(rot_vec3 v, double b, double *sh, double *ch)
{
    rot_i_half_sinc_cos(rot_i_scale(v, b), sh, ch);
}

/* sinc and cos of the half angle of the rotation vector b v, given
 * Z = |v|^2 / 4 (per segment, off the sample's critical path): numerics.h's
 * table at z = b^2 Z while the factor turns by at most pi, else
 * rot_i_half_sinc_cos of b v itself (libm; also for a |v| whose square
 * would overflow, or NaN). */
static inline void factor_sinc_cos1(rot_vec3 v, double Z, double b, double *sh, double *ch)
{
    double z = (b * b) * Z;
    if (z <= ROT_HALF_PI_SQ) {
        *sh = rot_i_sinc_z(z);
        *ch = rot_i_cos_z(z);
        return;
    }
    factor_sinc_cos_big(v, b, sh, ch);
}

/* The product of unit factors, renormalised (its norm drifts by a few
 * rounding errors per product): numerics.h's near-unit form, no sqrt. */
static inline void finish(rot_quat p, rot_quat *q)
{
    if (!rot_i_quat_normalize_near_unit(p, q))
        *q = p;
}

/* ---- Two samples in lanes ---------------------------------------------
 * The evaluation of q runs in the pair API of simd/quat4.h, one sample per
 * lane: rot_curve_eval uses lane 0 of a pair holding its one sample,
 * rot_curve_eval_n takes two samples a pass. Every lane operation is one
 * IEEE operation in the order of the scalar code it mirrors (no fused
 * multiply-add, no reassociation), so a sample gets the same bits in
 * either lane and either call: eval_n is eval bit for bit by construction.
 * The polynomials are numerics.h's rot_i_sinc_z and rot_i_cos_z (its
 * coefficient tables, the same Estrin order), and finish2 is
 * rot_i_quat_normalize_near_unit's fast branch, lane by lane; the rare
 * branches (a factor beyond pi, a norm off by more than 2^-20) call the
 * scalar primitives for that lane. */
typedef rot_i_d2 d2;

static inline d2 d2k(double a)
{
    return rot_i_d2_splat(a);
}

static inline d2 d2add(d2 a, d2 b)
{
    return rot_i_d2_add(a, b);
}

static inline d2 d2sub(d2 a, d2 b)
{
    return rot_i_d2_sub(a, b);
}

static inline d2 d2mul(d2 a, d2 b)
{
    return rot_i_d2_mul(a, b);
}

/* sinc and cos of the half angle of the rotation vectors b v (b per lane),
 * given Z = |v|^2 / 4 (per segment): the table at z = b^2 Z while the
 * factor turns by at most pi, else factor_sinc_cos_big for that lane. */
static inline void factor_sinc_cos(rot_vec3 v, double Z, d2 b, d2 *sh, d2 *ch)
{
    d2 z = d2mul(d2mul(b, b), d2k(Z));
    rot_i_d2_sinc_cos_z(z, sh, ch);
    rot_i_m2 ok = rot_i_d2_le(z, d2k(ROT_HALF_PI_SQ));
    if (!rot_i_m2_all(ok)) {
        double s0 = rot_i_d2_lane0(*sh), c0 = rot_i_d2_lane0(*ch);
        double s1 = rot_i_d2_lane1(*sh), c1 = rot_i_d2_lane1(*ch);
        if (!(rot_i_d2_lane0(z) <= ROT_HALF_PI_SQ))
            factor_sinc_cos_big(v, rot_i_d2_lane0(b), &s0, &c0);
        if (!(rot_i_d2_lane1(z) <= ROT_HALF_PI_SQ))
            factor_sinc_cos_big(v, rot_i_d2_lane1(b), &s1, &c1);
        *sh = rot_i_d2_set(s0, s1);
        *ch = rot_i_d2_set(c0, c1);
    }
}

/* Quaternions and vectors with one sample per lane. */
typedef struct q2 {
    d2 x, y, z, w;
} q2;

static inline rot_quat q2_lane(q2 a, int lane)
{
    return lane ? rot_i_quat(rot_i_d2_lane1(a.x), rot_i_d2_lane1(a.y), rot_i_d2_lane1(a.z),
                             rot_i_d2_lane1(a.w))
                : rot_i_quat(rot_i_d2_lane0(a.x), rot_i_d2_lane0(a.y), rot_i_d2_lane0(a.z),
                             rot_i_d2_lane0(a.w));
}

/* a p + b r with a, b per lane, p, r per segment (rot_i_curve_comb). */
static inline q2 q2_comb(d2 a, rot_quat p, d2 b, rot_quat r)
{
    q2 o = {d2add(d2mul(a, d2k(p.x)), d2mul(b, d2k(r.x))),
            d2add(d2mul(a, d2k(p.y)), d2mul(b, d2k(r.y))),
            d2add(d2mul(a, d2k(p.z)), d2mul(b, d2k(r.z))),
            d2add(d2mul(a, d2k(p.w)), d2mul(b, d2k(r.w)))};
    return o;
}

/* rot_i_qmul in lanes (the same pairing of the products). */
static inline q2 q2_mul(q2 a, q2 b)
{
    q2 o = {d2add(d2add(d2mul(a.w, b.x), d2mul(a.x, b.w)), d2sub(d2mul(a.y, b.z), d2mul(a.z, b.y))),
            d2add(d2add(d2mul(a.w, b.y), d2mul(a.y, b.w)), d2sub(d2mul(a.z, b.x), d2mul(a.x, b.z))),
            d2add(d2add(d2mul(a.w, b.z), d2mul(a.z, b.w)), d2sub(d2mul(a.x, b.y), d2mul(a.y, b.x))),
            d2sub(d2sub(d2mul(a.w, b.w), d2mul(a.x, b.x)),
                  d2add(d2mul(a.y, b.y), d2mul(a.z, b.z)))};
    return o;
}

/* The product of unit factors, renormalised (its norm drifts by a few
 * rounding errors per product): rot_i_quat_normalize_near_unit lane by
 * lane (its fast branch here, the primitive itself for a lane outside it;
 * a zero or non-finite product is returned as it is). */
BZ_COLD static void finish_lane(rot_quat p, rot_quat *q)
{
    finish(p, q);
}

static inline void finish2(q2 p, rot_quat *qa, rot_quat *qb)
{
    d2 e = d2sub(d2add(d2add(d2add(d2mul(p.x, p.x), d2mul(p.y, p.y)), d2mul(p.z, p.z)),
                       d2mul(p.w, p.w)),
                 d2k(1.0));
    rot_i_m2 ok = rot_i_d2_le(rot_i_d2_abs(e), d2k(0x1p-20));
    if (rot_i_m2_all(ok)) {
        d2 inv = d2sub(d2k(1.0), d2mul(e, d2sub(d2k(0.5), d2mul(d2k(0.375), e))));
        q2 o = {d2mul(p.x, inv), d2mul(p.y, inv), d2mul(p.z, inv), d2mul(p.w, inv)};
        *qa = q2_lane(o, 0);
        if (qb)
            *qb = q2_lane(o, 1);
        return;
    }
    finish_lane(q2_lane(p, 0), qa);
    if (qb)
        finish_lane(q2_lane(p, 1), qb);
}

static void put_vec(double *p, rot_vec3 v)
{
    p[0] = v.x;
    p[1] = v.y;
    p[2] = v.z;
}

static rot_vec3 get_vec(const double *p)
{
    return rot_i_vec3(p[0], p[1], p[2]);
}

/* Cumulative Bezier segments from the knot rates (BEZIER, HERMITE). */
static void bezier_segments(rot_curve *c, const rot_vec3 *win, const rot_vec3 *wout)
{
    size_t n = c->k.n;
    const double *t = c->k.t;
    for (size_t i = 1; i < n; i++) {
        double h = t[i] - t[i - 1];
        rot_vec3 v1 = rot_i_scale(wout[i - 1], h / 3.0), v3 = rot_i_scale(win[i], h / 3.0);
        /* An offset beyond 2^50 rad (a rate over a spacing near DBL_MAX)
         * has no resolvable phase and its |v|^2 overflows in the
         * evaluation: mark the segment non-finite, which the generic
         * creation refuses with ROT_ERANGE (rates that overflow). */
        double vmax = fmax(fmax(fabs(v1.x), fmax(fabs(v1.y), fabs(v1.z))),
                           fmax(fabs(v3.x), fmax(fabs(v3.y), fabs(v3.z))));
        if (!(vmax <= 0x1p50))
            v1.x = (double)NAN;
        /* the same forms as the evaluation at tau = 1 (b_j = 1 exactly):
         * a = q_{k-1} Exp(v1) as bezier_at's c1 q0 + k1 q0 (v1, 0), and
         * b = q_k Exp(-v3) with Exp(v3)'s own pair, so R(1) = q_k to
         * rounding at any |v| */
        rot_quat q0 = c->q[i - 1];
        double sh1, c1, sh3, c3;
        factor_sinc_cos1(v1, 0.25 * rot_i_dot3(v1, v1), 1.0, &sh1, &c1);
        factor_sinc_cos1(v3, 0.25 * rot_i_dot3(v3, v3), 1.0, &sh3, &c3);
        rot_quat a = rot_i_curve_comb(c1, q0, 0.5 * 1.0 * sh1,
                                      rot_i_qmul(q0, rot_i_quat(v1.x, v1.y, v1.z, 0.0)));
        double k3 = 0.5 * 1.0 * sh3;
        rot_quat b = rot_i_qmul(c->q[i], rot_i_quat(-(k3 * v3.x), -(k3 * v3.y), -(k3 * v3.z), c3));
        /* a, b are unit to rounding; the arc between them as given */
        rot_vec3 v2 = rot_i_no_flip_step(a, b);
        double *p = rot_i_curve_seg_w(c, i - 1);
        put_vec(p, v1);
        put_vec(p + 3, v2);
        put_vec(p + 6, v3);
    }
}

/* The knot rates of the tangent rule into work (win, then wout: 2 n
 * vectors), after the per-key TCB check (BEZIER and SQUAD). */
static rot_status rule_knot_rates(const rot_curve *c, const rot_curve_options *o,
                                  const rot_vec3 *phi, double *work, rot_vec3 **win,
                                  rot_vec3 **wout)
{
    size_t n = c->k.n;
    rot_status st = tcb_check(o, n);
    if (st != ROT_OK)
        return st;
    *win = (rot_vec3 *)(void *)work;
    *wout = *win + n;
    rot_i_tangent_rates(c->k.t, phi, n, o, o->omega_start, o->omega_end, *win, *wout);
    return ROT_OK;
}

static rot_status bezier_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                               double *work, const void *key_data)
{
    (void)key_data;
    rot_vec3 *win, *wout;
    rot_status st = rule_knot_rates(c, o, phi, work, &win, &wout);
    if (st != ROT_OK)
        return st;
    bezier_segments(c, win, wout);
    return ROT_OK;
}

static rot_status hermite_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                                double *work, const void *key_data)
{
    (void)o;
    (void)phi;
    (void)key_data;
    size_t n = c->k.n;
    rot_vec3 *win = (rot_vec3 *)(void *)work, *wout = win + n;
    for (size_t k = 0; k < n; k++) {
        const double *kd = c->key_data + 6 * k;
        win[k] = get_vec(kd);
        wout[k] = get_vec(kd + 3);
    }
    bezier_segments(c, win, wout);
    return ROT_OK;
}

static rot_status squad_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                              double *work, const void *key_data)
{
    (void)key_data;
    size_t n = c->k.n;
    rot_vec3 *win, *wout;
    rot_status st = rule_knot_rates(c, o, phi, work, &win, &wout);
    if (st != ROT_OK)
        return st;
    const double *t = c->k.t;
    for (size_t i = 1; i < n; i++) {
        double h = t[i] - t[i - 1];
        rot_vec3 ap = rot_i_scale(rot_i_sub(rot_i_scale(wout[i - 1], h), phi[i]), 0.5);
        rot_vec3 am = rot_i_scale(rot_i_sub(phi[i], rot_i_scale(win[i], h)), 0.5);
        double *p = rot_i_curve_seg_w(c, i - 1);
        put_vec(p, phi[i]);
        put_vec(p + 3, ap);
        put_vec(p + 6, am);
    }
    return ROT_OK;
}

/* ======================================================================
 * Evaluation
 * ==================================================================== */

/* A segment whose data is all zero (identical keys with zero rates) is
 * constant: the key and exactly zero rates, for every tau. */
static int seg_zero(const double *p)
{
    for (int j = 0; j < 9; j++)
        if (p[j] != 0.0)
            return 0;
    return 1;
}

static void constant_out(rot_quat q0, rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    *q = q0;
    if (omega)
        *omega = rot_i_vec3(0.0, 0.0, 0.0);
    if (alpha)
        *alpha = rot_i_vec3(0.0, 0.0, 0.0);
}

/* R(e)^T x for the unit e = (u, c): x - 2c (u x x) + 2 u x (u x x). */
static inline rot_vec3 rotate_inv(rot_quat e, rot_vec3 x)
{
    rot_vec3 u = rot_i_qvec(e);
    rot_vec3 ux = rot_i_cross(u, x), uux = rot_i_cross(u, ux);
    double c2 = 2.0 * e.w;
    return rot_i_vec3(x.x - c2 * ux.x + 2.0 * uux.x, x.y - c2 * ux.y + 2.0 * uux.y,
                      x.z - c2 * ux.z + 2.0 * uux.z);
}

/* The cumulative Bezier (BEZIER, HERMITE) at tau: q, and the rates when
 * asked (the chain in the header comment). q is computed the same way
 * either way (bit for bit). With E_j = Exp(b_j v_j) = (k_j v_j, c_j),
 * k_j = b_j sinc(b_j |v_j|/2)/2, the product is formed as
 *   (q0 E1) (E2 E3),  q0 E1 = c1 q0 + k1 (q0 (v1, 0)),
 *   E2 E3 = (c2 k3 v3 + c3 k2 v2 + k2 k3 v2 x v3, c2 c3 - k2 k3 v2 . v3),
 * whose parts that do not depend on tau (q0 (v1, 0), v2 x v3, v2 . v3,
 * |v_j|^2) overlap the sine/cosine polynomials: one quaternion product on
 * the critical path instead of three. */
/* The factors of bezier_q that the rates reuse (lane 0). */
typedef struct bz_factors {
    rot_quat e2, e3; /* Exp(b2 v2), Exp(b3 v3) */
} bz_factors;

/* Samples tau (two lanes) of one segment: qa from lane 0, qb from lane 1,
 * and (f not NULL) f[0], f[1] from the lanes. */
static BZ_INLINE void bezier_q2(rot_quat q0, const double *p, d2 tau, rot_quat *qa,
                                rot_quat *qb, bz_factors *f)
{
    rot_vec3 v1 = get_vec(p), v2 = get_vec(p + 3), v3 = get_vec(p + 6);
    double Z1 = 0.25 * rot_i_dot3(v1, v1), Z2 = 0.25 * rot_i_dot3(v2, v2),
           Z3 = 0.25 * rot_i_dot3(v3, v3);
    rot_quat Q1 = rot_i_qmul(q0, rot_i_quat(v1.x, v1.y, v1.z, 0.0));
    rot_vec3 m23 = rot_i_cross(v2, v3);
    double d23 = rot_i_dot3(v2, v3);
    d2 one = d2k(1.0);
    d2 s = d2sub(one, tau), t2 = d2mul(tau, tau);
    d2 b1 = d2sub(one, d2mul(d2mul(s, s), s)),
       b2 = d2mul(t2, d2sub(d2k(3.0), d2mul(d2k(2.0), tau))), b3 = d2mul(t2, tau);
    d2 sh1, c1, sh2, c2, sh3, c3;
    factor_sinc_cos(v1, Z1, b1, &sh1, &c1);
    factor_sinc_cos(v2, Z2, b2, &sh2, &c2);
    factor_sinc_cos(v3, Z3, b3, &sh3, &c3);
    d2 half = d2k(0.5);
    d2 k1 = d2mul(d2mul(half, b1), sh1), k2 = d2mul(d2mul(half, b2), sh2),
       k3 = d2mul(d2mul(half, b3), sh3);
    q2 A = q2_comb(c1, q0, k1, Q1);
    d2 f2 = d2mul(c3, k2), f3 = d2mul(c2, k3), f23 = d2mul(k2, k3);
    q2 E = {d2add(d2add(d2mul(f2, d2k(v2.x)), d2mul(f3, d2k(v3.x))), d2mul(f23, d2k(m23.x))),
            d2add(d2add(d2mul(f2, d2k(v2.y)), d2mul(f3, d2k(v3.y))), d2mul(f23, d2k(m23.y))),
            d2add(d2add(d2mul(f2, d2k(v2.z)), d2mul(f3, d2k(v3.z))), d2mul(f23, d2k(m23.z))),
            d2sub(d2mul(c2, c3), d2mul(f23, d2k(d23)))};
    finish2(q2_mul(A, E), qa, qb);
    for (int l = 0; f && l < 2; l++) {
        double a2 = l ? rot_i_d2_lane1(k2) : rot_i_d2_lane0(k2),
               a3 = l ? rot_i_d2_lane1(k3) : rot_i_d2_lane0(k3),
               cc2 = l ? rot_i_d2_lane1(c2) : rot_i_d2_lane0(c2),
               cc3 = l ? rot_i_d2_lane1(c3) : rot_i_d2_lane0(c3);
        f[l].e2 = rot_i_quat(a2 * v2.x, a2 * v2.y, a2 * v2.z, cc2);
        f[l].e3 = rot_i_quat(a3 * v3.x, a3 * v3.y, a3 * v3.z, cc3);
    }
}

/* One sample: bezier_q2's operations on scalars, in the same order (so
 * the same bits as either lane of bezier_q2). */
static BZ_INLINE void bezier_q(rot_quat q0, const double *p, double tau, rot_quat *q,
                               bz_factors *f)
{
    rot_vec3 v1 = get_vec(p), v2 = get_vec(p + 3), v3 = get_vec(p + 6);
    double Z1 = 0.25 * rot_i_dot3(v1, v1), Z2 = 0.25 * rot_i_dot3(v2, v2),
           Z3 = 0.25 * rot_i_dot3(v3, v3);
    rot_quat Q1 = rot_i_qmul(q0, rot_i_quat(v1.x, v1.y, v1.z, 0.0));
    rot_vec3 m23 = rot_i_cross(v2, v3);
    double d23 = rot_i_dot3(v2, v3);
    double s = 1.0 - tau, t2 = tau * tau;
    double b1 = 1.0 - s * s * s, b2 = t2 * (3.0 - 2.0 * tau), b3 = t2 * tau;
    double sh1, c1, sh2, c2, sh3, c3;
    factor_sinc_cos1(v1, Z1, b1, &sh1, &c1);
    factor_sinc_cos1(v2, Z2, b2, &sh2, &c2);
    factor_sinc_cos1(v3, Z3, b3, &sh3, &c3);
    double k1 = 0.5 * b1 * sh1, k2 = 0.5 * b2 * sh2, k3 = 0.5 * b3 * sh3;
    rot_quat A = rot_i_curve_comb(c1, q0, k1, Q1);
    double f2 = c3 * k2, f3 = c2 * k3, f23 = k2 * k3;
    rot_quat E = rot_i_quat(f2 * v2.x + f3 * v3.x + f23 * m23.x, f2 * v2.y + f3 * v3.y + f23 * m23.y,
                            f2 * v2.z + f3 * v3.z + f23 * m23.z, c2 * c3 - f23 * d23);
    finish(rot_i_qmul(A, E), q);
    if (f) {
        f->e2 = rot_i_quat(k2 * v2.x, k2 * v2.y, k2 * v2.z, c2);
        f->e3 = rot_i_quat(k3 * v3.x, k3 * v3.y, k3 * v3.z, c3);
    }
}

/* bezier_q (the same bits) and the rates (the chain in the header
 * comment), omega or alpha not NULL. */
static void bezier_rates_of(const double *p, double tau, double h, const bz_factors *f,
                            rot_vec3 *omega, rot_vec3 *alpha)
{
    rot_quat e2 = f->e2, e3 = f->e3;
    rot_vec3 v1 = get_vec(p), v2 = get_vec(p + 3), v3 = get_vec(p + 6);
    double s = 1.0 - tau, t2 = tau * tau;
    /* derivatives of the cumulative basis */
    double db1 = 3.0 * s * s, db2 = 6.0 * tau * s, db3 = 3.0 * t2;
    rot_vec3 w = rot_i_scale(v1, db1);
    if (!alpha) {
        w = rot_i_add(rotate_inv(e2, w), rot_i_scale(v2, db2));
        w = rot_i_add(rotate_inv(e3, w), rot_i_scale(v3, db3));
        *omega = rot_i_scale(w, 1.0 / h);
        return;
    }
    double dd1 = -6.0 * s, dd2 = 6.0 - 12.0 * tau, dd3 = 6.0 * tau;
    rot_vec3 a = rot_i_scale(v1, dd1);
    /* factor 2 */
    rot_vec3 wb = rot_i_scale(v2, db2), wr = rotate_inv(e2, w);
    a = rot_i_add(rot_i_sub(rotate_inv(e2, a), rot_i_cross(wb, wr)), rot_i_scale(v2, dd2));
    w = rot_i_add(wr, wb);
    /* factor 3 */
    wb = rot_i_scale(v3, db3);
    wr = rotate_inv(e3, w);
    a = rot_i_add(rot_i_sub(rotate_inv(e3, a), rot_i_cross(wb, wr)), rot_i_scale(v3, dd3));
    w = rot_i_add(wr, wb);
    if (omega)
        *omega = rot_i_scale(w, 1.0 / h);
    *alpha = rot_i_scale(a, 1.0 / (h * h));
}

static void bezier_rates(rot_quat q0, const double *p, double tau, double h, rot_quat *q,
                         rot_vec3 *omega, rot_vec3 *alpha)
{
    bz_factors f;
    bezier_q(q0, p, tau, q, &f);
    bezier_rates_of(p, tau, h, &f, omega, alpha);
}

/* The squad form at tau (header comment): q0 Exp(tau phi) = c q0 +
 * k (q0 (phi, 0)) with q0 (phi, 0) formed beside the polynomials, so one
 * quaternion product (by Exp(u L)) is on the critical path. */
typedef struct sq_factors {
    rot_vec3 L, r;  /* L(tau), r = u L */
    double sh, ch;  /* sinc(|r|/2), cos(|r|/2) */
} sq_factors;

static BZ_INLINE void squad_q2(rot_quat q0, const double *p, d2 tau, rot_quat *qa,
                               rot_quat *qb, sq_factors *f)
{
    rot_vec3 phi = get_vec(p), ap = get_vec(p + 3), am = get_vec(p + 6);
    double Zp = 0.25 * rot_i_dot3(phi, phi);
    rot_quat Qp = rot_i_qmul(q0, rot_i_quat(phi.x, phi.y, phi.z, 0.0));
    d2 s = d2sub(d2k(1.0), tau), u = d2mul(d2mul(d2k(2.0), tau), s);
    d2 Lx = d2add(d2mul(d2k(ap.x), s), d2mul(d2k(am.x), tau)),
       Ly = d2add(d2mul(d2k(ap.y), s), d2mul(d2k(am.y), tau)),
       Lz = d2add(d2mul(d2k(ap.z), s), d2mul(d2k(am.z), tau));
    d2 rx = d2mul(Lx, u), ry = d2mul(Ly, u), rz = d2mul(Lz, u);
    d2 z = d2mul(d2k(0.25), d2add(d2add(d2mul(rx, rx), d2mul(ry, ry)), d2mul(rz, rz)));
    d2 sh, ch, sa, ca;
    rot_i_d2_sinc_cos_z(z, &sh, &ch);
    if (!rot_i_m2_all(rot_i_d2_le(z, d2k(ROT_HALF_PI_SQ)))) {
        /* rot_i_half_sinc_cos of that lane's r (libm beyond pi) */
        double s0 = rot_i_d2_lane0(sh), c0 = rot_i_d2_lane0(ch);
        double s1 = rot_i_d2_lane1(sh), c1 = rot_i_d2_lane1(ch);
        if (!(rot_i_d2_lane0(z) <= ROT_HALF_PI_SQ))
            factor_sinc_cos_big(rot_i_vec3(rot_i_d2_lane0(rx), rot_i_d2_lane0(ry),
                                           rot_i_d2_lane0(rz)), 1.0, &s0, &c0);
        if (!(rot_i_d2_lane1(z) <= ROT_HALF_PI_SQ))
            factor_sinc_cos_big(rot_i_vec3(rot_i_d2_lane1(rx), rot_i_d2_lane1(ry),
                                           rot_i_d2_lane1(rz)), 1.0, &s1, &c1);
        sh = rot_i_d2_set(s0, s1);
        ch = rot_i_d2_set(c0, c1);
    }
    factor_sinc_cos(phi, Zp, tau, &sa, &ca);
    q2 A = q2_comb(ca, q0, d2mul(d2mul(d2k(0.5), tau), sa), Qp);
    d2 kb = d2mul(d2k(0.5), sh);
    q2 eb = {d2mul(kb, rx), d2mul(kb, ry), d2mul(kb, rz), ch};
    finish2(q2_mul(A, eb), qa, qb);
    if (f) {
        f[0].L = rot_i_vec3(rot_i_d2_lane0(Lx), rot_i_d2_lane0(Ly), rot_i_d2_lane0(Lz));
        f[0].r = rot_i_vec3(rot_i_d2_lane0(rx), rot_i_d2_lane0(ry), rot_i_d2_lane0(rz));
        f[0].sh = rot_i_d2_lane0(sh);
        f[0].ch = rot_i_d2_lane0(ch);
        f[1].L = rot_i_vec3(rot_i_d2_lane1(Lx), rot_i_d2_lane1(Ly), rot_i_d2_lane1(Lz));
        f[1].r = rot_i_vec3(rot_i_d2_lane1(rx), rot_i_d2_lane1(ry), rot_i_d2_lane1(rz));
        f[1].sh = rot_i_d2_lane1(sh);
        f[1].ch = rot_i_d2_lane1(ch);
    }
}

/* One sample: squad_q2's operations on scalars, in the same order. */
static BZ_INLINE void squad_q(rot_quat q0, const double *p, double tau, rot_quat *q,
                              sq_factors *f)
{
    rot_vec3 phi = get_vec(p), ap = get_vec(p + 3), am = get_vec(p + 6);
    double Zp = 0.25 * rot_i_dot3(phi, phi);
    rot_quat Qp = rot_i_qmul(q0, rot_i_quat(phi.x, phi.y, phi.z, 0.0));
    double s = 1.0 - tau, u = 2.0 * tau * s;
    rot_vec3 L = rot_i_add(rot_i_scale(ap, s), rot_i_scale(am, tau));
    rot_vec3 r = rot_i_scale(L, u);
    double sh, ch, sa, ca;
    factor_sinc_cos1(r, 0.25 * rot_i_dot3(r, r), 1.0, &sh, &ch);
    factor_sinc_cos1(phi, Zp, tau, &sa, &ca);
    rot_quat A = rot_i_curve_comb(ca, q0, 0.5 * tau * sa, Qp);
    rot_quat eb = rot_i_quat(0.5 * sh * r.x, 0.5 * sh * r.y, 0.5 * sh * r.z, ch);
    finish(rot_i_qmul(A, eb), q);
    if (f) {
        f->L = L;
        f->r = r;
        f->sh = sh;
        f->ch = ch;
    }
}

/* squad_q (the same bits) and the rates, omega or alpha not NULL. */
static void squad_rates_of(const double *p, double tau, double h, const sq_factors *f,
                           rot_vec3 *omega, rot_vec3 *alpha)
{
    rot_vec3 phi = get_vec(p), ap = get_vec(p + 3), am = get_vec(p + 6);
    rot_vec3 L = f->L, r = f->r;
    double sh = f->sh, ch = f->ch;
    rot_quat eb = rot_i_quat(0.5 * sh * r.x, 0.5 * sh * r.y, 0.5 * sh * r.z, ch);
    double s = 1.0 - tau, u = 2.0 * tau * s;
    double up = 2.0 - 4.0 * tau;
    rot_vec3 dL = rot_i_sub(am, ap);
    rot_vec3 rp = rot_i_add(rot_i_scale(L, up), rot_i_scale(dL, u));
    rot_i_so3_coefs k = rot_i_so3_coefs_half(rot_i_norm3(r), sh, ch,
                                             alpha ? ROT_I_SO3_DERIV : ROT_I_SO3_GAMMA);
    rot_vec3 wa = rotate_inv(eb, phi), wb = rot_i_so3_jr_apply(r, &k, rp);
    if (omega)
        *omega = rot_i_scale(rot_i_add(wa, wb), 1.0 / h);
    if (alpha) {
        rot_vec3 rpp = rot_i_add(rot_i_scale(L, -4.0), rot_i_scale(dL, 2.0 * up));
        rot_vec3 ab = rot_i_add(rot_i_so3_jr_apply(r, &k, rpp), rot_i_so3_jr_dir_quad(r, &k, rp));
        *alpha = rot_i_scale(rot_i_sub(ab, rot_i_cross(wb, wa)), 1.0 / (h * h));
    }
}

static void squad_rates(rot_quat q0, const double *p, double tau, double h, rot_quat *q,
                        rot_vec3 *omega, rot_vec3 *alpha)
{
    sq_factors f;
    squad_q(q0, p, tau, q, &f);
    squad_rates_of(p, tau, h, &f, omega, alpha);
}

static void bezier_eval(const rot_curve *c, size_t seg, double tau, double h, rot_quat *q,
                        rot_vec3 *omega, rot_vec3 *alpha)
{
    const double *p = rot_i_curve_seg(c, seg);
    if (seg_zero(p))
        constant_out(c->q[seg], q, omega, alpha);
    else if (omega || alpha)
        bezier_rates(c->q[seg], p, tau, h, q, omega, alpha);
    else
        bezier_q(c->q[seg], p, tau, q, NULL);
}

static void squad_eval(const rot_curve *c, size_t seg, double tau, double h, rot_quat *q,
                       rot_vec3 *omega, rot_vec3 *alpha)
{
    const double *p = rot_i_curve_seg(c, seg);
    if (seg_zero(p))
        constant_out(c->q[seg], q, omega, alpha);
    else if (omega || alpha)
        squad_rates(c->q[seg], p, tau, h, q, omega, alpha);
    else
        squad_q(c->q[seg], p, tau, q, NULL);
}

/* Runs of sorted samples inside one segment (rot_curve_eval_n): the
 * per-sample formula of rot_curve_eval (bit for bit: the same inline
 * bezier_q / squad_q, or the same rates function) without the per-sample
 * search, policy and indirect call of the generic loop; the loops are
 * specialised for values only. */
static inline size_t seg_run(const rot_curve *c, size_t seg, double lim, const double *t,
                             size_t m, rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha, int squad)
{
    const double *p = rot_i_curve_seg(c, seg);
    double t0 = c->k.t[seg], h = c->k.t[seg + 1] - t0;
    rot_quat q0 = c->q[seg];
    size_t k = 0;
    if (seg_zero(p)) {
        for (; k < m && t[k] >= t0 && t[k] < lim; k++)
            constant_out(q0, &q[k], omega ? &omega[k] : NULL, alpha ? &alpha[k] : NULL);
        return k;
    }
    if (!omega && !alpha) {
        /* two samples a pass while both are in the segment */
        for (; k + 1 < m && t[k] >= t0 && t[k + 1] < lim && t[k + 1] >= t0 && t[k] < lim;
             k += 2) {
            d2 tau = rot_i_d2_div(d2sub(rot_i_d2_set(t[k], t[k + 1]), d2k(t0)), d2k(h));
            if (squad)
                squad_q2(q0, p, tau, &q[k], &q[k + 1], NULL);
            else
                bezier_q2(q0, p, tau, &q[k], &q[k + 1], NULL);
        }
        for (; k < m && t[k] >= t0 && t[k] < lim; k++) {
            if (squad)
                squad_q(q0, p, (t[k] - t0) / h, &q[k], NULL);
            else
                bezier_q(q0, p, (t[k] - t0) / h, &q[k], NULL);
        }
        return k;
    }
    /* with rates: the values two a pass, then each sample's rates */
    for (; k + 1 < m && t[k] >= t0 && t[k + 1] < lim && t[k + 1] >= t0 && t[k] < lim; k += 2) {
        d2 tau = rot_i_d2_div(d2sub(rot_i_d2_set(t[k], t[k + 1]), d2k(t0)), d2k(h));
        if (squad) {
            sq_factors f[2];
            squad_q2(q0, p, tau, &q[k], &q[k + 1], f);
            for (int l = 0; l < 2; l++)
                squad_rates_of(p, l ? rot_i_d2_lane1(tau) : rot_i_d2_lane0(tau), h, &f[l],
                               omega ? &omega[k + (size_t)l] : NULL,
                               alpha ? &alpha[k + (size_t)l] : NULL);
        } else {
            bz_factors f[2];
            bezier_q2(q0, p, tau, &q[k], &q[k + 1], f);
            for (int l = 0; l < 2; l++)
                bezier_rates_of(p, l ? rot_i_d2_lane1(tau) : rot_i_d2_lane0(tau), h, &f[l],
                                omega ? &omega[k + (size_t)l] : NULL,
                                alpha ? &alpha[k + (size_t)l] : NULL);
        }
    }
    for (; k < m && t[k] >= t0 && t[k] < lim; k++) {
        rot_vec3 *w = omega ? &omega[k] : NULL, *a = alpha ? &alpha[k] : NULL;
        double tau = (t[k] - t0) / h;
        if (squad)
            squad_rates(q0, p, tau, h, &q[k], w, a);
        else
            bezier_rates(q0, p, tau, h, &q[k], w, a);
    }
    return k;
}

static size_t bezier_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                         rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    return seg_run(c, seg, lim, t, m, q, omega, alpha, 0);
}

static size_t squad_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                        rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    return seg_run(c, seg, lim, t, m, q, omega, alpha, 1);
}

const rot_i_curve_kind rot_i_curve_bezier = {
    ROT_CURVE_BEZIER, "bezier",
    9, /* seg_doubles: v1, v2, v3 */
    0, /* key_doubles */
    6, /* work_doubles: knot rates in and out */
    1, /* uses_end */
    2, /* keys_per_segment */
    ROT_POSE_TRANSLATION_HERMITE, /* pose_translation */
    bezier_build, bezier_eval, bezier_run,
};

const rot_i_curve_kind rot_i_curve_squad = {
    ROT_CURVE_SQUAD, "squad",
    9, /* seg_doubles: phi, a^+, a^- */
    0, /* key_doubles */
    6, /* work_doubles: knot rates in and out */
    1, /* uses_end */
    2, /* keys_per_segment */
    ROT_POSE_TRANSLATION_HERMITE, /* pose_translation */
    squad_build, squad_eval, squad_run,
};

const rot_i_curve_kind rot_i_curve_hermite = {
    ROT_CURVE_HERMITE, "hermite",
    9, /* seg_doubles: v1, v2, v3 (BEZIER's evaluator) */
    6, /* key_doubles: rate_in, rate_out */
    6, /* work_doubles: knot rates in and out */
    0, /* uses_end: the rates are the caller's */
    2, /* keys_per_segment */
    /* pose_translation: pose curves of this kind are refused (no
     * translation rates); the C1 Hermite rule, were they built */
    ROT_POSE_TRANSLATION_HERMITE,
    hermite_build, bezier_eval, bezier_run,
};

/* ======================================================================
 * Public entry points
 * ==================================================================== */

rot_status rot_curve_create_hermite(const double *times, const rot_quat *keys,
                                    const rot_vec3 *rate_in, const rot_vec3 *rate_out, size_t n,
                                    const rot_curve_options *opt, rot_curve **out)
{
    /* the curve's own size first (the rates below are read only then) */
    if (!times || !keys || !rate_out || !out || n == 0 ||
        !rot_i_curve_size_ok(&rot_i_curve_hermite, n))
        return ROT_EINVAL;
    /* the option errors first, as rot_curve_create_ex's */
    rot_curve_options o;
    rot_status st = rot_i_curve_options_copy(opt, &o);
    if (st == ROT_OK)
        st = rot_i_curve_options_check(&o);
    if (st != ROT_OK)
        return st;
    for (size_t k = 0; k < n; k++)
        if (!rot_i_isfinite_vec3(&rate_out[k]) || (rate_in && !rot_i_isfinite_vec3(&rate_in[k])))
            return ROT_EDOM;
    double *kd = malloc(n * 6 * sizeof(double));
    if (!kd)
        return ROT_ENOMEM;
    for (size_t k = 0; k < n; k++) {
        put_vec(kd + 6 * k, rate_in ? rate_in[k] : rate_out[k]);
        put_vec(kd + 6 * k + 3, rate_out[k]);
    }
    st = rot_i_curve_create(ROT_CURVE_HERMITE, times, keys, kd, n, opt, out);
    free(kd);
    return st;
}

rot_status rot_curve_tangents(rot_curve_kind kind, const double *times, const rot_quat *keys,
                              size_t n, const rot_curve_options *opt, rot_vec3 *rate_in,
                              rot_vec3 *rate_out)
{
    if ((kind != ROT_CURVE_BEZIER && kind != ROT_CURVE_SQUAD) || !rate_in || !rate_out ||
        !times || !keys || n == 0)
        return ROT_EINVAL;
    /* The curve's own creation: the same checks (and error codes), the
     * same keys (normalised, sign-aligned) and steps, the same rule. */
    rot_curve *c = NULL;
    rot_status st = rot_i_curve_create(kind, times, keys, NULL, n, opt, &c);
    if (st != ROT_OK)
        return st;
    if (n == 1) {
        rate_in[0] = rate_out[0] = rot_i_vec3(0.0, 0.0, 0.0);
        rot_curve_free(c);
        return ROT_OK;
    }
    rot_curve_options o;
    (void)rot_i_curve_options_copy(opt, &o); /* validated by the creation */
    rot_vec3 *phi = malloc(3 * n * sizeof(rot_vec3));
    if (!phi) {
        rot_curve_free(c);
        return ROT_ENOMEM;
    }
    rot_vec3 *win = phi + n, *wout = win + n;
    phi[0] = rot_i_vec3(0.0, 0.0, 0.0);
    for (size_t i = 1; i < n; i++) /* curve.c's steps, bit for bit */
        phi[i] = rot_i_quat_log(rot_i_qmul(rot_i_qconj(c->q[i - 1]), c->q[i]));
    rot_i_tangent_rates(c->k.t, phi, n, &o, o.omega_start, o.omega_end, win, wout);
    memcpy(rate_in, win, n * sizeof(rot_vec3));
    memcpy(rate_out, wout, n * sizeof(rot_vec3));
    free(phi);
    rot_curve_free(c);
    return ROT_OK;
}
