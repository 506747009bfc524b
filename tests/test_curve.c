/* test_curve.c -- curves through keys: the five kinds, their continuity at
 * every knot (one-sided finite differences and analytic omega/alpha), key
 * interpolation, the scalar-spline reduction, options, extrapolation and
 * bad input.
 *
 * Independent references: the scalar natural (and clamped) cubic spline is
 * solved here by the classical second-derivative ("moment") tridiagonal
 * system, a formulation different from the library's knot-rate one;
 * tests/data/curve_natural_1axis.txt holds scipy's CubicSpline
 * (bc_type='natural') values for one case (tests/gen_curve_refs.py). Finite
 * differences use only quaternion products and logs. */
#include "testutil.h"

#include "internal.h"
#include "curve_kind.h"

#include "curve_kinds.h"

#define NK_MAX 64

/* rot_curve_eval_n against rot_curve_eval where eval_n takes its uniform-run
 * fast path (slerp recurrence, spline cubic with quaternion coefficients):
 * max component difference, and | |q| - 1 |, in units of DBL_EPSILON
 * (measured: 3.0 and 2.0; rot_curve_eval's own | |q| - 1 | reaches 2.5). */
#define FAST_ERR_TOL 4.0
#define FAST_NORM_TOL 2.0

/* Every kind: loops run k = 0 .. ROT_CURVE_KIND_COUNT - 1 over KIND(k), so a
 * new kind is tested by every such test the moment it is registered. */
#define KIND(k) ((rot_curve_kind)(k))

/* The kinds that take end conditions, and those with a tangent rule. */
static const rot_curve_kind end_kinds[3] = {ROT_CURVE_BEZIER, ROT_CURVE_SQUAD, ROT_CURVE_SPLINE};
static const rot_curve_kind tangent_kinds[2] = {ROT_CURVE_BEZIER, ROT_CURVE_SQUAD};

/* ---- helpers ------------------------------------------------------------ */

static rot_quat qexp(rot_vec3 v)
{
    rot_quat q;
    rot_quat_from_rotvec(&v, &q);
    return q;
}

static rot_vec3 qlog(rot_quat q)
{
    rot_vec3 v;
    rot_quat_to_rotvec(&q, &v);
    return v;
}

static rot_quat qmul(rot_quat a, rot_quat b)
{
    rot_quat r;
    rot_quat_mul(&a, &b, &r);
    return r;
}

static rot_quat qconj(rot_quat a)
{
    rot_quat r;
    rot_quat_conj(&a, &r);
    return r;
}

/* Rotation vector of a^-1 b. */
static rot_vec3 rel(rot_quat a, rot_quat b)
{
    return qlog(qmul(qconj(a), b));
}

static rot_vec3 vlin(double sa, rot_vec3 a, double sb, rot_vec3 b)
{
    rot_vec3 r = {sa * a.x + sb * b.x, sa * a.y + sb * b.y, sa * a.z + sb * b.z};
    return r;
}

static rot_vec3 vsub(rot_vec3 a, rot_vec3 b)
{
    return vlin(1.0, a, -1.0, b);
}

static double vnorm(rot_vec3 v)
{
    return t_vnorm(&v);
}

static rot_vec3 rand_vec(t_rng *r, double scale)
{
    rot_vec3 v = {scale * t_rng_normal(r), scale * t_rng_normal(r), scale * t_rng_normal(r)};
    return v;
}

/* Random walk keys: step rotation vectors of length up to maxstep; times with
 * spacings in [1, ratio] times a base (log-uniform). Signs randomised. */
static void make_keys(t_rng *r, size_t n, double maxstep, double ratio, double *t, rot_quat *q)
{
    t[0] = 0.3;
    q[0] = t_rng_quat(r);
    for (size_t i = 1; i < n; i++) {
        double h = 0.1 * exp(log(ratio) * t_rng_uniform(r));
        t[i] = t[i - 1] + h;
        rot_vec3 v = rand_vec(r, 1.0);
        double len = maxstep * (0.2 + 0.8 * t_rng_uniform(r));
        v = vlin(len / vnorm(v), v, 0.0, v);
        q[i] = qmul(q[i - 1], qexp(v));
    }
    for (size_t i = 0; i < n; i++)
        if (t_rng_uniform(r) < 0.5) {
            q[i].x = -q[i].x;
            q[i].y = -q[i].y;
            q[i].z = -q[i].z;
            q[i].w = -q[i].w;
        }
}

static rot_curve *make_curve(rot_curve_kind kind, const double *t, const rot_quat *q, size_t n,
                             const rot_curve_options *o)
{
    rot_curve *c = NULL;
    rot_status st = rot_curve_create_ex(kind, t, q, n, o, &c);
    ck_assert_msg(st == ROT_OK, "create kind %d n %zu: %s", (int)kind, n, rot_strerror(st));
    return c;
}

static void ev(const rot_curve *c, double t, rot_quat *q, rot_vec3 *w, rot_vec3 *a)
{
    rot_quat qq;
    rot_vec3 ww, aa;
    ck_assert_int_eq(rot_curve_eval(c, t, &qq, &ww, &aa), ROT_OK);
    if (q)
        *q = qq;
    if (w)
        *w = ww;
    if (a)
        *a = aa;
}

static rot_quat evq(const rot_curve *c, double t)
{
    rot_quat q;
    ck_assert_int_eq(rot_curve_eval(c, t, &q, NULL, NULL), ROT_OK);
    return q;
}

/* One-sided second-order finite difference of the body rate at t from the
 * side sgn (+1 right, -1 left): r(s) = log(q(t)^-1 q(t + s)),
 * omega ~ sgn (4 r(sgn d) - r(2 sgn d)) / (2 d) (r(0) = 0). */
static rot_vec3 fd_omega_side(const rot_curve *c, double t, double sgn, double d)
{
    rot_quat q0 = evq(c, t);
    rot_vec3 r1 = rel(q0, evq(c, t + sgn * d)), r2 = rel(q0, evq(c, t + 2 * sgn * d));
    return vlin(4.0 * sgn / (2 * d), r1, -sgn / (2 * d), r2);
}

/* One-sided FD of alpha at t from analytic omega: sgn(-3 w0 + 4 w1 - w2)/(2d). */
static rot_vec3 fd_alpha_side(const rot_curve *c, double t0, double sgn, double d)
{
    rot_vec3 w0, w1, w2;
    ev(c, t0, NULL, &w0, NULL);
    ev(c, t0 + sgn * d, NULL, &w1, NULL);
    ev(c, t0 + 2 * sgn * d, NULL, &w2, NULL);
    return vlin(sgn / (2 * d), vlin(-3.0, w0, 4.0, w1), -sgn / (2 * d), w2);
}

static double left_of(double t)
{
    return nextafter(t, -(double)INFINITY);
}

/* ---- key interpolation and continuity, every kind ----------------------- */

typedef struct cont_stats {
    double key_err, w_jump, a_jump, w_scale, a_scale, fdw_jump, fda_jump, fdw_err, fda_err;
} cont_stats;

static cont_stats continuity(const rot_curve *c, const double *t, const rot_quat *q, size_t n)
{
    cont_stats s;
    memset(&s, 0, sizeof s);
    double hmin = (double)INFINITY;
    for (size_t i = 1; i < n; i++)
        hmin = fmin(hmin, t[i] - t[i - 1]);
    for (size_t i = 0; i < n; i++) {
        rot_quat qr, ql;
        rot_vec3 wr, wl, ar, al;
        ev(c, t[i], &qr, &wr, &ar);
        s.key_err = fmax(s.key_err, t_quat_diff(&qr, &q[i]));
        s.w_scale = fmax(s.w_scale, vnorm(wr));
        s.a_scale = fmax(s.a_scale, vnorm(ar));
        if (i == 0 || i == n - 1) {
            ev(c, i == 0 ? t[i] : left_of(t[i]), &ql, &wl, &al);
            s.key_err = fmax(s.key_err, t_quat_diff(&ql, &q[i]) - vnorm(wl) * (t[i] - left_of(t[i])));
            continue;
        }
        /* just left of the knot: the left segment at tau = 1 - ulp; allow
         * for the motion over that ulp of time */
        ev(c, left_of(t[i]), &ql, &wl, &al);
        s.key_err = fmax(s.key_err, t_quat_diff(&ql, &q[i]) - vnorm(wl) * (t[i] - left_of(t[i])));
        s.w_scale = fmax(s.w_scale, vnorm(wl));
        s.a_scale = fmax(s.a_scale, vnorm(al));
        /* The left value is taken one ulp of time before the knot: allow
         * for the change over that ulp (alpha dt for omega, an estimate of
         * the jerk times dt for alpha); with t ~ 1e3 the ulp is ~1e-13. */
        double dt = t[i] - left_of(t[i]);
        double dj = 1e-4 * (t[i] - t[i - 1]);
        rot_vec3 aj;
        ev(c, t[i] - dj, NULL, NULL, &aj);
        double jerk = vnorm(vsub(al, aj)) / dj;
        s.w_jump = fmax(s.w_jump, vnorm(vsub(wr, wl)) - 2.0 * vnorm(al) * dt);
        s.a_jump = fmax(s.a_jump, vnorm(vsub(ar, al)) - 2.0 * jerk * dt);
        /* Finite differences with a step well inside both segments. */
        double d = 1e-4 * fmin(t[i] - t[i - 1], t[i + 1] - t[i]);
        rot_vec3 fr = fd_omega_side(c, t[i], 1.0, d), fl = fd_omega_side(c, t[i], -1.0, d);
        s.fdw_jump = fmax(s.fdw_jump, vnorm(vsub(fr, fl)));
        s.fdw_err = fmax(s.fdw_err, fmax(vnorm(vsub(fr, wr)), vnorm(vsub(fl, wl))));
        rot_vec3 gr = fd_alpha_side(c, t[i], 1.0, d), gl = fd_alpha_side(c, left_of(t[i]), -1.0, d);
        s.fda_jump = fmax(s.fda_jump, vnorm(vsub(gr, gl)));
        s.fda_err = fmax(s.fda_err, fmax(vnorm(vsub(gr, ar)), vnorm(vsub(gl, al))));
    }
    (void)hmin;
    /* Rates inside the segments set the scale too (C1/C2 "relative" means
     * relative to the curve's own rates). */
    for (size_t i = 1; i < n; i++)
        for (int k = 1; k < 16; k++) {
            rot_vec3 w, a;
            ev(c, t[i - 1] + (t[i] - t[i - 1]) * k / 16.0, NULL, &w, &a);
            s.w_scale = fmax(s.w_scale, vnorm(w));
            s.a_scale = fmax(s.a_scale, vnorm(a));
        }
    return s;
}

/* Keys interpolated to 1e-13 and C0/C1/C2 as claimed, for every kind, on
 * random keys with steps up to 1.5 rad and spacing ratios up to 10. */
