/* test_curve_hermite.c -- BEZIER and SQUAD with rotation-vector offsets
 * (C1 at any knot spacing and rate size, exact CLAMPED rates), the HERMITE
 * kind (rot_curve_create_hermite), the TCB tangent rule and
 * rot_curve_tangents (issue 12, WP-A).
 *
 * Independent references:
 *   - keys on one axis reduce every construction to a scalar curve of the
 *     angle (all factors commute): the cumulative Bezier
 *     theta = b1 v1 + b2 v2 + b3 v3 and squad's theta = tau phi + u L are
 *     transcribed here in scalars, with their own wrap of v2;
 *   - knot rates: the Catmull-Rom, Shoemake and Kochanek-Bartels formulas
 *     transcribed here from the papers (header text), on steps computed
 *     with the public rot_quat_to_rotvec;
 *   - omega and alpha against central finite differences of q (body rate
 *     log(q(t-d)^* q(t+d))/(2d)) and of omega;
 *   - the issue's figure 6.5114 for the three-key case, and the given
 *     CLAMPED rates. */
#include "testutil.h"

#include <float.h>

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
    rot_quat r = {-a.x, -a.y, -a.z, a.w};
    return r;
}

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

static rot_vec3 vec(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    return v;
}

static rot_quat zrot(double theta)
{
    rot_quat q = {0.0, 0.0, sin(0.5 * theta), cos(0.5 * theta)};
    return q;
}

static rot_vec3 rand_vec(t_rng *r, double scale)
{
    return vec(scale * t_rng_normal(r), scale * t_rng_normal(r), scale * t_rng_normal(r));
}

static void ev(const rot_curve *c, double t, rot_quat *q, rot_vec3 *w, rot_vec3 *a)
{
    rot_quat qq;
    ck_assert_int_eq(rot_curve_eval(c, t, &qq, w, a), ROT_OK);
    if (q)
        *q = qq;
}

static rot_vec3 omega_at(const rot_curve *c, double t)
{
    rot_vec3 w;
    ev(c, t, NULL, &w, NULL);
    return w;
}

/* omega arriving at t from the left: the segment to the left at
 * tm = t - 1 ulp, continued to t to first order with its own alpha (the
 * error is O(ulp^2), while alpha ulp alone can reach 1e-7 with the rates
 * and spacings used here). */
static rot_vec3 omega_left(const rot_curve *c, double t)
{
    double tm = nextafter(t, -(double)INFINITY);
    rot_vec3 w, a;
    ev(c, tm, NULL, &w, &a);
    return vlin(1.0, w, t - tm, a);
}

static rot_curve *make(rot_curve_kind kind, const double *t, const rot_quat *q, size_t n,
                       const rot_curve_options *o)
{
    rot_curve *c = NULL;
    ck_assert_int_eq(rot_curve_create_ex(kind, t, q, n, o, &c), ROT_OK);
    return c;
}

static rot_curve_options opts(void)
{
    rot_curve_options o;
    ck_assert_int_eq(rot_curve_options_init(&o, ROT_CURVE_OPTIONS_VERSION), ROT_OK);
    return o;
}

/* Sign-align keys as the curves do (consecutive dots >= 0). */
static void align(rot_quat *q, size_t n)
{
    for (size_t i = 1; i < n; i++)
        if (rot_quat_dot(&q[i - 1], &q[i]) < 0) {
            q[i].x = -q[i].x; q[i].y = -q[i].y; q[i].z = -q[i].z; q[i].w = -q[i].w;
        }
}

/* Keys with steps of `step` rad about random axes. */
static void walk_keys(t_rng *r, size_t n, double step, rot_quat *q)
{
    q[0] = t_rng_quat(r);
    for (size_t i = 1; i < n; i++) {
        rot_vec3 a = rand_vec(r, 1.0);
        double an = vnorm(a);
        q[i] = qmul(q[i - 1], qexp(vlin(step / an, a, 0.0, a)));
    }
}

/* Worst relative mismatch of omega and alpha against central differences
 * at interior points of every segment (d = 1e-5 h, or less so that the
 * curve turns by at most 1e-4 rad: truncation ~1e-9 relative, rounding
 * ~1e-16 |angle| / (|omega| d)). */
typedef struct fd_err { double w, a; } fd_err;

static fd_err fd_check(const rot_curve *c, const double *t, size_t n)
{
    fd_err e = {0.0, 0.0};
    for (size_t i = 0; i + 1 < n; i++) {
        double h = t[i + 1] - t[i], ws = 1e-3, as = 1e-3;
        /* the segment's scales (errors are relative to its largest rates) */
        for (int k = 0; k <= 8; k++) {
            rot_vec3 w, a;
            ev(c, t[i] + h * k / 8.0, NULL, &w, &a);
            ws = fmax(ws, vnorm(w));
            as = fmax(as, fmax(vnorm(a), vnorm(w) / h));
        }
        for (int k = 1; k < 8; k++) {
            double tt = t[i] + h * k / 8.0;
            rot_quat q, qm, qp;
            rot_vec3 w, a, wm, wp;
            ev(c, tt, &q, &w, &a);
            /* a step that turns by at most 1e-4 rad */
            double d = fmin(1e-5 * h, 1e-4 / ws);
            /* the times as rounded (tp - tm is exact) */
            double tm = tt - d, tp = tt + d, dd = tp - tm;
            ev(c, tm, &qm, &wm, NULL);
            ev(c, tp, &qp, &wp, NULL);
            rot_vec3 wfd = vlin(1.0 / dd, rel(qm, qp), 0.0, w);
            rot_vec3 afd = vlin(1.0 / dd, vsub(wp, wm), 0.0, w);
            e.w = fmax(e.w, vnorm(vsub(w, wfd)) / ws);
            e.a = fmax(e.a, vnorm(vsub(a, afd)) / as);
        }
    }
    return e;
}

/* ---- the issue's three keys ------------------------------------------------ */

/* Keys about z at 0, 100, 250 degrees at t = 0, 0.25, 3.25, default options:
 * omega_z just before key 1 and at key 1 are the Catmull-Rom rate
 * (h2 phi1/h1 + h1 phi2/h2)/(h1 + h2) = 6.5114 for BEZIER and SQUAD (the
 * issue measured -6.0549 and -1.8662 at key 1 before the fix). */
