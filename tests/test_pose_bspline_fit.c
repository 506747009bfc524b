/* test_pose_bspline_fit.c -- rot_pose_bspline_fit (split mode).
 *
 * Independent references: the control poses a spline was made from
 * (fitting its own noiseless samples must give them back); a dense
 * least-squares solve written here, with the uniform cubic B-spline basis
 * transcribed from its closed form (de Boor's uniform cubic: N0 = (1-u)^3/6,
 * N1 = (3u^3 - 6u^2 + 4)/6, N2 = (-3u^3 + 3u^2 + 3u + 1)/6, N3 = u^3/6) and
 * the smoothness integral by Simpson's rule (exact for the quadratic
 * N_a'' N_b''); a clean fit (outliers given weight 0) for the robust loss;
 * a straight line at constant velocity across a gap (a cubic B-spline
 * reproduces it exactly, with zero p''); rot_bspline_fit for the rotation
 * half (the split objective decouples). */
#include "testutil.h"
#include "testutil_case.h"

#include <string.h>

#define DEG (T_PI / 180.0)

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

static double vdist(rot_vec3 a, rot_vec3 b)
{
    double x = a.x - b.x, y = a.y - b.y, z = a.z - b.z;
    return sqrt(x * x + y * y + z * z);
}

/* random control poses: rotation walk of steps <= step rad, positions a
 * walk of steps <= 1 */
static void random_poses(t_rng *rng, rot_pose *c, size_t m, double step)
{
    c[0].q = t_rng_quat(rng);
    c[0].t = (rot_vec3){t_rng_normal(rng), t_rng_normal(rng), t_rng_normal(rng)};
    for (size_t j = 1; j < m; j++) {
        c[j].q = qmul(c[j - 1].q, qexp(step * (t_rng_uniform(rng) - 0.5) * 2.0,
                                      step * (t_rng_uniform(rng) - 0.5) * 2.0,
                                      step * (t_rng_uniform(rng) - 0.5) * 2.0));
        c[j].t = (rot_vec3){c[j - 1].t.x + 2.0 * t_rng_uniform(rng) - 1.0,
                            c[j - 1].t.y + 2.0 * t_rng_uniform(rng) - 1.0,
                            c[j - 1].t.z + 2.0 * t_rng_uniform(rng) - 1.0};
    }
}

/* ---- recovery of a spline's own controls ---------------------------------- */

START_TEST(test_recovers_controls_uniform)
{
    t_rng rng = {21};
    enum { M = 14, PER = 9 };
    const double t0 = 0.5, dt = 0.25; /* exact binary: the fit's knots match */
    rot_pose c[M];
    random_poses(&rng, c, M, 0.6);
    rot_pose_bspline *ref = NULL;
    ck_assert_int_eq(rot_pose_bspline_create_uniform(t0, dt, c, M, ROT_POSE_BSPLINE_SPLIT, &ref),
                     ROT_OK);
    size_t n = (M - 3) * PER + 1;
    double *t = malloc(n * sizeof *t);
    rot_pose *s = malloc(n * sizeof *s);
    rot_quat *q = malloc(n * sizeof *q);
    for (size_t k = 0; k < n; k++) {
        t[k] = t0 + dt * (double)k / PER;
        ck_assert_int_eq(rot_pose_bspline_eval(ref, t[k], &s[k], NULL), ROT_OK);
        q[k] = s[k].q;
    }
    rot_pose_bspline *fit = NULL;
    rot_pose_bspline_fit_info info;
    ck_assert_int_eq(
        rot_pose_bspline_fit(t, s, NULL, n, dt, ROT_POSE_BSPLINE_SPLIT, NULL, &fit, &info),
        ROT_OK);
    ck_assert_uint_eq(info.rotation.n_ctrl, M);
    ck_assert_uint_eq(info.rotation.n_samples, n);
    ck_assert_int_eq(info.converged, 1);
    ck_assert_int_eq(info.position_converged, 1);
    ck_assert_uint_eq(info.position_iterations, 1);
    ck_assert(info.rms_position < 1e-10 && info.max_position < 1e-10);
    ck_assert(info.rotation.rms_residual < 1e-10);
    ck_assert_uint_eq(rot_pose_bspline_control_count(fit), M);
    ck_assert_int_eq(rot_pose_bspline_get_mode(fit), ROT_POSE_BSPLINE_SPLIT);
    rot_pose got[M];
    ck_assert_int_eq(rot_pose_bspline_get_control(fit, got), ROT_OK);
    for (size_t j = 0; j < M; j++) {
        ck_assert_msg(rot_quat_distance(&got[j].q, &c[j].q) < 1e-9, "rotation %zu off by %g",
                      j, rot_quat_distance(&got[j].q, &c[j].q));
        ck_assert_msg(vdist(got[j].t, c[j].t) < 1e-9, "translation %zu off by %g", j,
                      vdist(got[j].t, c[j].t));
    }
    double a0, a1;
    rot_pose_bspline_domain(fit, &a0, &a1);
    ck_assert(a0 == t0 && a1 == t0 + (M - 3) * dt);
    /* the rotation half is rot_bspline_fit's, control for control */
    rot_bspline *rf = NULL;
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, n, dt, NULL, &rf, NULL), ROT_OK);
    rot_quat rc[M];
    ck_assert_int_eq(rot_bspline_get_control(rf, rc), ROT_OK);
    for (size_t j = 0; j < M; j++)
        ck_assert(rot_quat_distance(&rc[j], &got[j].q) < 1e-15);
    rot_bspline_free(rf);
    rot_pose_bspline_free(fit);
    rot_pose_bspline_free(ref);
    free(t);
    free(s);
    free(q);
}
END_TEST

