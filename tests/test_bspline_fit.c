/* test_bspline_fit.c -- rot_bspline_fit and its banded solver.
 *
 * Independent references: the control rotations a spline was made from
 * (fitting its own noiseless samples must give them back); a dense
 * Gaussian elimination written here for the banded Cholesky; a clean fit
 * (no outliers) for the robust losses; a geodesic (constant angular
 * velocity, which a cumulative cubic B-spline reproduces exactly) across a
 * gap; the smoothness integral by a dense trapezoid sum of |alpha|^2 from
 * rot_bspline_eval (not the fit's quadrature). */
#include "testutil.h"
#include "testutil_case.h"

#include "banded.h"

#define DEG (T_PI / 180.0)

/* ---- the banded solver against a dense solve ---------------------------- */

static void dense_solve(double *a, double *b, size_t n)
{
    /* Gaussian elimination with partial pivoting, a row-major n x n */
    for (size_t c = 0; c < n; c++) {
        size_t piv = c;
        for (size_t r = c + 1; r < n; r++)
            if (fabs(a[r * n + c]) > fabs(a[piv * n + c]))
                piv = r;
        for (size_t k = 0; k < n; k++) {
            double t = a[c * n + k];
            a[c * n + k] = a[piv * n + k];
            a[piv * n + k] = t;
        }
        double t = b[c];
        b[c] = b[piv];
        b[piv] = t;
        for (size_t r = c + 1; r < n; r++) {
            double f = a[r * n + c] / a[c * n + c];
            for (size_t k = c; k < n; k++)
                a[r * n + k] -= f * a[c * n + k];
            b[r] -= f * b[c];
        }
    }
    for (size_t c = n; c-- > 0;) {
        double s = b[c];
        for (size_t k = c + 1; k < n; k++)
            s -= a[c * n + k] * b[k];
        b[c] = s / a[c * n + c];
    }
}

START_TEST(test_banded_vs_dense)
{
    t_rng rng = {7};
    const size_t sizes[] = {1, 5, 12, 13, 40, 97};
    const size_t bands[] = {0, 1, 11, 23};
    for (size_t si = 0; si < sizeof sizes / sizeof sizes[0]; si++) {
        for (size_t bi = 0; bi < sizeof bands / sizeof bands[0]; bi++) {
            size_t n = sizes[si], p = bands[bi];
            double *a = calloc(n * n, sizeof *a), *band = calloc(n * (p + 1), sizeof *band);
            double *b = malloc(n * sizeof *b), *x = malloc(n * sizeof *x);
            /* SPD: B^T B + I with B banded (bandwidth p) */
            double *bm = calloc(n * n, sizeof *bm);
            for (size_t i = 0; i < n; i++)
                for (size_t j = i; j < n && j <= i + p / 2; j++)
                    bm[i * n + j] = t_rng_uniform(&rng) - 0.5;
            for (size_t i = 0; i < n; i++)
                for (size_t j = 0; j < n; j++) {
                    double s = i == j ? 1.0 : 0.0;
                    for (size_t k = 0; k < n; k++)
                        s += bm[k * n + i] * bm[k * n + j];
                    a[i * n + j] = s;
                }
            for (size_t i = 0; i < n; i++)
                for (size_t j = i; j < n && j <= i + p; j++)
                    ROT_I_BAND(band, p, i, j - i) = a[i * n + j];
            for (size_t i = 0; i < n; i++)
                x[i] = b[i] = t_rng_normal(&rng);
            ck_assert_int_eq(rot_i_band_cholesky(band, n, p, 1e-14), 1);
            rot_i_band_solve(band, n, p, x);
            dense_solve(a, b, n);
            for (size_t i = 0; i < n; i++)
                ck_assert_msg(fabs(x[i] - b[i]) <= 1e-12 * (1.0 + fabs(b[i])),
                              "n %zu p %zu i %zu: %g vs %g", n, p, i, x[i], b[i]);
            free(a);
            free(band);
            free(b);
            free(x);
            free(bm);
        }
    }
    /* not positive definite: refused */
    double bad[2 * 2] = {1.0, 2.0, 1.0, 0.0}; /* [[1,2],[2,1]] */
    ck_assert_int_eq(rot_i_band_cholesky(bad, 2, 1, 1e-14), 0);
}
END_TEST