START_TEST(test_issue_three_keys)
{
    const double d2r = T_PI / 180.0;
    double t[3] = {0.0, 0.25, 3.25};
    rot_quat q[3] = {zrot(0.0), zrot(100.0 * d2r), zrot(250.0 * d2r)};
    double p1 = 100.0 * d2r, p2 = 150.0 * d2r, h1 = 0.25, h2 = 3.0;
    double ref = (h2 * p1 / h1 + h1 * p2 / h2) / (h1 + h2);
    ck_assert(fabs(ref - 6.5114) < 5e-5);
    const rot_curve_kind kinds[2] = {ROT_CURVE_BEZIER, ROT_CURVE_SQUAD};
    for (int k = 0; k < 2; k++) {
        rot_curve *c = make(kinds[k], t, q, 3, NULL);
        rot_vec3 wl = omega_left(c, t[1]), wr = omega_at(c, t[1]);
        ck_assert_msg(fabs(wl.z - ref) <= 1e-12 * ref && fabs(wr.z - ref) <= 1e-12 * ref,
                      "kind %d: %.17g %.17g (ref %.17g)", k, wl.z, wr.z, ref);
        ck_assert(fabs(wl.x) + fabs(wl.y) + fabs(wr.x) + fabs(wr.y) <= 1e-12);
        rot_curve_free(c);
    }
}
END_TEST

/* ---- one axis: the scalar transcriptions ------------------------------------ */

/* x reduced into (-2 pi, 2 pi] modulo 4 pi (a quaternion about one axis is
 * 4 pi periodic in its angle: the no-flip arc). */
static double wrap4pi(double x)
{
    double r = fmod(x, 4.0 * T_PI);
    if (r > 2.0 * T_PI)
        r -= 4.0 * T_PI;
    if (r <= -2.0 * T_PI)
        r += 4.0 * T_PI;
    return r;
}

/* Angle and rate (per tau) of the scalar cumulative Bezier / squad. */
static double mag; /* sum of the terms' magnitudes (the rounding scale) */

static void scalar_bezier(double v1, double v2, double v3, double tau, double *th, double *dth)
{
    double s = 1.0 - tau;
    double b1 = 1.0 - s * s * s, b2 = 3.0 * tau * tau - 2.0 * tau * tau * tau,
           b3 = tau * tau * tau;
    *th = b1 * v1 + b2 * v2 + b3 * v3;
    mag = fabs(b1 * v1) + fabs(b2 * v2) + fabs(b3 * v3);
    *dth = 3.0 * s * s * v1 + 6.0 * tau * s * v2 + 3.0 * tau * tau * v3;
}

static void scalar_squad(double phi, double ap, double am, double tau, double *th, double *dth)
{
    double u = 2.0 * tau * (1.0 - tau), up = 2.0 - 4.0 * tau;
    double L = (1.0 - tau) * ap + tau * am;
    *th = tau * phi + u * L;
    mag = fabs(tau * phi) + fabs(u * L);
    *dth = phi + up * L + u * (am - ap);
}

/* Single-axis Hermite curves with large rates (up to 200 rad/s, spacing
 * ratios to 1000) against the scalar transcription; BEZIER and SQUAD
 * CLAMPED on one axis likewise. */
START_TEST(test_one_axis_scalar)
{
    t_rng r = {101};
    for (int trial = 0; trial < 40; trial++) {
        size_t n = 2 + (size_t)(trial % 5);
        double t[8], th[8], win[8], wout[8];
        rot_quat q[8];
        rot_vec3 ri[8], ro[8];
        double big = trial % 2 ? 200.0 : 5.0;
        t[0] = t_rng_normal(&r);
        th[0] = 2.0 * T_PI * t_rng_uniform(&r);
        for (size_t i = 0; i < n; i++) {
            if (i > 0) {
                double h = trial % 3 == 0 ? (i % 2 ? 1000.0 : 1.0) : 0.1 + 3.0 * t_rng_uniform(&r);
                t[i] = t[i - 1] + h;
                th[i] = th[i - 1] + 2.6 * (2.0 * t_rng_uniform(&r) - 1.0);
            }
            q[i] = zrot(th[i]);
            win[i] = big * t_rng_normal(&r);
            wout[i] = trial % 4 == 1 ? win[i] : big * t_rng_normal(&r);
            ri[i] = vec(0.0, 0.0, win[i]);
            ro[i] = vec(0.0, 0.0, wout[i]);
        }
        align(q, n);
        rot_curve *c = NULL;
        ck_assert_int_eq(rot_curve_create_hermite(t, q, ri, ro, n, NULL, &c), ROT_OK);
        rot_curve_options o = opts();
        o.end = ROT_CURVE_END_CLAMPED;
        o.omega_start = ro[0];
        o.omega_end = ri[n - 1];
        rot_curve *sq = make(ROT_CURVE_SQUAD, t, q, n, &o);
        double rin[8], rout[8];
        { /* squad's knot rates: the rule's (interior Catmull-Rom), given ends */
            rot_vec3 a[8], b[8];
            ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_SQUAD, t, q, n, &o, a, b), ROT_OK);
            for (size_t i = 0; i < n; i++) {
                rin[i] = a[i].z;
                rout[i] = b[i].z;
            }
        }
        for (size_t i = 0; i + 1 < n; i++) {
            double h = t[i + 1] - t[i];
            double phi = qlog(qmul(qconj(q[i]), q[i + 1])).z; /* in [-pi, pi] */
            double v1 = h * wout[i] / 3.0, v3 = h * win[i + 1] / 3.0;
            double v2 = wrap4pi(phi - v1 - v3);
            double ap = (h * rout[i] - phi) / 2.0, am = (phi - h * rin[i + 1]) / 2.0;
            double th0 = 2.0 * atan2(q[i].z, q[i].w);
            for (int k = 0; k <= 8; k++) {
                double tau = k / 8.0, a, da;
                double tt = k == 8 ? nextafter(t[i + 1], -(double)INFINITY) : t[i] + h * tau;
                tau = (tt - t[i]) / h; /* as the curve computes it */
                rot_quat got;
                rot_vec3 w;
                scalar_bezier(v1, v2, v3, tau, &a, &da);
                ev(c, tt, &got, &w, NULL);
                rot_quat ref = zrot(th0 + a);
                double tol = 4e-15 * (1.0 + mag);
                ck_assert_msg(t_quat_diff(&got, &ref) <= tol, "hermite q %g (tol %g)",
                              t_quat_diff(&got, &ref), tol);
                ck_assert_msg(fabs(w.z - da / h) <= 1e-13 * (1.0 + fabs(da / h)),
                              "hermite w %.17g ref %.17g", w.z, da / h);
                scalar_squad(phi, ap, am, tau, &a, &da);
                ev(sq, tt, &got, &w, NULL);
                ref = zrot(th0 + a);
                tol = 4e-15 * (1.0 + mag);
                ck_assert_msg(t_quat_diff(&got, &ref) <= tol, "squad q %g tol %g trial %d seg %zu k %d phi %g ap %g am %g", t_quat_diff(&got, &ref), tol, trial, i, k, phi, ap, am);
                ck_assert_msg(fabs(w.z - da / h) <= 1e-13 * (1.0 + fabs(da / h)),
                              "squad w %.17g ref %.17g", w.z, da / h);
            }
            /* the end rates themselves */
            double tol = 1e-13 * (1.0 + big);
            ck_assert(fabs(omega_at(c, t[i]).z - wout[i]) <= tol);
            ck_assert(fabs(omega_left(c, t[i + 1]).z - win[i + 1]) <= tol);
        }
        ck_assert(fabs(omega_at(sq, t[0]).z - wout[0]) <= 1e-13 * (1.0 + big));
        ck_assert(fabs(omega_at(sq, t[n - 1]).z - win[n - 1]) <= 1e-13 * (1.0 + big));
        rot_curve_free(c);
        rot_curve_free(sq);
    }
}
END_TEST