START_TEST(test_recovers_controls_nonuniform)
{
    t_rng rng = {22};
    enum { M = 10 };
    double knots[M + 4];
    knots[0] = -1.0;
    for (size_t j = 1; j < M + 4; j++)
        knots[j] = knots[j - 1] + 0.1 + 0.3 * t_rng_uniform(&rng);
    rot_pose c[M];
    random_poses(&rng, c, M, 0.5);
    rot_pose_bspline *ref = NULL;
    ck_assert_int_eq(rot_pose_bspline_create(knots, M + 4, c, ROT_POSE_BSPLINE_SPLIT, &ref),
                     ROT_OK);
    enum { N = 300 };
    double t[N];
    rot_pose s[N];
    for (size_t k = 0; k < N; k++) {
        t[k] = knots[3] + (knots[M] - knots[3]) * t_rng_uniform(&rng);
        ck_assert_int_eq(rot_pose_bspline_eval(ref, t[k], &s[k], NULL), ROT_OK);
    }
    rot_pose_bspline_fit_options o = ROT_POSE_BSPLINE_FIT_OPTIONS_INIT;
    o.rotation.knots = knots;
    o.rotation.n_knots = M + 4;
    o.position_weight = 3.0;
    rot_pose_bspline *fit = NULL;
    ck_assert_int_eq(
        rot_pose_bspline_fit(t, s, NULL, N, -1.0, ROT_POSE_BSPLINE_SPLIT, &o, &fit, NULL),
        ROT_OK);
    rot_pose got[M];
    double kk[M + 4];
    ck_assert_int_eq(rot_pose_bspline_get_control(fit, got), ROT_OK);
    ck_assert_int_eq(rot_pose_bspline_get_knots(fit, kk), ROT_OK);
    ck_assert(memcmp(kk, knots, sizeof kk) == 0);
    for (size_t j = 0; j < M; j++) {
        ck_assert(rot_quat_distance(&got[j].q, &c[j].q) < 1e-9);
        ck_assert_msg(vdist(got[j].t, c[j].t) < 1e-9, "%zu: %g", j, vdist(got[j].t, c[j].t));
    }
    rot_pose_bspline_free(fit);
    rot_pose_bspline_free(ref);
}
END_TEST

/* ---- positions against a dense least-squares solve ------------------------- */

