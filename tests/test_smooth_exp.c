/* test_smooth_exp.c -- exponential smoothing (rot_smooth_exp, the streaming
 * rot_exp_smoother, rot_pose_smooth_exp): on rotations about one axis the
 * filter is the scalar first-order IIR on the angles, checked against an
 * independent long-double transcription (both modes, uneven times,
 * duplicates, gaps); the closed-form lag of the causal filter on a steady
 * turn and the absence of lag of the zero-phase one; streaming == batch
 * CAUSAL bit for bit; duplicates; sign invariance; in place; the pose
 * positions against the same scalar IIR; every error of the contract with
 * the outputs untouched; the options scheme. */
#include "contract_util.h"

#include "testutil_case.h"

/* ---- references ------------------------------------------------------------ */

/* The angle of a rotation about z. */
static double zangle(rot_quat q)
{
    return 2.0 * atan2(q.z, q.w);
}

/* a - b wrapped to (-pi, pi]. */
static double wrapd(double a, double b)
{
    double d = fmod(a - b, 2.0 * T_PI);
    if (d > T_PI)
        d -= 2.0 * T_PI;
    if (d <= -T_PI)
        d += 2.0 * T_PI;
    return d;
}

/* The scalar first-order IIR of the header, transcribed independently in
 * long double: x filtered over times t (a gap > max_gap restarts; max_gap 0
 * or Inf: none), forward (and backward for zero phase). The gain is
 * 1 - exp(-dt/tau) in long double. */
static void iir_ref(const double *t, const double *x, size_t n, double tau, double max_gap,
                    int zero_phase, long double *y)
{
    int gaps = max_gap > 0.0 && isfinite(max_gap);
    y[0] = (long double)x[0];
    for (size_t k = 1; k < n; k++) {
        long double dt = (long double)t[k] - (long double)t[k - 1];
        if (gaps && (double)(t[k] - t[k - 1]) > max_gap) {
            y[k] = (long double)x[k];
            continue;
        }
        long double a = 1.0L - expl(-dt / (long double)tau);
        y[k] = y[k - 1] + a * ((long double)x[k] - y[k - 1]);
    }
    if (!zero_phase)
        return;
    for (size_t k = n - 1; k-- > 0;) {
        long double dt = (long double)t[k + 1] - (long double)t[k];
        if (gaps && (double)(t[k + 1] - t[k]) > max_gap)
            continue; /* k ends its segment: b = f */
        long double a = 1.0L - expl(-dt / (long double)tau);
        y[k] = y[k + 1] + a * (y[k] - y[k + 1]);
    }
}

/* Uneven times: steps h (0.3 .. 1.7), some repeated times, and gaps of
 * 20 h every so often when asked. */
static void uneven_times(t_rng *r, double h, size_t n, int gaps, double *t)
{
    t[0] = 100.0;
    for (size_t k = 1; k < n; k++) {
        double u = t_rng_uniform(r);
        double dt = u < 0.05 ? 0.0 : h * (0.3 + 1.4 * t_rng_uniform(r));
        if (gaps && u > 0.98)
            dt = 20.0 * h;
        t[k] = t[k - 1] + dt;
    }
}

static rot_quat qscale(rot_quat q, double s)
{
    return Q(s * q.x, s * q.y, s * q.z, s * q.w);
}

static rot_quat qmulq(rot_quat a, rot_quat b)
{
    rot_quat o;
    rot_quat_mul(&a, &b, &o);
    return o;
}

/* A random 3-D path: a random walk (steps up to `step` rad) with random
 * signs and norms 0.5 .. 2. */
static void random_path(t_rng *r, size_t n, double step, rot_quat *q)
{
    rot_quat w = Q(0, 0, 0, 1);
    for (size_t k = 0; k < n; k++) {
        rot_vec3 v = V(step * (2 * t_rng_uniform(r) - 1), step * (2 * t_rng_uniform(r) - 1),
                       step * (2 * t_rng_uniform(r) - 1));
        rot_quat d;
        rot_quat_from_rotvec(&v, &d);
        w = qmulq(w, d);
        (void)rot_quat_normalize(&w, &w);
        double s = (t_rng_uniform(r) < 0.5 ? -1.0 : 1.0) * (0.5 + 1.5 * t_rng_uniform(r));
        q[k] = qscale(w, s);
    }
}

static rot_exp_options exp_opt(rot_exp_mode mode, double max_gap)
{
    rot_exp_options o = ROT_EXP_OPTIONS_INIT;
    o.mode = mode;
    o.max_gap = max_gap;
    return o;
}

/* The canonical sign: w > 0, or w == 0 and the first non-zero of x, y, z
 * positive. */
static int canonical(rot_quat q)
{
    if (q.w != 0.0)
        return q.w > 0.0;
    if (q.x != 0.0)
        return q.x > 0.0;
    if (q.y != 0.0)
        return q.y > 0.0;
    return q.z >= 0.0;
}