/* ---- CLAMPED end rates ---------------------------------------------------- */

/* Keys 0 -> 90 degrees about z over h = 1, omega_start = (0, 0, 20) (and
 * 200 rad/s, and a 3-D rate): omega(t0) = omega_start, omega(t1) =
 * omega_end exactly, BEZIER and SQUAD (the issue measured -17.70 and
 * -5.13 before the fix). */
START_TEST(test_clamped_exact)
{
    double t[2] = {0.0, 1.0};
    rot_quat q[2] = {zrot(0.0), zrot(0.5 * T_PI)};
    const rot_vec3 starts[4] = {{0, 0, 20}, {0, 0, 200}, {30, -70, 150}, {0, 0, -1e3}};
    const rot_vec3 ends[4] = {{0, 0, 0}, {0, 0, -200}, {-5, 40, 1}, {0, 0, 2e3}};
    const rot_curve_kind kinds[2] = {ROT_CURVE_BEZIER, ROT_CURVE_SQUAD};
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 4; j++) {
            rot_curve_options o = opts();
            o.end = ROT_CURVE_END_CLAMPED;
            o.omega_start = starts[j];
            o.omega_end = ends[j];
            rot_curve *c = make(kinds[k], t, q, 2, &o);
            rot_vec3 w0 = omega_at(c, 0.0), w1 = omega_at(c, 1.0);
            double s = vnorm(starts[j]) + vnorm(ends[j]);
            ck_assert_msg(vnorm(vsub(w0, starts[j])) <= 1e-13 * s &&
                              vnorm(vsub(w1, ends[j])) <= 1e-13 * s,
                          "kind %d case %d: w0 (%g %g %g) w1 (%g %g %g)", k, j, w0.x, w0.y, w0.z,
                          w1.x, w1.y, w1.z);
            rot_quat qe;
            ev(c, 1.0, &qe, NULL, NULL);
            ck_assert(t_quat_diff(&qe, &q[1]) <= 1e-13);
            fd_err e = fd_check(c, t, 2);
            ck_assert_msg(e.w <= 1e-7 && e.a <= 1e-5, "kind %d case %d fd %g %g", k, j, e.w, e.a);
            rot_curve_free(c);
        }
}
END_TEST

/* ---- C1 at any spacing -------------------------------------------------------- */

/* 150 degree steps about random axes with spacings alternating 1 and r
 * (r up to 1000, and random ratios): omega from both sides agrees at every
 * knot (BEZIER, SQUAD: Catmull-Rom, TCB with c = 0; HERMITE with random
 * rates), and omega, alpha match finite differences inside segments. The
 * old construction broke at r = 8 (BEZIER) and 6.6 (SQUAD). */
START_TEST(test_c1_any_spacing)
{
    t_rng r = {102};
    const double ratios[6] = {1.0, 6.6, 8.0, 50.0, 300.0, 1000.0};
    for (int ri = 0; ri < 7; ri++) {
        size_t n = 7;
        double t[8];
        rot_quat q[8];
        walk_keys(&r, n, 150.0 * T_PI / 180.0, q);
        t[0] = 0.0;
        for (size_t i = 1; i < n; i++)
            t[i] = t[i - 1] + (ri < 6 ? (i % 2 ? ratios[ri] : 1.0)
                                      : exp(6.0 * t_rng_uniform(&r)));
        for (int rule = 0; rule < 2; rule++)
            for (int k = 0; k < 3; k++) {
                rot_curve_options o = opts();
                if (rule == 1) {
                    o.tangent = ROT_CURVE_TANGENT_TCB;
                    o.tension = 0.3;
                    o.bias = -0.4;
                }
                rot_curve *c = NULL;
                if (k < 2) {
                    c = make(k ? ROT_CURVE_SQUAD : ROT_CURVE_BEZIER, t, q, n, &o);
                } else {
                    rot_vec3 w[8];
                    for (size_t i = 0; i < n; i++)
                        w[i] = rand_vec(&r, rule ? 200.0 : 3.0);
                    ck_assert_int_eq(rot_curve_create_hermite(t, q, NULL, w, n, &o, &c), ROT_OK);
                }
                double wmax = 0.0;
                for (size_t i = 1; i + 1 < n; i++) {
                    rot_vec3 wl = omega_left(c, t[i]), wr = omega_at(c, t[i]);
                    wmax = fmax(wmax, vnorm(wr));
                    ck_assert_msg(vnorm(vsub(wl, wr)) <= 1e-12 * fmax(vnorm(wr), 1.0),
                                  "ratio case %d rule %d kind %d knot %zu: jump %g of %g", ri,
                                  rule, k, i, vnorm(vsub(wl, wr)), vnorm(wr));
                    rot_quat qa, qb;
                    ev(c, nextafter(t[i], -(double)INFINITY), &qa, NULL, NULL);
                    ev(c, t[i], &qb, NULL, NULL);
                    /* qa is 1 ulp of t earlier: |omega| ulp of motion */
                    double tq = 1e-13 + 2.0 * vnorm(wr) * (t[i] - nextafter(t[i], -(double)INFINITY));
                    ck_assert_msg(t_quat_diff(&qb, &q[i]) <= 1e-13 && t_quat_diff(&qa, &qb) <= tq,
                                  "case %d rule %d kind %d knot %zu: %g %g", ri, rule, k, i,
                                  t_quat_diff(&qb, &q[i]), t_quat_diff(&qa, &qb));
                    /* continuous in sign too: the quaternions themselves */
                    ck_assert(rot_quat_dot(&qa, &qb) > 0.0);
                }
                fd_err e = fd_check(c, t, n);
                ck_assert_msg(e.w <= 1e-6 && e.a <= 1e-4, "case %d rule %d kind %d fd %g %g", ri,
                              rule, k, e.w, e.a);
                rot_curve_free(c);
            }
    }
}
END_TEST

