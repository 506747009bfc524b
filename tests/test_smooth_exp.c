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

#include "numerics.h"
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
        /* a = 1 exactly: the step gives the sample as the filter takes it
         * (a one-sample call) bit for bit */
        rot_quat u;
        ck_assert_int_eq(rot_smooth_exp(t + k, in + k, 1, 1e-3, &o, &u), ROT_OK);
        ck_assert(memcmp(&u, &out[k], sizeof u) == 0);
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

/* ---- the step: slerp weights of close rotations, and the step's error ------ */

/* rot_i_slerp_near_weights(m, t) against mpmath (40 digits): m, t, then
 * w_a = sin((1 - t) W)/sin W and w_b = sin(t W)/sin W with
 * W = 2 asin(sqrt(m)/2) (at m = 0: 1 - t and t), each as the double
 * nearest the exact value and the double nearest the rest (hi, lo), so
 * the error is measured against the exact value. Generated by
 *   from mpmath import mp, mpf, sin, asin, sqrt; mp.dps = 40
 *   ms = [0.0, 2.0**-60, 1e-12, 1e-8, 1e-5, 3e-4, 0.002, 0.0078125, 0.015,
 *         0.0234375, 0.03, 0.03125]
 *   ts = [0.0, 2.0**-30, 1e-6, 0.01, 0.1, 0.25, 0.5, 0.7, 0.9, 0.999,
 *         1.0 - 2.0**-30, 1.0]
 *   for m in ms: for t in ts: M, T = mpf(m), mpf(t); W = 2*asin(sqrt(M)/2)
 *     wa, wb = (sin((1-T)*W)/sin(W), sin(T*W)/sin(W)) if m else (1-T, T)
 *     print m, t, float(wa), float(wa - float(wa)), float(wb), ... (repr) */