static void dense_solve(double *a, double *b, size_t n, size_t nrhs)
{
    /* Gaussian elimination with partial pivoting; a row-major n x n, b
     * n x nrhs row-major */
    for (size_t c = 0; c < n; c++) {
        size_t piv = c;
        for (size_t r = c + 1; r < n; r++)
            if (fabs(a[r * n + c]) > fabs(a[piv * n + c]))
                piv = r;
        for (size_t k = 0; k < n; k++) {
            double x = a[c * n + k];
            a[c * n + k] = a[piv * n + k];
            a[piv * n + k] = x;
        }
        for (size_t k = 0; k < nrhs; k++) {
            double x = b[c * nrhs + k];
            b[c * nrhs + k] = b[piv * nrhs + k];
            b[piv * nrhs + k] = x;
        }
        for (size_t r = c + 1; r < n; r++) {
            double f = a[r * n + c] / a[c * n + c];
            for (size_t k = c; k < n; k++)
                a[r * n + k] -= f * a[c * n + k];
            for (size_t k = 0; k < nrhs; k++)
                b[r * nrhs + k] -= f * b[c * nrhs + k];
        }
    }
    for (size_t c = n; c-- > 0;) {
        for (size_t k = 0; k < nrhs; k++) {
            double x = b[c * nrhs + k];
            for (size_t j = c + 1; j < n; j++)
                x -= a[c * n + j] * b[j * nrhs + k];
            b[c * nrhs + k] = x / a[c * n + c];
        }
    }
}

/* the uniform cubic B-spline basis (closed form) and its u-second
 * derivatives */
