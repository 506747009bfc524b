/* test_bspline.c -- the cumulative cubic B-spline on SO(3) (rot_bspline_*).
 *
 * References are independent of the library: a long-double transcription
 * of the formula of issue 13 with its own Exp, Log and product and the
 * explicit uniform cubic basis functions; a textbook recursive Cox-de Boor
 * for non-uniform knots (through rotations about one axis, where the
 * cumulative product is the ordinary B-spline of the angles); central
 * finite differences for rates and Jacobians. */
#include "testutil.h"

#include <float.h>

/* ---- long-double reference ------------------------------------------------ */

typedef struct {
    long double x, y, z, w;
} lq;

static lq lq_of(rot_quat q)
{
    lq r = {(long double)q.x, (long double)q.y, (long double)q.z, (long double)q.w};
    return r;
}

static lq lq_mul(lq a, lq b)
{
    lq r = {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
            a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
    return r;
}

static lq lq_conj(lq a)
{
    lq r = {-a.x, -a.y, -a.z, a.w};
    return r;
}

static lq lq_exp(const long double v[3])
{
    long double th = sqrtl(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    long double k = th > 0 ? sinl(th / 2) / th : 0.5L;
    lq r = {k * v[0], k * v[1], k * v[2], cosl(th / 2)};
    return r;
}

/* shorter-way log */
static void lq_log(lq q, long double v[3])
{
    long double n = sqrtl(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    q.x /= n, q.y /= n, q.z /= n, q.w /= n;
    if (q.w < 0)
        q.x = -q.x, q.y = -q.y, q.z = -q.z, q.w = -q.w;
    long double s = sqrtl(q.x * q.x + q.y * q.y + q.z * q.z);
    long double f = s > 0 ? 2 * atan2l(s, q.w) / s : 2.0L;
    v[0] = f * q.x, v[1] = f * q.y, v[2] = f * q.z;
}

/* the explicit uniform cubic B-spline basis (not the library's matrix) */
static void ref_cum_basis(long double u, long double bt[4])
{
    long double N0 = (1 - u) * (1 - u) * (1 - u) / 6;
    long double N1 = (3 * u * u * u - 6 * u * u + 4) / 6;
    long double N2 = (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6;
    long double N3 = u * u * u / 6;
    bt[0] = N0 + N1 + N2 + N3;
    bt[1] = N1 + N2 + N3;
    bt[2] = N2 + N3;
    bt[3] = N3;
}

/* issue 13's formula: segment i, u = (t - t0)/dt - i */
static lq ref_uniform(double t0, double dt, const rot_quat *c, size_t n, double t, int seg_override)
{
    long double s = ((long double)t - (long double)t0) / (long double)dt;
    long double fl = floorl(s);
    long i = seg_override >= 0 ? seg_override : (long)fl;
    if (seg_override < 0 && i > (long)n - 4)
        i = (long)n - 4;
    if (seg_override < 0 && i < 0)
        i = 0;
    long double u = s - i, bt[4];
    ref_cum_basis(u, bt);
    lq r = lq_of(c[i]);
    for (int j = 1; j <= 3; j++) {
        long double d[3], v[3];
        lq_log(lq_mul(lq_conj(lq_of(c[i + j - 1])), lq_of(c[i + j])), d);
        for (int k = 0; k < 3; k++)
            v[k] = bt[j] * d[k];
        r = lq_mul(r, lq_exp(v));
    }
    long double nn = sqrtl(r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w);
    r.x /= nn, r.y /= nn, r.z /= nn, r.w /= nn;
    return r;
}

static double lq_diff(lq a, rot_quat b)
{
    lq c = lq_of(b);
    long double d1 = fmaxl(fmaxl(fabsl(a.x - c.x), fabsl(a.y - c.y)),
                           fmaxl(fabsl(a.z - c.z), fabsl(a.w - c.w)));
    long double d2 = fmaxl(fmaxl(fabsl(a.x + c.x), fabsl(a.y + c.y)),
                           fmaxl(fabsl(a.z + c.z), fabsl(a.w + c.w)));
    return (double)fminl(d1, d2);
}

/* ---- double helpers (test-local) ----------------------------------------- */

static rot_quat q_mul(rot_quat a, rot_quat b)
{
    lq r = lq_mul(lq_of(a), lq_of(b));
    rot_quat o = {(double)r.x, (double)r.y, (double)r.z, (double)r.w};
    return o;
}

static rot_quat q_exp(double x, double y, double z)
{
    long double v[3] = {(long double)x, (long double)y, (long double)z};
    lq r = lq_exp(v);
    rot_quat o = {(double)r.x, (double)r.y, (double)r.z, (double)r.w};
    return o;
}

/* Log(a^-1 b) */
static rot_vec3 q_between(rot_quat a, rot_quat b)
{
    long double v[3];
    lq_log(lq_mul(lq_conj(lq_of(a)), lq_of(b)), v);
    rot_vec3 o = {(double)v[0], (double)v[1], (double)v[2]};
    return o;
}

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * 0x1p-53;
}

static rot_quat rand_quat(void)
{
    double a = 2 * T_PI * urand(), b = acos(2 * urand() - 1), th = T_PI * urand();
    return q_exp(th * sin(b) * cos(a), th * sin(b) * sin(a), th * cos(b));
}

/* controls with relative rotations up to max_step rad, random signs */
static void rand_ctrl(rot_quat *c, size_t n, double max_step)
{
    c[0] = rand_quat();
    for (size_t k = 1; k < n; k++) {
        double a = 2 * T_PI * urand(), b = acos(2 * urand() - 1), th = max_step * urand();
        c[k] = q_mul(c[k - 1], q_exp(th * sin(b) * cos(a), th * sin(b) * sin(a), th * cos(b)));
    }
    for (size_t k = 0; k < n; k++)
        if (urand() < 0.3)
            c[k].x = -c[k].x, c[k].y = -c[k].y, c[k].z = -c[k].z, c[k].w = -c[k].w;
}

static double vdiff(rot_vec3 a, rot_vec3 b)
{
    return fmax(fabs(a.x - b.x), fmax(fabs(a.y - b.y), fabs(a.z - b.z)));
}

static double vnorm(rot_vec3 a)
{
    return sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
}

/* ---- tests ---------------------------------------------------------------- */

START_TEST(test_uniform_vs_formula)
{
    enum { N = 9 };
    rot_quat c[N];
    for (int trial = 0; trial < 20; trial++) {
        rand_ctrl(c, N, trial < 10 ? 1.0 : 3.0);
        double t0 = -1.5 + urand(), dt = 0.1 + urand();
        rot_bspline *s = NULL;
        ck_assert_int_eq(rot_bspline_create_uniform(t0, dt, c, N, &s), ROT_OK);
        double a, b;
        rot_bspline_domain(s, &a, &b);
        ck_assert(fabs(a - t0) <= 1e-15 * fabs(t0) + 1e-300);
        ck_assert(fabs(b - (t0 + (N - 3) * dt)) <= 1e-14);
        for (int k = 0; k <= 200; k++) {
            double t = t0 + (N - 3) * dt * k / 200.0;
            rot_quat q;
            ck_assert_int_eq(rot_bspline_eval(s, t, &q, NULL, NULL), ROT_OK);
            double e = lq_diff(ref_uniform(t0, dt, c, N, t, -1), q);
            ck_assert_msg(e <= 2e-14, "trial %d t %g err %g", trial, t, e);
            ck_assert(fabs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1) <= 4 * DBL_EPSILON);
        }
        rot_bspline_free(s);
    }
}
END_TEST

/* Cox-de Boor, recursive textbook form (Piegl and Tiller eq. 2.5) */
static double cox(const double *k, int j, int p, double t)
{
    if (p == 0)
        return (k[j] <= t && t < k[j + 1]) ? 1.0 : 0.0;
    double a = 0, b = 0;
    if (k[j + p] > k[j])
        a = (t - k[j]) / (k[j + p] - k[j]) * cox(k, j, p - 1, t);
    if (k[j + p + 1] > k[j + 1])
        b = (k[j + p + 1] - t) / (k[j + p + 1] - k[j + 1]) * cox(k, j + 1, p - 1, t);
    return a + b;
}

START_TEST(test_nonuniform_one_axis)
{
    /* rotations about z by angles th_k (steps below pi): the spline is the
     * rotation about z by sum_k N_k(t) th_k */
    enum { N = 8 };
    double kn[3][N + 4] = {
        {0, 0.3, 0.5, 1.0, 1.2, 2.0, 2.1, 3.5, 4.0, 4.2, 5.0, 6.0},
        {1, 1, 1, 1, 1.5, 2.0, 2.0, 3.0, 4.0, 4.0, 4.0, 4.0},   /* clamped, a double knot */
        {0, 1, 2, 3, 4.0, 5.0, 5.0, 5.0, 6.0, 7.0, 8.0, 9.0},   /* a triple knot: C0 */
    };
    double th[N];
    rot_quat c[N];
    for (int v = 0; v < 3; v++) {
        double acc = 0;
        for (int k = 0; k < N; k++) {
            acc += (urand() - 0.5) * 4.0;
            th[k] = acc;
            c[k] = q_exp(0, 0, acc);
        }
        rot_bspline *s = NULL;
        ck_assert_int_eq(rot_bspline_create(kn[v], N + 4, c, &s), ROT_OK);
        double a, b;
        rot_bspline_domain(s, &a, &b);
        ck_assert(a == kn[v][3] && b == kn[v][N]);
        for (int i = 0; i <= 300; i++) {
            double t = a + (b - a) * i / 300.0;
            if (i == 300)
                t = nextafter(b, a); /* Cox-de Boor's half-open spans */
            double ang = 0;
            for (int k = 0; k < N; k++)
                ang += cox(kn[v], k, 3, t) * th[k];
            rot_quat q;
            rot_vec3 w;
            ck_assert_int_eq(rot_bspline_eval(s, t, &q, &w, NULL), ROT_OK);
            rot_quat r = q_exp(0, 0, ang);
            ck_assert_msg(t_quat_diff(&q, &r) < 1e-13, "v %d t %g", v, t);
            ck_assert(fabs(w.x) < 1e-12 && fabs(w.y) < 1e-12);
        }
        rot_bspline_free(s);
    }
}
END_TEST

START_TEST(test_nonuniform_equals_uniform)
{
    enum { N = 10 };
    rot_quat c[N];
    rand_ctrl(c, N, 2.5);
    double t0 = 0.25, dt = 0.37, kn[N + 4];
    for (int k = 0; k < N + 4; k++)
        kn[k] = t0 + (k - 3) * dt;
    rot_bspline *su = NULL, *sn = NULL;
    ck_assert_int_eq(rot_bspline_create_uniform(t0, dt, c, N, &su), ROT_OK);
    ck_assert_int_eq(rot_bspline_create(kn, N + 4, c, &sn), ROT_OK);
    double gk[N + 4];
    ck_assert_int_eq(rot_bspline_get_knots(su, gk), ROT_OK);
    for (int k = 0; k < N + 4; k++)
        ck_assert(gk[k] == kn[k]);
    for (int i = 0; i <= 500; i++) {
        double t = t0 + (N - 3) * dt * i / 500.0;
        rot_quat q1, q2;
        rot_vec3 w1, w2, a1, a2;
        ck_assert_int_eq(rot_bspline_eval(su, t, &q1, &w1, &a1), ROT_OK);
        ck_assert_int_eq(rot_bspline_eval(sn, t, &q2, &w2, &a2), ROT_OK);
        ck_assert(t_quat_diff(&q1, &q2) <= 8 * DBL_EPSILON);
        ck_assert(vdiff(w1, w2) <= 1e-13 * (1 + vnorm(w1)));
        ck_assert(vdiff(a1, a2) <= 1e-12 * (1 + vnorm(a1)));
    }
    rot_bspline_free(su);
    rot_bspline_free(sn);
}
END_TEST

/* omega by central differences of rotations: Log(R(t-h)^-1 R(t+h)) / 2h */
static rot_vec3 fd_omega(const rot_bspline *s, double t, double h)
{
    rot_quat a, b;
    ck_assert_int_eq(rot_bspline_eval(s, t - h, &a, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_bspline_eval(s, t + h, &b, NULL, NULL), ROT_OK);
    rot_vec3 v = q_between(a, b);
    return (rot_vec3){v.x / (2 * h), v.y / (2 * h), v.z / (2 * h)};
}

START_TEST(test_rates_fd)
{
    enum { N = 12 };
    rot_quat c[N];
    double kn[N + 4];
    for (int trial = 0; trial < 10; trial++) {
        rand_ctrl(c, N, 2.8);
        rot_bspline *s = NULL;
        if (trial % 2) {
            kn[0] = 0;
            for (int k = 1; k < N + 4; k++)
                kn[k] = kn[k - 1] + 0.2 + 2 * urand();
            ck_assert_int_eq(rot_bspline_create(kn, N + 4, c, &s), ROT_OK);
        } else {
            ck_assert_int_eq(rot_bspline_create_uniform(0.0, 0.7, c, N, &s), ROT_OK);
        }
        double a, b;
        rot_bspline_domain(s, &a, &b);
        for (int i = 0; i < 60; i++) {
            double h = 1e-4 * (b - a) / N;
            /* alpha is only C0 at knots (the jerk jumps): keep the
             * differences' stencil off them */
            double kk[N + 4], t;
            ck_assert_int_eq(rot_bspline_get_knots(s, kk), ROT_OK);
            for (;;) {
                t = a + (b - a) * (0.01 + 0.98 * urand());
                int near = 0;
                for (int k = 0; k < N + 4; k++)
                    near |= fabs(t - kk[k]) < 30 * h;
                if (!near)
                    break;
            }
            rot_quat q;
            rot_vec3 w, al;
            ck_assert_int_eq(rot_bspline_eval(s, t, &q, &w, &al), ROT_OK);
            rot_vec3 wf = fd_omega(s, t, h);
            ck_assert_msg(vdiff(w, wf) <= 1e-6 * (1 + vnorm(w)), "omega %g", vdiff(w, wf));
            /* alpha: central difference of the finite-difference omega */
            rot_vec3 wp = fd_omega(s, t + 10 * h, h), wm = fd_omega(s, t - 10 * h, h);
            rot_vec3 af = {(wp.x - wm.x) / (20 * h), (wp.y - wm.y) / (20 * h), (wp.z - wm.z) / (20 * h)};
            ck_assert_msg(vdiff(al, af) <= 1e-4 * (1 + vnorm(al)), "alpha %g", vdiff(al, af));
        }
        rot_bspline_free(s);
    }
}
END_TEST

/* continuity at interior knots: values from both sides by a Richardson pair
 * of one-sided limits (x(k-e), x(k-2e) -> 2 x(k-e) - x(k-2e)) */
static void side_limits(const rot_bspline *s, double tk, double e, rot_vec3 *wl, rot_vec3 *al,
                        rot_vec3 *wr, rot_vec3 *ar)
{
    rot_quat q;
    rot_vec3 w1, a1, w2, a2;
    ck_assert_int_eq(rot_bspline_eval(s, tk - e, &q, &w1, &a1), ROT_OK);
    ck_assert_int_eq(rot_bspline_eval(s, tk - 2 * e, &q, &w2, &a2), ROT_OK);
    *wl = (rot_vec3){2 * w1.x - w2.x, 2 * w1.y - w2.y, 2 * w1.z - w2.z};
    *al = (rot_vec3){2 * a1.x - a2.x, 2 * a1.y - a2.y, 2 * a1.z - a2.z};
    ck_assert_int_eq(rot_bspline_eval(s, tk, &q, wr, ar), ROT_OK);
}

START_TEST(test_c2_at_knots)
{
    enum { N = 9 };
    rot_quat c[N];
    rand_ctrl(c, N, 2.9);
    double kn[N + 4] = {0, 0.5, 1.1, 1.5, 2.6, 3.0, 3.9, 4.3, 5.0, 6.2, 6.9, 7.1, 8.0};
    rot_bspline *s = NULL;
    ck_assert_int_eq(rot_bspline_create(kn, N + 4, c, &s), ROT_OK);
    for (int k = 4; k < N; k++) {
        rot_vec3 wl, al, wr, ar;
        side_limits(s, kn[k], 1e-6, &wl, &al, &wr, &ar);
        ck_assert_msg(vdiff(wl, wr) <= 1e-8 * (1 + vnorm(wr)), "omega jump %g", vdiff(wl, wr));
        ck_assert_msg(vdiff(al, ar) <= 1e-6 * (1 + vnorm(ar)), "alpha jump %g", vdiff(al, ar));
    }
    rot_bspline_free(s);
    /* a double knot leaves C1: omega continuous, alpha jumps (the check
     * above would see it) */
    double kd[N + 4] = {0, 0.5, 1.1, 1.5, 2.6, 3.0, 3.0, 4.3, 5.0, 6.2, 6.9, 7.1, 8.0};
    ck_assert_int_eq(rot_bspline_create(kd, N + 4, c, &s), ROT_OK);
    rot_vec3 wl, al, wr, ar;
    side_limits(s, 3.0, 1e-6, &wl, &al, &wr, &ar);
    ck_assert(vdiff(wl, wr) <= 1e-8 * (1 + vnorm(wr)));
    ck_assert(vdiff(al, ar) > 1e-3);
    rot_bspline_free(s);
}
END_TEST

static void perturbed(const rot_quat *c, size_t n, const double *kn, int k, int axis, double h,
                      rot_bspline **out)
{
    rot_quat cc[16];
    memcpy(cc, c, n * sizeof *c);
    double v[3] = {0, 0, 0};
    v[axis] = h;
    cc[k] = q_mul(c[k], q_exp(v[0], v[1], v[2]));
    if (kn)
        ck_assert_int_eq(rot_bspline_create(kn, n + 4, cc, out), ROT_OK);
    else
        ck_assert_int_eq(rot_bspline_create_uniform(0.0, 0.5, cc, n, out), ROT_OK);
}

static void check_jacobian(const rot_quat *c, size_t n, const double *kn, double t,
                           rot_curve_extrapolate mode)
{
    rot_bspline *s = NULL;
    if (kn)
        ck_assert_int_eq(rot_bspline_create(kn, n + 4, c, &s), ROT_OK);
    else
        ck_assert_int_eq(rot_bspline_create_uniform(0.0, 0.5, c, n, &s), ROT_OK);
    ck_assert_int_eq(rot_bspline_set_extrapolate(s, mode), ROT_OK);
    size_t first = 999;
    double jq[3][12], jw[3][12], ja[3][12];
    ck_assert_int_eq(rot_bspline_jacobian(s, t, &first, jq, jw, ja), ROT_OK);
    ck_assert(first + 4 <= n);
    rot_quat q0;
    rot_vec3 w0, a0;
    ck_assert_int_eq(rot_bspline_eval(s, t, &q0, &w0, &a0), ROT_OK);
    double scale = 1 + vnorm(w0) + vnorm(a0);
    const double h = 1e-6;
    for (int j = 0; j < 4; j++) {
        for (int ax = 0; ax < 3; ax++) {
            rot_bspline *sp, *sm;
            perturbed(c, n, kn, (int)first + j, ax, h, &sp);
            perturbed(c, n, kn, (int)first + j, ax, -h, &sm);
            rot_bspline_set_extrapolate(sp, mode);
            rot_bspline_set_extrapolate(sm, mode);
            rot_quat qp, qm;
            rot_vec3 wp, wm, ap, am;
            ck_assert_int_eq(rot_bspline_eval(sp, t, &qp, &wp, &ap), ROT_OK);
            ck_assert_int_eq(rot_bspline_eval(sm, t, &qm, &wm, &am), ROT_OK);
            rot_vec3 ep = q_between(q0, qp), em = q_between(q0, qm);
            double fq[3] = {(ep.x - em.x) / (2 * h), (ep.y - em.y) / (2 * h), (ep.z - em.z) / (2 * h)};
            double fw[3] = {(wp.x - wm.x) / (2 * h), (wp.y - wm.y) / (2 * h), (wp.z - wm.z) / (2 * h)};
            double fa[3] = {(ap.x - am.x) / (2 * h), (ap.y - am.y) / (2 * h), (ap.z - am.z) / (2 * h)};
            for (int r = 0; r < 3; r++) {
                int col = 3 * j + ax;
                ck_assert_msg(fabs(jq[r][col] - fq[r]) <= 1e-7, "jq[%d][%d] %g fd %g t %g", r, col,
                              jq[r][col], fq[r], t);
                ck_assert_msg(fabs(jw[r][col] - fw[r]) <= 1e-7 * scale, "jw[%d][%d] %g fd %g t %g",
                              r, col, jw[r][col], fw[r], t);
                ck_assert_msg(fabs(ja[r][col] - fa[r]) <= 1e-6 * scale, "ja[%d][%d] %g fd %g t %g",
                              r, col, ja[r][col], fa[r], t);
            }
            rot_bspline_free(sp);
            rot_bspline_free(sm);
        }
    }
    /* any output may be NULL; the others unchanged */
    double jq2[3][12];
    size_t f2;
    ck_assert_int_eq(rot_bspline_jacobian(s, t, &f2, jq2, NULL, NULL), ROT_OK);
    ck_assert(f2 == first && memcmp(jq, jq2, sizeof jq) == 0);
    rot_bspline_free(s);
}

START_TEST(test_jacobians_fd)
{
    enum { N = 8 };
    rot_quat c[N];
    double kn[N + 4];
    for (int trial = 0; trial < 12; trial++) {
        rand_ctrl(c, N, trial < 6 ? 1.5 : 3.0);
        const double *k = NULL;
        if (trial % 2) {
            kn[0] = 0;
            for (int i = 1; i < N + 4; i++)
                kn[i] = kn[i - 1] + 0.2 + urand();
            k = kn;
        }
        double a = k ? k[3] : 0.0, b = k ? k[N] : 0.5 * (N - 3);
        for (int i = 0; i < 4; i++)
            check_jacobian(c, N, k, a + (b - a) * urand(), ROT_CURVE_EXTRAPOLATE_CLAMP);
    }
}
END_TEST

START_TEST(test_jacobians_near_pi)
{
    enum { N = 7 };
    rot_quat c[N];
    /* consecutive relative rotations of pi - 1e-3 .. pi - 1e-5 about random axes */
    const double gap[3] = {1e-3, 1e-4, 1e-5};
    for (int g = 0; g < 3; g++) {
        c[0] = rand_quat();
        for (int k = 1; k < N; k++) {
            double a = 2 * T_PI * urand(), b = acos(2 * urand() - 1), th = T_PI - gap[g];
            c[k] = q_mul(c[k - 1], q_exp(th * sin(b) * cos(a), th * sin(b) * sin(a), th * cos(b)));
        }
        for (int i = 0; i < 4; i++)
            check_jacobian(c, N, NULL, 2.0 * urand(), ROT_CURVE_EXTRAPOLATE_CLAMP);
    }
}
END_TEST

START_TEST(test_jacobians_outside)
{
    enum { N = 6 };
    rot_quat c[N];
    rand_ctrl(c, N, 2.0);
    /* domain [0, 1.5] */
    check_jacobian(c, N, NULL, -0.3, ROT_CURVE_EXTRAPOLATE_EXTEND);
    check_jacobian(c, N, NULL, 1.9, ROT_CURVE_EXTRAPOLATE_EXTEND);
    check_jacobian(c, N, NULL, 2.2, ROT_CURVE_EXTRAPOLATE_CLAMP);
    check_jacobian(c, N, NULL, 1.5, ROT_CURVE_EXTRAPOLATE_CLAMP);
    check_jacobian(c, N, NULL, 0.0, ROT_CURVE_EXTRAPOLATE_CLAMP);
    check_jacobian(c, N, NULL, 2.1, ROT_CURVE_EXTRAPOLATE_LOOP);
    /* CLAMP outside: the rates and their Jacobians are zero */
    rot_bspline *s;
    ck_assert_int_eq(rot_bspline_create_uniform(0.0, 0.5, c, N, &s), ROT_OK);
    size_t f;
    double jw[3][12], ja[3][12];
    ck_assert_int_eq(rot_bspline_jacobian(s, 3.0, &f, NULL, jw, ja), ROT_OK);
    ck_assert_uint_eq(f, N - 4);
    for (int r = 0; r < 3; r++)
        for (int k = 0; k < 12; k++)
            ck_assert(jw[r][k] == 0.0 && ja[r][k] == 0.0);
    rot_bspline_free(s);
}
END_TEST

START_TEST(test_eval_n_equals_eval)
{
    enum { N = 11, M = 400 };
    rot_quat c[N];
    rand_ctrl(c, N, 2.5);
    double kn[N + 4];
    kn[0] = -1;
    for (int i = 1; i < N + 4; i++)
        kn[i] = kn[i - 1] + 0.1 + urand();
    kn[7] = kn[6]; /* a double knot */
    for (int v = 0; v < 2; v++) {
        rot_bspline *s;
        if (v)
            ck_assert_int_eq(rot_bspline_create(kn, N + 4, c, &s), ROT_OK);
        else
            ck_assert_int_eq(rot_bspline_create_uniform(-1.0, 0.3, c, N, &s), ROT_OK);
        rot_curve_extrapolate modes[4] = {ROT_CURVE_EXTRAPOLATE_CLAMP, ROT_CURVE_EXTRAPOLATE_EXTEND,
                                          ROT_CURVE_EXTRAPOLATE_LOOP, ROT_CURVE_EXTRAPOLATE_ERROR};
        for (int mi = 0; mi < 4; mi++) {
            ck_assert_int_eq(rot_bspline_set_extrapolate(s, modes[mi]), ROT_OK);
            double a, b;
            rot_bspline_domain(s, &a, &b);
            double t[M];
            double lo = mi == 3 ? a : a - 0.5, hi = mi == 3 ? b : b + 0.5;
            for (int i = 0; i < M; i++)
                t[i] = lo + (hi - lo) * (i < M / 2 ? (double)i / (M / 2) : urand());
            t[M - 1] = b;
            t[M - 2] = a;
            static rot_quat q[M];
            static rot_vec3 w[M], al[M];
            ck_assert_int_eq(rot_bspline_eval_n(s, t, M, q, w, al), ROT_OK);
            for (int i = 0; i < M; i++) {
                rot_quat q1;
                rot_vec3 w1, a1;
                ck_assert_int_eq(rot_bspline_eval(s, t[i], &q1, &w1, &a1), ROT_OK);
                ck_assert(memcmp(&q1, &q[i], sizeof q1) == 0);
                ck_assert(memcmp(&w1, &w[i], sizeof w1) == 0);
                ck_assert(memcmp(&a1, &al[i], sizeof a1) == 0);
                ck_assert_int_eq(rot_bspline_eval(s, t[i], &q1, NULL, NULL), ROT_OK);
                ck_assert(memcmp(&q1, &q[i], sizeof q1) == 0); /* q independent of the rates */
            }
            ck_assert_int_eq(rot_bspline_eval_n(s, t, M, q, NULL, NULL), ROT_OK);
        }
        rot_bspline_free(s);
    }
}
END_TEST

START_TEST(test_extrapolation)
{
    enum { N = 6 };
    rot_quat c[N];
    rand_ctrl(c, N, 2.0);
    double t0 = 1.0, dt = 0.5, t1 = t0 + (N - 3) * dt;
    rot_bspline *s;
    ck_assert_int_eq(rot_bspline_create_uniform(t0, dt, c, N, &s), ROT_OK);
    rot_quat qa, qb, qe;
    rot_vec3 w, a;
    /* CLAMP (default): the end rotation, zero rates */
    ck_assert_int_eq(rot_bspline_eval(s, t1, &qe, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_bspline_eval(s, t1 + 7.0, &qa, &w, &a), ROT_OK);
    ck_assert(memcmp(&qa, &qe, sizeof qa) == 0);
    ck_assert(w.x == 0 && w.y == 0 && w.z == 0 && a.x == 0 && a.y == 0 && a.z == 0);
    ck_assert_int_eq(rot_bspline_eval(s, t0, &qe, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_bspline_eval(s, t0 - 1e9, &qa, &w, NULL), ROT_OK);
    ck_assert(memcmp(&qa, &qe, sizeof qa) == 0 && w.x == 0);
    /* EXTEND: the end segment's formula continued (the reference with
     * u outside [0, 1]) */
    ck_assert_int_eq(rot_bspline_set_extrapolate(s, ROT_CURVE_EXTRAPOLATE_EXTEND), ROT_OK);
    for (int i = 1; i <= 10; i++) {
        double t = t1 + 0.2 * i;
        ck_assert_int_eq(rot_bspline_eval(s, t, &qa, NULL, NULL), ROT_OK);
        ck_assert(lq_diff(ref_uniform(t0, dt, c, N, t, N - 4), qa) <= 1e-12);
        t = t0 - 0.2 * i;
        ck_assert_int_eq(rot_bspline_eval(s, t, &qa, NULL, NULL), ROT_OK);
        ck_assert(lq_diff(ref_uniform(t0, dt, c, N, t, 0), qa) <= 1e-12);
    }
    qa.x = 42;
    ck_assert_int_eq(rot_bspline_eval(s, t1 + 2e6 * dt, &qa, NULL, NULL), ROT_ERANGE);
    ck_assert(qa.x == 42);
    /* ERROR */
    ck_assert_int_eq(rot_bspline_set_extrapolate(s, ROT_CURVE_EXTRAPOLATE_ERROR), ROT_OK);
    ck_assert_int_eq(rot_bspline_eval(s, t1 + 1e-9, &qa, NULL, NULL), ROT_EDOM);
    ck_assert_int_eq(rot_bspline_eval(s, t0 - 1e-9, &qa, NULL, NULL), ROT_EDOM);
    ck_assert(qa.x == 42);
    ck_assert_int_eq(rot_bspline_eval(s, t1, &qa, NULL, NULL), ROT_OK);
    /* LOOP: period t1 - t0 */
    ck_assert_int_eq(rot_bspline_set_extrapolate(s, ROT_CURVE_EXTRAPOLATE_LOOP), ROT_OK);
    ck_assert_int_eq(rot_bspline_eval(s, t0 + 0.3, &qa, &w, NULL), ROT_OK);
    ck_assert_int_eq(rot_bspline_eval(s, t0 + 0.3 + 2 * (t1 - t0), &qb, &a, NULL), ROT_OK);
    ck_assert(t_quat_diff(&qa, &qb) < 1e-13 && vdiff(w, a) < 1e-12);
    ck_assert_int_eq(rot_bspline_eval(s, t1, &qa, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_bspline_eval(s, t0, &qb, NULL, NULL), ROT_OK);
    ck_assert(memcmp(&qa, &qb, sizeof qa) == 0);
    ck_assert_int_eq(rot_bspline_set_extrapolate(s, (rot_curve_extrapolate)7), ROT_EINVAL);
    rot_bspline_free(s);
}
END_TEST

START_TEST(test_bad_input)
{
    enum { N = 6 };
    rot_quat c[N];
    rand_ctrl(c, N, 1.0);
    rot_bspline *sent = (rot_bspline *)(uintptr_t)0x1234, *s = sent;
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1, c, 3, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1, NULL, N, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1, c, N, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_create_uniform(0, 0, c, N, &s), ROT_EDOM);
    ck_assert_int_eq(rot_bspline_create_uniform(0, -1, c, N, &s), ROT_EDOM);
    ck_assert_int_eq(rot_bspline_create_uniform(0, (double)NAN, c, N, &s), ROT_EDOM);
    ck_assert_int_eq(rot_bspline_create_uniform((double)INFINITY, 1, c, N, &s), ROT_EDOM);
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1e308, c, N, &s), ROT_EDOM);
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1e-200, c, N, &s), ROT_ERANGE);
    /* dt below the resolution of the times near t0: the knots t0 + k dt
     * would coincide (an empty domain; fuzz_bspline found it) */
    ck_assert_int_eq(rot_bspline_create_uniform(1e300, 1.0, c, N, &s), ROT_ERANGE);
    ck_assert_int_eq(rot_bspline_create_uniform(1e-3, 1e-125, c, N, &s), ROT_ERANGE);
    {
        rot_pose_bspline *ps = (rot_pose_bspline *)&s;
        rot_pose pc[N];
        for (size_t i = 0; i < N; i++)
            pc[i] = (rot_pose){c[i], {0, 0, 0}};
        ck_assert_int_eq(rot_pose_bspline_create_uniform(1e300, 1.0, pc, N, ROT_POSE_BSPLINE_SPLIT, &ps),
                         ROT_ERANGE);
        ck_assert_ptr_eq(ps, (rot_pose_bspline *)&s);
    }
    rot_quat bad[N];
    memcpy(bad, c, sizeof c);
    bad[2] = (rot_quat){0, 0, 0, 0};
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1, bad, N, &s), ROT_EDOM);
    bad[2] = (rot_quat){0, (double)NAN, 0, 1};
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1, bad, N, &s), ROT_EDOM);
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1e-200, bad, N, &s), ROT_EDOM); /* EDOM first */
    double kn[N + 4] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
    ck_assert_int_eq(rot_bspline_create(kn, 7, c, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_create(NULL, N + 4, c, &s), ROT_EINVAL);
    double k2[N + 4];
    memcpy(k2, kn, sizeof kn);
    k2[5] = 3.5; /* decreasing */
    ck_assert_int_eq(rot_bspline_create(k2, N + 4, c, &s), ROT_EDOM);
    memcpy(k2, kn, sizeof kn);
    k2[4] = 3; /* empty first span */
    ck_assert_int_eq(rot_bspline_create(k2, N + 4, c, &s), ROT_EDOM);
    memcpy(k2, kn, sizeof kn);
    k2[5] = 6; /* empty last span (k_{n-1} = k_n, n = 6) */
    ck_assert_int_eq(rot_bspline_create(k2, N + 4, c, &s), ROT_EDOM);
    double k4[11] = {0, 1, 2, 3, 4, 4, 4, 4, 8, 9, 10}; /* 4-fold interior */
    rot_quat c7[7];
    rand_ctrl(c7, 7, 1.0);
    ck_assert_int_eq(rot_bspline_create(k4, 11, c7, &s), ROT_EDOM);
    double k3[11] = {0, 1, 2, 3, 4, 4, 4, 7, 8, 9, 10}; /* 3-fold: allowed (C0) */
    ck_assert_int_eq(rot_bspline_create(k3, 11, c7, &s), ROT_OK);
    rot_bspline_free(s);
    s = sent;
    memcpy(k2, kn, sizeof kn);
    k2[9] = (double)INFINITY;
    ck_assert_int_eq(rot_bspline_create(k2, N + 4, c, &s), ROT_EDOM);
    memcpy(k2, kn, sizeof kn);
    k2[0] = -3, k2[1] = -2, k2[2] = -1, k2[3] = 0, k2[4] = 1e-200;
    ck_assert_int_eq(rot_bspline_create(k2, N + 4, c, &s), ROT_ERANGE);
    ck_assert(s == sent);

    /* evaluation */
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1, c, N, &s), ROT_OK);
    rot_quat q = {7, 7, 7, 7};
    rot_vec3 w = {7, 7, 7};
    ck_assert_int_eq(rot_bspline_eval(NULL, 0.5, &q, &w, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_eval(s, 0.5, NULL, &w, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_eval(s, (double)NAN, &q, &w, NULL), ROT_EDOM);
    ck_assert(q.x == 7 && w.x == 7);
    double ts[4] = {0.1, 0.2, (double)INFINITY, 0.3};
    rot_quat qs[4];
    rot_vec3 ws[4];
    for (int i = 0; i < 4; i++)
        qs[i] = q, ws[i] = w;
    ck_assert_int_eq(rot_bspline_eval_n(s, ts, 4, qs, ws, NULL), ROT_EDOM);
    for (int i = 0; i < 4; i++)
        ck_assert(qs[i].x == 7 && ws[i].x == 7);
    ck_assert_int_eq(rot_bspline_eval_n(s, NULL, 4, qs, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_eval_n(s, ts, 0, NULL, NULL, NULL), ROT_OK);
    size_t f = 77;
    double jq[3][12];
    jq[0][0] = 7;
    ck_assert_int_eq(rot_bspline_jacobian(s, (double)NAN, &f, jq, NULL, NULL), ROT_EDOM);
    ck_assert_int_eq(rot_bspline_jacobian(s, 0.5, NULL, jq, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_jacobian(NULL, 0.5, &f, jq, NULL, NULL), ROT_EINVAL);
    ck_assert(f == 77 && jq[0][0] == 7);
    ck_assert_int_eq(rot_bspline_set_extrapolate(s, ROT_CURVE_EXTRAPOLATE_ERROR), ROT_OK);
    ck_assert_int_eq(rot_bspline_jacobian(s, 5.0, &f, jq, NULL, NULL), ROT_EDOM);
    ck_assert(f == 77 && jq[0][0] == 7);
    ck_assert_int_eq(rot_bspline_get_control(s, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_get_knots(NULL, kn), ROT_EINVAL);
    ck_assert_uint_eq(rot_bspline_control_count(NULL), 0);
    ck_assert_uint_eq(rot_bspline_control_count(s), N);
    double d0 = 5, d1 = 5;
    rot_bspline_domain(NULL, &d0, &d1);
    ck_assert(d0 == 5 && d1 == 5);
    rot_bspline_free(s);
    rot_bspline_free(NULL);
}
END_TEST

START_TEST(test_controls_sign_and_scale)
{
    /* q and -q, and a scaled q, give the same spline; get_control returns
     * unit controls, consecutive dots >= 0 */
    enum { N = 7 };
    rot_quat c[N], c2[N], g[N];
    rand_ctrl(c, N, 2.5);
    for (int k = 0; k < N; k++) {
        double f = (k % 3 == 0) ? -3.0 : (k % 3 == 1 ? 0.25 : 1.0);
        c2[k] = (rot_quat){f * c[k].x, f * c[k].y, f * c[k].z, f * c[k].w};
    }
    rot_bspline *s1, *s2;
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1, c, N, &s1), ROT_OK);
    ck_assert_int_eq(rot_bspline_create_uniform(0, 1, c2, N, &s2), ROT_OK);
    ck_assert_int_eq(rot_bspline_get_control(s2, g), ROT_OK);
    for (int k = 0; k < N; k++) {
        ck_assert(fabs(g[k].x * g[k].x + g[k].y * g[k].y + g[k].z * g[k].z + g[k].w * g[k].w - 1) <= 4 * DBL_EPSILON);
        ck_assert(t_quat_diff(&g[k], &c[k]) < 1e-15);
        if (k)
            ck_assert(g[k].x * g[k - 1].x + g[k].y * g[k - 1].y + g[k].z * g[k - 1].z + g[k].w * g[k - 1].w >= 0);
    }
    rot_quat prev = {0, 0, 0, 0};
    for (int i = 0; i <= 400; i++) {
        double t = 4.0 * i / 400.0;
        rot_quat a, b;
        rot_vec3 wa, wb;
        ck_assert_int_eq(rot_bspline_eval(s1, t, &a, &wa, NULL), ROT_OK);
        ck_assert_int_eq(rot_bspline_eval(s2, t, &b, &wb, NULL), ROT_OK);
        ck_assert(t_quat_diff(&a, &b) < 1e-14 && vdiff(wa, wb) < 1e-12);
        /* the q output is continuous as a quaternion (no sign jumps) */
        if (i)
            ck_assert(fabs(b.x - prev.x) + fabs(b.y - prev.y) + fabs(b.z - prev.z) + fabs(b.w - prev.w) < 0.2);
        prev = b;
    }
    rot_bspline_free(s1);
    rot_bspline_free(s2);
}
END_TEST

static Suite *bspline_suite(void)
{
    Suite *s = suite_create("bspline");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_uniform_vs_formula);
    tcase_add_test(tc, test_nonuniform_one_axis);
    tcase_add_test(tc, test_nonuniform_equals_uniform);
    tcase_add_test(tc, test_rates_fd);
    tcase_add_test(tc, test_c2_at_knots);
    tcase_add_test(tc, test_jacobians_fd);
    tcase_add_test(tc, test_jacobians_near_pi);
    tcase_add_test(tc, test_jacobians_outside);
    tcase_add_test(tc, test_eval_n_equals_eval);
    tcase_add_test(tc, test_extrapolation);
    tcase_add_test(tc, test_bad_input);
    tcase_add_test(tc, test_controls_sign_and_scale);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    return t_run_suite(bspline_suite());
}