static const double near_weights_ref[][6] = {
    {0.0, 0.0, 1.0, 0.0, 0.0, 0.0},
    {0.0, 9.313225746154785e-10, 0.9999999990686774, 0.0, 9.313225746154785e-10, 0.0},
    {0.0, 1e-06, 0.999999, 2.875570976809943e-17, 1e-06, 0.0},
    {0.0, 0.01, 0.99, 8.673617379884035e-18, 0.01, 0.0},
    {0.0, 0.1, 0.9, -2.7755575615628914e-17, 0.1, 0.0},
    {0.0, 0.25, 0.75, 0.0, 0.25, 0.0},
    {0.0, 0.5, 0.5, 0.0, 0.5, 0.0},
    {0.0, 0.7, 0.30000000000000004, 0.0, 0.7, 0.0},
    {0.0, 0.9, 0.09999999999999998, 0.0, 0.9, 0.0},
    {0.0, 0.999, 0.0010000000000000009, 0.0, 0.999, 0.0},
    {0.0, 0.9999999990686774, 9.313225746154785e-10, 0.0, 0.9999999990686774, 0.0},
    {0.0, 1.0, 0.0, 0.0, 1.0, 0.0},
    {8.673617379884035e-19, 0.0, 1.0, 0.0, 0.0, 0.0},
    {8.673617379884035e-19, 9.313225746154785e-10, 0.9999999990686774, 2.6926452193927668e-28, 9.313225746154785e-10, 1.3463226115771934e-28},
    {8.673617379884035e-19, 1e-06, 0.999999, 2.8755710057219576e-17, 1e-06, 1.4456028966458936e-25},
    {8.673617379884035e-19, 0.01, 0.99, 8.67646536215072e-18, 0.01, 1.4454583363576745e-21},
    {8.673617379884035e-19, 0.1, 0.9, -2.7730855806096243e-17, 0.1, 1.431146867680866e-20},
    {8.673617379884035e-19, 0.25, 0.75, 4.743384504624082e-20, 0.25, 3.3881317890172014e-20},
    {8.673617379884035e-19, 0.5, 0.5, 5.421010862427522e-20, 0.5, 5.421010862427522e-20},
    {8.673617379884035e-19, 0.7, 0.30000000000000004, 3.9464959078472366e-20, 0.7, 5.1608023410310015e-20},
    {8.673617379884035e-19, 0.9, 0.09999999999999998, 1.4311468676808656e-20, 0.9, 2.4719809532669496e-20},
    {8.673617379884035e-19, 0.999, 0.0010000000000000009, 1.4456014510444438e-22, 0.999, 2.8868704302076354e-22},
    {8.673617379884035e-19, 0.9999999990686774, 9.313225746154785e-10, 1.3463226115771934e-28, 0.9999999990686774, 2.6926452193927668e-28},
    {8.673617379884035e-19, 1.0, 0.0, 0.0, 1.0, 0.0},
    {1e-12, 0.0, 1.0, 0.0, 0.0, 0.0},
    {1e-12, 9.313225746154785e-10, 0.9999999990686774, 3.104408577715252e-22, 9.313225746156338e-10, -8.273090422015252e-26},
    {1e-12, 1e-06, 0.999999, 2.908904260143298e-17, 1.0000000000001666e-06, 1.2934294249730728e-23},
    {1e-12, 0.01, 0.9900000000000033, -3.849545649508979e-17, 0.010000000000001667, -5.692604133783249e-19},
    {1e-12, 0.1, 0.9000000000000284, 5.053499398491015e-17, 0.1000000000000165, -6.897034880967665e-19},
    {1e-12, 0.25, 0.7500000000000547, -4.649511401081913e-17, 0.2500000000000391, -1.735046679782058e-17},
    {1e-12, 0.5, 0.5000000000000625, -5.556286384595733e-18, 0.5000000000000625, -5.556286384595733e-18},
    {1e-12, 0.7, 0.30000000000004556, -1.914400962251842e-17, 0.7000000000000595, -7.954119897946035e-18},
    {1e-12, 0.9, 0.10000000000001648, -6.897034881012536e-19, 0.9000000000000286, -3.2731732861983205e-17},
    {1e-12, 0.999, 0.0010000000000001676, -8.379412823710398e-20, 0.9990000000000003, -2.3340738749671534e-19},
    {1e-12, 0.9999999990686774, 9.313225746156338e-10, -8.273090422015252e-26, 0.9999999990686774, 3.104408577715252e-22},
    {1e-12, 1.0, 0.0, 0.0, 1.0, 0.0},
    {1e-08, 0.0, 1.0, 0.0, 0.0, 0.0},
    {1e-08, 9.313225746154785e-10, 0.9999999990686774, 3.1044085823713993e-18, 9.313225761676827e-10, 8.146960285223605e-26},
    {1e-08, 1e-06, 0.9999990000000033, 3.1414974227625566e-17, 1.0000000016666667e-06, -3.800719571157057e-23},
    {1e-08, 0.01, 0.990000000032835, 5.1747605122390194e-17, 0.010000000016665, 7.916402072205192e-19},
    {1e-08, 0.1, 0.900000000285, -5.088200633029016e-17, 0.100000000165, 5.548016060956618e-19},
    {1e-08, 0.25, 0.750000000546875, 1.120245226071058e-17, 0.250000000390625, 2.395973678829753e-17},
    {1e-08, 0.5, 0.500000000625, -5.054085685891348e-17, 0.500000000625, -5.054085685891348e-17},
    {1e-08, 0.7, 0.300000000455, 1.875380749210939e-17, 0.700000000595, -4.818629569510706e-17},
    {1e-08, 0.9, 0.10000000016499998, 5.548015612241477e-19, 0.900000000285, -2.3126430780812035e-17},
    {1e-08, 0.999, 0.001000000001666666, -6.651047833270269e-20, 0.9990000000033283, -2.6005279245908304e-18},
    {1e-08, 0.9999999990686774, 9.313225761676827e-10, 8.146960285223605e-26, 0.9999999990686774, 3.1044085823713993e-18},
    {1e-08, 1.0, 0.0, 0.0, 1.0, 0.0},
    {1e-05, 0.0, 1.0, 0.0, 0.0, 0.0},
    {1e-05, 9.313225746154785e-10, 0.9999999990686805, -4.211234613912475e-18, 9.31324126822874e-10, -3.773222398235818e-27},
    {1e-05, 1e-06, 0.9999990000033333, 2.8479915555377274e-17, 1.00000166667e-06, 6.397747769585122e-24},
    {1e-05, 0.01, 0.9900000328350496, 1.9784821497982572e-17, 0.01000001666503333, 2.3290747761256044e-19},
    {1e-05, 0.1, 0.9000002850004546, -2.1453010177922662e-17, 0.10000016500032918, -1.8401980327387836e-18},
    {1e-05, 0.25, 0.75000054687594, -3.408136160986619e-17, 0.25000039062576906, -1.985127206968e-17},
    {1e-05, 0.5, 0.5000006250011719, -5.0322258496744123e-17, 0.5000006250011719, -5.0322258496744123e-17},
    {1e-05, 0.7, 0.30000045500088957, 5.891559702651226e-18, 0.7000005950010442, 1.47204732437851e-17},
    {1e-05, 0.9, 0.10000016500032916, -1.8402429043417566e-18, 0.9000002850004546, 6.30249928680507e-18},
    {1e-05, 0.999, 0.0010000016666683342, 4.396294438317731e-20, 0.99900000332834, -5.217571864869334e-17},
    {1e-05, 0.9999999990686774, 9.31324126822874e-10, -3.773222398235818e-27, 0.9999999990686805, -4.211234613912475e-18},
    {1e-05, 1.0, 0.0, 0.0, 1.0, 0.0},
    {0.0003, 0.0, 1.0, 0.0, 0.0, 0.0},
    {0.0003, 9.313225746154785e-10, 0.9999999990687706, -1.1263243526617657e-17, 9.313691435383566e-10, 3.3409086526293285e-27},
    {0.0003, 1e-06, 0.9999990001000043, 4.0865335392659294e-17, 1.0000500030001927e-06, 1.0535605534995449e-22},
    {0.0003, 0.01, 0.9900009850946239, -2.0806036864744862e-17, 0.01000049997999818, -6.078461648977242e-19},
    {0.0003, 0.1, 0.9000085504091414, 2.3635647195687182e-17, 0.10000495029627653, 4.459722227096174e-18},
    {0.0003, 0.25, 0.7500164070959983, -8.624409503923307e-18, 0.25001171944218287, -6.576857585581741e-18},
    {0.0003, 0.5, 0.5000187510547535, -4.0765677943326834e-17, 0.5000187510547535, -4.0765677943326834e-17},
    {0.0003, 0.7, 0.3000136508006235, 2.149770255797346e-17, 0.7000178509398596, 9.761772360291263e-18},
    {0.0003, 0.9, 0.1000049502962765, 4.4583760015190475e-18, 0.9000085504091414, 5.138923818628667e-17},
    {0.0003, 0.999, 0.00100005000295019, 6.175556131591099e-20, 0.9990000998545465, -1.702135289666404e-17},
    {0.0003, 0.9999999990686774, 9.313691435383566e-10, 3.3409086526293285e-27, 0.9999999990687706, -1.1263243526617657e-17},
    {0.0003, 1.0, 0.0, 0.0, 1.0, 0.0},
    {0.002, 0.0, 1.0, 0.0, 0.0, 0.0},
    {0.002, 9.313225746154785e-10, 0.9999999990692985, 9.291069912363911e-18, 9.31633139703269e-10, 9.527298830449264e-26},
    {0.002, 1e-06, 0.9999990006668658, -1.3336994749055055e-17, 1.0003334667238346e-06, -3.027296616461069e-23},
    {0.002, 0.01, 0.990006568983926, -9.543913310219918e-18, 0.010003334333738276, -6.892218938885948e-19},
    {0.002, 0.1, 0.9000570181900943, 4.229848820471567e-17, 0.10003301317263924, 1.434155443463226e-19},
    {0.002, 0.25, 0.750109412612769, -4.573752567401499e-17, 0.25007815577481657, 2.1166890444841924e-17},
    {0.002, 0.5, 0.5001250468945398, -4.985833332229372e-17, 0.5001250468945398, -4.985833332229372e-17},
    {0.002, 0.7, 0.30009103559610323, 9.522777651887371e-19, 0.7001190417859336, -7.697709784619871e-18},
    {0.002, 0.9, 0.10003301317263921, 1.3443767761355241e-19, 0.9000570181900944, -4.0981473306874756e-17},
    {0.002, 0.999, 0.0010003334663903358, -6.52058737024934e-20, 0.9990006658669094, -4.389048878928869e-17},
    {0.002, 0.9999999990686774, 9.31633139703269e-10, 9.527298830449264e-26, 0.9999999990692985, 9.291069912363911e-18},
    {0.002, 1.0, 0.0, 0.0, 1.0, 0.0},
    {0.0078125, 0.0, 1.0, 0.0, 0.0, 0.0},
    {0.0078125, 9.313225746154785e-10, 0.9999999990711056, -3.168560546835905e-18, 9.325371321760537e-10, 5.21557315797886e-26},
    {0.0078125, 1e-06, 0.9999990026072191, -1.412495158525356e-17, 1.0013041212504438e-06, -9.062375571126766e-23},
    {0.0078125, 0.01, 0.9900256826497138, 8.053512788640258e-18, 0.010013039907873392, 6.139981370062736e-20},
    {0.0078125, 0.1, 0.900222934123938, 2.859435555297279e-17, 0.10012910749903485, -6.88612715219051e-18},
    {0.0078125, 0.25, 0.7504278206903666, -4.215632765649237e-17, 0.2503056459495259, 7.426514427377933e-18},
    {0.0078125, 0.5, 0.5004889976718836, -4.923850731867278e-17, 0.5004889976718836, -4.923850731867278e-17},
    {0.0078125, 0.7, 0.30035601257435196, -1.022501026922312e-17, 0.7004654821049526, 7.601970312932998e-18},
    {0.0078125, 0.9, 0.10012910749903482, -6.921237471624144e-18, 0.9002229341239381, -5.4724120448736084e-17},
    {0.0078125, 0.999, 0.0010013041199458147, 9.11783491594566e-20, 0.999002603315477, -2.478241911106561e-17},
    {0.0078125, 0.9999999990686774, 9.325371321760537e-10, 5.21557315797886e-26, 0.9999999990711056, -3.168560546835905e-18},
    {0.0078125, 1.0, 0.0, 0.0, 1.0, 0.0},
    {0.015, 0.0, 1.0, 0.0, 0.0, 0.0},
    {0.015, 9.313225746154785e-10, 0.9999999990733446, -3.5276167090067454e-17, 9.336578884979477e-10, -9.746912877457685e-26},
    {0.015, 1e-06, 0.9999990050112747, 3.4480896477613464e-17, 1.0025075241877723e-06, 5.294789073367483e-23},
    {0.015, 0.01, 0.9900493643737379, 5.0770997493952015e-17, 0.01002507273247001, 8.650687959027314e-19},
    {0.015, 0.1, 0.9004285257949205, -5.472626942663792e-17, 0.10024824302969426, -1.266373896592327e-18},
    {0.015, 0.25, 0.7508224337616575, 1.4086188672840828e-17, 0.25058767338828586, -2.3320444658556576e-17},
    {0.015, 0.5, 0.5009401449856243, -1.1916334287647916e-17, 0.5009401449856243, -1.1916334287647916e-17},
    {0.015, 0.7, 0.3006845078212722, 9.575618450561067e-19, 0.7008948566702219, 8.569470564337596e-18},
    {0.015, 0.9, 0.10024824302969423, -1.3338821981011888e-18, 0.9004285257949205, -2.7070174172851143e-17},
    {0.015, 0.999, 0.001002507521678368, -9.812711157968832e-20, 0.9990050037753404, 2.844890716116091e-17},
    {0.015, 0.9999999990686774, 9.336578884979477e-10, -9.746912877457685e-26, 0.9999999990733446, -3.5276167090067454e-17},
    {0.015, 1.0, 0.0, 0.0, 1.0, 0.0},
    {0.0234375, 0.0, 1.0, 0.0, 0.0, 0.0},
    {0.0234375, 9.313225746154785e-10, 0.999999999075979, 4.8131258533424463e-17, 9.349776925424654e-10, 1.6500478949051726e-26},
    {0.0234375, 1e-06, 0.9999990078400773, -4.0679018184419506e-17, 1.003924652989854e-06, 2.0504122286826797e-23},
    {0.0234375, 0.01, 0.990077230602823, -4.719034582049938e-17, 0.010039242600635002, 6.944197748454353e-19},
    {0.0234375, 0.1, 0.9006704772740981, -1.0153910370760522e-17, 0.10038853608108286, 1.4928382891280142e-18},
    {0.0234375, 0.25, 0.7512869259672038, 2.3806498393124846e-17, 0.2509197730021942, 2.4749558281451435e-17},
    {0.0234375, 0.5, 0.5014713126457782, -1.7989775610941187e-17, 0.5014713126457782, -1.7989775610941187e-17},
    {0.0234375, 0.7, 0.301071316978457, 1.1759941004557906e-17, 0.7014002947275652, -1.9212303427561758e-17},
    {0.0234375, 0.9, 0.10038853608108284, 1.3871789918308753e-18, 0.9006704772740981, 1.7446002728333475e-17},
    {0.0234375, 0.999, 0.0010039246490605948, 1.0405637376452373e-19, 0.9990078283512106, 2.4465302895194176e-17},
    {0.0234375, 0.9999999990686774, 9.349776925424654e-10, 1.6500478949051726e-26, 0.999999999075979, 4.8131258533424463e-17},
    {0.0234375, 1.0, 0.0, 0.0, 1.0, 0.0},
    {0.03, 0.0, 1.0, 0.0, 0.0, 0.0},
    {0.03, 9.313225746154785e-10, 0.9999999990780328, -2.9100757337311034e-17, 9.360073079836411e-10, -9.645831610732942e-26},
    {0.03, 1e-06, 0.9999990100452437, 3.77590300165258e-18, 1.0050301941516794e-06, -6.479283286129475e-24},
    {0.03, 0.01, 0.9900989537851073, -4.585595641309123e-17, 0.01005029690375326, -5.304955067155871e-19},
    {0.03, 0.1, 0.9008591152608582, 5.2817309305387307e-17, 0.10049798172658077, 6.556104971733697e-18},
    {0.03, 0.25, 0.7516491357862262, -2.7061591184798707e-17, 0.2511788408677869, 5.743591191687656e-19},
    {0.03, 0.5, 0.5018856132284956, 3.138614391671333e-17, 0.5018856132284956, 3.138614391671333e-17},
    {0.03, 0.7, 0.3013730570157927, -8.97085069817651e-19, 0.7017944555232314, 2.692301554156805e-17},
    {0.03, 0.9, 0.10049798172658074, 6.420683713938521e-18, 0.9008591152608583, -3.0648889690638174e-17},
    {0.03, 0.999, 0.001005030189113921, 5.722233715726647e-20, 0.999010030226072, 5.506845688719177e-17},
    {0.03, 0.9999999990686774, 9.360073079836411e-10, -9.645831610732942e-26, 0.9999999990780328, -2.9100757337311034e-17},
    {0.03, 1.0, 0.0, 0.0, 1.0, 0.0},
    {0.03125, 0.0, 1.0, 0.0, 0.0, 0.0},
    {0.03125, 9.313225746154785e-10, 0.9999999990784244, 4.2997626251033566e-17, 9.36203733947096e-10, 4.594373007537847e-26},
    {0.03125, 1e-06, 0.9999990104657717, 9.647740592144871e-18, 1.0052411049239602e-06, 1.0530655918425839e-22},
    {0.03125, 0.01, 0.9901030964550643, -5.814337869348787e-18, 0.010052405799918172, -3.2037987996204535e-19},
    {0.03125, 0.1, 0.9008950914399954, -2.353363197524779e-17, 0.10051886125232405, 6.8963437496795606e-18},
    {0.03125, 0.25, 0.7517182215046884, -1.2090622072560624e-17, 0.25122826360034584, 1.274868814333929e-17},
    {0.03125, 0.5, 0.5019646441105269, -3.462271830923801e-17, 0.5019646441105269, -3.462271830923801e-17},
    {0.03125, 0.7, 0.30143061975669955, 2.0387017378395133e-17, 0.7018696375165315, 5.372528786738623e-17},
    {0.03125, 0.9, 0.10051886125232402, 6.755244690396703e-18, 0.9008950914399954, 4.014115611924778e-18},
    {0.03125, 0.999, 0.0010052410996746442, -1.2730557107582811e-20, 0.9990104501266474, -4.307619606552604e-17},
    {0.03125, 0.9999999990686774, 9.36203733947096e-10, 4.594373007537847e-26, 0.9999999990784244, 4.2997626251033566e-17},
    {0.03125, 1.0, 0.0, 0.0, 1.0, 0.0},
};