/* ---- helpers ------------------------------------------------------------- */

static rot_quat qmul(rot_quat a, rot_quat b)
{
    rot_quat r;
    rot_quat_mul(&a, &b, &r);
    return r;
}

static rot_quat qexp(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    rot_quat q;
    rot_quat_from_rotvec(&v, &q);
    return q;
}

/* random controls: a walk with steps of up to `step` rad */
static void random_controls(t_rng *rng, rot_quat *c, size_t m, double step)
{
    c[0] = t_rng_quat(rng);
    for (size_t j = 1; j < m; j++)
        c[j] = qmul(c[j - 1], qexp(step * (t_rng_uniform(rng) - 0.5) * 2.0,
                                  step * (t_rng_uniform(rng) - 0.5) * 2.0,
                                  step * (t_rng_uniform(rng) - 0.5) * 2.0));
}

/* largest angle between two splines at `m` points of [a, b] */
static double max_angle_between(const rot_bspline *s1, const rot_bspline *s2, double a,
                                double b, size_t m)
{
    double worst = 0.0;
    for (size_t i = 0; i < m; i++) {
        double t = a + (b - a) * (double)i / (double)(m - 1);
        rot_quat q1, q2;
        ck_assert_int_eq(rot_bspline_eval(s1, t, &q1, NULL, NULL), ROT_OK);
        ck_assert_int_eq(rot_bspline_eval(s2, t, &q2, NULL, NULL), ROT_OK);
        worst = fmax(worst, rot_quat_distance(&q1, &q2));
    }
    return worst;
}

/* trapezoid sum of |alpha|^2 over [a, b] */
static double alpha_integral(const rot_bspline *s, double a, double b, size_t m)
{
    double sum = 0.0, h = (b - a) / (double)(m - 1);
    for (size_t i = 0; i < m; i++) {
        rot_vec3 al;
        rot_quat q;
        ck_assert_int_eq(rot_bspline_eval(s, a + h * (double)i, &q, NULL, &al), ROT_OK);
        double f = al.x * al.x + al.y * al.y + al.z * al.z;
        sum += (i == 0 || i + 1 == m) ? 0.5 * f : f;
    }
    return sum * h;
}

/* ---- recovery of a spline's own controls ---------------------------------- */

START_TEST(test_recovers_controls_uniform)
{
    t_rng rng = {11};
    enum { M = 14, PER = 9 };
    const double t0 = 0.5, dt = 0.25; /* exact binary: the fit's knots match */
    rot_quat c[M];
    random_controls(&rng, c, M, 0.6);
    rot_bspline *ref = NULL;
    ck_assert_int_eq(rot_bspline_create_uniform(t0, dt, c, M, &ref), ROT_OK);
    size_t n = (M - 3) * PER + 1;
    double *t = malloc(n * sizeof *t);
    rot_quat *q = malloc(n * sizeof *q);
    for (size_t k = 0; k < n; k++) {
        t[k] = t0 + dt * (double)k / PER;
        ck_assert_int_eq(rot_bspline_eval(ref, t[k], &q[k], NULL, NULL), ROT_OK);
    }
    rot_bspline *fit = NULL;
    rot_bspline_fit_info info;
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, n, dt, NULL, &fit, &info), ROT_OK);
    ck_assert_uint_eq(info.n_ctrl, M);
    ck_assert_uint_eq(info.n_samples, n);
    ck_assert_int_eq(info.converged, 1);
    ck_assert(info.rms_residual < 1e-10);
    ck_assert(info.max_residual < 1e-10);
    rot_quat got[M];
    ck_assert_int_eq(rot_bspline_get_control(fit, got), ROT_OK);
    for (size_t j = 0; j < M; j++)
        ck_assert_msg(rot_quat_distance(&got[j], &c[j]) < 1e-9, "control %zu off by %g rad", j,
                      rot_quat_distance(&got[j], &c[j]));
    double a0, a1;
    rot_bspline_domain(fit, &a0, &a1);
    ck_assert(a0 == t0 && a1 == t0 + (M - 3) * dt);
    rot_bspline_free(fit);
    rot_bspline_free(ref);
    free(t);
    free(q);
}
END_TEST