START_TEST(test_continuity_all_kinds)
{
    t_rng r = {11};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    for (int trial = 0; trial < 6; trial++) {
        size_t n = 3 + (size_t)(t_rng_uniform(&r) * 10);
        make_keys(&r, n, 1.5, 10.0, t, q);
        FOR_KEY_KINDS(k) {
            size_t nn = n;
            double tr[NK_MAX];
            memcpy(tr, t, n * sizeof *t);
            if (KIND(k) == ROT_CURVE_SPLINE_RECURSIVE) {
                /* the recursion only survives a few keys, and spacing jumps
                 * amplify it (c ~ h_{i+1}/h_i, b ~ (h_{i+1}/h_i)^2): four
                 * keys, ratios <= 1.5 */
                nn = n < 4 ? n : 4;
                for (size_t i = 1; i < nn; i++)
                    tr[i] = tr[i - 1] + 0.2 * (1.0 + 0.5 * (double)(i % 2));
            }
            rot_curve *c = make_curve(KIND(k), tr, q, nn, NULL);
            cont_stats s = continuity(c, tr, q, nn);
            ck_assert_msg(s.key_err <= 1e-13, "kind %d key err %g", k, s.key_err);
            if (KIND(k) != ROT_CURVE_SLERP) {
                /* C1: analytic and one-sided finite-difference rates agree
                 * across each knot. */
                ck_assert_msg(s.w_jump <= 1e-12 * s.w_scale, "kind %d w jump %g (scale %g)", k,
                              s.w_jump, s.w_scale);
                ck_assert_msg(s.fdw_jump <= 1e-6 * s.w_scale, "kind %d fd w jump %g", k,
                              s.fdw_jump);
                ck_assert_msg(s.fdw_err <= 1e-6 * s.w_scale, "kind %d fd w err %g", k, s.fdw_err);
            } else {
                /* C0 only: the rate jumps, and the analytic rate still
                 * matches the finite differences on each side. */
                ck_assert_msg(s.w_jump > 1e-3 * s.w_scale, "slerp should jump");
                ck_assert_msg(s.fdw_err <= 1e-6 * s.w_scale, "slerp fd w err %g", s.fdw_err);
            }
            if (KIND(k) == ROT_CURVE_SPLINE || KIND(k) == ROT_CURVE_SPLINE_RECURSIVE) {
                ck_assert_msg(s.a_jump <= 1e-10 * s.a_scale, "kind %d a jump %g (scale %g)", k,
                              s.a_jump, s.a_scale);
                ck_assert_msg(s.fda_jump <= 1e-5 * s.a_scale, "kind %d fd a jump %g (scale %g)",
                              k, s.fda_jump, s.a_scale);
            }
            /* analytic alpha agrees with one-sided FD of omega on each side */
            ck_assert_msg(s.fda_err <= 1e-5 * fmax(s.a_scale, s.w_scale), "kind %d fd a err %g", k,
                          s.fda_err);
            rot_curve_free(c);
        }
    }
}
END_TEST

/* Inside segments: omega and alpha against central finite differences. */
START_TEST(test_fd_inside_segments)
{
    t_rng r = {12};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    size_t n = 8;
    make_keys(&r, n, 2.0, 30.0, t, q);
    FOR_KEY_KINDS(k) {
        size_t nn = KIND(k) == ROT_CURVE_SPLINE_RECURSIVE ? 4 : n;
        rot_curve *c = make_curve(KIND(k), t, q, nn, NULL);
        for (int s = 0; s < 40; s++) {
            size_t i = 1 + (size_t)(t_rng_uniform(&r) * (double)(nn - 1));
            double h = t[i] - t[i - 1];
            double tt = t[i - 1] + h * (0.05 + 0.9 * t_rng_uniform(&r));
            double d = 1e-5 * h;
            rot_quat q0;
            rot_vec3 w0, a0, wp, wm;
            ev(c, tt, &q0, &w0, &a0);
            ck_assert(fabs(rot_quat_norm(&q0) - 1.0) <= 4e-16);
            rot_vec3 fdw = vlin(1.0 / (2 * d), rel(evq(c, tt - d), evq(c, tt + d)), 0.0, w0);
            /* the relative rotation over [t-d, t+d] is expressed in the frame
             * at t-d; map to t: to second order it is the same vector. */
            ev(c, tt + d, NULL, &wp, NULL);
            ev(c, tt - d, NULL, &wm, NULL);
            rot_vec3 fda = vlin(1.0 / (2 * d), wp, -1.0 / (2 * d), wm);
            double ws = fmax(vnorm(w0), 1.0 / h), as = fmax(vnorm(a0), ws / h);
            ck_assert_msg(vnorm(vsub(fdw, w0)) <= 1e-7 * ws, "kind %d omega fd %g vs %g", k,
                          vnorm(vsub(fdw, w0)), ws);
            ck_assert_msg(vnorm(vsub(fda, a0)) <= 1e-6 * as, "kind %d alpha fd %g vs %g", k,
                          vnorm(vsub(fda, a0)), as);
        }
        rot_curve_free(c);
    }
}
END_TEST

/* ---- the spline: scalar reduction, hard cases ---------------------------- */

/* Scalar cubic spline by moments M_k = s''(t_k): the classical tridiagonal
 * system h_k M_{k-1} + 2(h_k + h_{k+1}) M_k + h_{k+1} M_{k+1} =
 * 6 (d_{k+1} - d_k), d_k = (y_k - y_{k-1})/h_k, with natural (M = 0) or
 * clamped (given slopes) ends. Then s, s', s'' at t. */
typedef struct sspline {
    size_t n;
    double t[NK_MAX], y[NK_MAX], M[NK_MAX];
} sspline;

static void sspline_build(sspline *s, const double *t, const double *y, size_t n, int clamped,
                          double s0, double s1)
{
    double a[NK_MAX], b[NK_MAX], c[NK_MAX], d[NK_MAX];
    s->n = n;
    memcpy(s->t, t, n * sizeof *t);
    memcpy(s->y, y, n * sizeof *y);
    for (size_t k = 0; k < n; k++) {
        a[k] = b[k] = c[k] = d[k] = 0.0;
        if (k > 0 && k + 1 < n) {
            double hl = t[k] - t[k - 1], hr = t[k + 1] - t[k];
            a[k] = hl;
            b[k] = 2 * (hl + hr);
            c[k] = hr;
            d[k] = 6 * ((y[k + 1] - y[k]) / hr - (y[k] - y[k - 1]) / hl);
        } else if (!clamped) {
            b[k] = 1.0;
        } else if (k == 0) {
            double h = t[1] - t[0];
            b[k] = 2 * h;
            c[k] = h;
            d[k] = 6 * ((y[1] - y[0]) / h - s0);
        } else {
            double h = t[k] - t[k - 1];
            a[k] = h;
            b[k] = 2 * h;
            d[k] = 6 * (s1 - (y[k] - y[k - 1]) / h);
        }
    }
    for (size_t k = 1; k < n; k++) {
        double m = a[k] / b[k - 1];
        b[k] -= m * c[k - 1];
        d[k] -= m * d[k - 1];
    }
    s->M[n - 1] = d[n - 1] / b[n - 1];
    for (size_t k = n - 1; k-- > 0;)
        s->M[k] = (d[k] - c[k] * s->M[k + 1]) / b[k];
}

static void sspline_eval(const sspline *s, double t, double *y, double *dy, double *ddy)
{
    size_t i = 1;
    while (i + 1 < s->n && t >= s->t[i])
        i++;
    double h = s->t[i] - s->t[i - 1], A = (s->t[i] - t) / h, B = (t - s->t[i - 1]) / h;
    double M0 = s->M[i - 1], M1 = s->M[i];
    *y = A * s->y[i - 1] + B * s->y[i] + ((A * A * A - A) * M0 + (B * B * B - B) * M1) * h * h / 6;
    *dy = (s->y[i] - s->y[i - 1]) / h - (3 * A * A - 1) / 6 * h * M0 + (3 * B * B - 1) / 6 * h * M1;
    *ddy = A * M0 + B * M1;
}

/* Keys about one fixed axis reproduce the scalar natural cubic spline of
 * the angle: q, omega and alpha, at knots and inside, with steps up to 3
 * rad and spacing ratios of 100. */
START_TEST(test_spline_single_axis)
{
    t_rng r = {13};
    for (int trial = 0; trial < 4; trial++) {
        size_t n = 4 + (size_t)(trial * 5);
        double t[NK_MAX], y[NK_MAX];
        rot_quat q[NK_MAX];
        rot_vec3 axis = rand_vec(&r, 1.0);
        axis = vlin(1.0 / vnorm(axis), axis, 0.0, axis);
        t[0] = -1.0;
        y[0] = 0.7;
        for (size_t i = 1; i < n; i++) {
            t[i] = t[i - 1] + 0.05 * exp(log(100.0) * t_rng_uniform(&r));
            y[i] = y[i - 1] + (2 * t_rng_uniform(&r) - 1) * 3.0;
        }
        for (size_t i = 0; i < n; i++)
            q[i] = qexp(vlin(y[i], axis, 0.0, axis));
        for (int clamped = 0; clamped < 2; clamped++) {
            rot_curve_options o;
            ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
            double s0 = 0.3, s1 = -1.2;
            if (clamped) {
                o.end = ROT_CURVE_END_CLAMPED;
                o.omega_start = vlin(s0, axis, 0.0, axis);
                o.omega_end = vlin(s1, axis, 0.0, axis);
            }
            sspline ss;
            sspline_build(&ss, t, y, n, clamped, s0, s1);
            rot_curve *c = make_curve(ROT_CURVE_SPLINE, t, q, n, &o);
            double ys = 0, dys = 0, ddys = 0;
            for (size_t i = 0; i < n; i++)
                ys = fmax(ys, fabs(y[i]));
            for (int s = 0; s <= 400; s++) {
                double tt = t[0] + (t[n - 1] - t[0]) * s / 400.0;
                double yy, dy, ddy;
                sspline_eval(&ss, tt, &yy, &dy, &ddy);
                dys = fmax(dys, fabs(dy));
                ddys = fmax(ddys, fabs(ddy));
            }
            for (int s = 0; s <= 400; s++) {
                double tt = fmin(t[0] + (t[n - 1] - t[0]) * s / 400.0, t[n - 1]);
                double yy, dy, ddy;
                sspline_eval(&ss, tt, &yy, &dy, &ddy);
                rot_quat qc, qr = qexp(vlin(yy, axis, 0.0, axis));
                rot_vec3 w, a;
                ev(c, tt, &qc, &w, &a);
                ck_assert_msg(t_quat_diff(&qc, &qr) <= 1e-13 * fmax(1.0, ys),
                              "q %g at %g", t_quat_diff(&qc, &qr), tt);
                rot_vec3 wr = vlin(dy, axis, 0.0, axis), ar = vlin(ddy, axis, 0.0, axis);
                ck_assert_msg(vnorm(vsub(w, wr)) <= 1e-12 * dys, "omega %g / %g at %g (i=%d) clamped %d n %zu: %g %g",
                              vnorm(vsub(w, wr)), dys, tt, s, clamped, n, rot_i_dot3(w, axis), dy);
                ck_assert_msg(vnorm(vsub(a, ar)) <= 1e-11 * ddys, "alpha %g / %g",
                              vnorm(vsub(a, ar)), ddys);
            }
            rot_curve_free(c);
        }
    }
}
END_TEST

/* scipy.interpolate.CubicSpline(bc_type='natural') values of one case
 * (tests/gen_curve_refs.py): columns t, angle, rate, acceleration. */
START_TEST(test_spline_scipy_reference)
{
    size_t rows = 0, krows = 0;
    double *keys = t_read_table(ROT_TEST_DATA "/curve_natural_1axis_keys.txt", 2, &krows);
    double *ref = t_read_table(ROT_TEST_DATA "/curve_natural_1axis.txt", 4, &rows);
    ck_assert_ptr_nonnull(keys);
    ck_assert_ptr_nonnull(ref);
    ck_assert(krows >= 3 && krows <= NK_MAX && rows > 10);
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    rot_vec3 axis = {0.48, -0.6, 0.64}; /* unit */
    for (size_t i = 0; i < krows; i++) {
        t[i] = keys[2 * i];
        q[i] = qexp(vlin(keys[2 * i + 1], axis, 0.0, axis));
    }
    rot_curve *c = make_curve(ROT_CURVE_SPLINE, t, q, krows, NULL);
    for (size_t k = 0; k < rows; k++) {
        const double *rw = ref + 4 * k;
        rot_quat qc, qr = qexp(vlin(rw[1], axis, 0.0, axis));
        rot_vec3 w, a;
        ev(c, rw[0], &qc, &w, &a);
        ck_assert_msg(t_quat_diff(&qc, &qr) <= 1e-13, "q at %g: %g", rw[0], t_quat_diff(&qc, &qr));
        ck_assert(fabs(rot_i_dot3(w, axis) - rw[2]) <= 1e-12 * fmax(1.0, fabs(rw[2])));
        ck_assert(fabs(rot_i_dot3(a, axis) - rw[3]) <= 1e-11 * fmax(1.0, fabs(rw[3])));
    }
    rot_curve_free(c);
    free(keys);
    free(ref);
}
END_TEST