/* |got - (hi + lo)| / |hi + lo| in units of DBL_EPSILON (0 for an exact 0). */
static double rel_eps(double got, double hi, double lo)
{
    if (hi == 0.0)
        return got == 0.0 ? 0.0 : (double)INFINITY;
    return fabs((got - hi) - lo) / (fabs(hi) * DBL_EPSILON);
}

START_TEST(test_near_weights_mpmath)
{
    double worst_a = 0.0, worst_b = 0.0;
    size_t rows = sizeof near_weights_ref / sizeof near_weights_ref[0];
    for (size_t i = 0; i < rows; i++) {
        const double *r = near_weights_ref[i];
        ck_assert_double_le(r[0], ROT_I_SLERP_NEAR_M);
        double wa = -1.0, wb = -1.0;
        rot_i_slerp_near_weights(r[0], r[1], &wa, &wb);
        worst_a = fmax(worst_a, rel_eps(wa, r[2], r[3]));
        worst_b = fmax(worst_b, rel_eps(wb, r[4], r[5]));
        if (r[1] == 0.0) { /* the ends exactly */
            ck_assert(wa == 1.0 && wb == 0.0);
        } else if (r[1] == 1.0) {
            ck_assert(wa == 0.0 && wb == 1.0);
        }
    }
    ck_assert_uint_eq(rows, 144);
    /* measured 1.03 and 0.63: the series' truncation (4.2e-18 relative,
     * 0.02 eps) is far below the rounding of the sums */
    ck_assert_msg(worst_a <= 2.0 && worst_b <= 2.0, "w_a %g eps, w_b %g eps", worst_a, worst_b);
}
END_TEST