/* ---- HERMITE ---------------------------------------------------------------- */

/* Random keys, spacings and rates (in != out): each segment meets its keys
 * and its two end rates; rate_in NULL is rate_in = rate_out (bit for bit);
 * omega/alpha match finite differences; keys given with flipped signs give
 * the same curve. */
START_TEST(test_hermite_rates_exact)
{
    t_rng r = {103};
    for (int trial = 0; trial < 20; trial++) {
        size_t n = 2 + (size_t)(trial % 6);
        double t[8];
        rot_quat q[8], p[8];
        rot_vec3 wi[8], wo[8];
        walk_keys(&r, n, 2.5 * t_rng_uniform(&r), q);
        t[0] = -1.0;
        for (size_t i = 0; i < n; i++) {
            if (i)
                t[i] = t[i - 1] + exp(4.0 * t_rng_normal(&r));
            double s = trial % 3 == 0 ? 200.0 : 2.0;
            wi[i] = rand_vec(&r, s);
            wo[i] = rand_vec(&r, s);
            p[i] = q[i];
            if (i % 2) {
                p[i].x = -p[i].x; p[i].y = -p[i].y; p[i].z = -p[i].z; p[i].w = -p[i].w;
            }
        }
        rot_curve *c = NULL, *c2 = NULL;
        ck_assert_int_eq(rot_curve_create_hermite(t, q, wi, wo, n, NULL, &c), ROT_OK);
        ck_assert_int_eq(rot_curve_get_kind(c), ROT_CURVE_HERMITE);
        ck_assert_int_eq(rot_curve_create_hermite(t, p, wi, wo, n, NULL, &c2), ROT_OK);
        for (size_t i = 0; i < n; i++) {
            double s = vnorm(wi[i]) + vnorm(wo[i]) + 1.0;
            rot_quat qk;
            rot_vec3 w;
            ev(c, t[i], &qk, &w, NULL);
            ck_assert(t_quat_diff(&qk, &q[i]) <= 1e-13);
            if (i + 1 < n)
                ck_assert_msg(vnorm(vsub(w, wo[i])) <= 1e-13 * s, "out %zu: %g", i,
                              vnorm(vsub(w, wo[i])));
            if (i > 0) {
                rot_vec3 wl = omega_left(c, t[i]);
                ck_assert_msg(vnorm(vsub(wl, wi[i])) <= 1e-13 * s, "in %zu: %g", i,
                              vnorm(vsub(wl, wi[i])));
            }
        }
        for (int s = 0; s <= 40; s++) {
            double tt = t[0] + (t[n - 1] - t[0]) * s / 40.0;
            rot_quat a, b;
            rot_vec3 wa, wb;
            ev(c, tt, &a, &wa, NULL);
            ev(c2, tt, &b, &wb, NULL);
            ck_assert(t_quat_diff(&a, &b) <= 1e-15 && vnorm(vsub(wa, wb)) <= 1e-12 * (1.0 + vnorm(wa)));
        }
        fd_err e = fd_check(c, t, n);
        ck_assert_msg(e.w <= 1e-6 && e.a <= 1e-4, "trial %d fd %g %g", trial, e.w, e.a);
        rot_curve_free(c);
        rot_curve_free(c2);
        /* rate_in NULL: C1, the same curve as rate_in = rate_out */
        ck_assert_int_eq(rot_curve_create_hermite(t, q, NULL, wo, n, NULL, &c), ROT_OK);
        ck_assert_int_eq(rot_curve_create_hermite(t, q, wo, wo, n, NULL, &c2), ROT_OK);
        for (int s = 0; s <= 40; s++) {
            double tt = t[0] + (t[n - 1] - t[0]) * s / 40.0;
            rot_quat a, b;
            rot_vec3 wa, wb, aa, ab;
            ev(c, tt, &a, &wa, &aa);
            ev(c2, tt, &b, &wb, &ab);
            ck_assert(memcmp(&a, &b, sizeof a) == 0 && memcmp(&wa, &wb, sizeof wa) == 0 &&
                      memcmp(&aa, &ab, sizeof aa) == 0);
        }
        for (size_t i = 1; i + 1 < n; i++) {
            rot_vec3 wl = omega_left(c, t[i]), wr = omega_at(c, t[i]);
            ck_assert(vnorm(vsub(wl, wr)) <= 1e-13 * (1.0 + vnorm(wr)));
        }
        rot_curve_free(c);
        rot_curve_free(c2);
    }
}
END_TEST

/* Hermite through the rates of rot_curve_tangents is the BEZIER curve of
 * the same options (rules CATMULL_ROM, SHOEMAKE, TCB; ends NATURAL,
 * CLAMPED, PERIODIC). */