START_TEST(test_recovers_controls_nonuniform)
{
    t_rng rng = {12};
    enum { M = 10 };
    double knots[M + 4];
    knots[0] = -1.0;
    for (size_t j = 1; j < M + 4; j++)
        knots[j] = knots[j - 1] + 0.1 + 0.3 * t_rng_uniform(&rng);
    rot_quat c[M];
    random_controls(&rng, c, M, 0.5);
    rot_bspline *ref = NULL;
    ck_assert_int_eq(rot_bspline_create(knots, M + 4, c, &ref), ROT_OK);
    size_t n = 200;
    double *t = malloc(n * sizeof *t);
    rot_quat *q = malloc(n * sizeof *q);
    for (size_t k = 0; k < n; k++) {
        /* reversed order: times need not be sorted */
        t[k] = knots[3] + (knots[M] - knots[3]) * (double)(n - 1 - k) / (double)(n - 1);
        ck_assert_int_eq(rot_bspline_eval(ref, t[k], &q[k], NULL, NULL), ROT_OK);
    }
    rot_bspline_fit_options o;
    ck_assert_int_eq(rot_bspline_fit_options_init(&o, ROT_BSPLINE_FIT_OPTIONS_VERSION), ROT_OK);
    o.knots = knots;
    o.n_knots = M + 4;
    rot_bspline *fit = NULL;
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, n, 0.0, &o, &fit, NULL), ROT_OK);
    rot_quat got[M];
    ck_assert_int_eq(rot_bspline_get_control(fit, got), ROT_OK);
    for (size_t j = 0; j < M; j++)
        ck_assert_msg(rot_quat_distance(&got[j], &c[j]) < 1e-9, "control %zu off by %g rad", j,
                      rot_quat_distance(&got[j], &c[j]));
    rot_bspline_free(fit);
    rot_bspline_free(ref);
    free(t);
    free(q);
}
END_TEST

/* noisy samples of a smooth motion, n of them on [0, T] */
static void noisy_motion(t_rng *rng, size_t n, double T, double noise, double *t, rot_quat *q,
                         rot_quat *truth)
{
    for (size_t k = 0; k < n; k++) {
        t[k] = T * (double)k / (double)(n - 1);
        rot_quat r = qmul(qexp(0.8 * t[k], 0.3 * sin(1.7 * t[k]), 0.2),
                          qexp(0.0, 0.4 * cos(0.9 * t[k]), 0.1 * t[k]));
        if (truth)
            truth[k] = r;
        q[k] = qmul(r, qexp(noise * t_rng_normal(rng), noise * t_rng_normal(rng),
                            noise * t_rng_normal(rng)));
    }
}