/* ---- rotations about one axis: the scalar IIR ------------------------------ */

START_TEST(test_single_axis_iir)
{
    enum { N = 3000 };
    static double t[N], th[N];
    static rot_quat in[N], out[N];
    static long double ref[N];
    t_rng r = {11};
    const double taus[3] = {0.05, 0.7, 40.0};
    for (int gi = 0; gi < 2; gi++) {
        uneven_times(&r, 0.01, N, gi, t);
        /* a smooth turn plus noise: the steps between the filter and the
         * input stay far below pi */
        double a = 0.3;
        for (size_t k = 0; k < N; k++) {
            a += 0.002 * sin(0.003 * (double)k) + 0.001 * (2 * t_rng_uniform(&r) - 1);
            th[k] = a + 0.05 * t_rng_normal(&r);
            in[k] = qscale(rz(th[k]), k % 3 == 0 ? -1.7 : 0.9);
        }
        for (int ti = 0; ti < 3; ti++) {
            for (int zp = 0; zp < 2; zp++) {
                double max_gap = gi ? 0.15 : 0.0;
                rot_exp_options o = exp_opt(zp ? ROT_EXP_ZERO_PHASE : ROT_EXP_CAUSAL, max_gap);
                ck_assert_int_eq(rot_smooth_exp(t, in, N, taus[ti], &o, out), ROT_OK);
                iir_ref(t, th, N, taus[ti], max_gap, zp, ref);
                if (!zp) /* the premise: every step of the filter is below pi */
                    for (size_t k = 1; k < N; k++)
                        ck_assert_double_lt(fabs(th[k] - (double)ref[k - 1]), 3.0);
                double worst = 0.0;
                for (size_t k = 0; k < N; k++) {
                    ck_assert(canonical(out[k]));
                    ck_assert_double_le(fabs(out[k].x) + fabs(out[k].y), 1e-15);
                    ck_assert_double_le(fabs(rot_quat_norm(&out[k]) - 1.0), 4 * DBL_EPSILON);
                    worst = fmax(worst, fabs(wrapd(zangle(out[k]), (double)ref[k])));
                }
                ck_assert_msg(worst < 1e-12, "tau %g gaps %d zero_phase %d: %g", taus[ti], gi,
                              zp, worst);
            }
        }
    }
}
END_TEST

/* A steady turn theta_k = omega k h. With a = 1 - exp(-h/tau) the causal
 * error e_k = theta_k - f_k obeys e_k = (1 - a)(e_{k-1} + omega h), e_0 = 0,
 * so e_k = e_ss (1 - (1 - a)^k) with the steady lag
 *   e_ss = omega h (1 - a)/a = omega h / (exp(h/tau) - 1)  (about omega tau).
 * The zero-phase filter passes a ramp unchanged away from the ends. */
START_TEST(test_steady_turn_lag)
{
    enum { N = 4000 };
    static double t[N];
    static rot_quat in[N], out[N];
    const double h = 0.01, tau = 0.25, omega = 0.8;
    for (size_t k = 0; k < N; k++) {
        t[k] = (double)k * h;
        in[k] = rz(omega * (double)k * h);
    }
    rot_exp_options o = exp_opt(ROT_EXP_CAUSAL, 0.0);
    ck_assert_int_eq(rot_smooth_exp(t, in, N, tau, &o, out), ROT_OK);
    long double one_minus_a = expl(-(long double)h / (long double)tau);
    long double ess =
        (long double)omega * (long double)h / expm1l((long double)h / (long double)tau);
    ck_assert_double_gt((double)ess, 0.9 * omega * tau);
    long double pw = 1.0L;
    double worst = 0.0, causal_mid = 0.0;
    for (size_t k = 0; k < N; k++) {
        long double ek = ess * (1.0L - pw);
        pw *= one_minus_a;
        /* t[k] is k h rounded: the input angle is omega t[k] */
        double lag = wrapd(omega * t[k], zangle(out[k]));
        worst = fmax(worst, fabs(lag - (double)ek));
        if (k == N / 2)
            causal_mid = lag;
    }
    ck_assert_msg(worst < 1e-11, "causal lag vs closed form: %g", worst);
    ck_assert_double_gt(causal_mid, 0.19);
    o.mode = ROT_EXP_ZERO_PHASE;
    ck_assert_int_eq(rot_smooth_exp(t, in, N, tau, &o, out), ROT_OK);
    double zp = 0.0;
    for (size_t k = N / 4; k < 3 * N / 4; k++)
        zp = fmax(zp, fabs(wrapd(omega * t[k], zangle(out[k]))));
    ck_assert_msg(zp < 1e-9 * causal_mid, "zero-phase error in the middle %g", zp);
}
END_TEST

/* ---- streaming == batch CAUSAL --------------------------------------------- */