/* n = 2 spline (natural) is the slerp. */
START_TEST(test_spline_two_keys_is_slerp)
{
    t_rng r = {14};
    for (int trial = 0; trial < 20; trial++) {
        double t[2] = {1.0, 1.0 + 0.01 + 10 * t_rng_uniform(&r)};
        rot_quat q[2] = {t_rng_quat(&r), t_rng_quat(&r)};
        FOR_KEY_KINDS(k) {
            if (KIND(k) == ROT_CURVE_SPLINE_RECURSIVE)
                continue; /* the recursion starts at rest: not slerp */
            rot_curve *c = make_curve(KIND(k), t, q, 2, NULL);
            for (int s = 0; s <= 10; s++) {
                double u = s / 10.0;
                rot_quat a = evq(c, t[0] + u * (t[1] - t[0])), b;
                rot_slerp(&q[0], &q[1], u, &b);
                ck_assert_msg(t_quat_diff(&a, &b) <= 2e-15, "kind %d diff %g", k,
                              t_quat_diff(&a, &b));
            }
            rot_curve_free(c);
        }
    }
}
END_TEST

/* Steps up to nearly pi and spacing ratios of 1000: still C2 to 1e-10
 * relative, keys to 1e-13. */
START_TEST(test_spline_hard_cases)
{
    t_rng r = {15};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    for (int trial = 0; trial < 8; trial++) {
        size_t n = 6 + (size_t)(t_rng_uniform(&r) * 30);
        make_keys(&r, n, 0.999 * T_PI, 1000.0, t, q);
        /* force the extreme ratio between two neighbouring segments:
         * h_2 = 1000 h_1 */
        double shift = 1000.0 * (t[1] - t[0]) - (t[2] - t[1]);
        for (size_t i = 2; i < n; i++)
            t[i] += shift;
        rot_curve *c = make_curve(ROT_CURVE_SPLINE, t, q, n, NULL);
        cont_stats s = continuity(c, t, q, n);
        ck_assert_msg(s.key_err <= 1e-13, "key err %g", s.key_err);
        ck_assert_msg(s.w_jump <= 1e-12 * s.w_scale, "w jump %g / %g", s.w_jump, s.w_scale);
        ck_assert_msg(s.a_jump <= 1e-10 * s.a_scale, "a jump %g / %g", s.a_jump, s.a_scale);
        /* natural ends */
        rot_vec3 a0, a1;
        ev(c, t[0], NULL, NULL, &a0);
        ev(c, t[n - 1], NULL, NULL, &a1);
        ck_assert(vnorm(a0) <= 1e-10 * s.a_scale && vnorm(a1) <= 1e-10 * s.a_scale);
        rot_curve_free(c);
    }
}
END_TEST

/* Clamped ends give the requested rates; periodic closes with matching
 * omega and alpha; bad periodic input is refused. */
START_TEST(test_spline_end_conditions)
{
    t_rng r = {16};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    size_t n = 9;
    make_keys(&r, n, 1.2, 5.0, t, q);
    rot_curve_options o;
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.end = ROT_CURVE_END_CLAMPED;
    o.omega_start = rand_vec(&r, 2.0);
    o.omega_end = rand_vec(&r, 2.0);
    for (int k = 0; k < 3; k++) {
        rot_curve *c = make_curve(end_kinds[k], t, q, n, &o);
        rot_vec3 w0, w1;
        ev(c, t[0], NULL, &w0, NULL);
        ev(c, t[n - 1], NULL, &w1, NULL);
        ck_assert_msg(vnorm(vsub(w0, o.omega_start)) <= 1e-12 * vnorm(o.omega_start) &&
                          vnorm(vsub(w1, o.omega_end)) <= 1e-12 * vnorm(o.omega_end),
                      "kind %d clamped %g %g", k, vnorm(vsub(w0, o.omega_start)),
                      vnorm(vsub(w1, o.omega_end)));
        cont_stats s = continuity(c, t, q, n);
        ck_assert(s.key_err <= 1e-13 && s.w_jump <= 1e-12 * s.w_scale);
        if (end_kinds[k] == ROT_CURVE_SPLINE)
            ck_assert_msg(s.a_jump <= 1e-10 * s.a_scale, "clamped a jump %g scale %g", s.a_jump, s.a_scale);
        rot_curve_free(c);
    }
    /* periodic: close the loop with the first key (sign flipped) */
    q[n - 1] = q[0];
    q[n - 1].x = -q[n - 1].x;
    q[n - 1].y = -q[n - 1].y;
    q[n - 1].z = -q[n - 1].z;
    q[n - 1].w = -q[n - 1].w;
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.end = ROT_CURVE_END_PERIODIC;
    for (int k = 0; k < 3; k++) {
        rot_curve *c = make_curve(end_kinds[k], t, q, n, &o);
        rot_quat q0, q1;
        rot_vec3 w0, w1, a0, a1;
        ev(c, t[0], &q0, &w0, &a0);
        ev(c, left_of(t[n - 1]), &q1, &w1, &a1);
        cont_stats s = continuity(c, t, q, n);
        ck_assert(t_quat_diff(&q0, &q1) <= 1e-13);
        ck_assert_msg(vnorm(vsub(w0, w1)) <= 1e-12 * s.w_scale, "kind %d periodic w %g", k,
                      vnorm(vsub(w0, w1)));
        ck_assert(s.w_jump <= 1e-12 * s.w_scale);
        if (end_kinds[k] == ROT_CURVE_SPLINE) {
            ck_assert_msg(vnorm(vsub(a0, a1)) <= 1e-10 * s.a_scale, "periodic a %g",
                          vnorm(vsub(a0, a1)));
            ck_assert(s.a_jump <= 1e-10 * s.a_scale);
        }
        rot_curve_free(c);
    }
    /* the smallest loop, n = 3 (the cyclic system has two unknowns whose
     * neighbours coincide) */
    {
        double t3[3] = {0.0, 0.7, 1.1};
        rot_quat q3[3] = {q[0], q[3], q[0]};
        for (int k = 0; k < 3; k++) {
            rot_curve *c = make_curve(end_kinds[k], t3, q3, 3, &o);
            rot_vec3 w0, w1, a0, a1;
            ev(c, t3[0], NULL, &w0, &a0);
            ev(c, left_of(t3[2]), NULL, &w1, &a1);
            cont_stats s = continuity(c, t3, q3, 3);
            ck_assert(s.key_err <= 1e-13 && s.w_jump <= 1e-12 * s.w_scale);
            ck_assert(vnorm(vsub(w0, w1)) <= 1e-12 * s.w_scale);
            if (end_kinds[k] == ROT_CURVE_SPLINE)
                ck_assert(s.a_jump <= 1e-10 * s.a_scale && vnorm(vsub(a0, a1)) <= 1e-10 * s.a_scale);
            rot_curve_free(c);
        }
    }
    /* not closed -> EDOM, too few keys -> EINVAL; *out untouched */
    rot_curve *sentinel = (rot_curve *)&o, *c = sentinel;
    q[n - 1] = q[n - 2];
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SPLINE, t, q, n, &o, &c), ROT_EDOM);
    ck_assert_ptr_eq(c, sentinel);
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SPLINE, t, q, 2, &o, &c), ROT_EINVAL);
    ck_assert_ptr_eq(c, sentinel);
}
END_TEST

/* ---- the recursive scheme ------------------------------------------------ */

/* Keys at a constant rate (uniform times): the exact answer is the constant
 * rate, which the globally solved natural spline reproduces; the recursion
 * starts at rest and its error at the last key grows about 2 + sqrt 3 per
 * knot until it is refused with ROT_ERANGE. */
START_TEST(test_recursive_divergence)
{
    rot_vec3 step = {0.3, -0.2, 0.1};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    q[0] = qexp(vlin(1.0, (rot_vec3){0.5, 0.1, -0.7}, 0.0, step));
    for (size_t i = 0; i < 30; i++) {
        t[i] = (double)i;
        if (i > 0)
            q[i] = qmul(q[i - 1], qexp(step));
    }
    double prev_err = 0.0;
    int grew = 0;
    size_t nmax = 0;
    for (size_t n = 3; n < 30; n++) {
        rot_curve *c = NULL;
        rot_status st = rot_curve_create(ROT_CURVE_SPLINE_RECURSIVE, t, q, n, &c);
        if (st == ROT_ERANGE) {
            ck_assert_ptr_null(c);
            nmax = n;
            break;
        }
        ck_assert_int_eq(st, ROT_OK);
        cont_stats s = continuity(c, t, q, n);
        ck_assert(s.key_err <= 1e-13);
        rot_vec3 w;
        ev(c, t[n - 1], NULL, &w, NULL);
        double err = vnorm(vsub(w, step));
        if (n > 4) {
            double ratio = err / prev_err;
            ck_assert_msg(ratio > 3.0 && ratio < 4.5, "growth ratio %g at n %zu", ratio, n);
            grew++;
        }
        prev_err = err;
        rot_curve_free(c);
    }
    ck_assert_msg(grew >= 3 && nmax > 0 && nmax < 15, "grew %d, refused at %zu", grew, nmax);
    /* The globally solved spline on the same 29 keys is fine (rate exact in
     * the middle, where the natural ends have decayed). */
    rot_curve *c = make_curve(ROT_CURVE_SPLINE, t, q, 29, NULL);
    rot_vec3 w;
    ev(c, t[14] + 0.3, NULL, &w, NULL);
    ck_assert_msg(vnorm(vsub(w, step)) <= 1e-6, "spline mid rate %g", vnorm(vsub(w, step)));
    rot_curve_free(c);
}
END_TEST

/* ---- Bezier and squad: time-corrected tangents ---------------------------- */

START_TEST(test_tangent_rules_nonuniform)
{
    t_rng r = {17};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    size_t n = 7;
    make_keys(&r, n, 1.0, 20.0, t, q);
    rot_curve_options o;
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    for (int k = 0; k < 2; k++) {
        o.tangent = ROT_CURVE_TANGENT_CATMULL_ROM;
        rot_curve *c = make_curve(tangent_kinds[k], t, q, n, &o);
        cont_stats s = continuity(c, t, q, n);
        ck_assert(s.w_jump <= 1e-12 * s.w_scale);
        rot_curve_free(c);
        /* Shoemake's uniform rules on non-uniform knots: the rate jumps. */
        o.tangent = ROT_CURVE_TANGENT_SHOEMAKE;
        c = make_curve(tangent_kinds[k], t, q, n, &o);
        s = continuity(c, t, q, n);
        ck_assert(s.key_err <= 1e-13);
        ck_assert_msg(s.w_jump >= 1e-2 * s.w_scale, "kind %d shoemake jump %g", k, s.w_jump);
        rot_curve_free(c);
    }
    /* uniform knots: both rules coincide */
    for (size_t i = 0; i < n; i++)
        t[i] = 0.5 * (double)i;
    for (int k = 0; k < 2; k++) {
        o.tangent = ROT_CURVE_TANGENT_CATMULL_ROM;
        rot_curve *a = make_curve(tangent_kinds[k], t, q, n, &o);
        o.tangent = ROT_CURVE_TANGENT_SHOEMAKE;
        rot_curve *b = make_curve(tangent_kinds[k], t, q, n, &o);
        for (int s = 0; s <= 60; s++) {
            double tt = t[n - 1] * s / 60.0;
            rot_quat qa = evq(a, tt), qb = evq(b, tt);
            ck_assert(t_quat_diff(&qa, &qb) <= 1e-14);
        }
        rot_curve_free(a);
        rot_curve_free(b);
    }
}
END_TEST