START_TEST(test_sign_and_order_invariance)
{
    t_rng rng = {13};
    enum { N = 300 };
    double t[N], ts[N];
    rot_quat q[N], qf[N], qs[N];
    noisy_motion(&rng, N, 6.0, 0.5 * DEG, t, q, NULL);
    for (size_t k = 0; k < N; k++) {
        qf[k] = q[k];
        if (k % 2) {
            qf[k].x = -q[k].x;
            qf[k].y = -q[k].y;
            qf[k].z = -q[k].z;
            qf[k].w = -q[k].w;
        }
    }
    /* a shuffled copy */
    size_t perm[N];
    for (size_t k = 0; k < N; k++)
        perm[k] = k;
    for (size_t k = N - 1; k > 0; k--) {
        size_t j = (size_t)(t_rng_uniform(&rng) * (double)(k + 1));
        size_t tmp = perm[k];
        perm[k] = perm[j];
        perm[j] = tmp;
    }
    for (size_t k = 0; k < N; k++) {
        ts[k] = t[perm[k]];
        qs[k] = q[perm[k]];
    }
    rot_bspline_fit_options o = ROT_BSPLINE_FIT_OPTIONS_INIT;
    o.lambda = 1e-4;
    rot_bspline *a = NULL, *b = NULL, *c = NULL;
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, N, 0.1, &o, &a, NULL), ROT_OK);
    ck_assert_int_eq(rot_bspline_fit(t, qf, NULL, N, 0.1, &o, &b, NULL), ROT_OK);
    ck_assert_int_eq(rot_bspline_fit(ts, qs, NULL, N, 0.1, &o, &c, NULL), ROT_OK);
    double dab = max_angle_between(a, b, 0.0, 6.0, 601);
    double dac = max_angle_between(a, c, 0.0, 6.0, 601);
    ck_assert_msg(dab < 1e-10, "q vs -q: %g rad", dab);
    ck_assert_msg(dac < 1e-10, "shuffled: %g rad", dac);
    rot_bspline_free(a);
    rot_bspline_free(b);
    rot_bspline_free(c);
}
END_TEST

/* ---- robust losses --------------------------------------------------------- */

START_TEST(test_robust_ignores_outliers)
{
    t_rng rng = {14};
    enum { N = 1000 };
    static double t[N];
    static rot_quat q[N], qo[N];
    static double win[N]; /* 1 for inliers, 0 for outliers */
    noisy_motion(&rng, N, 10.0, 0.3 * DEG, t, q, NULL);
    /* 5 % outliers, 30 degrees about random axes */
    size_t n_out = 0;
    for (size_t k = 0; k < N; k++) {
        qo[k] = q[k];
        win[k] = 1.0;
        if (t_rng_uniform(&rng) < 0.05) {
            win[k] = 0.0;
            double x = t_rng_normal(&rng), y = t_rng_normal(&rng), z = t_rng_normal(&rng);
            double s = 30.0 * DEG / sqrt(x * x + y * y + z * z);
            qo[k] = qmul(q[k], qexp(s * x, s * y, s * z));
            n_out++;
        }
    }
    ck_assert(n_out > 20);
    rot_bspline_fit_options o = ROT_BSPLINE_FIT_OPTIONS_INIT;
    o.lambda = 1e-5;
    const double dt = 0.1;
    rot_bspline *clean = NULL, *sq = NULL, *hub = NULL, *cau = NULL;
    /* the reference: the squared-loss fit to the inliers alone (the
     * outliers given weight 0), i.e. the fit that ignores them */
    ck_assert_int_eq(rot_bspline_fit(t, qo, win, N, dt, &o, &clean, NULL), ROT_OK);
    ck_assert_int_eq(rot_bspline_fit(t, qo, NULL, N, dt, &o, &sq, NULL), ROT_OK);
    o.loss = ROT_LOSS_HUBER;
    rot_bspline_fit_info ih;
    ck_assert_int_eq(rot_bspline_fit(t, qo, NULL, N, dt, &o, &hub, &ih), ROT_OK);
    o.loss = ROT_LOSS_CAUCHY;
    rot_bspline_fit_info ic;
    ck_assert_int_eq(rot_bspline_fit(t, qo, NULL, N, dt, &o, &cau, &ic), ROT_OK);
    double dsq = max_angle_between(sq, clean, 0.0, 10.0, 2001);
    double dhu = max_angle_between(hub, clean, 0.0, 10.0, 2001);
    double dca = max_angle_between(cau, clean, 0.0, 10.0, 2001);
    /* the squared loss is pulled by degrees; the robust ones stay within a
     * fraction of the noise of the clean fit */
    ck_assert_msg(dsq > 1.0 * DEG, "squared only %g deg", dsq / DEG);
    ck_assert_msg(dhu < 0.3 * DEG, "huber %g deg", dhu / DEG);
    ck_assert_msg(dca < 0.1 * DEG, "cauchy %g deg", dca / DEG);
    ck_assert(dhu < 0.25 * dsq && dca < 0.1 * dsq);
    /* outliers show in max_residual, not in the cost's loss */
    ck_assert(ic.max_residual > 25.0 * DEG);
    rot_bspline_free(clean);
    rot_bspline_free(sq);
    rot_bspline_free(hub);
    rot_bspline_free(cau);
}
END_TEST