/* The same over the whole range at random (m, t), against an independent
 * long-double transcription of the sine weights. */
START_TEST(test_near_weights_dense)
{
    if (LDBL_MANT_DIG < 64) /* the reference needs more digits than a double */
        return;
    t_rng r = {81};
    double worst_a = 0.0, worst_b = 0.0;
    for (int i = 0; i < 200000; i++) {
        double m = ROT_I_SLERP_NEAR_M * t_rng_uniform(&r);
        if (i % 3 == 0) /* small angles too */
            m *= pow(2.0, -60.0 * t_rng_uniform(&r));
        double t = t_rng_uniform(&r);
        if (i % 7 == 0)
            t = i % 2 ? pow(2.0, -40.0 * t_rng_uniform(&r)) : 1.0 - pow(2.0, -40.0 * t);
        double wa, wb;
        rot_i_slerp_near_weights(m, t, &wa, &wb);
        long double W = 2.0L * asinl(sqrtl((long double)m) / 2.0L), sw = sinl(W);
        long double tl = (long double)t;
        long double ra = m > 0.0 ? sinl((1.0L - tl) * W) / sw : 1.0L - tl;
        long double rb = m > 0.0 ? sinl(tl * W) / sw : tl;
        if (t < 1.0)
            worst_a = fmax(worst_a, (double)(fabsl((long double)wa - ra) / ra) / DBL_EPSILON);
        if (t > 0.0)
            worst_b = fmax(worst_b, (double)(fabsl((long double)wb - rb) / rb) / DBL_EPSILON);
    }
    /* measured 1.45 and 1.44 */
    ck_assert_msg(worst_a <= 2.0 && worst_b <= 2.0, "w_a %g eps, w_b %g eps", worst_a, worst_b);
}
END_TEST