START_TEST(test_stream_equals_batch)
{
    enum { N = 2500 };
    static double t[N];
    static rot_quat in[N], out[N], s_out[N];
    t_rng r = {5};
    const double gaps[3] = {0.0, 0.12, (double)INFINITY};
    for (int rep = 0; rep < 6; rep++) {
        uneven_times(&r, 0.01, N, 1, t);
        random_path(&r, N, rep < 3 ? 0.05 : 1.5, in);
        double tau = rep % 2 ? 0.03 : 0.4;
        rot_exp_options o = exp_opt(ROT_EXP_CAUSAL, gaps[rep % 3]);
        ck_assert_int_eq(rot_smooth_exp(t, in, N, tau, &o, out), ROT_OK);
        rot_exp_options so = o;
        so.mode = ROT_EXP_ZERO_PHASE; /* ignored by the streaming filter */
        rot_exp_smoother *s = NULL;
        ck_assert_int_eq(rot_exp_smoother_create(tau, &so, &s), ROT_OK);
        for (int pass = 0; pass < 2; pass++) {
            memset(s_out, 0, sizeof s_out);
            for (size_t k = 0; k < N; k++)
                ck_assert_int_eq(rot_exp_smoother_push(s, t[k], &in[k], &s_out[k]), ROT_OK);
            ck_assert(memcmp(s_out, out, sizeof out) == 0);
            rot_exp_smoother_reset(s); /* the second pass restarts alike */
        }
        rot_exp_smoother_free(s);
    }
    rot_exp_smoother_free(NULL);
    rot_exp_smoother_reset(NULL);
}
END_TEST

/* ---- duplicates, gaps, saturation ------------------------------------------ */

START_TEST(test_duplicates_leave_filter)
{
    enum { N = 600 };
    static double t[N];
    static rot_quat in[N], out[N];
    t_rng r = {21};
    uneven_times(&r, 0.02, N, 0, t);
    for (size_t k = 1; k < N; k += 7)
        t[k] = t[k - 1]; /* more repeated times */
    random_path(&r, N, 0.2, in);
    size_t dups = 0;
    for (int zp = 0; zp < 2; zp++) {
        rot_exp_options o = exp_opt(zp ? ROT_EXP_ZERO_PHASE : ROT_EXP_CAUSAL, 0.0);
        ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.1, &o, out), ROT_OK);
        for (size_t k = 1; k < N; k++) {
            if (t[k] != t[k - 1])
                continue;
            dups++;
            /* causal: f[k] = slerp(f[k-1], in[k], 0) = f[k-1]; zero phase:
             * b[k-1] = slerp(b[k], f[k-1], 0) = b[k] */
            ck_assert(memcmp(&out[k], &out[k - 1], sizeof out[k]) == 0);
        }
    }
    ck_assert_uint_gt(dups, 100);
}
END_TEST

START_TEST(test_gaps_restart)
{
    enum { N = 900 };
    static double t[N];
    static rot_quat in[N], out[N], seg[N];
    t_rng r = {8};
    uneven_times(&r, 0.01, N, 1, t);
    random_path(&r, N, 0.3, in);
    const double max_gap = 0.1;
    for (int zp = 0; zp < 2; zp++) {
        rot_exp_options o = exp_opt(zp ? ROT_EXP_ZERO_PHASE : ROT_EXP_CAUSAL, max_gap);
        ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.2, &o, out), ROT_OK);
        /* each segment on its own gives the same bits */
        size_t lo = 0, nseg = 0;
        for (size_t k = 1; k <= N; k++) {
            if (k < N && !(t[k] - t[k - 1] > max_gap))
                continue;
            ck_assert_int_eq(rot_smooth_exp(t + lo, in + lo, k - lo, 0.2, &o, seg), ROT_OK);
            ck_assert(memcmp(seg, out + lo, (k - lo) * sizeof *seg) == 0);
            if (!zp) { /* the first sample of a segment is the sample itself */
                rot_quat u;
                ck_assert_int_eq(rot_quat_normalize(&in[lo], &u), ROT_OK);
                ck_assert_double_lt(rot_quat_distance(&u, &out[lo]), 1e-15);
            }
            lo = k;
            nseg++;
        }
        ck_assert_uint_gt(nseg, 5);
        /* max_gap +Inf is the same as 0 (no limit) */
        rot_exp_options a = exp_opt(o.mode, 0.0), b = exp_opt(o.mode, (double)INFINITY);
        ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.2, &a, out), ROT_OK);
        ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.2, &b, seg), ROT_OK);
        ck_assert(memcmp(seg, out, sizeof out) == 0);
    }
}
END_TEST

/* dt >> tau: a_k rounds to 1 and the causal output is the sample itself
 * (normalised, canonical sign); dt << tau: it stays at the first sample. */