static void ubasis(double u, double nb[4], double dd[4])
{
    double v = 1.0 - u;
    nb[0] = v * v * v / 6.0;
    nb[1] = (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0;
    nb[2] = (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) / 6.0;
    nb[3] = u * u * u / 6.0;
    dd[0] = 1.0 - u;
    dd[1] = 3.0 * u - 2.0;
    dd[2] = 1.0 - 3.0 * u;
    dd[3] = u;
}

/* Dense minimiser of pw sum w_k |p(t_k) - p_k|^2 + lp int |p''|^2 on the
 * uniform knots t0 + (k - 3) dt with m controls; x: m x 3. */
static void dense_positions(const double *t, const rot_pose *s, const double *w, size_t n,
                            double t0, double dt, size_t m, double pw, double lp, double *x)
{
    double *a = calloc(m * m, sizeof *a);
    for (size_t j = 0; j < 3 * m; j++)
        x[j] = 0.0;
    for (size_t k = 0; k < n; k++) {
        double wk = pw * (w ? w[k] : 1.0);
        if (!(wk > 0.0))
            continue;
        double f = (t[k] - t0) / dt;
        size_t i = (size_t)floor(f);
        if (i > m - 4)
            i = m - 4;
        double nb[4], dd[4];
        ubasis(f - (double)i, nb, dd);
        double pv[3] = {s[k].t.x, s[k].t.y, s[k].t.z};
        for (size_t r = 0; r < 4; r++) {
            for (size_t c = 0; c < 4; c++)
                a[(i + r) * m + i + c] += wk * nb[r] * nb[c];
            for (size_t d = 0; d < 3; d++)
                x[(i + r) * 3 + d] += wk * nb[r] * pv[d];
        }
    }
    /* int over each segment of (N_a''/dt^2)(N_b''/dt^2) dt: Simpson in u */
    for (size_t i = 0; i + 3 < m; i++) {
        const double us[3] = {0.0, 0.5, 1.0}, ws[3] = {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0};
        for (int qd = 0; qd < 3; qd++) {
            double nb[4], dd[4];
            ubasis(us[qd], nb, dd);
            double c = lp * ws[qd] / (dt * dt * dt);
            for (size_t r = 0; r < 4; r++)
                for (size_t cc = 0; cc < 4; cc++)
                    a[(i + r) * m + i + cc] += c * dd[r] * dd[cc];
        }
    }
    dense_solve(a, x, m, 3);
    free(a);
}

START_TEST(test_positions_vs_dense)
{
    t_rng rng = {23};
    enum { N = 700 };
    static double t[N], w[N];
    static rot_pose s[N];
    for (size_t k = 0; k < N; k++) {
        /* uneven times in [0, 7], not sorted */
        t[k] = 7.0 * t_rng_uniform(&rng);
        w[k] = 0.2 + t_rng_uniform(&rng);
        double tt = t[k];
        s[k].q = qexp(0.3 * sin(tt), 0.2 * cos(0.7 * tt), 0.1 * tt);
        s[k].t = (rot_vec3){sin(tt) + 0.01 * t_rng_normal(&rng),
                            0.5 * tt + 0.01 * t_rng_normal(&rng),
                            cos(2.0 * tt) + 0.01 * t_rng_normal(&rng)};
    }
    w[5] = 0.0; /* dropped */
    double tmin = t[0];
    for (size_t k = 1; k < N; k++)
        if (w[k] > 0.0 && t[k] < tmin)
            tmin = t[k];
    const double dt = 0.25;
    const double lps[] = {0.0, 1e-3, 0.5};
    const double pws[] = {1.0, 7.5};
    for (size_t li = 0; li < 3; li++) {
        for (size_t pi = 0; pi < 2; pi++) {
            rot_pose_bspline_fit_options o = ROT_POSE_BSPLINE_FIT_OPTIONS_INIT;
            o.rotation.lambda = 1e-4;
            o.position_lambda = lps[li];
            o.position_weight = pws[pi];
            rot_pose_bspline *fit = NULL;
            rot_pose_bspline_fit_info info;
            ck_assert_int_eq(rot_pose_bspline_fit(t, s, w, N, dt, ROT_POSE_BSPLINE_SPLIT, &o,
                                                  &fit, &info),
                             ROT_OK);
            size_t m = rot_pose_bspline_control_count(fit);
            ck_assert_uint_eq(m, info.rotation.n_ctrl);
            rot_pose *got = malloc(m * sizeof *got);
            double *x = malloc(3 * m * sizeof *x);
            ck_assert_int_eq(rot_pose_bspline_get_control(fit, got), ROT_OK);
            dense_positions(t, s, w, N, tmin, dt, m, pws[pi], lps[li], x);
            double worst = 0.0;
            for (size_t j = 0; j < m; j++)
                worst = fmax(worst, vdist(got[j].t, (rot_vec3){x[3 * j], x[3 * j + 1],
                                                                x[3 * j + 2]}));
            ck_assert_msg(worst < 1e-10, "lp %g pw %g: %g", lps[li], pws[pi], worst);
            /* info against the evaluated spline */
            double swe2 = 0.0, sw = 0.0, emax = 0.0;
            for (size_t k = 0; k < N; k++) {
                if (!(w[k] > 0.0))
                    continue;
                rot_pose p;
                ck_assert_int_eq(rot_pose_bspline_eval(fit, t[k], &p, NULL), ROT_OK);
                double e = vdist(p.t, s[k].t);
                swe2 += w[k] * e * e;
                sw += w[k];
                emax = fmax(emax, e);
            }
            ck_assert(fabs(info.rms_position - sqrt(swe2 / sw)) < 1e-12);
            ck_assert(fabs(info.max_position - emax) < 1e-12);
            /* 3-D noise of 0.01 per coordinate: rms |e| about 0.017 less
             * what the fit absorbs; heavy smoothing adds its bias */
            ck_assert_msg(info.rms_position > 0.01 &&
                              (lps[li] > 0.01 || info.rms_position < 0.02),
                          "rms %g", info.rms_position);
            ck_assert(fabs(info.cost - (info.rotation.cost + info.position_cost)) <=
                      1e-15 * info.cost);
            if (lps[li] == 0.0)
                ck_assert(fabs(info.position_cost - pws[pi] * swe2) < 1e-12 * swe2 * pws[pi]);
            free(got);
            free(x);
            rot_pose_bspline_free(fit);
        }
    }
}
END_TEST

/* ---- robust loss ------------------------------------------------------------ */

START_TEST(test_robust_ignores_outliers)
{
    t_rng rng = {24};
    enum { N = 1000 };
    static double t[N], win[N];
    static rot_pose s[N], so[N];
    static rot_quat q[N];
    for (size_t k = 0; k < N; k++) {
        t[k] = 10.0 * (double)k / (N - 1);
        double tt = t[k];
        s[k].q = qmul(qexp(0.4 * sin(tt), 0.3 * cos(0.5 * tt), 0.2 * tt),
                      qexp(0.3 * DEG * t_rng_normal(&rng), 0.3 * DEG * t_rng_normal(&rng),
                           0.3 * DEG * t_rng_normal(&rng)));
        s[k].t = (rot_vec3){sin(tt) + 0.002 * t_rng_normal(&rng),
                            0.3 * tt + 0.002 * t_rng_normal(&rng),
                            0.2 * cos(tt) + 0.002 * t_rng_normal(&rng)};
        so[k] = s[k];
        win[k] = 1.0;
    }
    /* 5 % position outliers (0.5 length units) and, on OTHER samples, 5 %
     * rotation outliers (30 degrees) */
    size_t np = 0, nr = 0;
    for (size_t k = 0; k < N; k++) {
        double u = t_rng_uniform(&rng);
        if (u < 0.05) {
            so[k].t.x += 0.5 * t_rng_normal(&rng) + 0.3;
            so[k].t.z -= 0.5;
            win[k] = 0.0;
            np++;
        } else if (u < 0.10) {
            so[k].q = qmul(so[k].q, qexp(30.0 * DEG, 0.0, 0.0));
            nr++;
        }
        q[k] = so[k].q;
    }
    ck_assert(np > 20 && nr > 20);
    const double dt = 0.1;
    rot_pose_bspline_fit_options o = ROT_POSE_BSPLINE_FIT_OPTIONS_INIT;
    o.rotation.lambda = 1e-5;
    o.position_lambda = 1e-5;
    rot_pose_bspline *clean = NULL, *sq = NULL, *hub = NULL, *cau = NULL;
    /* the clean reference: squared loss, the position outliers' samples at
     * weight 0 -- and their rotation outliers are kept out the same way
     * by checking positions only */
    ck_assert_int_eq(
        rot_pose_bspline_fit(t, so, win, N, dt, ROT_POSE_BSPLINE_SPLIT, &o, &clean, NULL),
        ROT_OK);
    ck_assert_int_eq(
        rot_pose_bspline_fit(t, so, NULL, N, dt, ROT_POSE_BSPLINE_SPLIT, &o, &sq, NULL), ROT_OK);
    rot_pose_bspline_fit_info ih, ic;
    o.rotation.loss = ROT_LOSS_HUBER;
    ck_assert_int_eq(
        rot_pose_bspline_fit(t, so, NULL, N, dt, ROT_POSE_BSPLINE_SPLIT, &o, &hub, &ih), ROT_OK);
    o.rotation.loss = ROT_LOSS_CAUCHY;
    ck_assert_int_eq(
        rot_pose_bspline_fit(t, so, NULL, N, dt, ROT_POSE_BSPLINE_SPLIT, &o, &cau, &ic), ROT_OK);
    ck_assert_int_eq(ih.position_converged, 1);
    ck_assert_int_eq(ic.position_converged, 1);
    ck_assert(ih.position_iterations > 1 && ic.position_iterations > 1);
    double dsq = 0.0, dhu = 0.0, dca = 0.0;
    for (size_t i = 0; i <= 2000; i++) {
        double tt = 10.0 * (double)i / 2000.0;
        rot_pose pc, ps, ph, pa;
        ck_assert_int_eq(rot_pose_bspline_eval(clean, tt, &pc, NULL), ROT_OK);
        ck_assert_int_eq(rot_pose_bspline_eval(sq, tt, &ps, NULL), ROT_OK);
        ck_assert_int_eq(rot_pose_bspline_eval(hub, tt, &ph, NULL), ROT_OK);
        ck_assert_int_eq(rot_pose_bspline_eval(cau, tt, &pa, NULL), ROT_OK);
        dsq = fmax(dsq, vdist(ps.t, pc.t));
        dhu = fmax(dhu, vdist(ph.t, pc.t));
        dca = fmax(dca, vdist(pa.t, pc.t));
    }
    /* the squared loss is pulled by a large fraction of the outliers'
     * offset; the robust ones stay within the noise of the clean fit */
    ck_assert_msg(dsq > 0.1, "squared only %g", dsq);
    ck_assert_msg(dhu < 0.01, "huber %g", dhu);
    ck_assert_msg(dca < 0.003, "cauchy %g", dca);
    ck_assert(ic.max_position > 0.3);
    /* the loss acts separately: the rotation half is rot_bspline_fit on the
     * rotations alone (the position outliers do not discount a sample's
     * rotation) */
    rot_bspline *rf = NULL;
    ck_assert_int_eq(rot_bspline_fit(t, q, NULL, N, dt, &o.rotation, &rf, NULL), ROT_OK);
    size_t m = rot_bspline_control_count(rf);
    ck_assert_uint_eq(m, rot_pose_bspline_control_count(cau));
    rot_quat *rc = malloc(m * sizeof *rc);
    rot_pose *pc = malloc(m * sizeof *pc);
    ck_assert_int_eq(rot_bspline_get_control(rf, rc), ROT_OK);
    ck_assert_int_eq(rot_pose_bspline_get_control(cau, pc), ROT_OK);
    for (size_t j = 0; j < m; j++)
        ck_assert(rot_quat_distance(&rc[j], &pc[j].q) < 1e-15);
    free(rc);
    free(pc);
    rot_bspline_free(rf);
    rot_pose_bspline_free(clean);
    rot_pose_bspline_free(sq);
    rot_pose_bspline_free(hub);
    rot_pose_bspline_free(cau);
}
END_TEST

/* ---- gaps ------------------------------------------------------------------- */

START_TEST(test_gap_bridged)
{
    /* constant velocity and a geodesic rotation: samples on [0, 3] and
     * [5, 8], dt = 0.2 (the gap spans 10 segments) */
    enum { N = 400 };
    static double t[N];
    static rot_pose s[N];
    size_t n = 0;
    for (size_t k = 0; k < N; k++) {
        double tt = 8.0 * (double)k / (N - 1);
        if (tt > 3.0 && tt < 5.0)
            continue;
        t[n] = tt;
        s[n].q = qexp(0.1 * tt, -0.05 * tt, 0.02 * tt);
        s[n].t = (rot_vec3){1.0 + 0.5 * tt, -0.25 * tt, 2.0};
        n++;
    }
    rot_pose_bspline_fit_options o = ROT_POSE_BSPLINE_FIT_OPTIONS_INIT;
    o.rotation.lambda = 1e-3;
    o.position_lambda = 1e-3;
    rot_pose_bspline *fit = NULL;
    rot_pose_bspline_fit_info info;
    ck_assert_int_eq(
        rot_pose_bspline_fit(t, s, NULL, n, 0.2, ROT_POSE_BSPLINE_SPLIT, &o, &fit, &info),
        ROT_OK);
    double worst = 0.0, worst_v = 0.0;
    for (size_t i = 0; i <= 200; i++) {
        double tt = 3.0 + 2.0 * (double)i / 200.0;
        rot_pose p;
        rot_pose_bspline_rates r;
        ck_assert_int_eq(rot_pose_bspline_eval(fit, tt, &p, &r), ROT_OK);
        worst = fmax(worst, vdist(p.t, (rot_vec3){1.0 + 0.5 * tt, -0.25 * tt, 2.0}));
        worst_v = fmax(worst_v, vdist(r.world_velocity, (rot_vec3){0.5, -0.25, 0.0}));
    }
    ck_assert_msg(worst < 1e-9 && worst_v < 1e-8, "%g %g", worst, worst_v);
    rot_pose_bspline_free(fit);
    /* without position smoothing the gap's controls are undetermined */
    o.position_lambda = 0.0;
    fit = (rot_pose_bspline *)(uintptr_t)0x1234;
    ck_assert_int_eq(
        rot_pose_bspline_fit(t, s, NULL, n, 0.2, ROT_POSE_BSPLINE_SPLIT, &o, &fit, NULL),
        ROT_EDEGENERATE);
    ck_assert(fit == (rot_pose_bspline *)(uintptr_t)0x1234);
}
END_TEST

/* ---- bad input ---------------------------------------------------------------- */

START_TEST(test_bad_input)
{
    enum { N = 40 };
    double t[N];
    rot_pose s[N], s_copy[N];
    double w[N];
    for (size_t k = 0; k < N; k++) {
        t[k] = 0.1 * (double)k;
        s[k].q = qexp(0.05 * (double)k, 0.0, 0.0);
        s[k].t = (rot_vec3){0.01 * (double)k, 0.0, 1.0};
        w[k] = 1.0;
    }
    memcpy(s_copy, s, sizeof s);
    rot_pose_bspline *const SENT = (rot_pose_bspline *)(uintptr_t)0xdeadbeef;
    rot_pose_bspline *out = SENT;
    rot_pose_bspline_fit_info info, info_sent;
    memset(&info_sent, 0xab, sizeof info_sent);
    info = info_sent;
    const rot_pose_bspline_mode SP = ROT_POSE_BSPLINE_SPLIT;
    rot_pose_bspline_fit_options o = ROT_POSE_BSPLINE_FIT_OPTIONS_INIT;
#define EXPECT(call, code)                                                               \
    do {                                                                                 \
        out = SENT;                                                                      \
        info = info_sent;                                                                \
        ck_assert_int_eq((call), (code));                                                \
        ck_assert(out == SENT);                                                          \
        ck_assert(memcmp(&info, &info_sent, sizeof info) == 0);                          \
        ck_assert(memcmp(s, s_copy, sizeof s) == 0);                                     \
    } while (0)
    EXPECT(rot_pose_bspline_fit(NULL, s, NULL, N, 0.5, SP, &o, &out, &info), ROT_EINVAL);
    EXPECT(rot_pose_bspline_fit(t, NULL, NULL, N, 0.5, SP, &o, &out, &info), ROT_EINVAL);
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &o, NULL, &info), ROT_EINVAL);
    EXPECT(rot_pose_bspline_fit(t, s, NULL, 0, 0.5, SP, &o, &out, &info), ROT_EINVAL);
    EXPECT(rot_pose_bspline_fit(t, s, NULL, SIZE_MAX / 8, 0.5, SP, &o, &out, &info),
           ROT_EINVAL);
    /* SE3 mode is not implemented; not a mode */
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, ROT_POSE_BSPLINE_SE3, &o, &out, &info),
           ROT_EINVAL);
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, (rot_pose_bspline_mode)7, &o, &out, &info),
           ROT_EINVAL);
    /* options */
    rot_pose_bspline_fit_options b = o;
    b.version = 0;
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &b, &out, &info), ROT_ENOTINIT);
    b = o;
    b.version = ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION + 1;
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &b, &out, &info), ROT_EINVAL);
    b = o;
    b.rotation.version = 0;
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &b, &out, &info), ROT_ENOTINIT);
    b = o;
    b.rotation.max_iterations = 0;
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &b, &out, &info), ROT_EINVAL);
    b = o;
    b.rotation.loss_scale = -1.0;
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &b, &out, &info), ROT_EDOM);
    const double bad_pw[] = {0.0, -1.0, NAN, INFINITY};
    for (size_t i = 0; i < 4; i++) {
        b = o;
        b.position_weight = bad_pw[i];
        EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &b, &out, &info), ROT_EDOM);
    }
    const double bad_lp[] = {-1e-300, NAN, INFINITY};
    for (size_t i = 0; i < 3; i++) {
        b = o;
        b.position_lambda = bad_lp[i];
        EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &b, &out, &info), ROT_EDOM);
    }
    /* data */
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.0, SP, &o, &out, &info), ROT_EDOM);
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, NAN, SP, &o, &out, &info), ROT_EDOM);
    s[7].t.y = NAN;
    memcpy(s_copy, s, sizeof s);
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &o, &out, &info), ROT_EDOM);
    s[7].t.y = INFINITY;
    memcpy(s_copy, s, sizeof s);
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &o, &out, &info), ROT_EDOM);
    s[7].t.y = 0.0;
    s[9].q = (rot_quat){0.0, 0.0, 0.0, 0.0};
    memcpy(s_copy, s, sizeof s);
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &o, &out, &info), ROT_EDOM);
    s[9].q = (rot_quat){0.0, 0.0, 0.0, 1.0};
    memcpy(s_copy, s, sizeof s);
    t[3] = NAN;
    EXPECT(rot_pose_bspline_fit(t, s, NULL, N, 0.5, SP, &o, &out, &info), ROT_EDOM);
    t[3] = 0.3;
    w[4] = -1.0;
    EXPECT(rot_pose_bspline_fit(t, s, w, N, 0.5, SP, &o, &out, &info), ROT_EDOM);
    w[4] = 1.0;
    /* a single time: the positions are undetermined under smoothing alone
     * (every straight line through the point is as good) */
    double t1[3] = {1.0, 1.0, 1.0};
    b = o;
    b.rotation.lambda = 1.0;
    b.position_lambda = 1.0;
    EXPECT(rot_pose_bspline_fit(t1, s, NULL, 3, 0.5, SP, &b, &out, &info), ROT_EDEGENERATE);
    /* huge positions overflow the normal equations */
    rot_pose big[N];
    memcpy(big, s, sizeof s);
    for (size_t k = 0; k < N; k++)
        big[k].t.x = 1e300 * ((k & 1) ? 1.0 : -1.0);
    memcpy(s_copy, s, sizeof s);
    out = SENT;
    info = info_sent;
    ck_assert_int_eq(rot_pose_bspline_fit(t, big, NULL, N, 0.5, SP, &o, &out, &info),
                     ROT_ERANGE);
    ck_assert(out == SENT);
    ck_assert(memcmp(&info, &info_sent, sizeof info) == 0);