/* ---- gaps ----------------------------------------------------------------- */

START_TEST(test_gap_bridged)
{
    /* a geodesic (constant body rate w): samples on [0, 2] and [3, 5], none
     * in between (10 knot spacings); the spline bridges it */
    enum { N = 401 };
    double t[N];
    rot_quat q[N];
    size_t n = 0;
    rot_quat r0 = qexp(0.3, -0.2, 0.1);
    const double w[3] = {0.4, -0.7, 0.25};
    for (size_t k = 0; k < N; k++) {
        double tk = 5.0 * (double)k / (double)(N - 1);
        if (tk > 2.0 && tk < 3.0)
            continue;
        t[n] = tk;
        q[n] = qmul(r0, qexp(w[0] * tk, w[1] * tk, w[2] * tk));
        n++;
    }
    rot_bspline_fit_options o = ROT_BSPLINE_FIT_OPTIONS_INIT;
    rot_bspline *s = (rot_bspline *)(uintptr_t)0x1;
    /* lambda = 0: the gap's controls are undetermined */
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, n, 0.1, &o, &s, NULL), ROT_EDEGENERATE);
    ck_assert(s == (rot_bspline *)(uintptr_t)0x1);
    o.lambda = 1e-6;
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, n, 0.1, &o, &s, NULL), ROT_OK);
    double worst = 0.0, wmax = 0.0;
    for (size_t i = 0; i <= 1000; i++) {
        double tk = 5.0 * (double)i / 1000.0;
        rot_quat g, truth = qmul(r0, qexp(w[0] * tk, w[1] * tk, w[2] * tk));
        rot_vec3 om, al;
        ck_assert_int_eq(rot_bspline_eval(s, tk, &g, &om, &al), ROT_OK);
        ck_assert(isfinite(g.x) && isfinite(g.w) && isfinite(om.x) && isfinite(al.z));
        worst = fmax(worst, rot_quat_distance(&g, &truth));
        wmax = fmax(wmax, fabs(om.x - w[0]) + fabs(om.y - w[1]) + fabs(om.z - w[2]));
    }
    /* a geodesic has alpha = 0: the bridge is the geodesic itself */
    ck_assert_msg(worst < 1e-6, "bridge off by %g rad", worst);
    ck_assert_msg(wmax < 1e-5, "rate off by %g", wmax);
    rot_bspline_free(s);

    /* a non-geodesic motion with noise across a gap: finite, and the bridge
     * stays near the truth */
    t_rng rng = {15};
    static double t2[600];
    static rot_quat q2[600], tr2[600];
    noisy_motion(&rng, 600, 6.0, 0.2 * DEG, t2, q2, tr2);
    size_t m = 0;
    for (size_t k = 0; k < 600; k++) {
        if (t2[k] > 2.5 && t2[k] < 3.5)
            continue;
        t2[m] = t2[k];
        q2[m] = q2[k];
        m++;
    }
    o.lambda = 1e-3;
    ck_assert_int_eq(rot_bspline_fit(t2, q2, NULL, m, 0.1, &o, &s, NULL), ROT_OK);
    double gap_err = 0.0;
    for (size_t k = 0; k < 600; k++) {
        double tk = 6.0 * (double)k / 599.0;
        if (!(tk > 2.5 && tk < 3.5))
            continue;
        rot_quat g;
        ck_assert_int_eq(rot_bspline_eval(s, tk, &g, NULL, NULL), ROT_OK);
        gap_err = fmax(gap_err, rot_quat_distance(&g, &tr2[k]));
    }
    ck_assert_msg(gap_err < 3.0 * DEG, "gap error %g deg", gap_err / DEG);
    rot_bspline_free(s);
}
END_TEST