START_TEST(test_gain_extremes)
{
    double t[4] = {0.0, 1.0, 2.0, 3.0};
    rot_quat in[4] = {rz(0.1), qscale(rz(1.0), -1.0), rz(-0.5), qscale(rx(0.7), 2.0)}, out[4];
    rot_quat unit[4] = {rz(0.1), rz(1.0), rz(-0.5), rx(0.7)};
    rot_exp_options o = exp_opt(ROT_EXP_CAUSAL, 0.0);
    ck_assert_int_eq(rot_smooth_exp(t, in, 4, 1e-3, &o, out), ROT_OK);
    for (int k = 0; k < 4; k++) {
        ck_assert(canonical(out[k]));
        ck_assert_double_le(t_quat_diff(&out[k], &unit[k]), 2 * DBL_EPSILON);
    }
    ck_assert_int_eq(rot_smooth_exp(t, in, 4, 1e300, &o, out), ROT_OK);
    for (int k = 0; k < 4; k++)
        ck_assert_double_le(t_quat_diff(&out[k], &unit[0]), 2 * DBL_EPSILON);
    /* one sample */
    rot_quat one = qscale(rx(0.3), -3.0), o1, u1 = rx(0.3);
    for (int zp = 0; zp < 2; zp++) {
        o.mode = zp ? ROT_EXP_ZERO_PHASE : ROT_EXP_CAUSAL;
        ck_assert_int_eq(rot_smooth_exp(t, &one, 1, 0.5, &o, &o1), ROT_OK);
        ck_assert_double_le(t_quat_diff(&o1, &u1), 2 * DBL_EPSILON);
        ck_assert(canonical(o1));
    }
}
END_TEST

/* ---- sign invariance, in place ---------------------------------------------- */

START_TEST(test_sign_invariance)
{
    enum { N = 1500 };
    static double t[N];
    static rot_quat in[N], flip[N], a[N], b[N];
    t_rng r = {31};
    for (int rep = 0; rep < 4; rep++) {
        uneven_times(&r, 0.01, N, 1, t);
        random_path(&r, N, rep < 2 ? 0.1 : 2.0, in);
        for (size_t k = 0; k < N; k++)
            flip[k] = t_rng_uniform(&r) < 0.5 ? qscale(in[k], -1.0) : in[k];
        for (int zp = 0; zp < 2; zp++) {
            rot_exp_options o = exp_opt(zp ? ROT_EXP_ZERO_PHASE : ROT_EXP_CAUSAL, 0.05);
            ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.08, &o, a), ROT_OK);
            ck_assert_int_eq(rot_smooth_exp(t, flip, N, 0.08, &o, b), ROT_OK);
            ck_assert(memcmp(a, b, sizeof a) == 0);
            for (size_t k = 0; k < N; k++)
                ck_assert(canonical(a[k]));
        }
    }
}
END_TEST

START_TEST(test_in_place)
{
    enum { N = 700 };
    static double t[N];
    static rot_quat in[N], buf[N], out[N];
    static rot_pose pin[N], pbuf[N], pout[N];
    t_rng r = {41};
    uneven_times(&r, 0.01, N, 1, t);
    random_path(&r, N, 0.2, in);
    rot_vec3 c = V(0.3, -0.1, 0.2);
    for (size_t k = 0; k < N; k++) {
        pin[k].q = in[k];
        pin[k].t = V(t_rng_normal(&r), 1e3 + t_rng_normal(&r), -2.0);
    }
    for (int zp = 0; zp < 2; zp++) {
        rot_exp_options o = exp_opt(zp ? ROT_EXP_ZERO_PHASE : ROT_EXP_CAUSAL, 0.1);
        ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.1, &o, out), ROT_OK);
        memcpy(buf, in, sizeof in);
        ck_assert_int_eq(rot_smooth_exp(t, buf, N, 0.1, &o, buf), ROT_OK);
        ck_assert(memcmp(buf, out, sizeof out) == 0);
        for (int bp = 0; bp < 2; bp++) {
            const rot_vec3 *cp = bp ? &c : NULL;
            ck_assert_int_eq(rot_pose_smooth_exp(t, pin, N, 0.1, cp, &o, pout), ROT_OK);
            memcpy(pbuf, pin, sizeof pin);
            ck_assert_int_eq(rot_pose_smooth_exp(t, pbuf, N, 0.1, cp, &o, pbuf), ROT_OK);
            ck_assert(memcmp(pbuf, pout, sizeof pout) == 0);
        }
    }
}
END_TEST

/* ---- poses -------------------------------------------------------------------- */