START_TEST(test_hermite_from_tangents_is_bezier)
{
    t_rng r = {104};
    size_t n = 7;
    double t[8];
    rot_quat q[8];
    walk_keys(&r, n, 1.2, q);
    t[0] = 0.0;
    for (size_t i = 1; i < n; i++)
        t[i] = t[i - 1] + 0.2 + 2.0 * t_rng_uniform(&r);
    q[n - 1] = q[0]; /* closes, for PERIODIC */
    double tcb[24];
    for (int j = 0; j < 21; j++)
        tcb[j] = 2.0 * t_rng_uniform(&r) - 1.0;
    for (int rule = 0; rule < 3; rule++)
        for (int end = 0; end < 3; end++) {
            rot_curve_options o = opts();
            o.tangent = (rot_curve_tangent)rule;
            o.end = (rot_curve_end)end;
            o.omega_start = vec(0.3, -1.0, 2.0);
            o.omega_end = vec(-4.0, 0.5, 0.1);
            o.tcb = rule == 2 ? tcb : NULL;
            o.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
            rot_vec3 wi[8], wo[8];
            ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, n, &o, wi, wo), ROT_OK);
            rot_curve *b = make(ROT_CURVE_BEZIER, t, q, n, &o), *h = NULL;
            ck_assert_int_eq(rot_curve_create_hermite(t, q, wi, wo, n, &o, &h), ROT_OK);
            for (int s = -10; s <= 70; s++) {
                double tt = t[0] + (t[n - 1] - t[0]) * s / 60.0;
                rot_quat qa, qb;
                rot_vec3 wa, wb;
                ev(b, tt, &qa, &wa, NULL);
                ev(h, tt, &qb, &wb, NULL);
                ck_assert(t_quat_diff(&qa, &qb) <= 1e-15);
                ck_assert(vnorm(vsub(wa, wb)) <= 1e-14 * (1.0 + vnorm(wa)));
            }
            /* the curve takes those rates at the knots */
            for (size_t i = 0; i < n; i++) {
                if (i + 1 < n)
                    ck_assert(vnorm(vsub(omega_at(b, t[i]), wo[i])) <= 1e-12 * (1.0 + vnorm(wo[i])));
                if (i > 0)
                    ck_assert(vnorm(vsub(omega_left(b, t[i]), wi[i])) <= 1e-12 * (1.0 + vnorm(wi[i])));
            }
            rot_curve_free(b);
            rot_curve_free(h);
        }
}
END_TEST

/* rot_curve_create(HERMITE) without rates, bad arguments, non-finite rates,
 * pose curves: refused, *out untouched. */