/* Squad with uniform knots uses Shoemake's s_k = q_k exp(a_k),
 * a_k = -(log(q_k^-1 q_{k+1}) + log(q_k^-1 q_{k-1}))/4, in the rotation-vector
 * form of issue 12: R(tau) = q_i exp(tau log(q_i^-1 q_{i+1}))
 * exp(u ((1 - tau) a_i + tau a_{i+1})), u = 2 tau (1 - tau) (the relative
 * rotation of Shoemake's outer slerp, slerp(q,q)^-1 slerp(s,s), replaced by
 * the exponential of the linear interpolation of its end values a_i,
 * a_{i+1}). Compare at interior segments with that formula transcribed here
 * from the public rotation-vector functions. */
START_TEST(test_squad_shoemake_formula)
{
    t_rng r = {18};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    size_t n = 6;
    make_keys(&r, n, 1.0, 1.0, t, q);
    for (size_t i = 0; i < n; i++)
        t[i] = (double)i;
    for (size_t i = 1; i < n; i++) /* align signs as the curve does */
        if (rot_quat_dot(&q[i - 1], &q[i]) < 0) {
            q[i].x = -q[i].x; q[i].y = -q[i].y; q[i].z = -q[i].z; q[i].w = -q[i].w;
        }
    rot_curve *c = make_curve(ROT_CURVE_SQUAD, t, q, n, NULL);
    rot_vec3 a[NK_MAX];
    for (size_t i = 1; i + 1 < n; i++)
        a[i] = vlin(-0.25, rel(q[i], q[i + 1]), -0.25, rel(q[i], q[i - 1]));
    for (size_t i = 1; i + 1 < n - 1; i++) {
        for (int k = 1; k < 10; k++) {
            double u = k / 10.0, w = 2 * u * (1 - u);
            rot_quat got = evq(c, t[i] + u);
            rot_vec3 step = rel(q[i], q[i + 1]);
            rot_vec3 l = vlin(w * (1 - u), a[i], w * u, a[i + 1]);
            rot_quat ref = qmul(qmul(q[i], qexp(vlin(u, step, 0.0, step))), qexp(l));
            ck_assert_msg(t_quat_diff(&got, &ref) <= 1e-14, "squad %g", t_quat_diff(&got, &ref));
        }
    }
    rot_curve_free(c);
}
END_TEST

/* ---- signs, n = 1, extrapolation, eval_n ----------------------------------- */

START_TEST(test_sign_invariance)
{
    t_rng r = {19};
    double t[NK_MAX];
    rot_quat q[NK_MAX], p[NK_MAX];
    size_t n = 8;
    make_keys(&r, n, 1.0, 3.0, t, q);
    for (size_t i = 0; i < n; i++) {
        p[i] = q[i];
        if (i % 3 == 1) {
            p[i].x = -p[i].x; p[i].y = -p[i].y; p[i].z = -p[i].z; p[i].w = -p[i].w;
        }
    }
    FOR_KINDS_WITH_STEP(k) {
        size_t nn = KIND(k) == ROT_CURVE_SPLINE_RECURSIVE ? 4 : n;
        rot_curve *a = make_curve(KIND(k), t, q, nn, NULL), *b = make_curve(KIND(k), t, p, nn, NULL);
        for (int s = 0; s <= 50; s++) {
            double tt = t[0] + (t[nn - 1] - t[0]) * s / 50.0;
            rot_quat qa, qb;
            rot_vec3 wa, wb;
            ev(a, tt, &qa, &wa, NULL);
            ev(b, tt, &qb, &wb, NULL);
            ck_assert(t_quat_diff(&qa, &qb) <= 1e-15 && vnorm(vsub(wa, wb)) <= 1e-12);
        }
        rot_curve_free(a);
        rot_curve_free(b);
    }
}
END_TEST

START_TEST(test_single_key_and_extrapolation)
{
    t_rng r = {20};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    size_t n = 5;
    make_keys(&r, n, 1.0, 3.0, t, q);
    rot_curve_options o;
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    FOR_KINDS_WITH_STEP(k) {
        /* n = 1: constant */
        rot_curve *c = make_curve(KIND(k), t, q, 1, NULL);
        rot_quat qq;
        rot_vec3 w, a;
        ev(c, -100.0, &qq, &w, &a);
        ck_assert(t_quat_diff(&qq, &q[0]) <= 3e-16 && vnorm(w) == 0 && vnorm(a) == 0);
        ck_assert_uint_eq(rot_curve_key_count(c), 1);
        rot_curve_free(c);
        /* CLAMP (default): end keys held, zero rates */
        c = make_curve(KIND(k), t, q, n, NULL);
        ev(c, t[0] - 1.0, &qq, &w, &a);
        ck_assert(t_quat_diff(&qq, &q[0]) <= 3e-16 && vnorm(w) == 0 && vnorm(a) == 0);
        ev(c, t[n - 1] + 1.0, &qq, &w, &a);
        ck_assert(t_quat_diff(&qq, &q[n - 1]) <= 1e-13 && vnorm(w) == 0 && vnorm(a) == 0);
        rot_curve_free(c);
        /* EXTEND: the end segments continue smoothly */
        o.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
        c = make_curve(KIND(k), t, q, n, &o);
        if (KIND(k) == ROT_CURVE_STEP) {
            /* a step curve continued: the end keys are held, zero rates */
            ev(c, t[0] - 3.0, &qq, &w, &a);
            ck_assert(t_quat_diff(&qq, &q[0]) <= 3e-16 && vnorm(w) == 0 && vnorm(a) == 0);
            ev(c, t[n - 1] + 3.0, &qq, &w, &a);
            ck_assert(t_quat_diff(&qq, &q[n - 1]) <= 3e-16 && vnorm(w) == 0 && vnorm(a) == 0);
        }
        for (int side = 0; side < 2 && KIND(k) != ROT_CURVE_STEP; side++) {
            /* second-order symmetric check across the end: x(te - d) +
             * x(te + d) - 2 x(te) = O(d^2) for omega and alpha */
            double te = side ? t[n - 1] : t[0], d = 1e-6, sg = side ? 1.0 : -1.0;
            rot_quat qi, qo;
            rot_vec3 wi, wo, ai, ao, we, ae;
            ev(c, te - sg * d, &qi, &wi, &ai);
            ev(c, te + sg * d, &qo, &wo, &ao);
            ev(c, side ? left_of(te) : te, NULL, &we, &ae);
            ck_assert(t_quat_diff(&qi, &qo) <= 3.0 * d * fmax(1.0, vnorm(wi)));
            rot_vec3 d2w = vlin(1.0, vlin(1.0, wi, 1.0, wo), -2.0, we);
            rot_vec3 d2a = vlin(1.0, vlin(1.0, ai, 1.0, ao), -2.0, ae);
            ck_assert_msg(vnorm(d2w) <= 1e-8 * fmax(1, vnorm(wi)), "kind %d ext w %g", k,
                          vnorm(d2w));
            ck_assert_msg(vnorm(d2a) <= 1e-6 * fmax(1, vnorm(ai)), "kind %d ext a %g", k,
                          vnorm(d2a));
            ck_assert(vnorm(wo) > 0.0);
        }
        if (KIND(k) == ROT_CURVE_SLERP) { /* constant rate on the geodesic */
            rot_quat qe, ref;
            ev(c, t[n - 1] + 0.5 * (t[n - 1] - t[n - 2]), &qe, NULL, NULL);
            rot_slerp(&q[n - 2], &q[n - 1], 1.5, &ref);
            ck_assert(t_quat_diff(&qe, &ref) <= 1e-15);
        }
        rot_curve_free(c);
        /* ERROR: refused, outputs untouched */
        o.extrapolate = ROT_CURVE_EXTRAPOLATE_ERROR;
        c = make_curve(KIND(k), t, q, n, &o);
        rot_quat keep = {9, 9, 9, 9};
        rot_vec3 kw = {7, 7, 7};
        qq = keep;
        w = kw;
        ck_assert_int_eq(rot_curve_eval(c, t[0] - 1e-9, &qq, &w, NULL), ROT_EDOM);
        ck_assert_int_eq(rot_curve_eval(c, t[n - 1] + 1e-9, &qq, &w, NULL), ROT_EDOM);
        ck_assert(qq.x == 9 && w.x == 7);
        ck_assert_int_eq(rot_curve_eval(c, t[n - 1], &qq, &w, NULL), ROT_OK);
        rot_curve_free(c);
        o.extrapolate = ROT_CURVE_EXTRAPOLATE_CLAMP;
    }
}
END_TEST