START_TEST(test_pose_positions_iir)
{
    enum { N = 1200 };
    static double t[N], px[3][N];
    static rot_quat q[N], qout[N];
    static rot_pose in[N], out[N];
    static long double ref[3][N];
    t_rng r = {51};
    uneven_times(&r, 0.01, N, 1, t);
    random_path(&r, N, 0.1, q);
    const rot_vec3 cs[2] = {{0.0, 0.0, 0.0}, {0.25, -0.4, 0.1}};
    for (int ci = 0; ci < 2; ci++) {
        for (size_t k = 0; k < N; k++) {
            in[k].q = q[k];
            in[k].t = V(5.0 + sin(0.01 * (double)k) + 0.01 * t_rng_normal(&r),
                        -3.0 + 0.002 * (double)k, 0.1 * t_rng_normal(&r));
            /* the body point's world position p = t + R(q) c */
            rot_vec3 rc;
            rot_quat_rotate(&q[k], &cs[ci], &rc);
            px[0][k] = in[k].t.x + rc.x;
            px[1][k] = in[k].t.y + rc.y;
            px[2][k] = in[k].t.z + rc.z;
        }
        for (int zp = 0; zp < 2; zp++) {
            rot_exp_options o = exp_opt(zp ? ROT_EXP_ZERO_PHASE : ROT_EXP_CAUSAL, 0.1);
            ck_assert_int_eq(rot_pose_smooth_exp(t, in, N, 0.07, ci ? &cs[1] : NULL, &o, out),
                             ROT_OK);
            ck_assert_int_eq(rot_smooth_exp(t, q, N, 0.07, &o, qout), ROT_OK);
            for (int d = 0; d < 3; d++)
                iir_ref(t, px[d], N, 0.07, 0.1, zp, ref[d]);
            double worst = 0.0;
            for (size_t k = 0; k < N; k++) {
                /* the rotations are rot_smooth_exp's, bit for bit */
                ck_assert(memcmp(&out[k].q, &qout[k], sizeof qout[k]) == 0);
                rot_vec3 rc;
                rot_quat_rotate(&out[k].q, &cs[ci], &rc);
                double p[3] = {out[k].t.x + rc.x, out[k].t.y + rc.y, out[k].t.z + rc.z};
                for (int d = 0; d < 3; d++)
                    worst = fmax(worst, fabs(p[d] - (double)ref[d][k]));
            }
            ck_assert_msg(worst < 1e-12, "body point %d zero_phase %d: %g", ci, zp, worst);
        }
    }
}
END_TEST

/* ---- errors ---------------------------------------------------------------------- */

/* rot_smooth_exp(t, in, n, tau, opt, out) gives st with out untouched and
 * in, t unchanged. */
static void expect_exp_error(const double *t, const rot_quat *in, size_t n, double tau,
                             const rot_exp_options *opt, rot_status st)
{
    rot_quat out[8], in_copy[8];
    double t_copy[8];
    ck_assert_uint_le(n, 8);
    memcpy(in_copy, in, n * sizeof *in);
    memcpy(t_copy, t, n * sizeof *t);
    sent(out, sizeof out);
    ck_assert_int_eq(rot_smooth_exp(t, in, n, tau, opt, out), st);
    ck_assert(is_sent(out, sizeof out));
    ck_assert(memcmp(in_copy, in, n * sizeof *in) == 0);
    ck_assert(memcmp(t_copy, t, n * sizeof *t) == 0);
}