/* ---- the smoothness term ---------------------------------------------------- */

START_TEST(test_lambda_reduces_alpha)
{
    t_rng rng = {16};
    enum { N = 500 };
    static double t[N];
    static rot_quat q[N];
    noisy_motion(&rng, N, 5.0, 1.0 * DEG, t, q, NULL);
    rot_bspline_fit_options o = ROT_BSPLINE_FIT_OPTIONS_INIT;
    double prev_int = (double)INFINITY, prev_rms = 0.0;
    const double lambdas[] = {0.0, 1e-5, 1e-3, 1e-1};
    for (size_t i = 0; i < 4; i++) {
        o.lambda = lambdas[i];
        rot_bspline *s = NULL;
        rot_bspline_fit_info info;
        ck_assert_int_eq(rot_bspline_fit(t, q, NULL, N, 0.05, &o, &s, &info), ROT_OK);
        double ia = alpha_integral(s, 0.0, 5.0, 5001);
        ck_assert_msg(ia < prev_int, "lambda %g: int alpha^2 %g not below %g", lambdas[i], ia,
                      prev_int);
        ck_assert(info.rms_residual >= prev_rms);
        /* the reported cost: data term + lambda * integral */
        double data = info.rms_residual * info.rms_residual * (double)N;
        ck_assert_msg(fabs(info.cost - (data + lambdas[i] * ia)) <= 1e-3 * info.cost + 1e-12,
                      "cost %g vs %g", info.cost, data + lambdas[i] * ia);
        prev_int = ia;
        prev_rms = info.rms_residual;
        rot_bspline_free(s);
    }
}
END_TEST

/* ---- weights, cap, bad input ------------------------------------------------- */

START_TEST(test_weights_and_enoconv)
{
    t_rng rng = {17};
    enum { N = 200 };
    double t[N + 1], w[N + 1];
    rot_quat q[N + 1];
    noisy_motion(&rng, N, 4.0, 0.5 * DEG, t, q, NULL);
    for (size_t k = 0; k < N; k++)
        w[k] = 1.0;
    /* an extra sample of weight 0 far outside: ignored, not even in the knots */
    t[N] = 100.0;
    q[N] = qexp(2.0, 0.0, 0.0);
    w[N] = 0.0;
    rot_bspline *a = NULL, *b = NULL;
    rot_bspline_fit_info ia, ib;
    rot_bspline_fit_options o = ROT_BSPLINE_FIT_OPTIONS_INIT;
    o.lambda = 1e-4;
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, N, 0.1, &o, &a, &ia), ROT_OK);
    /* uniform weights scaled by 2^-600 (extreme scale) and a zero-weight
     * sample: the same fit (lambda scaled along) */
    for (size_t k = 0; k < N; k++)
        w[k] = 0x1p-600;
    o.lambda = 1e-4 * 0x1p-600;
    ck_assert_int_eq(rot_bspline_fit(t, q, w, N + 1, 0.1, &o, &b, &ib), ROT_OK);
    ck_assert_uint_eq(ib.n_samples, N);
    ck_assert_uint_eq(ib.n_ctrl, ia.n_ctrl);
    ck_assert(max_angle_between(a, b, 0.0, 4.0, 401) < 1e-10);
    ck_assert(fabs(ib.rms_residual - ia.rms_residual) < 1e-12);
    rot_bspline_free(a);
    rot_bspline_free(b);

    /* the cap: one iteration is not enough; out IS written, info says so */
    o.lambda = 1e-4;
    o.max_iterations = 1;
    rot_bspline *c = NULL;
    rot_bspline_fit_info ic;
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, N, 0.1, &o, &c, &ic), ROT_ENOCONV);
    ck_assert(c != NULL);
    ck_assert_int_eq(ic.converged, 0);
    ck_assert_uint_eq(ic.iterations, 1);
    rot_bspline_free(c);
}
END_TEST