START_TEST(test_hermite_bad_input)
{
    double t[3] = {0.0, 1.0, 2.0}, tb[3] = {0.0, 2.0, 1.0};
    rot_quat q[3] = {zrot(0.0), zrot(1.0), zrot(2.0)};
    rot_vec3 w[3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}, wn[3] = {{0, 0, 1}, {0, (double)NAN, 1}, {0, 0, 1}};
    rot_vec3 winf[3] = {{0, 0, 1}, {0, 0, 1}, {(double)INFINITY, 0, 1}};
    rot_curve *sentinel = (rot_curve *)(void *)&t[0], *c = sentinel;
    ck_assert_int_eq(rot_curve_create(ROT_CURVE_HERMITE, t, q, 3, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_HERMITE, t, q, 3, NULL, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_hermite(NULL, q, w, w, 3, NULL, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_hermite(t, NULL, w, w, 3, NULL, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_hermite(t, q, w, NULL, 3, NULL, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_hermite(t, q, w, w, 0, NULL, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_hermite(t, q, w, w, 3, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_hermite(t, q, w, w, SIZE_MAX / 8, NULL, &c), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_create_hermite(t, q, wn, w, 3, NULL, &c), ROT_EDOM);
    ck_assert_int_eq(rot_curve_create_hermite(t, q, w, wn, 3, NULL, &c), ROT_EDOM);
    ck_assert_int_eq(rot_curve_create_hermite(t, q, NULL, winf, 3, NULL, &c), ROT_EDOM);
    ck_assert_int_eq(rot_curve_create_hermite(tb, q, w, w, 3, NULL, &c), ROT_EDOM);
    rot_curve_options o;
    memset(&o, 0, sizeof o);
    ck_assert_int_eq(rot_curve_create_hermite(t, q, w, w, 3, &o, &c), ROT_ENOTINIT);
    o = opts();
    o.extrapolate = (rot_curve_extrapolate)99;
    ck_assert_int_eq(rot_curve_create_hermite(t, q, w, w, 3, &o, &c), ROT_EINVAL);
    /* the option errors come before the rates' */
    ck_assert_int_eq(rot_curve_create_hermite(t, q, wn, w, 3, &o, &c), ROT_EINVAL);
    /* h rate / 3 overflows */
    double th[2] = {0.0, 1e300};
    rot_vec3 wh[2] = {{0, 0, 1e300}, {0, 0, 1e300}};
    ck_assert_int_eq(rot_curve_create_hermite(th, q, NULL, wh, 2, NULL, &c), ROT_ERANGE);
    ck_assert(c == sentinel);
    /* end and tangent options do not apply: PERIODIC with keys that do not
     * close, or CLAMPED with NaN rates, are not refused */
    o = opts();
    o.end = ROT_CURVE_END_PERIODIC;
    ck_assert_int_eq(rot_curve_create_hermite(t, q, NULL, w, 2, &o, &c), ROT_OK);
    rot_curve_free(c);
    o.end = ROT_CURVE_END_CLAMPED;
    o.omega_start.x = (double)NAN;
    ck_assert_int_eq(rot_curve_create_hermite(t, q, NULL, w, 3, &o, &c), ROT_OK);
    rot_curve_free(c);
    /* pose curves of kind HERMITE */
    rot_pose pk[3];
    for (int i = 0; i < 3; i++) {
        pk[i].q = q[i];
        pk[i].t = vec(i, 0, 0);
    }
    rot_pose_curve *pc = (rot_pose_curve *)(void *)&t[0];
    ck_assert_int_eq(rot_pose_curve_create(ROT_CURVE_HERMITE, t, pk, 3, &pc), ROT_EINVAL);
    ck_assert(pc == (rot_pose_curve *)(void *)&t[0]);
}
END_TEST

/* One key, identical keys with zero rates (exactly constant), EXTEND
 * (continues the segment's formula: smooth through t_0), eval_n and the
 * value path bit for bit. */
START_TEST(test_hermite_edges)
{
    rot_quat k = {0.1, -0.7, 0.2, 0.4}, kn;
    rot_quat_normalize(&k, &kn);
    double t[4] = {0.0, 0.5, 2.0, 2.25};
    rot_quat q[4] = {k, k, k, k};
    rot_vec3 z[4] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    rot_curve *c = NULL;
    ck_assert_int_eq(rot_curve_create_hermite(t, q, NULL, z, 4, NULL, &c), ROT_OK);
    for (int s = 0; s <= 30; s++) {
        rot_quat g;
        rot_vec3 w, a;
        ev(c, 2.25 * s / 30.0, &g, &w, &a);
        ck_assert(memcmp(&g, &kn, sizeof g) == 0 || (g.x == -kn.x && g.y == -kn.y &&
                                                     g.z == -kn.z && g.w == -kn.w));
        ck_assert(w.x == 0 && w.y == 0 && w.z == 0 && a.x == 0 && a.y == 0 && a.z == 0);
    }
    rot_curve_free(c);
    ck_assert_int_eq(rot_curve_create_hermite(t, q, NULL, z, 1, NULL, &c), ROT_OK);
    rot_quat g;
    rot_vec3 w;
    ev(c, 5.0, &g, &w, NULL);
    ck_assert(t_quat_diff(&g, &kn) == 0.0 && vnorm(w) == 0.0);
    rot_curve_free(c);

    t_rng r = {105};
    rot_vec3 wi[4], wo[4];
    walk_keys(&r, 4, 1.0, q);
    for (int i = 0; i < 4; i++) {
        wi[i] = rand_vec(&r, 3.0);
        wo[i] = rand_vec(&r, 3.0);
    }
    rot_curve_options o = opts();
    o.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
    ck_assert_int_eq(rot_curve_create_hermite(t, q, wi, wo, 4, &o, &c), ROT_OK);
    /* EXTEND: omega continuous through t_0 and t_{n-1}, and FD-consistent outside */
    rot_vec3 wl = omega_left(c, t[0]), wr = omega_at(c, t[0]);
    ck_assert(vnorm(vsub(wl, wo[0])) <= 1e-12 && vnorm(vsub(wr, wo[0])) <= 1e-12);
    double te[2] = {-0.3, 2.6};
    for (int j = 0; j < 2; j++) {
        double d = 1e-6;
        rot_quat qm, qp;
        rot_vec3 we;
        ev(c, te[j] - d, &qm, NULL, NULL);
        ev(c, te[j] + d, &qp, NULL, NULL);
        ev(c, te[j], NULL, &we, NULL);
        rot_vec3 fd = vlin(1.0 / (2.0 * d), rel(qm, qp), 0.0, we);
        ck_assert_msg(vnorm(vsub(fd, we)) <= 1e-7 * (1.0 + vnorm(we)), "extend fd %g",
                      vnorm(vsub(fd, we)));
    }
    /* eval_n and the value-only path: bit for bit */
    double ts[64];
    rot_quat qn[64], qv[64];
    rot_vec3 wn[64], an[64];
    for (int s = 0; s < 64; s++)
        ts[s] = -0.2 + 2.6 * s / 63.0;
    ck_assert_int_eq(rot_curve_eval_n(c, ts, 64, qn, wn, an), ROT_OK);
    ck_assert_int_eq(rot_curve_eval_n(c, ts, 64, qv, NULL, NULL), ROT_OK);
    for (int s = 0; s < 64; s++) {
        rot_quat q1, q2;
        rot_vec3 w1, a1;
        ev(c, ts[s], &q1, &w1, &a1);
        ev(c, ts[s], &q2, NULL, NULL);
        ck_assert(memcmp(&q1, &qn[s], sizeof q1) == 0 && memcmp(&q2, &qv[s], sizeof q2) == 0 &&
                  memcmp(&q1, &q2, sizeof q1) == 0);
        ck_assert(memcmp(&w1, &wn[s], sizeof w1) == 0 && memcmp(&a1, &an[s], sizeof a1) == 0);
        ck_assert(fabs(rot_quat_norm(&q1) - 1.0) <= 2.0 * DBL_EPSILON);
    }
    rot_curve_free(c);
}
END_TEST

/* rot_curve_eval_n evaluates two samples a pass (in the lanes of a pair)
 * and rot_curve_eval one: the two must agree bit for bit for every sample,
 * in either lane, on either path of every branch: factors beyond pi (the
 * libm side, rates up to 40 rad per time unit), tiny rates, samples
 * outside the domain under EXTEND, odd and even run lengths, values only
 * and with rates. */
START_TEST(test_eval_n_lanes_bitwise)
{
    t_rng r = {907};
    enum { NK = 7, NS = 301 };
    double t[NK];
    rot_quat q[NK];
    rot_vec3 wi[NK], wo[NK];
    static double ts[NS];
    static rot_quat qn[NS], qv[NS];
    static rot_vec3 wn[NS], an[NS];
    for (int trial = 0; trial < 12; trial++) {
        double big = trial % 3 == 0 ? 40.0 : trial % 3 == 1 ? 1e-3 : 2.0;
        walk_keys(&r, NK, trial % 2 ? 2.5 : 0.4, q);
        t[0] = 0.0;
        for (int i = 1; i < NK; i++)
            t[i] = t[i - 1] + 0.2 + 2.0 * t_rng_uniform(&r);
        for (int i = 0; i < NK; i++) {
            wi[i] = rand_vec(&r, big);
            wo[i] = rand_vec(&r, big);
        }
        rot_curve_options o = opts();
        o.extrapolate = ROT_CURVE_EXTRAPOLATE_EXTEND;
        rot_curve *c[3] = {NULL, NULL, NULL};
        ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_BEZIER, t, q, NK, &o, &c[0]), ROT_OK);
        ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SQUAD, t, q, NK, &o, &c[1]), ROT_OK);
        ck_assert_int_eq(rot_curve_create_hermite(t, q, wi, wo, NK, &o, &c[2]), ROT_OK);
        /* sorted, with repeats and uneven gaps, reaching outside the domain */
        double span = t[NK - 1] - t[0];
        for (int s = 0; s < NS; s++)
            ts[s] = t[0] - 0.1 * span + 1.2 * span * (double)s / (NS - 1) +
                    (s % 5 == 0 ? 0.0 : 1e-3 * t_rng_uniform(&r));
        for (int s = 1; s < NS; s++)
            if (ts[s] < ts[s - 1])
                ts[s] = ts[s - 1];
        for (int k = 0; k < 3; k++) {
            int off = trial % 2; /* shift which samples share a pass */
            size_t m = (size_t)(NS - off);
            ck_assert_int_eq(rot_curve_eval_n(c[k], ts + off, m, qv, NULL, NULL), ROT_OK);
            ck_assert_int_eq(rot_curve_eval_n(c[k], ts + off, m, qn, wn, an), ROT_OK);
            for (size_t s = 0; s < m; s++) {
                rot_quat q1, q2;
                rot_vec3 w1, a1;
                ev(c[k], ts[off + (int)s], &q1, &w1, &a1);
                ev(c[k], ts[off + (int)s], &q2, NULL, NULL);
                ck_assert_msg(memcmp(&q1, &qn[s], sizeof q1) == 0 &&
                                  memcmp(&q2, &qv[s], sizeof q2) == 0 &&
                                  memcmp(&q1, &q2, sizeof q1) == 0,
                              "trial %d kind %d sample %zu", trial, k, s);
                ck_assert(memcmp(&w1, &wn[s], sizeof w1) == 0 &&
                          memcmp(&a1, &an[s], sizeof a1) == 0);
            }
        }
        for (int k = 0; k < 3; k++)
            rot_curve_free(c[k]);
    }
}
END_TEST

/* ---- tangent rules and rot_curve_tangents -------------------------------------- */

/* The rates of every rule against the formulas transcribed here. */
START_TEST(test_tangent_formulas)
{
    t_rng r = {106};
    size_t n = 8;
    double t[8], tcb[24];
    rot_quat q[8];
    walk_keys(&r, n, 1.5, q);
    t[0] = 1.0;
    for (size_t i = 1; i < n; i++)
        t[i] = t[i - 1] + 0.05 + 4.0 * t_rng_uniform(&r);
    for (int j = 0; j < 24; j++)
        tcb[j] = 2.0 * t_rng_uniform(&r) - 1.0;
    rot_vec3 phi[8];
    double h[8];
    align(q, n);
    for (size_t i = 1; i < n; i++) {
        phi[i] = rel(q[i - 1], q[i]);
        h[i] = t[i] - t[i - 1];
    }
    for (int rule = 0; rule < 4; rule++) {
        rot_curve_options o = opts();
        o.tangent = rule == 3 ? ROT_CURVE_TANGENT_TCB : (rot_curve_tangent)rule;
        if (rule == 2) { /* global values */
            o.tension = 0.25;
            o.continuity = -0.5;
            o.bias = 0.75;
        }
        if (rule == 3)
            o.tcb = tcb;
        rot_vec3 wi[8], wo[8];
        ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_SQUAD, t, q, n, &o, wi, wo), ROT_OK);
        for (size_t k = 1; k + 1 < n; k++) {
            rot_vec3 ri, ro;
            double hl = h[k], hr = h[k + 1];
            if (rule == 0) {
                ri = ro = vlin(hr / hl / (hl + hr), phi[k], hl / hr / (hl + hr), phi[k + 1]);
            } else if (rule == 1) {
                ri = vlin(0.5 / hl, phi[k], 0.5 / hl, phi[k + 1]);
                ro = vlin(0.5 / hr, phi[k], 0.5 / hr, phi[k + 1]);
            } else {
                double tn = rule == 2 ? 0.25 : tcb[3 * k], cn = rule == 2 ? -0.5 : tcb[3 * k + 1],
                       bs = rule == 2 ? 0.75 : tcb[3 * k + 2], s = hl + hr;
                ro = vlin((1 - tn) * (1 + cn) * (1 + bs) / s, phi[k],
                          (1 - tn) * (1 - cn) * (1 - bs) / s, phi[k + 1]);
                ri = vlin((1 - tn) * (1 - cn) * (1 + bs) / s, phi[k],
                          (1 - tn) * (1 + cn) * (1 - bs) / s, phi[k + 1]);
            }
            ck_assert_msg(vnorm(vsub(ri, wi[k])) <= 1e-14 * (1 + vnorm(ri)) &&
                              vnorm(vsub(ro, wo[k])) <= 1e-14 * (1 + vnorm(ro)),
                          "rule %d key %zu", rule, k);
        }
        /* natural ends */
        rot_vec3 e0 = vlin(1.5 / h[1], phi[1], -0.5, wi[1]);
        rot_vec3 e1 = vlin(1.5 / h[n - 1], phi[n - 1], -0.5, wo[n - 2]);
        ck_assert(vnorm(vsub(e0, wo[0])) <= 1e-14 * (1 + vnorm(e0)));
        ck_assert(vnorm(vsub(e1, wi[n - 1])) <= 1e-14 * (1 + vnorm(e1)));
        ck_assert(memcmp(&wi[0], &wo[0], sizeof wi[0]) == 0);
        ck_assert(memcmp(&wi[n - 1], &wo[n - 1], sizeof wi[0]) == 0);
        /* the curves follow them: C0 only where in != out, C1 where c = 0 */
        for (int kind = 0; kind < 2; kind++) {
            rot_curve *c = make(kind ? ROT_CURVE_SQUAD : ROT_CURVE_BEZIER, t, q, n, &o);
            for (size_t k = 1; k + 1 < n; k++) {
                ck_assert(vnorm(vsub(omega_left(c, t[k]), wi[k])) <= 1e-12 * (1 + vnorm(wi[k])));
                ck_assert(vnorm(vsub(omega_at(c, t[k]), wo[k])) <= 1e-12 * (1 + vnorm(wo[k])));
            }
            rot_curve_free(c);
        }
    }
    /* TCB with t = c = b = 0 on uniform knots is Catmull-Rom; t = 1 stops */
    for (size_t i = 0; i < n; i++)
        t[i] = 0.5 * (double)i;
    rot_curve_options o = opts();
    rot_vec3 ai[8], ao[8], bi[8], bo[8];
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, n, &o, ai, ao), ROT_OK);
    o.tangent = ROT_CURVE_TANGENT_TCB;
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, n, &o, bi, bo), ROT_OK);
    for (size_t k = 0; k < n; k++)
        ck_assert(vnorm(vsub(ai[k], bi[k])) <= 1e-15 && vnorm(vsub(ao[k], bo[k])) <= 1e-15);
    o.tension = 1.0;
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, n, &o, bi, bo), ROT_OK);
    for (size_t k = 1; k + 1 < n; k++)
        ck_assert(vnorm(bi[k]) == 0.0 && vnorm(bo[k]) == 0.0);
}
END_TEST