/* The long-double slerp of unit f, u at a along the shortest path, with
 * the canonical sign (Shoemake's sine weights, W = 2 atan2(|u - f|, |u + f|)
 * on the inputs normalised in long double). */
static void slerp_ref(rot_quat f, rot_quat u, double a, long double o[4])
{
    long double fv[4] = {(long double)f.x, (long double)f.y, (long double)f.z,
                         (long double)f.w};
    long double uv[4] = {(long double)u.x, (long double)u.y, (long double)u.z,
                         (long double)u.w};
    long double nf = 0, nu = 0, dot = 0;
    for (int i = 0; i < 4; i++) {
        nf += fv[i] * fv[i];
        nu += uv[i] * uv[i];
    }
    nf = sqrtl(nf);
    nu = sqrtl(nu);
    for (int i = 0; i < 4; i++) {
        fv[i] /= nf;
        uv[i] /= nu;
        dot += fv[i] * uv[i];
    }
    long double sg = dot < 0 ? -1.0L : 1.0L, nd = 0, ns = 0;
    for (int i = 0; i < 4; i++) {
        uv[i] *= sg;
        nd += (uv[i] - fv[i]) * (uv[i] - fv[i]);
        ns += (uv[i] + fv[i]) * (uv[i] + fv[i]);
    }
    long double W = 2.0L * atan2l(sqrtl(nd), sqrtl(ns)), sw = sinl(W);
    long double al = (long double)a;
    long double wa = W > 0 ? sinl((1.0L - al) * W) / sw : 1.0L - al;
    long double wb = W > 0 ? sinl(al * W) / sw : al;
    for (int i = 0; i < 4; i++)
        o[i] = wa * fv[i] + wb * uv[i];
    if (o[3] < 0)
        for (int i = 0; i < 4; i++)
            o[i] = -o[i];
}