START_TEST(test_bad_input)
{
    enum { N = 50 };
    double t[N], w[N];
    rot_quat q[N];
    for (size_t k = 0; k < N; k++) {
        t[k] = 0.1 * (double)k;
        q[k] = qexp(0.01 * (double)k, 0.0, 0.0);
        w[k] = 1.0;
    }
    rot_bspline *const SENT = (rot_bspline *)(uintptr_t)0x5e7;
    rot_bspline *s = SENT;
    rot_bspline_fit_info info, info0;
    memset(&info, 0xA5, sizeof info);
    info0 = info;
    rot_bspline_fit_options o = ROT_BSPLINE_FIT_OPTIONS_INIT, oz;
    memset(&oz, 0, sizeof oz);
#define EXPECT(call, code)                                                                     \
    do {                                                                                       \
        ck_assert_int_eq((call), (code));                                                      \
        ck_assert(s == SENT);                                                                  \
        ck_assert(memcmp(&info, &info0, sizeof info) == 0);                                   \
    } while (0)
    EXPECT(rot_bspline_fit(NULL, q, w, N, 0.5, &o, &s, &info), ROT_EINVAL);
    EXPECT(rot_bspline_fit(t, NULL, w, N, 0.5, &o, &s, &info), ROT_EINVAL);
    EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &o, NULL, &info), ROT_EINVAL);
    EXPECT(rot_bspline_fit(t, q, w, 0, 0.5, &o, &s, &info), ROT_EINVAL);
    EXPECT(rot_bspline_fit(t, q, w, SIZE_MAX / 8, 0.5, &o, &s, &info), ROT_EINVAL);
    EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &oz, &s, &info), ROT_ENOTINIT);
    EXPECT(rot_bspline_fit(t, q, w, N, 0.0, &o, &s, &info), ROT_EDOM);
    EXPECT(rot_bspline_fit(t, q, w, N, -1.0, &o, &s, &info), ROT_EDOM);
    EXPECT(rot_bspline_fit(t, q, w, N, (double)NAN, &o, &s, &info), ROT_EDOM);
    EXPECT(rot_bspline_fit(t, q, w, N, (double)INFINITY, &o, &s, &info), ROT_EDOM);
    EXPECT(rot_bspline_fit(t, q, w, N, 1e-300, &o, &s, &info), ROT_ERANGE);
    {
        rot_bspline_fit_options b = o;
        b.version = ROT_BSPLINE_FIT_OPTIONS_VERSION + 1;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EINVAL);
        b = o;
        b.loss = (rot_robust_loss)7;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EINVAL);
        b = o;
        b.max_iterations = 0;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EINVAL);
        b = o;
        b.extrapolate = (rot_curve_extrapolate)9;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EINVAL);
        b = o;
        b.n_knots = 8;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EINVAL);
        b = o;
        b.lambda = -1.0;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EDOM);
        b.lambda = (double)NAN;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EDOM);
        b = o;
        b.loss_scale = 0.0;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EDOM);
        b = o;
        b.tolerance = (double)INFINITY;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EDOM);
        /* given knots that do not cover the samples */
        double kn[8] = {0, 0.5, 1, 1.5, 2, 2.5, 3, 3.5};
        b = o;
        b.knots = kn;
        b.n_knots = 8;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EDOM);
        b.n_knots = 7;
        EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &b, &s, &info), ROT_EINVAL);
    }
    /* bad values in the data (each restored after) */
    t[7] = (double)NAN;
    EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &o, &s, &info), ROT_EDOM);
    t[7] = 0.1 * 7.0;
    w[3] = -1.0;
    EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &o, &s, &info), ROT_EDOM);
    w[3] = (double)INFINITY;
    EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &o, &s, &info), ROT_EDOM);
    w[3] = 1.0;
    double wz[N];
    memset(wz, 0, sizeof wz);
    EXPECT(rot_bspline_fit(t, q, wz, N, 0.5, &o, &s, &info), ROT_EDOM);
    rot_quat keep = q[9];
    q[9].x = q[9].y = q[9].z = q[9].w = 0.0;
    EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &o, &s, &info), ROT_EDOM);
    q[9].w = (double)NAN;
    EXPECT(rot_bspline_fit(t, q, w, N, 0.5, &o, &s, &info), ROT_EDOM);
    q[9] = keep;