/* End conditions of rot_curve_tangents; n = 1 and 2. */
START_TEST(test_tangent_ends)
{
    t_rng r = {107};
    size_t n = 6;
    double t[6] = {0.0, 0.3, 1.0, 1.2, 3.0, 3.5};
    rot_quat q[6];
    walk_keys(&r, n, 1.0, q);
    q[n - 1] = q[0];
    rot_vec3 wi[6], wo[6];
    rot_curve_options o = opts();
    o.end = ROT_CURVE_END_CLAMPED;
    o.omega_start = vec(1, 2, 3);
    o.omega_end = vec(-3, 0, 7);
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, n, &o, wi, wo), ROT_OK);
    ck_assert(memcmp(&wo[0], &o.omega_start, sizeof wo[0]) == 0);
    ck_assert(memcmp(&wi[n - 1], &o.omega_end, sizeof wo[0]) == 0);
    o.end = ROT_CURVE_END_PERIODIC;
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, n, &o, wi, wo), ROT_OK);
    align(q, n);
    rot_vec3 pl = rel(q[n - 2], q[n - 1]), pr = rel(q[0], q[1]);
    double hl = t[n - 1] - t[n - 2], hr = t[1] - t[0];
    rot_vec3 ref = vlin(hr / hl / (hl + hr), pl, hl / hr / (hl + hr), pr);
    ck_assert(vnorm(vsub(ref, wo[0])) <= 1e-14 && vnorm(vsub(ref, wi[n - 1])) <= 1e-14);
    ck_assert(memcmp(&wi[0], &wi[n - 1], sizeof ref) == 0 &&
              memcmp(&wo[n - 1], &wo[0], sizeof ref) == 0);
    /* PERIODIC curves are C1 through the closing key */
    rot_curve *c = make(ROT_CURVE_SQUAD, t, q, n, &o);
    ck_assert(vnorm(vsub(omega_at(c, t[0]), omega_left(c, t[n - 1]))) <= 1e-12);
    rot_curve_free(c);
    o = opts();
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_SQUAD, t, q, 2, &o, wi, wo), ROT_OK);
    ref = vlin(1.0 / t[1], rel(q[0], q[1]), 0.0, pr);
    ck_assert(vnorm(vsub(ref, wo[0])) <= 1e-15 && vnorm(vsub(ref, wi[1])) <= 1e-15);
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_SQUAD, t, q, 1, &o, wi, wo), ROT_OK);
    ck_assert(vnorm(wi[0]) == 0.0 && vnorm(wo[0]) == 0.0);
}
END_TEST