START_TEST(test_exp_errors)
{
    double t[5] = {0.0, 0.1, 0.1, 0.3, 0.4};
    rot_quat in[5] = {rz(0.1), rz(0.2), rx(0.3), rz(0.4), rz(0.5)}, out[5];
    rot_exp_options ok = ROT_EXP_OPTIONS_INIT;
    sent(out, sizeof out);
    ck_assert_int_eq(rot_smooth_exp(NULL, in, 5, 1.0, NULL, out), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_exp(t, NULL, 5, 1.0, NULL, out), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_exp(t, in, 5, 1.0, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_exp(t, in, 0, 1.0, NULL, out), ROT_EINVAL);
    ck_assert(is_sent(out, sizeof out));
    /* options */
    rot_exp_options z;
    memset(&z, 0, sizeof z);
    expect_exp_error(t, in, 5, 1.0, &z, ROT_ENOTINIT);
    rot_exp_options bad = ok;
    bad.version = ROT_EXP_OPTIONS_VERSION + 1;
    expect_exp_error(t, in, 5, 1.0, &bad, ROT_EINVAL);
    bad = ok;
    bad.mode = (rot_exp_mode)ROT_EXP_MODE_COUNT;
    expect_exp_error(t, in, 5, 1.0, &bad, ROT_EINVAL);
    bad.mode = (rot_exp_mode)-1;
    expect_exp_error(t, in, 5, 1.0, &bad, ROT_EINVAL);
    const double bad_gap[3] = {-1.0, D_NAN, -D_INF};
    for (int i = 0; i < 3; i++) {
        bad = ok;
        bad.max_gap = bad_gap[i];
        expect_exp_error(t, in, 5, 1.0, &bad, ROT_EINVAL);
    }
    /* tau */
    const double bad_tau[6] = {0.0, -0.0, -1.0, D_NAN, D_INF, -D_INF};
    for (int i = 0; i < 6; i++)
        expect_exp_error(t, in, 5, bad_tau[i], &ok, ROT_EDOM);
    /* times: non-finite anywhere, or before the predecessor */
    for (int k = 0; k < 5; k++) {
        for (int b = 0; b < 3; b++) {
            double tb[5];
            memcpy(tb, t, sizeof t);
            tb[k] = BAD[b];
            expect_exp_error(tb, in, 5, 1.0, &ok, ROT_EDOM);
        }
    }
    double dec[5] = {0.0, 0.2, 0.1, 0.3, 0.4};
    expect_exp_error(dec, in, 5, 1.0, &ok, ROT_EDOM);
    /* samples: zero or non-finite anywhere */
    for (int k = 0; k < 5; k++) {
        rot_quat qb[5];
        memcpy(qb, in, sizeof in);
        qb[k] = Q(0, 0, 0, 0);
        expect_exp_error(t, qb, 5, 1.0, &ok, ROT_EDOM);
        for (int c = 0; c < 4; c++)
            for (int b = 0; b < 3; b++) {
                memcpy(qb, in, sizeof in);
                *qc(&qb[k], c) = BAD[b];
                expect_exp_error(t, qb, 5, 1.0, &ok, ROT_EDOM);
            }
    }
    /* overlap: out partly over in, out over t */
    rot_quat buf[6];
    memcpy(buf, in, sizeof in);
    buf[5] = rz(0.6);
    rot_quat keep[6];
    memcpy(keep, buf, sizeof buf);
    ck_assert_int_eq(rot_smooth_exp(t, buf, 5, 1.0, NULL, buf + 1), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_exp(t, buf + 1, 5, 1.0, NULL, buf), ROT_EINVAL);
    ck_assert(memcmp(keep, buf, sizeof buf) == 0);
    double tq[5 * 4 + 8];
    memcpy(tq, t, sizeof t);
    ck_assert_int_eq(rot_smooth_exp(tq, in, 5, 1.0, NULL, (rot_quat *)(void *)(tq + 4)),
                     ROT_EINVAL);
    ck_assert(memcmp(tq, t, sizeof t) == 0);
}
END_TEST

static int child_exp_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    for (int zp = 0; zp < 2; zp++) {
        rot_exp_options o = exp_opt(zp ? ROT_EXP_ZERO_PHASE : ROT_EXP_CAUSAL, 0.0);
        rot_status st = rot_smooth_exp(s.t, s.q, n, 1.0, &o, s.out);
        if (st != ROT_EINVAL || !is_sent(s.out, 3 * sizeof(rot_quat))) {
            fprintf(stderr, "rot_smooth_exp n = %zu: status %d\n", n, st);
            ok = 0;
        }
    }
    return ok;
}

static int child_pose_exp_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    guarded go;
    rot_pose *out = guard_tail(3 * sizeof(rot_pose), &go);
    if (!out)
        return 0;
    sent(out, 3 * sizeof(rot_pose));
    rot_status st = rot_pose_smooth_exp(s.t, s.pose, n, 1.0, NULL, NULL, out);
    if (st != ROT_EINVAL || !is_sent(out, 3 * sizeof(rot_pose))) {
        fprintf(stderr, "rot_pose_smooth_exp n = %zu: status %d\n", n, st);
        return 0;
    }
    return 1;
}

START_TEST(test_exp_huge_n)
{
    CHECK_HUGE(child_exp_n, sizeof(rot_quat));
    CHECK_HUGE(child_pose_exp_n, sizeof(rot_pose));
}
END_TEST