#undef EXPECT
    /* the caller's data untouched; a valid call works */
    for (size_t k = 0; k < N; k++)
        ck_assert(t[k] == 0.1 * (double)k && w[k] == 1.0);
    ck_assert_int_eq(rot_bspline_fit(t, q, w, N, 0.5, &o, &s, &info), ROT_OK);
    rot_bspline_free(s);
    /* options init */
    ck_assert_int_eq(rot_bspline_fit_options_init(NULL, ROT_BSPLINE_FIT_OPTIONS_VERSION),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_fit_options_init(&o, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_bspline_fit_options_init(&o, ROT_BSPLINE_FIT_OPTIONS_VERSION + 1),
                     ROT_EINVAL);
    memset(&o, 0x5A, sizeof o);
    ck_assert_int_eq(rot_bspline_fit_options_init(&o, ROT_BSPLINE_FIT_OPTIONS_VERSION), ROT_OK);
    rot_bspline_fit_options d = ROT_BSPLINE_FIT_OPTIONS_INIT;
    ck_assert(o.lambda == d.lambda && o.knots == NULL && o.n_knots == 0 &&
              o.loss == ROT_LOSS_SQUARED && o.loss_scale == d.loss_scale &&
              o.max_iterations == 50u && o.tolerance == 1e-10 &&
              o.extrapolate == ROT_CURVE_EXTRAPOLATE_CLAMP);
}
END_TEST

START_TEST(test_repeated_times_and_single_time)
{
    /* every sample at the same time: one segment; the spline passes through
     * their mean there */
    rot_quat q[3] = {qexp(0.1, 0, 0), qexp(0.2, 0, 0), qexp(0.3, 0, 0)};
    double t[3] = {2.0, 2.0, 2.0};
    rot_bspline_fit_options o = ROT_BSPLINE_FIT_OPTIONS_INIT;
    o.lambda = 1e-3;
    rot_bspline *s = NULL;
    rot_bspline_fit_info info;
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, 3, 0.5, &o, &s, &info), ROT_OK);
    ck_assert_uint_eq(info.n_ctrl, 4);
    rot_quat g, e = qexp(0.2, 0, 0);
    ck_assert_int_eq(rot_bspline_eval(s, 2.0, &g, NULL, NULL), ROT_OK);
    /* the Karcher mean of three rotations about one axis is the middle one */
    ck_assert_msg(rot_quat_distance(&g, &e) < 1e-9, "%g", rot_quat_distance(&g, &e));
    rot_bspline_free(s);
}
END_TEST

static Suite *fit_suite(void)
{
    Suite *s = suite_create("bspline_fit");
    ADD_CASE(s, test_banded_vs_dense);
    ADD_CASE(s, test_recovers_controls_uniform);
    ADD_CASE(s, test_recovers_controls_nonuniform);
    ADD_CASE(s, test_sign_and_order_invariance);
    ADD_CASE_T(s, test_robust_ignores_outliers, 120);
    ADD_CASE_T(s, test_gap_bridged, 120);
    ADD_CASE_T(s, test_lambda_reduces_alpha, 120);
    ADD_CASE(s, test_weights_and_enoconv);
    ADD_CASE(s, test_bad_input);
    ADD_CASE(s, test_repeated_times_and_single_time);
    return s;
}

int main(void)
{
    return t_run_suite(fit_suite());
}