/* Bad input of rot_curve_tangents and of the per-key TCB values: refused,
 * outputs untouched. */
START_TEST(test_tangent_bad_input)
{
    double t[4] = {0.0, 1.0, 2.0, 3.0}, tb[4] = {0.0, 1.0, 1.0, 3.0};
    rot_quat q[4] = {zrot(0.0), zrot(1.0), zrot(2.0), zrot(2.5)};
    rot_vec3 wi[4], wo[4];
    const unsigned char fill = 0xA5;
    memset(wi, fill, sizeof wi);
    memset(wo, fill, sizeof wo);
    unsigned char ref[sizeof wi];
    memset(ref, fill, sizeof ref);
    rot_curve_options o = opts();
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_SPLINE, t, q, 4, &o, wi, wo), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_HERMITE, t, q, 4, &o, wi, wo), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_tangents((rot_curve_kind)-1, t, q, 4, &o, wi, wo), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, NULL, q, 4, &o, wi, wo), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, NULL, 4, &o, wi, wo), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, 4, &o, NULL, wo), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, 4, &o, wi, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, 0, &o, wi, wo), ROT_EINVAL);
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, tb, q, 4, &o, wi, wo), ROT_EDOM);
    o.end = ROT_CURVE_END_PERIODIC; /* keys do not close */
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, 4, &o, wi, wo), ROT_EDOM);
    o = opts();
    o.end = ROT_CURVE_END_CLAMPED;
    o.omega_end.y = (double)INFINITY;
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, 4, &o, wi, wo), ROT_EDOM);
    o = opts();
    o.tangent = ROT_CURVE_TANGENT_TCB;
    o.tension = 1.5;
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, 4, &o, wi, wo), ROT_EDOM);
    o = opts();
    o.version = 0;
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_BEZIER, t, q, 4, &o, wi, wo), ROT_ENOTINIT);
    /* per-key TCB values: each finite and in [-1, 1] */
    double tcb[12] = {0};
    const double bad[3] = {1.0000001, -2.0, (double)NAN};
    o = opts();
    o.tangent = ROT_CURVE_TANGENT_TCB;
    o.tcb = tcb;
    rot_curve *sentinel = (rot_curve *)(void *)&t[0], *c = sentinel;
    for (int j = 0; j < 3; j++)
        for (int pos = 0; pos < 12; pos += 5) {
            tcb[pos] = bad[j];
            ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_SQUAD, t, q, 4, &o, wi, wo), ROT_EDOM);
            ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_BEZIER, t, q, 4, &o, &c), ROT_EDOM);
            ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_SQUAD, t, q, 4, &o, &c), ROT_EDOM);
            tcb[pos] = 0.0;
        }
    ck_assert(c == sentinel);
    ck_assert(memcmp(wi, ref, sizeof wi) == 0 && memcmp(wo, ref, sizeof wo) == 0);
    /* the bounds themselves are accepted */
    for (int j = 0; j < 12; j++)
        tcb[j] = j % 2 ? 1.0 : -1.0;
    ck_assert_int_eq(rot_curve_tangents(ROT_CURVE_SQUAD, t, q, 4, &o, wi, wo), ROT_OK);
    /* without the TCB rule the array is not read */
    o.tangent = ROT_CURVE_TANGENT_CATMULL_ROM;
    tcb[0] = (double)NAN;
    ck_assert_int_eq(rot_curve_create_ex(ROT_CURVE_BEZIER, t, q, 4, &o, &c), ROT_OK);
    rot_curve_free(c);
}
END_TEST

#include "testutil_case.h"

static Suite *hermite_suite(void)
{
    Suite *s = suite_create("curve_hermite");
    ADD_CASE_T(s, test_issue_three_keys, 600);
    ADD_CASE_T(s, test_one_axis_scalar, 600);
    ADD_CASE_T(s, test_clamped_exact, 600);
    ADD_CASE_T(s, test_c1_any_spacing, 600);
    ADD_CASE_T(s, test_hermite_rates_exact, 600);
    ADD_CASE_T(s, test_hermite_from_tangents_is_bezier, 600);
    ADD_CASE_T(s, test_hermite_bad_input, 600);
    ADD_CASE_T(s, test_hermite_edges, 600);
    ADD_CASE_T(s, test_eval_n_lanes_bitwise, 600);
    ADD_CASE_T(s, test_tangent_formulas, 600);
    ADD_CASE_T(s, test_tangent_ends, 600);
    ADD_CASE_T(s, test_tangent_bad_input, 600);
    return s;
}

int main(void)
{
    return t_run_suite(hermite_suite());
}