START_TEST(test_eval_n_matches_eval)
{
    t_rng r = {21};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    size_t n = 40;
    make_keys(&r, n, 1.0, 10.0, t, q);
    enum { M = 700 };
    double *ts = malloc(M * sizeof *ts);
    rot_quat *qs = malloc(M * sizeof *qs);
    rot_vec3 *ws = malloc(M * sizeof *ws), *as = malloc(M * sizeof *as);
    ck_assert(ts && qs && ws && as);
    FOR_KINDS_WITH_STEP(k) {
        size_t nn = KIND(k) == ROT_CURVE_SPLINE_RECURSIVE ? 5 : n;
        rot_curve *c = make_curve(KIND(k), t, q, nn, NULL);
        double span = t[nn - 1] - t[0];
        for (int pattern = 0; pattern < 3; pattern++) {
            for (size_t i = 0; i < M; i++) {
                double u = pattern == 0 ? (double)i / (M - 1)      /* sorted */
                         : pattern == 1 ? t_rng_uniform(&r)        /* random */
                                        : (double)(i / 7) / (M / 7); /* repeats, jumps */
                ts[i] = t[0] - 0.05 * span + 1.1 * span * u;
            }
            if (pattern == 2)
                ts[M - 1] = t[nn - 1];
            ck_assert_int_eq(rot_curve_eval_n(c, ts, M, qs, ws, as), ROT_OK);
            for (size_t i = 0; i < M; i++) {
                rot_quat qq;
                rot_vec3 w, a;
                ev(c, ts[i], &qq, &w, &a);
                /* SLERP's q comes from the uniform-run recurrence (equal to
                 * rounding, see test_eval_n_uniform_fast_path); every other
                 * output bit for bit. */
                if (KIND(k) == ROT_CURVE_SLERP)
                    ck_assert(t_quat_diff(&qq, &qs[i]) <= FAST_ERR_TOL * DBL_EPSILON);
                else
                    ck_assert(memcmp(&qq, &qs[i], sizeof qq) == 0);
                ck_assert(memcmp(&w, &ws[i], sizeof w) == 0 && memcmp(&a, &as[i], sizeof a) == 0);
            }
            ck_assert_int_eq(rot_curve_eval_n(c, ts, M, qs, NULL, NULL), ROT_OK);
            for (size_t i = 0; i < M; i++) { /* value only: the spline run path */
                rot_quat qq;
                ev(c, ts[i], &qq, NULL, NULL);
                ck_assert(t_quat_diff(&qq, &qs[i]) <= FAST_ERR_TOL * DBL_EPSILON);
            }
        }
        /* a NaN anywhere: refused and nothing written */
        for (size_t i = 0; i < M; i++)
            qs[i] = (rot_quat){5, 5, 5, 5};
        ts[M / 2] = ROT_NAN;
        ck_assert_int_eq(rot_curve_eval_n(c, ts, M, qs, ws, NULL), ROT_EDOM);
        for (size_t i = 0; i < M; i++)
            ck_assert(qs[i].x == 5);
        ck_assert_int_eq(rot_curve_eval_n(c, ts, 0, NULL, NULL, NULL), ROT_OK);
        ck_assert_int_eq(rot_curve_eval_n(c, NULL, 3, qs, NULL, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_eval_n(c, ts, 3, NULL, NULL, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_curve_eval_n(NULL, ts, 3, qs, NULL, NULL), ROT_EINVAL);
        rot_curve_free(c);
    }
    free(ts);
    free(qs);
    free(ws);
    free(as);
}
END_TEST

/* ---- eval_n's fast path on uniform runs ------------------------------------ */

/* rot_curve_eval_n carries slerp's (cos, sin) by a recurrence along runs of
 * uniformly spaced samples and evaluates the spline's cubic with quaternion
 * coefficients (src/curve.c, "Runs of sorted samples"). Against rot_curve_eval
 * at every sample: long runs (up to 4000 samples per segment), exact
 * arithmetic progressions and the usual rounded t_k = t_0 + k dt, tiny key
 * steps (1e-9 rad), steps near pi, equal keys, and sample steps from 1e-9 of
 * a segment up to a whole one, and sorted non-uniform times (which must
 * fall back to exact evaluations). Errors in units of DBL_EPSILON (the
 * quaternions are unit); |q| - 1 likewise. */

/* grid: 0 rounded t_0 + span k/(m-1), 1 exact t_0 + k step, 2 sorted random
 * increments of 0.5 to 1.5 step. */
static void fast_path_case(rot_curve_kind kind, const double *t, const rot_quat *q, size_t n,
                           double step, size_t m, int exact_grid, double *err, double *nrm,
                           double *nrm_ref)
{
    rot_curve *c = make_curve(kind, t, q, n, NULL);
    double *ts = malloc(m * sizeof *ts);
    rot_quat *qs = malloc(m * sizeof *qs), *qw = malloc(m * sizeof *qw);
    rot_vec3 *ws = malloc(m * sizeof *ws);
    ck_assert(ts && qs && qw && ws);
    for (size_t k = 0; k < m; k++) {
        ts[k] = t[0] + step * (double)k;
        if (ts[k] > t[n - 1])
            ts[k] = t[n - 1];
    }
    if (exact_grid == 0) /* rounded times: t_k = t_0 + span k / m */
        for (size_t k = 0; k < m; k++)
            ts[k] = t[0] + (t[n - 1] - t[0]) * ((double)k / (double)(m - 1));
    if (exact_grid == 2) { /* sorted but not uniform: every sample restarts */
        t_rng r = {(uint64_t)m};
        ts[0] = t[0];
        for (size_t k = 1; k < m; k++)
            ts[k] = fmin(t[n - 1], ts[k - 1] + step * (0.5 + t_rng_uniform(&r)));
    }
    ck_assert_int_eq(rot_curve_eval_n(c, ts, m, qs, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_curve_eval_n(c, ts, m, qw, ws, NULL), ROT_OK);
    for (size_t k = 0; k < m; k++) {
        rot_quat r;
        rot_vec3 w;
        ck_assert_int_eq(rot_curve_eval(c, ts[k], &r, &w, NULL), ROT_OK);
        const double *a = &qs[k].x, *b = &r.x, *aw = &qw[k].x;
        for (int j = 0; j < 4; j++) {
            *err = fmax(*err, fabs(a[j] - b[j]) / DBL_EPSILON);
            *err = fmax(*err, fabs(aw[j] - b[j]) / DBL_EPSILON);
        }
        *nrm = fmax(*nrm, fabs(rot_quat_norm(&qs[k]) - 1.0) / DBL_EPSILON);
        *nrm_ref = fmax(*nrm_ref, fabs(rot_quat_norm(&r) - 1.0) / DBL_EPSILON);
        /* omega is exact: bit for bit what rot_curve_eval gives */
        ck_assert(memcmp(&w, &ws[k], sizeof w) == 0);
    }
    free(ts);
    free(qs);
    free(qw);
    free(ws);
    rot_curve_free(c);
}

/* The eval_n bound at uneven spacings (issue 12's report): keys at
 * {0, 1, 2, 50, 51, 52} sampled at 600 Hz gave 13.5 eps, random uneven
 * spacings (ratios to 1000) up to 33 eps and a norm error of 13 eps, where
 * the header promises 4 DBL_EPSILON per component and 2 on the norm. */
START_TEST(test_eval_n_uneven_spacing_bound)
{
    t_rng r = {4242};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    /* SPLINE only: the recursion refuses such spacings (its growth bound);
     * it shares the batch path. */
    const rot_curve_kind fk[1] = {ROT_CURVE_SPLINE};
    for (int kk = 0; kk < 1; kk++) {
        double worst = 0, wn = 0, wr = 0;
        for (int set = 0; set < 40; set++) {
            size_t n = fk[kk] == ROT_CURVE_SPLINE_RECURSIVE ? 4 : (set == 0 ? 6 : 10);
            make_keys(&r, n, fk[kk] == ROT_CURVE_SPLINE_RECURSIVE ? 0.3 : 1.5, 1000.0, t, q);
            if (set == 0 && n == 6) {
                static const double tk[6] = {0, 1, 2, 50, 51, 52};
                memcpy(t, tk, sizeof tk);
            }
            double span = t[n - 1] - t[0];
            size_t m = (size_t)fmin(40000.0, span * 600.0) + 2;
            fast_path_case(fk[kk], t, q, n, span / (double)(m - 1), m, 1, &worst, &wn, &wr);
            fast_path_case(fk[kk], t, q, n, span / 400.0, 800, 2, &worst, &wn, &wr);
        }
        printf("eval_n at uneven spacings, kind %d: max err %.2f eps, max ||q|-1| %.2f eps "
               "(rot_curve_eval: %.2f eps)\n", (int)fk[kk], worst, wn, wr);
        ck_assert_msg(worst <= FAST_ERR_TOL, "kind %d: %.2f eps", (int)fk[kk], worst);
        ck_assert_msg(wn <= fmax(FAST_NORM_TOL, wr), "kind %d: norm %.2f eps", (int)fk[kk], wn);
    }
}
END_TEST

START_TEST(test_eval_n_uniform_fast_path)
{
    t_rng r = {77};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    const rot_curve_kind fk[3] = {ROT_CURVE_SLERP, ROT_CURVE_SPLINE, ROT_CURVE_SPLINE_RECURSIVE};
    double worst[3] = {0, 0, 0}, wn[3] = {0, 0, 0}, wr[3] = {0, 0, 0};
    for (int kk = 0; kk < 3; kk++) {
        for (int keyset = 0; keyset < 5; keyset++) {
            size_t n = fk[kk] == ROT_CURVE_SPLINE_RECURSIVE ? 4 : 12;
            /* key steps: random up to 1 rad, tiny, near pi (not for the
             * recursion, which refuses their growth), equal keys, mixed */
            double maxstep = keyset == 0 ? 1.0 : keyset == 1 ? 1e-9 : keyset == 2 ? 3.1 : 1.0;
            if (fk[kk] == ROT_CURVE_SPLINE_RECURSIVE && keyset == 2)
                maxstep = 0.5;
            make_keys(&r, n, maxstep, 4.0, t, q);
            if (keyset == 2 && fk[kk] == ROT_CURVE_SLERP)
                for (size_t i = 1; i < n; i++) { /* steps pi (1 - 1e-9) */
                    rot_vec3 v = rand_vec(&r, 1.0);
                    v = vlin(T_PI * (1 - 1e-9) / vnorm(v), v, 0.0, v);
                    q[i] = qmul(q[i - 1], qexp(v));
                }
            if (keyset == 3)
                for (size_t i = 1; i < n; i++)
                    q[i] = q[0];
            if (keyset == 4) { /* times far from 0: t_k rounds at 1e-13 */
                for (size_t i = 0; i < n; i++)
                    t[i] += 1000.0;
            }
            double span = t[n - 1] - t[0];
            const size_t ms[4] = {4001 * 11, 301, 23, 12};
            for (int mi = 0; mi < 4; mi++) {
                size_t m = ms[mi];
                double e = 0, nr = 0, nrr = 0;
                fast_path_case(fk[kk], t, q, n, 0.0, m, 0, &e, &nr, &nrr);
                /* exact progressions: steps 2^-j */
                double st = ldexp(1.0, (int)floor(log2(span / (double)m)));
                fast_path_case(fk[kk], t, q, n, st, m, 1, &e, &nr, &nrr);
                worst[kk] = fmax(worst[kk], e);
                wn[kk] = fmax(wn[kk], nr);
                wr[kk] = fmax(wr[kk], nrr);
            }
            /* sorted non-uniform times */
            {
                double e = 0, nr = 0, nrr = 0;
                fast_path_case(fk[kk], t, q, n, span / 500.0, 1000, 2, &e, &nr, &nrr);
                worst[kk] = fmax(worst[kk], e);
                wn[kk] = fmax(wn[kk], nr);
                wr[kk] = fmax(wr[kk], nrr);
            }
            /* tiny sample steps: 1e-9 of the first segment, 3000 samples */
            double e = 0, nr = 0, nrr = 0;
            fast_path_case(fk[kk], t, q, n, 1e-9 * (t[1] - t[0]), 3000, 1, &e, &nr, &nrr);
            worst[kk] = fmax(worst[kk], e);
            wn[kk] = fmax(wn[kk], nr);
            wr[kk] = fmax(wr[kk], nrr);
        }
        printf("eval_n fast path, kind %d: max err %.2f eps, max ||q|-1| %.2f eps "
               "(rot_curve_eval: %.2f eps)\n", (int)fk[kk], worst[kk], wn[kk], wr[kk]);
        fflush(stdout);
        ck_assert_msg(worst[kk] <= FAST_ERR_TOL, "kind %d: %.2f eps", (int)fk[kk], worst[kk]);
        ck_assert_msg(wn[kk] <= FAST_NORM_TOL, "kind %d: norm %.2f eps", (int)fk[kk], wn[kk]);
    }
}
END_TEST

/* At a knot the segment to the right is used (the last knot belongs to the
 * last segment): for the SLERP kind omega there is phi_{i+1}/h_{i+1}, and
 * just below it phi_i/h_i. Random order of the queries exercises the
 * search. */
START_TEST(test_knot_uses_right_segment)
{
    t_rng r = {23};
    double t[NK_MAX];
    rot_quat q[NK_MAX];
    size_t n = 50;
    make_keys(&r, n, 1.0, 30.0, t, q);
    rot_curve *c = make_curve(ROT_CURVE_SLERP, t, q, n, NULL);
    for (int s = 0; s < 300; s++) {
        size_t i = (size_t)(t_rng_uniform(&r) * (double)n);
        rot_vec3 w, wl;
        ev(c, t[i], NULL, &w, NULL);
        size_t seg = i + 1 < n ? i + 1 : n - 1;
        rot_vec3 ref = vlin(1.0 / (t[seg] - t[seg - 1]), rel(q[seg - 1], q[seg]), 0.0, w);
        ck_assert_msg(vnorm(vsub(w, ref)) <= 1e-12 * vnorm(ref), "knot %zu", i);
        if (i > 0) {
            ev(c, left_of(t[i]), NULL, &wl, NULL);
            rot_vec3 refl = vlin(1.0 / (t[i] - t[i - 1]), rel(q[i - 1], q[i]), 0.0, w);
            ck_assert(vnorm(vsub(wl, refl)) <= 1e-12 * vnorm(refl));
        }
    }
    rot_curve_free(c);
}
END_TEST

/* ---- bad input ------------------------------------------------------------ */

START_TEST(test_bad_input)
{
    double t[4] = {0, 1, 2, 3};
    rot_quat q[4] = {{0, 0, 0, 1}, {0.1, 0, 0, 1}, {0, 0.2, 0, 1}, {0, 0, 0.3, 1}};
    rot_curve *sentinel = (rot_curve *)(void *)t, *c = sentinel;
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SPLINE, NULL, q, 4, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SPLINE, t, NULL, 4, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SPLINE, t, q, 4, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SPLINE, t, q, 0, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create((rot_curve_kind)ROT_CURVE_KIND_COUNT, t, q, 4, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create((rot_curve_kind)-1, t, q, 4, &c), ROT_EINVAL);
    ck_assert_ptr_eq(c, sentinel);
    FOR_KINDS_WITH_STEP(k) {
        double tb[4];
        rot_quat qb[4];
        /* NaN, Inf, unsorted, duplicate times */
        double badt[4][4] = {{0, ROT_NAN, 2, 3}, {0, 1, 2, (double)INFINITY}, {0, 2, 1, 3}, {0, 1, 1, 3}};
        for (int b = 0; b < 4; b++) {
            memcpy(tb, badt[b], sizeof tb);
            ck_assert_int_eq(rot_curve_create(KIND(k), tb, q, 4, &c), ROT_EDOM);
        }
        /* zero, NaN, Inf keys */
        rot_quat badq[3] = {{0, 0, 0, 0}, {ROT_NAN, 0, 0, 1}, {0, (double)INFINITY, 0, 1}};
        for (int b = 0; b < 3; b++) {
            memcpy(qb, q, sizeof qb);
            qb[2] = badq[b];
            ck_assert_int_eq(rot_curve_create(KIND(k), t, qb, 4, &c), ROT_EDOM);
        }
        ck_assert_ptr_eq(c, sentinel);
    }
    /* options */
    rot_curve_options o;
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.version = 99;
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SPLINE, t, q, 4, &o, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.end = (rot_curve_end)7;
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SPLINE, t, q, 4, &o, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.tangent = (rot_curve_tangent)3;
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_BEZIER, t, q, 4, &o, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.extrapolate = (rot_curve_extrapolate)-2;
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SLERP, t, q, 4, &o, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.end = ROT_CURVE_END_CLAMPED;
    o.omega_end.y = ROT_NAN;
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SPLINE, t, q, 4, &o, &c), ROT_EDOM);
    ck_assert_ptr_eq(c, sentinel);
    ck_assert_int_eq(rot_curve_options_init(NULL, ROT_CURVE_OPTIONS_VERSION), ROT_EINVAL);
    /* eval */
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_SPLINE, t, q, 4, &c), ROT_OK);
    rot_quat qq = {3, 3, 3, 3};
    rot_vec3 w = {4, 4, 4};
    ck_assert_int_eq(rot_curve_eval(NULL, 1.0, &qq, &w, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval(c, 1.0, NULL, &w, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_eval(c, ROT_NAN, &qq, &w, NULL), ROT_EDOM);
    ck_assert_int_eq(rot_curve_eval(c, (double)INFINITY, &qq, &w, NULL), ROT_EDOM);
    ck_assert(qq.x == 3 && w.x == 4);
    double t0 = -1, t1 = -1;
    rot_curve_domain(c, &t0, &t1);
    ck_assert(t0 == 0 && t1 == 3);
    ck_assert_int_eq(rot_curve_get_kind(c), ROT_CURVE_SPLINE);
    /* huge n: refused before the arrays are read */
    ck_assert_int_eq(rot_curve_eval_n(c, t, SIZE_MAX / 16, &qq, NULL, NULL), ROT_EINVAL);
    rot_curve_free(c);
    rot_curve *c2 = sentinel;
    FOR_KINDS_WITH_STEP(k)
        ck_assert_int_eq(rot_curve_create(KIND(k), t, q, SIZE_MAX / 16, &c2), ROT_EINVAL);
    /* a spacing below ROT_CURVE_MIN_SPACING, or rates that overflow */
    double ts[3] = {0.0, 1e-200, 1.0}, tsub[3] = {0.0, 4.9e-324, 1.0};
    FOR_KINDS_WITH_STEP(k) {
        ck_assert_int_eq(rot_curve_create(KIND(k), ts, q, 3, &c2), ROT_ERANGE);
        ck_assert_int_eq(rot_curve_create(KIND(k), tsub, q, 3, &c2), ROT_ERANGE);
    }
    ck_assert_ptr_eq(c2, sentinel);
    /* EXTEND is bounded by ROT_CURVE_EXTEND_MAX end-segment lengths */
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
    FOR_KINDS_WITH_STEP(k) {
        ck_assert_int_eq(rot_curve_create_ex(KIND(k), t, q, 4, &o, &c2), ROT_OK);
        rot_vec3 a;
        ck_assert_int_eq(rot_curve_eval(c2, 3.0 + 0.9 * ROT_CURVE_EXTEND_MAX, &qq, &w, &a), ROT_OK);
        ck_assert(fabs(rot_quat_norm(&qq) - 1.0) <= 1e-12 && isfinite(w.x) && isfinite(a.x));
        ck_assert_int_eq(rot_curve_eval(c2, -0.9 * ROT_CURVE_EXTEND_MAX, &qq, &w, &a), ROT_OK);
        ck_assert(fabs(rot_quat_norm(&qq) - 1.0) <= 1e-12 && isfinite(w.x) && isfinite(a.x));
        qq.x = 3;
        ck_assert_int_eq(rot_curve_eval(c2, 3.0 + 1.1 * ROT_CURVE_EXTEND_MAX, &qq, &w, NULL), ROT_ERANGE);
        ck_assert_int_eq(rot_curve_eval(c2, 1e300, &qq, &w, NULL), ROT_ERANGE);
        double tt[2] = {1.0, -2e6};
        ck_assert_int_eq(rot_curve_eval_n(c2, tt, 2, &qq, NULL, NULL), ROT_ERANGE);
        ck_assert(qq.x == 3);
        rot_curve_free(c2);
    }
    rot_curve_free(NULL);
    ck_assert_uint_eq(rot_curve_memory(NULL), 0);
    ck_assert_uint_eq(rot_curve_key_count(NULL), 0);
}
END_TEST

/* Memory: at most 128 bytes per key for every kind. */
START_TEST(test_memory_per_key)
{
    enum { N = 1000 };
    double *t = malloc(N * sizeof *t);
    rot_quat *q = malloc(N * sizeof *q);
    ck_assert(t && q);
    t_rng r = {22};
    make_keys(&r, 2, 0.5, 1.0, t, q);
    for (size_t i = 0; i < N; i++) {
        t[i] = 0.01 * (double)i;
        q[i] = qexp(vlin(0.01 * (double)i, (rot_vec3){0.3, 0.4, 0.5}, 0.0, (rot_vec3){0, 0, 0}));
    }
    FOR_KINDS_WITH_STEP(k) {
        if (KIND(k) == ROT_CURVE_SPLINE_RECURSIVE)
            continue; /* diverges over 1000 keys; the storage of SPLINE */
        rot_curve *c = make_curve(KIND(k), t, q, N, NULL);
        double per = (double)rot_curve_memory(c) / N;
        ck_assert_msg(per <= 128.0, "kind %d: %g bytes/key", k, per);
        rot_curve_free(c);
    }
    free(t);
    free(q);
}
END_TEST

/* ---- the kind table ------------------------------------------------------ */

/* Every value 0 .. ROT_CURVE_KIND_COUNT - 1 is a kind that builds and
 * reports itself; the values around it are refused. */
START_TEST(test_kind_table_complete)
{
    double t[4] = {0.0, 0.5, 1.25, 2.0};
    rot_quat q[4];
    t_rng r = {31};
    make_keys(&r, 4, 0.8, 2.0, t, q);
    FOR_KINDS_WITH_STEP(k) {
        rot_curve *c = make_curve(KIND(k), t, q, 4, NULL);
        ck_assert_int_eq(rot_curve_get_kind(c), KIND(k));
        ck_assert_uint_eq(rot_curve_key_count(c), 4);
        rot_curve_free(c);
    }
    rot_curve *sentinel = (rot_curve *)(uintptr_t)0x1234, *c = sentinel;
    const int bad[3] = {ROT_CURVE_KIND_COUNT, -1, 1000};
    for (int j = 0; j < 3; j++)
        ck_assert_int_eq(rot_curve_create(KIND(bad[j]), t, q, 4, &c), ROT_EINVAL);
    ck_assert_ptr_eq(c, sentinel);
    /* The rows (curve_kind.h): each at the index of its kind, named as the
     * command (examples/rotkit) and the Python bindings spell the kinds,
     * with a pose translation rule of its own (never AUTO) and a segment of
     * 2 or 4 keys, which creation enforces (1 < n < keys_per_segment is
     * refused; n = keys_per_segment and n = 1 are curves). */
    static const char *const user_names[6] = {"slerp", "bezier", "squad", "spline",
                                              "spline-recursive", "step"};
    FOR_KINDS_WITH_STEP(k) {
        const rot_i_curve_kind *row = rot_i_curve_kind_row(KIND(k));
        ck_assert_ptr_nonnull(row);
        ck_assert_int_eq(row->kind, KIND(k));
        ck_assert_ptr_nonnull(row->name);
        if (k < 6)
            ck_assert_str_eq(row->name, user_names[k]);
        if (KIND(k) == ROT_CURVE_STEP)
            ck_assert(row->pose_translation == ROT_I_POSE_TRANSLATION_STEP);
        else
            ck_assert(row->pose_translation == ROT_POSE_TRANSLATION_LINEAR ||
                      row->pose_translation == ROT_POSE_TRANSLATION_HERMITE ||
                      row->pose_translation == ROT_POSE_TRANSLATION_SPLINE);
        ck_assert(row->keys_per_segment == 2 || row->keys_per_segment == 4);
        ck_assert(row->build != NULL);
        ck_assert(row->eval != NULL);
        for (int n = 1; n <= row->keys_per_segment; n++) {
            rot_curve *cn = sentinel;
            rot_status st = rot_curve_create(KIND(k), t, q, (size_t)n, &cn);
            if (n > 1 && n < row->keys_per_segment) {
                ck_assert_int_eq(st, ROT_EINVAL);
                ck_assert_ptr_eq(cn, sentinel);
            } else {
                ck_assert_int_eq(st, ROT_OK);
                rot_curve_free(cn);
            }
        }
    }
    ck_assert_ptr_null(rot_i_curve_kind_row(KIND(ROT_CURVE_KIND_COUNT)));
    ck_assert_ptr_null(rot_i_curve_kind_row(KIND(-1)));
}
END_TEST

/* The one validator of rot_curve_options (curve.c), used by
 * rot_curve_create_ex and by the pose curve for its embedded rotation
 * options: version 0 is ROT_ENOTINIT, a newer version or an enum value out
 * of range ROT_EINVAL, and the public functions answer as it does. */
START_TEST(test_curve_options_check)
{
    double t[4] = {0.0, 0.5, 1.25, 2.0};
    rot_quat q[4];
    t_rng r = {33};
    make_keys(&r, 4, 0.8, 2.0, t, q);
    rot_curve_options ok;
    ck_assert_int_eq(rot_curve_options_init(&ok, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    ck_assert_int_eq(rot_i_curve_options_check(&ok), ROT_OK);
    enum { NB = 8 };
    rot_curve_options bad[NB];
    rot_status want[NB];
    for (int i = 0; i < NB; i++)
        bad[i] = ok;
    bad[0].version = 0;
    want[0] = ROT_ENOTINIT;
    bad[1].version = ROT_CURVE_OPTIONS_VERSION + 1;
    want[1] = ROT_EINVAL;
    bad[2].end = (rot_curve_end)3;
    want[2] = ROT_EINVAL;
    bad[3].end = (rot_curve_end)-1;
    want[3] = ROT_EINVAL;
    bad[4].tangent = (rot_curve_tangent)3;
    want[4] = ROT_EINVAL;
    bad[5].extrapolate = (rot_curve_extrapolate)4;
    want[5] = ROT_EINVAL;
    bad[6].extrapolate = (rot_curve_extrapolate)-7;
    want[6] = ROT_EINVAL;
    bad[7].end = ROT_CURVE_END_PERIODIC; /* valid values pass (n is the creator's) */
    want[7] = ROT_OK;
    for (int i = 0; i < NB; i++) {
        ck_assert_int_eq(rot_i_curve_options_check(&bad[i]), want[i]);
        if (want[i] == ROT_OK)
            continue;
        rot_curve *sentinel = (rot_curve *)(uintptr_t)0x1234, *c = sentinel;
        FOR_KINDS_WITH_STEP(k)
            ck_assert_int_eq(rot_curve_create_ex(KIND(k), t, q, 4, &bad[i], &c), want[i]);
        ck_assert_ptr_eq(c, sentinel);
    }
}
END_TEST

/* q does not depend on whether omega or alpha is asked for (SLERP, BEZIER,
 * SQUAD; the header's rot_curve_eval): bit for bit, through rot_curve_eval
 * and rot_curve_eval_n, for both tangent rules, clamped ends with large
 * rates (control points far from the keys: long arcs between them),
 * periodic ends, and extrapolation under EXTEND. */
START_TEST(test_rates_do_not_change_q)
{
    enum { NKEY = 9, M = 401 };
    const rot_curve_kind kinds[3] = {ROT_CURVE_SLERP, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD};
    double t[NKEY], ts[M];
    rot_quat q[NKEY];
    static rot_quat qa[M], qb[M];
    static rot_vec3 wa[M], aa[M];
    t_rng r = {34};
    size_t checked = 0;
    for (int cfg = 0; cfg < 5; cfg++) {
        make_keys(&r, NKEY, cfg == 4 ? 3.0 : 1.5, 10.0, t, q);
        rot_curve_options o;
        ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
        o.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
        if (cfg == 1)
            o.tangent = ROT_CURVE_TANGENT_SHOEMAKE;
        if (cfg == 2 || cfg == 4) {
            o.end = ROT_CURVE_END_CLAMPED;
            o.omega_start = rot_i_vec3(30.0, -20.0, 10.0);
            o.omega_end = rot_i_vec3(-5.0, 40.0, 25.0);
        }
        if (cfg == 3) {
            o.end = ROT_CURVE_END_PERIODIC;
            q[NKEY - 1] = q[0];
        }
        double span = t[NKEY - 1] - t[0];
        for (int j = 0; j < M; j++)
            ts[j] = t[0] - 0.1 * span + 1.2 * span * j / (M - 1.0);
        for (int k = 0; k < 3; k++) {
            rot_curve *c = make_curve(kinds[k], t, q, NKEY, &o);
            for (int j = 0; j < M; j++) {
                rot_quat q0, q1, q2, q3;
                rot_vec3 w, a;
                ck_assert_int_eq(rot_curve_eval(c, ts[j], &q0, NULL, NULL), ROT_OK);
                ck_assert_int_eq(rot_curve_eval(c, ts[j], &q1, &w, NULL), ROT_OK);
                ck_assert_int_eq(rot_curve_eval(c, ts[j], &q2, NULL, &a), ROT_OK);
                ck_assert_int_eq(rot_curve_eval(c, ts[j], &q3, &w, &a), ROT_OK);
                ck_assert_msg(memcmp(&q0, &q1, sizeof q0) == 0 &&
                                  memcmp(&q0, &q2, sizeof q0) == 0 &&
                                  memcmp(&q0, &q3, sizeof q0) == 0,
                              "kind %d cfg %d t = %.17g: q with rates differs by %g", (int)kinds[k],
                              cfg, ts[j], t_quat_diff(&q0, &q3));
                checked++;
            }
            ck_assert_int_eq(rot_curve_eval_n(c, ts, M, qa, NULL, NULL), ROT_OK);
            ck_assert_int_eq(rot_curve_eval_n(c, ts, M, qb, wa, aa), ROT_OK);
            ck_assert_mem_eq(qa, qb, sizeof qa);
            rot_curve_free(c);
        }
    }
    ck_assert_uint_eq(checked, 5u * 3u * M);
}
END_TEST

/* rot_i_omc_z(z) = 1 - cos(sqrt z) (numerics.h, the slerp recurrence's
 * step) against the cancellation-free closed form 2 sin^2(sqrt(z)/2) from
 * libm, relative, over [0, (pi/2)^2] with small z densely covered. */
START_TEST(test_omc_z)
{
    ck_assert(rot_i_omc_z(0.0) == 0.0);
    double worst = 0.0;
    for (int i = 1; i <= 4000; i++) {
        double z = i <= 2000 ? ROT_HALF_PI_SQ * pow(10.0, -12.0 * (2000 - i) / 2000.0)
                             : ROT_HALF_PI_SQ * (i - 2000) / 2000.0;
        double s = sin(0.5 * sqrt(z)), ref = 2.0 * s * s;
        double e = fabs(rot_i_omc_z(z) - ref) / ref;
        if (e > worst)
            worst = e;
    }
    /* the reference's own rounding is ~1.5 ulp */
    ck_assert_msg(worst <= 4.0 * DBL_EPSILON, "rot_i_omc_z off by %g eps", worst / DBL_EPSILON);
}
END_TEST

/* ---- options (the libgit2-style scheme) --------------------------------- */

START_TEST(test_options_init_macro_equals_init)
{
    rot_curve_options a = ROT_CURVE_OPTIONS_INIT, b;
    memset(&b, 0x5a, sizeof b);
    ck_assert_int_eq(rot_curve_options_init(&b, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    ck_assert(memcmp(&a, &b, sizeof a) == 0);
    ck_assert_uint_eq(a.version, ROT_CURVE_OPTIONS_VERSION);
    ck_assert_int_eq(a.end, ROT_CURVE_END_NATURAL);
    ck_assert_int_eq(a.tangent, ROT_CURVE_TANGENT_CATMULL_ROM);
    ck_assert_int_eq(a.extrapolate, ROT_CURVE_EXTRAPOLATE_CLAMP);
    ck_assert(a.omega_start.x == 0.0 && a.omega_start.y == 0.0 && a.omega_start.z == 0.0);
    ck_assert(a.omega_end.x == 0.0 && a.omega_end.y == 0.0 && a.omega_end.z == 0.0);
    /* the macro's options give the same curve as NULL */
    double t[5];
    rot_quat q[5];
    t_rng r = {32};
    make_keys(&r, 5, 1.0, 3.0, t, q);
    rot_curve *c1 = make_curve(ROT_CURVE_SPLINE, t, q, 5, &a), *c2 = make_curve(ROT_CURVE_SPLINE, t, q, 5, NULL);
    for (int s = 0; s <= 20; s++) {
        double tt = t[0] + (t[4] - t[0]) * s / 20.0;
        rot_quat q1 = evq(c1, tt), q2 = evq(c2, tt);
        ck_assert(memcmp(&q1, &q2, sizeof q1) == 0);
    }
    rot_curve_free(c1);
    rot_curve_free(c2);
}
END_TEST

START_TEST(test_options_init_bad_arguments)
{
    ck_assert_int_eq(rot_curve_options_init(NULL, ROT_CURVE_OPTIONS_VERSION), ROT_EINVAL);
    rot_curve_options o, keep;
    memset(&o, 0x77, sizeof o);
    keep = o;
    ck_assert_int_eq(rot_curve_options_init(&o, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION + 1), ROT_EINVAL);
    ck_assert(memcmp(&o, &keep, sizeof o) == 0);
}
END_TEST

/* init writes no byte past the struct of the version asked for. */
START_TEST(test_options_init_writes_only_its_version)
{
    unsigned char buf[sizeof(rot_curve_options) + 64];
    memset(buf, 0xa5, sizeof buf);
    rot_curve_options *o = (rot_curve_options *)(void *)buf;
    ck_assert_int_eq(rot_curve_options_init(o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    for (size_t i = sizeof(rot_curve_options); i < sizeof buf; i++)
        ck_assert_msg(buf[i] == 0xa5, "byte %zu written", i);
}
END_TEST

START_TEST(test_options_zero_refused)
{
    double t[4] = {0.0, 1.0, 2.0, 3.0};
    rot_quat q[4];
    t_rng r = {33};
    make_keys(&r, 4, 0.8, 1.0, t, q);
    rot_curve_options o;
    memset(&o, 0, sizeof o);
    rot_curve *sentinel = (rot_curve *)(uintptr_t)0x4321, *c = sentinel;
    FOR_KINDS_WITH_STEP(k)
        ck_assert_int_eq(rot_curve_create_ex(KIND(k), t, q, 4, &o, &c), ROT_ENOTINIT);
    ck_assert_ptr_eq(c, sentinel);
    ck_assert_str_ne(rot_strerror(ROT_ENOTINIT), rot_strerror(ROT_EINVAL));
    /* a version newer than the library's */
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    o.version = ROT_CURVE_OPTIONS_VERSION + 1;
    FOR_KINDS_WITH_STEP(k)
        ck_assert_int_eq(rot_curve_create_ex(KIND(k), t, q, 4, &o, &c), ROT_EINVAL);
    ck_assert_ptr_eq(c, sentinel);
}
END_TEST

/* ---- identical keys: exactly constant ----------------------------------- */

static void assert_exact_constant(const rot_curve *c, const rot_quat *qn, double t, const char *what)
{
    rot_quat q;
    rot_vec3 w, a;
    ck_assert_int_eq(rot_curve_eval(c, t, &q, &w, &a), ROT_OK);
    ck_assert_msg(q.x == qn->x && q.y == qn->y && q.z == qn->z && q.w == qn->w,
                  "%s kind %d t %.17g: q (%.17g %.17g %.17g %.17g) vs (%.17g %.17g %.17g %.17g)",
                  what, (int)rot_curve_get_kind(c), t, q.x, q.y, q.z, q.w, qn->x, qn->y, qn->z,
                  qn->w);
    ck_assert_msg(w.x == 0.0 && w.y == 0.0 && w.z == 0.0, "%s kind %d t %.17g: omega %g %g %g",
                  what, (int)rot_curve_get_kind(c), t, w.x, w.y, w.z);
    ck_assert_msg(a.x == 0.0 && a.y == 0.0 && a.z == 0.0, "%s kind %d t %.17g: alpha %g %g %g",
                  what, (int)rot_curve_get_kind(c), t, a.x, a.y, a.z);
    ck_assert_int_eq(rot_curve_eval(c, t, &q, NULL, NULL), ROT_OK);
    ck_assert_msg(q.x == qn->x && q.y == qn->y && q.z == qn->z && q.w == qn->w,
                  "%s kind %d t %.17g (value only)", what, (int)rot_curve_get_kind(c), t);
}

/* A curve through n copies of one key (any kind, uneven times) is exactly
 * that key, normalised, with exactly zero omega and alpha: inside, at the
 * knots, under EXTEND beyond both ends, through rot_curve_eval and
 * rot_curve_eval_n (sorted runs on the batch paths, and unsorted). */
START_TEST(test_identical_keys_exactly_constant)
{
    t_rng r = {34};
    const size_t ns[3] = {2, 3, 7};
    enum { M = 97 };
    for (int trial = 0; trial < 6; trial++) {
        rot_quat key = t_rng_quat(&r);
        if (trial == 1) /* a non-unit key */
            key = (rot_quat){3.0 * key.x, 3.0 * key.y, 3.0 * key.z, 3.0 * key.w};
        if (trial == 2) /* the identity itself */
            key = (rot_quat){0.0, 0.0, 0.0, 1.0};
        rot_quat qn;
        ck_assert_int_eq(rot_quat_normalize(&key, &qn), ROT_OK);
        for (int in = 0; in < 3; in++) {
            size_t n = ns[in];
            double t[7];
            rot_quat q[7];
            t[0] = -1.0 + t_rng_uniform(&r);
            for (size_t i = 0; i < n; i++) {
                if (i > 0)
                    t[i] = t[i - 1] + 0.05 + 3.0 * t_rng_uniform(&r) * t_rng_uniform(&r);
                q[i] = key;
            }
            for (int ext = 0; ext < 2; ext++) {
                rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
                o.extrapolate = ext ? ROT_CURVE_EXTRAPOLATE_EXTEND : ROT_CURVE_EXTRAPOLATE_CLAMP;
                double h0 = t[1] - t[0], h1 = t[n - 1] - t[n - 2];
                FOR_KINDS_WITH_STEP(k) {
                    rot_curve *c = make_curve(KIND(k), t, q, n, &o);
                    double ts[M];
                    for (int j = 0; j < M; j++) /* sorted: beyond both ends and inside */
                        ts[j] = t[0] - 3.0 * h0 + (t[n - 1] - t[0] + 3.0 * h0 + 5.0 * h1) * j / (M - 1);
                    for (int j = 0; j < M; j++)
                        assert_exact_constant(c, &qn, ts[j], ext ? "extend" : "clamp");
                    for (size_t i = 0; i < n; i++) {
                        assert_exact_constant(c, &qn, t[i], "knot");
                        assert_exact_constant(c, &qn, left_of(t[i]), "left of knot");
                    }
                    /* eval_n, sorted and then reversed, with and without rates */
                    for (int pass = 0; pass < 4; pass++) {
                        double tt[M];
                        for (int j = 0; j < M; j++)
                            tt[j] = pass & 1 ? ts[M - 1 - j] : ts[j];
                        rot_quat qb[M];
                        rot_vec3 wb[M], ab[M];
                        int rates = pass < 2;
                        ck_assert_int_eq(rot_curve_eval_n(c, tt, M, qb, rates ? wb : NULL,
                                                          rates ? ab : NULL), ROT_OK);
                        for (int j = 0; j < M; j++) {
                            ck_assert_msg(qb[j].x == qn.x && qb[j].y == qn.y && qb[j].z == qn.z &&
                                              qb[j].w == qn.w,
                                          "eval_n kind %d pass %d t %.17g", k, pass, tt[j]);
                            if (rates)
                                ck_assert_msg(wb[j].x == 0.0 && wb[j].y == 0.0 && wb[j].z == 0.0 &&
                                                  ab[j].x == 0.0 && ab[j].y == 0.0 && ab[j].z == 0.0,
                                              "eval_n rates kind %d t %.17g", k, tt[j]);
                        }
                    }
                    rot_curve_free(c);
                }
            }
        }
    }
}
END_TEST

/* The same with end conditions: CLAMPED with zero end rates and PERIODIC
 * give the constant curve exactly too. */
START_TEST(test_identical_keys_end_conditions)
{
    t_rng r = {35};
    for (int trial = 0; trial < 4; trial++) {
        rot_quat key = t_rng_quat(&r), qn;
        ck_assert_int_eq(rot_quat_normalize(&key, &qn), ROT_OK);
        double t[7];
        rot_quat q[7];
        t[0] = 0.0;
        for (size_t i = 0; i < 7; i++) {
            if (i > 0)
                t[i] = t[i - 1] + 0.1 + t_rng_uniform(&r);
            q[i] = key;
        }
        for (int e = 0; e < 2; e++) {
            rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
            o.end = e ? ROT_CURVE_END_PERIODIC : ROT_CURVE_END_CLAMPED;
            o.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
            FOR_KINDS_WITH_STEP(k) {
                rot_curve *c = make_curve(KIND(k), t, q, 7, &o);
                for (int j = -20; j <= 120; j++)
                    assert_exact_constant(c, &qn, t[0] + (t[6] - t[0]) * j / 100.0,
                                          e ? "periodic" : "clamped");
                rot_curve_free(c);
            }
        }
    }
}
END_TEST

/* The segment convention at knots through the public API: at t_i the
 * segment to the right is used, at t_{n-1} the last; a SLERP curve's omega
 * is constant per segment, so it tells which one. */
START_TEST(test_segment_convention_at_knots)
{
    double t[5] = {0.0, 0.3, 1.0, 1.1, 2.5};
    rot_quat q[5];
    t_rng r = {36};
    make_keys(&r, 5, 1.0, 3.0, t, q);
    rot_curve *c = make_curve(ROT_CURVE_SLERP, t, q, 5, NULL);
    for (size_t i = 0; i < 5; i++) {
        size_t seg = i < 4 ? i : 3;
        rot_quat mid;
        rot_vec3 w_knot, w_mid;
        ev(c, t[i], NULL, &w_knot, NULL);
        ev(c, 0.5 * (t[seg] + t[seg + 1]), &mid, &w_mid, NULL);
        ck_assert_msg(memcmp(&w_knot, &w_mid, sizeof w_knot) == 0, "knot %zu", i);
    }
    /* eval_n agrees at the knots, sorted and reversed */
    double tr[5] = {t[4], t[3], t[2], t[1], t[0]};
    rot_quat qa[5], qb[5];
    rot_vec3 wa[5], wb[5];
    ck_assert_int_eq(rot_curve_eval_n(c, t, 5, qa, wa, NULL), ROT_OK);
    ck_assert_int_eq(rot_curve_eval_n(c, tr, 5, qb, wb, NULL), ROT_OK);
    for (size_t i = 0; i < 5; i++) {
        rot_vec3 w;
        ev(c, t[i], NULL, &w, NULL);
        ck_assert(memcmp(&w, &wa[i], sizeof w) == 0 && memcmp(&w, &wb[4 - i], sizeof w) == 0);
    }
    rot_curve_free(c);
}
END_TEST

#include "testutil_case.h"

/* The norm bound of rot_curve_eval_n on uneven knots, measured in long
 * double (the reviewer's find: SLERP's batch path reached 2.9 eps where
 * the header allows 2 eps or rot_curve_eval's own): random keys, spacings
 * log-uniform over three decades, sampled at 600 Hz. */
START_TEST(test_eval_n_norm_uneven)
{
    t_rng rng = {20261217};
    const rot_curve_kind kinds[2] = {ROT_CURVE_SLERP, ROT_CURVE_SPLINE};
    for (int ki = 0; ki < 2; ki++) {
        double worst = 0.0;
        for (int trial = 0; trial < 120; trial++) {
            enum { NMAX = 16 };
            int n = 6 + (int)(t_rng_uniform(&rng) * 10);
            double t[NMAX];
            rot_quat k[NMAX];
            t[0] = 0.0;
            for (int i = 1; i < n; i++)
                t[i] = t[i - 1] + pow(10.0, 3.0 * t_rng_uniform(&rng) - 1.5);
            for (int i = 0; i < n; i++)
                k[i] = t_rng_quat(&rng);
            rot_curve *c = NULL;
            ck_assert_int_eq(rot_curve_create(kinds[ki], t, k, (size_t)n, &c), ROT_OK);
            size_t m = (size_t)((t[n - 1] - t[0]) * 600.0) + 1;
            if (m > 20000)
                m = 20000;
            double *ts = malloc(m * sizeof *ts);
            rot_quat *qn = malloc(m * sizeof *qn);
            ck_assert(ts && qn);
            for (size_t j = 0; j < m; j++)
                ts[j] = t[0] + (t[n - 1] - t[0]) * (double)j / (double)(m - 1);
            ck_assert_int_eq(rot_curve_eval_n(c, ts, m, qn, NULL, NULL), ROT_OK);
            for (size_t j = 0; j < m; j++) {
                rot_quat q;
                ck_assert_int_eq(rot_curve_eval(c, ts[j], &q, NULL, NULL), ROT_OK);
                long double ax = (long double)qn[j].x, ay = (long double)qn[j].y,
                            az = (long double)qn[j].z, aw = (long double)qn[j].w;
                long double bx = (long double)q.x, by = (long double)q.y, bz = (long double)q.z,
                            bw = (long double)q.w;
                long double a = ax * ax + ay * ay + az * az + aw * aw;
                long double b = bx * bx + by * by + bz * bz + bw * bw;
                const long double eps = (long double)DBL_EPSILON;
                double ea = (double)(fabsl(sqrtl(a) - 1.0L) / eps);
                double eb = (double)(fabsl(sqrtl(b) - 1.0L) / eps);
                double excess = ea - fmax(FAST_NORM_TOL, eb);
                worst = fmax(worst, excess);
            }
            free(ts);
            free(qn);
            rot_curve_free(c);
        }
        ck_assert_msg(worst <= 0.0, "kind %d: | |q| - 1 | exceeds the bound by %.3f eps",
                      kinds[ki], worst);
    }
}
END_TEST

static Suite *curve_suite(void)
{
    Suite *s = suite_create("curve");
    ADD_CASE_T(s, test_continuity_all_kinds, 600);
    ADD_CASE_T(s, test_fd_inside_segments, 600);
    ADD_CASE_T(s, test_spline_single_axis, 600);
    ADD_CASE_T(s, test_spline_scipy_reference, 600);
    ADD_CASE_T(s, test_spline_two_keys_is_slerp, 600);
    ADD_CASE_T(s, test_spline_hard_cases, 600);
    ADD_CASE_T(s, test_spline_end_conditions, 600);
    ADD_CASE_T(s, test_recursive_divergence, 600);
    ADD_CASE_T(s, test_tangent_rules_nonuniform, 600);
    ADD_CASE_T(s, test_squad_shoemake_formula, 600);
    ADD_CASE_T(s, test_sign_invariance, 600);
    ADD_CASE_T(s, test_single_key_and_extrapolation, 600);
    ADD_CASE_T(s, test_eval_n_matches_eval, 600);
    ADD_CASE_T(s, test_eval_n_uniform_fast_path, 600);
    ADD_CASE_T(s, test_eval_n_uneven_spacing_bound, 600);
    ADD_CASE_T(s, test_eval_n_norm_uneven, 600);
    ADD_CASE_T(s, test_knot_uses_right_segment, 600);
    ADD_CASE_T(s, test_bad_input, 600);
    ADD_CASE_T(s, test_memory_per_key, 600);
    ADD_CASE_T(s, test_kind_table_complete, 600);
    ADD_CASE_T(s, test_curve_options_check, 600);
    ADD_CASE_T(s, test_rates_do_not_change_q, 600);
    ADD_CASE_T(s, test_omc_z, 600);
    ADD_CASE_T(s, test_options_init_macro_equals_init, 600);
    ADD_CASE_T(s, test_options_init_bad_arguments, 600);
    ADD_CASE_T(s, test_options_init_writes_only_its_version, 600);
    ADD_CASE_T(s, test_options_zero_refused, 600);
    ADD_CASE_T(s, test_identical_keys_exactly_constant, 600);
    ADD_CASE_T(s, test_identical_keys_end_conditions, 600);
    ADD_CASE_T(s, test_segment_convention_at_knots, 600);
    return s;
}

int main(void)
{
    return t_run_suite(curve_suite());
}