/* One step of the filter through rot_smooth_exp on two samples (CAUSAL:
 * out[1] = slerp(out[0], unit(in[1]), a)) against the long-double slerp,
 * at angles between state and sample on both sides of the switch to
 * rot_slerp (m = |u - f|^2 = 1/32, a rotation of 0.354 rad) and at gains
 * from 1e-9 to 1. */
START_TEST(test_step_accuracy)
{
    if (LDBL_MANT_DIG < 64) /* the reference needs more digits than a double */
        return;
    t_rng r = {91};
    double worst[2] = {0.0, 0.0}, worst_norm = 0.0;
    int count[2] = {0, 0};
    const double theta_switch = 4.0 * asin(sqrt(ROT_I_SLERP_NEAR_M) / 2.0);
    for (int i = 0; i < 20000; i++) {
        rot_quat f0 = t_rng_quat(&r);
        double theta = i % 2 ? theta_switch * (1.0 + 0.02 * (2 * t_rng_uniform(&r) - 1))
                             : 0.7 * t_rng_uniform(&r);
        if (i % 5 == 0)
            theta *= pow(10.0, -8.0 * t_rng_uniform(&r));
        rot_vec3 n = V(t_rng_normal(&r), t_rng_normal(&r), t_rng_normal(&r));
        double nn = t_vnorm(&n);
        rot_vec3 v = V(theta * n.x / nn, theta * n.y / nn, theta * n.z / nn);
        rot_quat d;
        rot_quat_from_rotvec(&v, &d);
        rot_quat u0 = qmulq(f0, d);
        rot_quat in[2] = {qscale(f0, t_rng_uniform(&r) < 0.5 ? -1.3 : 0.8),
                          qscale(u0, t_rng_uniform(&r) < 0.5 ? -0.6 : 1.1)};
        double t[2] = {0.0, 1.0};
        double tau = pow(10.0, -0.3 + 9.3 * t_rng_uniform(&r));
        rot_exp_options o = exp_opt(ROT_EXP_CAUSAL, 0.0);
        rot_quat out[2], f, u;
        ck_assert_int_eq(rot_smooth_exp(t, in, 2, tau, &o, out), ROT_OK);
        ck_assert_int_eq(rot_smooth_exp(t, in, 1, tau, &o, &f), ROT_OK);
        ck_assert_int_eq(rot_smooth_exp(t + 1, in + 1, 1, tau, &o, &u), ROT_OK);
        ck_assert(memcmp(&f, &out[0], sizeof f) == 0);
        double a = -expm1(-(t[1] - t[0]) / tau);
        long double ref[4];
        slerp_ref(f, u, a, ref);
        double got[4] = {out[1].x, out[1].y, out[1].z, out[1].w}, e = 0.0;
        for (int c = 0; c < 4; c++)
            e = fmax(e, (double)fabsl((long double)got[c] - ref[c]));
        double ux = u.x - f.x, uy = u.y - f.y, uz = u.z - f.z, uw = u.w - f.w;
        int near = (ux * ux + uy * uy) + (uz * uz + uw * uw) <= ROT_I_SLERP_NEAR_M;
        worst[near] = fmax(worst[near], e / DBL_EPSILON);
        count[near]++;
        worst_norm = fmax(worst_norm, fabs(rot_quat_norm(&out[1]) - 1.0) / DBL_EPSILON);
        ck_assert(canonical(out[1]));
    }
    ck_assert_int_gt(count[0], 5000);
    ck_assert_int_gt(count[1], 5000);
    /* measured: 0.89 eps (the series) and 0.98 eps (rot_slerp) in the
     * largest component error, 1 eps in the norm; rot_slerp itself gives
     * 0.93 eps on the close pairs */
    ck_assert_msg(worst[1] <= 1.5 && worst[0] <= 1.5, "close %g eps, far %g eps", worst[1],
                  worst[0]);
    ck_assert_double_le(worst_norm, 2.0);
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
    ADD_CASE(s, test_near_weights_mpmath);
    ADD_CASE(s, test_near_weights_dense);
    ADD_CASE(s, test_step_accuracy);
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