#undef EXPECT
    /* and the good call works */
    ck_assert_int_eq(rot_pose_bspline_fit(t, s, w, N, 0.5, SP, &o, &out, &info), ROT_OK);
    ck_assert(out != SENT && out != NULL);
    rot_pose_bspline_free(out);
}
END_TEST

START_TEST(test_options_init)
{
    rot_pose_bspline_fit_options a, b = ROT_POSE_BSPLINE_FIT_OPTIONS_INIT;
    memset(&a, 0x5a, sizeof a);
    ck_assert_int_eq(rot_pose_bspline_fit_options_init(&a, ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION),
                     ROT_OK);
    ck_assert_uint_eq(a.version, ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION);
    ck_assert_uint_eq(a.rotation.version, ROT_BSPLINE_FIT_OPTIONS_VERSION);
    ck_assert(a.position_weight == 1.0 && a.position_lambda == 0.0);
    ck_assert(a.rotation.lambda == b.rotation.lambda && a.rotation.knots == NULL &&
              a.rotation.max_iterations == b.rotation.max_iterations);
    rot_pose_bspline_fit_options c;
    memset(&c, 0x5a, sizeof c);
    rot_pose_bspline_fit_options c0 = c;
    ck_assert_int_eq(rot_pose_bspline_fit_options_init(&c, 0), ROT_EINVAL);
    ck_assert_int_eq(
        rot_pose_bspline_fit_options_init(&c, ROT_POSE_BSPLINE_FIT_OPTIONS_VERSION + 1),
        ROT_EINVAL);
    ck_assert(memcmp(&c, &c0, sizeof c) == 0);
    ck_assert_int_eq(rot_pose_bspline_fit_options_init(NULL, 1), ROT_EINVAL);
}
END_TEST

static Suite *pfit_suite(void)
{
    Suite *s = suite_create("pose_bspline_fit");
    ADD_CASE(s, test_recovers_controls_uniform);
    ADD_CASE(s, test_recovers_controls_nonuniform);
    ADD_CASE_T(s, test_positions_vs_dense, 120);
    ADD_CASE_T(s, test_robust_ignores_outliers, 120);
    ADD_CASE_T(s, test_gap_bridged, 120);
    ADD_CASE(s, test_bad_input);
    ADD_CASE(s, test_options_init);
    return s;
}

int main(void)
{
    return t_run_suite(pfit_suite());
}