START_TEST(test_stream_errors)
{
    static char dummy;
    rot_exp_smoother *const keep = (rot_exp_smoother *)(void *)&dummy;
    rot_exp_smoother *s = keep;
    rot_exp_options z;
    memset(&z, 0, sizeof z);
    rot_exp_options nv = ROT_EXP_OPTIONS_INIT, bm = ROT_EXP_OPTIONS_INIT,
                    bg = ROT_EXP_OPTIONS_INIT;
    nv.version = ROT_EXP_OPTIONS_VERSION + 1;
    bm.mode = (rot_exp_mode)ROT_EXP_MODE_COUNT;
    bg.max_gap = -0.5;
    ck_assert_int_eq(rot_exp_smoother_create(1.0, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_exp_smoother_create(1.0, &z, &s), ROT_ENOTINIT);
    ck_assert_int_eq(rot_exp_smoother_create(1.0, &nv, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_exp_smoother_create(1.0, &bm, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_exp_smoother_create(1.0, &bg, &s), ROT_EINVAL);
    const double bad_tau[5] = {0.0, -1.0, D_NAN, D_INF, -D_INF};
    for (int i = 0; i < 5; i++)
        ck_assert_int_eq(rot_exp_smoother_create(bad_tau[i], NULL, &s), ROT_EDOM);
    ck_assert_ptr_eq(s, keep);

    /* A refused push changes nothing: the outputs after it are those of
     * the sequence without it. */
    enum { N = 40 };
    double t[N];
    rot_quat in[N], ref[N], got;
    t_rng r = {61};
    uneven_times(&r, 0.05, N, 0, t);
    random_path(&r, N, 0.3, in);
    rot_exp_options c = exp_opt(ROT_EXP_CAUSAL, 0.0);
    ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.2, &c, ref), ROT_OK);
    s = NULL;
    ck_assert_int_eq(rot_exp_smoother_create(0.2, NULL, &s), ROT_OK);
    ck_assert_ptr_nonnull(s);
    for (size_t k = 0; k < N; k++) {
        rot_quat o;
        sent(&o, sizeof o);
        ck_assert_int_eq(rot_exp_smoother_push(NULL, t[k], &in[k], &o), ROT_EINVAL);
        ck_assert_int_eq(rot_exp_smoother_push(s, t[k], NULL, &o), ROT_EINVAL);
        ck_assert_int_eq(rot_exp_smoother_push(s, t[k], &in[k], NULL), ROT_EINVAL);
        for (int b = 0; b < 3; b++) {
            ck_assert_int_eq(rot_exp_smoother_push(s, BAD[b], &in[k], &o), ROT_EDOM);
            rot_quat qb = in[k];
            *qc(&qb, b + 1) = BAD[b];
            ck_assert_int_eq(rot_exp_smoother_push(s, t[k], &qb, &o), ROT_EDOM);
        }
        rot_quat zq = Q(0, 0, 0, 0);
        ck_assert_int_eq(rot_exp_smoother_push(s, t[k], &zq, &o), ROT_EDOM);
        if (k > 0) /* before the previous sample's time */
            ck_assert_int_eq(rot_exp_smoother_push(s, nextafter(t[k - 1], -1e9), &in[k], &o),
                             ROT_EDOM);
        ck_assert(SENT_OK(o));
        ck_assert_int_eq(rot_exp_smoother_push(s, t[k], &in[k], &got), ROT_OK);
        ck_assert(memcmp(&got, &ref[k], sizeof got) == 0);
    }
    /* a sample at any time starts a sequence after reset */
    rot_exp_smoother_reset(s);
    ck_assert_int_eq(rot_exp_smoother_push(s, -5.0, &in[3], &got), ROT_OK);
    ck_assert(memcmp(&got, &ref[0], sizeof got) != 0);
    rot_quat u = in[3];
    ck_assert_int_eq(rot_quat_normalize(&u, &u), ROT_OK);
    ck_assert_double_lt(rot_quat_distance(&u, &got), 1e-15);
    rot_exp_smoother_free(s);
}
END_TEST

/* rot_pose_smooth_exp(...) gives st with out untouched and in unchanged. */
static void expect_pose_error(const double *t, const rot_pose *in, size_t n, double tau,
                              const rot_vec3 *c, const rot_exp_options *opt, rot_status st)
{
    rot_pose out[8], in_copy[8];
    memcpy(in_copy, in, n * sizeof *in);
    sent(out, sizeof out);
    ck_assert_int_eq(rot_pose_smooth_exp(t, in, n, tau, c, opt, out), st);
    ck_assert(is_sent(out, sizeof out));
    ck_assert(memcmp(in_copy, in, n * sizeof *in) == 0);
}

START_TEST(test_pose_errors)
{
    double t[4] = {0.0, 0.1, 0.2, 0.3};
    rot_pose in[4];
    for (int k = 0; k < 4; k++) {
        in[k].q = rz(0.1 * k);
        in[k].t = V(k, 1, 2);
    }
    rot_vec3 c = V(1, 0, 0);
    rot_pose out[4];
    sent(out, sizeof out);
    ck_assert_int_eq(rot_pose_smooth_exp(NULL, in, 4, 1.0, NULL, NULL, out), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smooth_exp(t, NULL, 4, 1.0, NULL, NULL, out), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smooth_exp(t, in, 4, 1.0, NULL, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smooth_exp(t, in, 0, 1.0, NULL, NULL, out), ROT_EINVAL);
    ck_assert(is_sent(out, sizeof out));
    rot_exp_options z;
    memset(&z, 0, sizeof z);
    expect_pose_error(t, in, 4, 1.0, &c, &z, ROT_ENOTINIT);
    rot_exp_options b = ROT_EXP_OPTIONS_INIT;
    b.mode = (rot_exp_mode)2;
    expect_pose_error(t, in, 4, 1.0, &c, &b, ROT_EINVAL);
    expect_pose_error(t, in, 4, 0.0, &c, NULL, ROT_EDOM);
    double dec[4] = {0.0, 0.2, 0.1, 0.3};
    expect_pose_error(dec, in, 4, 1.0, &c, NULL, ROT_EDOM);
    for (int k = 0; k < 4; k++)
        for (int i = 0; i < 3; i++)
            for (int bb = 0; bb < 3; bb++) {
                rot_pose pb[4];
                memcpy(pb, in, sizeof in);
                *vc(&pb[k].t, i) = BAD[bb];
                expect_pose_error(t, pb, 4, 1.0, NULL, NULL, ROT_EDOM);
                memcpy(pb, in, sizeof in);
                *qc(&pb[k].q, i) = BAD[bb];
                expect_pose_error(t, pb, 4, 1.0, NULL, NULL, ROT_EDOM);
                rot_vec3 cb = c;
                *vc(&cb, i) = BAD[bb];
                expect_pose_error(t, in, 4, 1.0, &cb, NULL, ROT_EDOM);
            }
    /* a body point whose world position overflows */
    rot_pose big[4];
    memcpy(big, in, sizeof in);
    big[2].t = V(1.5e308, 0, 0);
    rot_vec3 cbig = V(1.5e308, 0, 0);
    expect_pose_error(t, big, 4, 1.0, &cbig, NULL, ROT_EDOM);
    /* partial overlap */
    rot_pose buf[5];
    memcpy(buf, in, sizeof in);
    buf[4] = in[0];
    ck_assert_int_eq(rot_pose_smooth_exp(t, buf, 4, 1.0, NULL, NULL, buf + 1), ROT_EINVAL);
    ck_assert(memcmp(buf, in, sizeof in) == 0);
}
END_TEST

/* ---- options ----------------------------------------------------------------- */

START_TEST(test_options_scheme)
{
    static const rot_exp_options init = ROT_EXP_OPTIONS_INIT;
    rot_exp_options o;
    memset(&o, 0xab, sizeof o);
    ck_assert_int_eq(rot_exp_options_init(&o, ROT_EXP_OPTIONS_VERSION), ROT_OK);
    ck_assert(memcmp(&o, &init, sizeof o) == 0);
    ck_assert_uint_eq(o.version, ROT_EXP_OPTIONS_VERSION);
    ck_assert_int_eq(o.mode, ROT_EXP_ZERO_PHASE);
    ck_assert_double_eq(o.max_gap, 0.0);
    ck_assert_int_eq(rot_exp_options_init(NULL, ROT_EXP_OPTIONS_VERSION), ROT_EINVAL);
    unsigned char buf[sizeof(rot_exp_options) + 64];
    memset(buf, 0x5c, sizeof buf);
    ck_assert_int_eq(rot_exp_options_init((rot_exp_options *)(void *)buf, 0), ROT_EINVAL);
    ck_assert_int_eq(
        rot_exp_options_init((rot_exp_options *)(void *)buf, ROT_EXP_OPTIONS_VERSION + 1),
        ROT_EINVAL);
    for (size_t i = 0; i < sizeof buf; i++)
        ck_assert_uint_eq(buf[i], 0x5c);
    ck_assert_int_eq(rot_exp_options_init((rot_exp_options *)(void *)buf, ROT_EXP_OPTIONS_VERSION),
                     ROT_OK);
    /* version 1 is the whole struct: nothing written past it */
    for (size_t i = sizeof(rot_exp_options); i < sizeof buf; i++)
        ck_assert_uint_eq(buf[i], 0x5c);
    ck_assert(memcmp(buf, &init, sizeof init) == 0);
    /* the mode values and their count */
    ck_assert_int_eq(ROT_EXP_ZERO_PHASE, 0);
    ck_assert_int_eq(ROT_EXP_CAUSAL, 1);
    ck_assert_int_eq(ROT_EXP_MODE_COUNT, 2);
    /* NULL options, the macro's struct and _init's give the same bits (the
     * default mode is ZERO_PHASE, which differs from CAUSAL) */
    enum { N = 200 };
    double t[N];
    rot_quat in[N], a[N], b[N], c[N];
    t_rng r = {71};
    uneven_times(&r, 0.01, N, 0, t);
    random_path(&r, N, 0.1, in);
    rot_exp_options d = ROT_EXP_OPTIONS_INIT;
    ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.1, NULL, a), ROT_OK);
    ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.1, &d, b), ROT_OK);
    ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.1, &o, c), ROT_OK);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    ck_assert(memcmp(a, c, sizeof a) == 0);
    d.mode = ROT_EXP_CAUSAL;
    ck_assert_int_eq(rot_smooth_exp(t, in, N, 0.1, &d, b), ROT_OK);
    ck_assert(memcmp(a, b, sizeof a) != 0);
}
END_TEST

static Suite *smooth_exp_suite(void)
{
    Suite *s = suite_create("smooth_exp");
    ADD_CASE(s, test_single_axis_iir);
    ADD_CASE(s, test_steady_turn_lag);
    ADD_CASE(s, test_stream_equals_batch);
    ADD_CASE(s, test_duplicates_leave_filter);
    ADD_CASE(s, test_gaps_restart);
    ADD_CASE(s, test_gain_extremes);
    ADD_CASE(s, test_sign_invariance);
    ADD_CASE(s, test_in_place);
    ADD_CASE(s, test_pose_positions_iir);
    ADD_CASE(s, test_exp_errors);
    ADD_CASE_T(s, test_exp_huge_n, 60);
    ADD_CASE(s, test_stream_errors);
    ADD_CASE(s, test_pose_errors);
    ADD_CASE(s, test_options_scheme);
    return s;
}

int main(void)
{
    return t_run_suite(smooth_exp_suite());
}
