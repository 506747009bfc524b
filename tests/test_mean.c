/* test_mean.c -- rot_mean / rot_mean_ex: closed forms (rotations about one
 * axis, symmetric sets), mpmath references (tests/gen_mean_refs.py ->
 * tests/data/mean_refs.txt), degenerate inputs, properties (shuffle, sign,
 * one element), argument errors, and the Gramkow (2001) accuracy check. */
#include "testutil.h"

#include "internal.h"
#include "simd/dispatch.h"

#include "testutil_case.h"

static const rot_mean_method ALL[4] = {ROT_MEAN_KARCHER, ROT_MEAN_QUAT, ROT_MEAN_SVD,
                                       ROT_MEAN_MEDIAN};

static rot_quat qaxis(double x, double y, double z, double angle)
{
    rot_vec3 a = {x, y, z};
    rot_quat q;
    ck_assert_int_eq(rot_quat_from_axis_angle(&a, angle, &q), ROT_OK);
    return q;
}

static rot_quat rz(double a)
{
    return rot_i_quat(0.0, 0.0, sin(0.5 * a), cos(0.5 * a));
}

static rot_quat qmul(rot_quat a, rot_quat b)
{
    rot_quat o;
    rot_quat_mul(&a, &b, &o);
    return o;
}

static rot_quat qexpv(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    rot_quat o;
    rot_quat_from_rotvec(&v, &o);
    return o;
}

static double qdist(rot_quat a, rot_quat b)
{
    return rot_quat_distance(&a, &b);
}

/* A sample of a cluster: c Exp(v) with v uniform in direction and its angle
 * uniform in [0, radius]. */
static rot_quat cluster_sample(t_rng *r, rot_quat c, double radius)
{
    double x, y, z, nn;
    do {
        x = 2 * t_rng_uniform(r) - 1;
        y = 2 * t_rng_uniform(r) - 1;
        z = 2 * t_rng_uniform(r) - 1;
        nn = sqrt(x * x + y * y + z * z);
    } while (nn < 0.1 || nn > 1.0);
    double a = radius * t_rng_uniform(r) / nn;
    return qmul(c, qexpv(x * a, y * a, z * a));
}

/* ---- rotations about one axis: closed forms ---------------------------- */

/* About one axis, with angles a_k spread less than pi/2 from their mean:
 *   KARCHER = the weighted mean of the angles,
 *   QUAT    = 2 atan2(sum w sin(a/2), sum w cos(a/2)),
 *   SVD     = atan2(sum w sin a, sum w cos a) (Sum Rz(a) = [[C, -S, 0], [S, C,
 *             0], [0, 0, W]], whose nearest rotation is Rz(atan2(S, C))),
 *   MEDIAN  = the weighted median of the angles. */
START_TEST(test_one_axis_closed_forms)
{
    const double a[5] = {-0.4, 0.1, 0.25, 0.7, 1.1};
    const double w[5] = {1.0, 2.0, 0.5, 1.5, 1.0};
    rot_quat q[5];
    double sw = 0, sa = 0, s2 = 0, c2 = 0, s1 = 0, c1 = 0;
    for (int k = 0; k < 5; k++) {
        q[k] = rz(a[k]);
        if (k % 2)
            q[k] = rot_i_qneg(q[k]); /* signs must not matter */
        sw += w[k];
        sa += w[k] * a[k];
        s2 += w[k] * sin(0.5 * a[k]);
        c2 += w[k] * cos(0.5 * a[k]);
        s1 += w[k] * sin(a[k]);
        c1 += w[k] * cos(a[k]);
    }
    rot_quat o;
    ck_assert_int_eq(rot_mean(ROT_MEAN_KARCHER, q, w, 5, &o), ROT_OK);
    rot_quat e = rz(sa / sw);
    ck_assert_double_le(t_quat_diff(&o, &e), 2e-16);
    ck_assert_int_eq(rot_mean(ROT_MEAN_QUAT, q, w, 5, &o), ROT_OK);
    e = rz(2.0 * atan2(s2, c2));
    ck_assert_double_le(t_quat_diff(&o, &e), 2e-16);
    ck_assert_int_eq(rot_mean(ROT_MEAN_SVD, q, w, 5, &o), ROT_OK);
    e = rz(atan2(s1, c1));
    ck_assert_double_le(t_quat_diff(&o, &e), 1e-15);
    /* Weighted median: with weights wm the sample at 0.1 carries 2.5, the
     * others pull with |r| = |3 - 1| = 2 < 2.5 (Vardi-Zhang), so the median
     * is that sample, exactly. */
    const double wm[5] = {1.0, 2.5, 0.5, 1.5, 1.0};
    ck_assert_int_eq(rot_mean(ROT_MEAN_MEDIAN, q, wm, 5, &o), ROT_OK);
    e = rz(0.1);
    ck_assert_double_le(t_quat_diff(&o, &e), 1e-16);
    /* Exactly the (normalised, w >= 0) input sample. */
    rot_quat in1 = q[1];
    if (in1.w < 0)
        in1 = rot_i_qneg(in1);
    ck_assert(memcmp(&o, &in1, sizeof o) == 0 || t_quat_diff(&o, &in1) <= 1e-16);
}
END_TEST

/* Median of an odd number of equal-weight samples on one axis: the middle
 * one, exactly. */
START_TEST(test_median_middle_sample_exact)
{
    rot_quat q[7];
    const double a[7] = {0.9, -0.3, 0.05, 0.4, -0.1, 0.33, 1.2};
    for (int k = 0; k < 7; k++)
        q[k] = qmul(qaxis(1, 2, 3, 0.7), qaxis(0.3, -1, 0.2, a[k]));
    rot_quat o;
    rot_mean_info info;
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_MEDIAN, q, NULL, 7, NULL, &o, &info), ROT_OK);
    /* sorted: -0.3 -0.1 0.05 0.33 0.4 0.9 1.2 -> middle 0.33 = q[5] */
    rot_quat e = q[5];
    rot_quat_normalize(&e, &e);
    if (e.w < 0)
        e = rot_i_qneg(e);
    ck_assert(memcmp(&o, &e, sizeof o) == 0);
    ck_assert_double_eq(info.final_step, 0.0);
}
END_TEST

/* A heavy sample among light ones, the light ones' pull |sum u_k| < its
 * weight (Vardi-Zhang): the heavy sample is the median, exactly. */
START_TEST(test_median_heavy_sample_exact)
{
    rot_quat c = qaxis(-1, 0.5, 2, 2.1);
    /* tangent directions at c, distance 0.4 each; |sum of directions| is
     * computed here: at most 4 < 4.5 */
    const double d[4][3] = {{1, 0, 0}, {0, 1, 0}, {0.6, 0.8, 0}, {0, 0, 1}};
    rot_quat q[5];
    double wts[5] = {1, 1, 1, 1, 4.5};
    double sx = 0, sy = 0, sz = 0;
    for (int k = 0; k < 4; k++) {
        q[k] = qmul(c, qexpv(0.4 * d[k][0], 0.4 * d[k][1], 0.4 * d[k][2]));
        sx += d[k][0];
        sy += d[k][1];
        sz += d[k][2];
    }
    ck_assert_double_lt(sqrt(sx * sx + sy * sy + sz * sz), 4.5);
    q[4] = c;
    rot_quat o;
    ck_assert_int_eq(rot_mean(ROT_MEAN_MEDIAN, q, wts, 5, &o), ROT_OK);
    rot_quat e = c.w < 0 ? rot_i_qneg(c) : c;
    ck_assert(memcmp(&o, &e, sizeof o) == 0);
}
END_TEST

/* A set symmetric about c: c Rx(+-a), c Ry(+-a), c Rz(+-a). Every mean is c
 * by symmetry. */
START_TEST(test_symmetric_set)
{
    rot_quat c = qaxis(0.2, -0.7, 0.4, 2.5);
    const double a = 0.9;
    rot_quat q[6] = {qmul(c, qaxis(1, 0, 0, a)), qmul(c, qaxis(1, 0, 0, -a)),
                     qmul(c, qaxis(0, 1, 0, a)), qmul(c, qaxis(0, 1, 0, -a)),
                     qmul(c, qaxis(0, 0, 1, a)), qmul(c, qaxis(0, 0, 1, -a))};
    for (int m = 0; m < 4; m++) {
        rot_quat o;
        ck_assert_int_eq(rot_mean(ALL[m], q, NULL, 6, &o), ROT_OK);
        ck_assert_double_le(qdist(o, c), 1e-14);
        ck_assert_double_ge(o.w, 0.0);
    }
}
END_TEST

/* ---- mpmath references ---------------------------------------------------- */

START_TEST(test_mpmath_references)
{
    size_t rows = 0;
    double *t = t_read_table(ROT_TEST_DATA "/mean_refs.txt", 7, &rows);
    ck_assert_ptr_nonnull(t);
    ck_assert_uint_gt(rows, 30);
    int checked = 0;
    for (size_t i = 0; i < rows;) {
        int ci = (int)t[7 * i];
        rot_quat q[64];
        double w[64];
        size_t n = 0;
        while (i < rows && (int)t[7 * i] == ci && t[7 * i + 1] < 0) {
            const double *r = t + 7 * i;
            ck_assert_uint_lt(n, 64);
            q[n] = rot_i_quat(r[2], r[3], r[4], r[5]);
            w[n] = r[6];
            n++;
            i++;
        }
        while (i < rows && (int)t[7 * i] == ci && t[7 * i + 1] >= 0) {
            const double *r = t + 7 * i;
            int m = (int)r[1];
            int st = (int)r[6];
            rot_quat o = {9, 9, 9, 9};
            rot_status got = rot_mean(ALL[m], q, w, n, &o);
            if (got != st)
                ck_abort_msg("case %d method %d: status %d, expected %d", ci, m, got, st);
            if (st == ROT_OK) {
                rot_quat e = rot_i_quat(r[2], r[3], r[4], r[5]);
                double d = t_quat_diff(&o, &e);
                /* 40-digit references of the same double inputs: only the
                 * rounding of the sums remains, and for the iterative
                 * methods the documented convergence tolerance (1e-14 rad
                 * still to go, estimated from the contraction). */
                double tol = m == ROT_MEAN_QUAT || m == ROT_MEAN_SVD ? 4e-15 : 1e-14 + 4e-15;
                if (!(d <= tol))
                    ck_abort_msg("case %d method %d: off by %g", ci, m, d);
                ck_assert_double_ge(o.w, 0.0);
            } else {
                ck_assert_double_eq(o.x, 9.0); /* untouched */
            }
            checked++;
            i++;
        }
    }
    ck_assert_int_eq(checked, 24);
    free(t);
}
END_TEST

/* ---- degenerate inputs ----------------------------------------------------- */

static void expect_degenerate(const rot_quat *q, const double *w, size_t n, int mask)
{
    for (int m = 0; m < 4; m++) {
        if (!(mask & (1 << m)))
            continue;
        rot_quat o = {7, 7, 7, 7};
        rot_status st = rot_mean(ALL[m], q, w, n, &o);
        if (st != ROT_EDEGENERATE)
            ck_abort_msg("method %d: status %d, expected ROT_EDEGENERATE", m, st);
        ck_assert_double_eq(o.x, 7.0);
    }
}

START_TEST(test_degenerate_pi_apart)
{
    rot_quat q[2] = {{0, 0, 0, 1}, {1, 0, 0, 0}}; /* I, Rx(pi) */
    expect_degenerate(q, NULL, 2, 0xF);
    rot_quat p[2] = {rz(-0.5 * T_PI), rz(0.5 * T_PI)}; /* pi apart about z */
    expect_degenerate(p, NULL, 2, 0xF);
    /* pi apart about an oblique axis, from a rotated frame */
    rot_quat c = qaxis(1, 1, 0, 0.8);
    rot_quat r[2] = {c, qmul(c, qaxis(0.3, 0.4, 1.2, T_PI))};
    expect_degenerate(r, NULL, 2, 0xF);
}
END_TEST

START_TEST(test_degenerate_three_120)
{
    rot_quat c = qaxis(-0.2, 0.9, 0.1, 1.3);
    rot_quat q[3];
    for (int k = 0; k < 3; k++)
        q[k] = qmul(c, qaxis(0.5, -0.5, 1.0, 2.0 * T_PI * k / 3.0));
    expect_degenerate(q, NULL, 3, 0xF);
    double w[3] = {2, 2, 2};
    expect_degenerate(q, w, 3, 0xF);
}
END_TEST

/* KARCHER from a given start on two samples pi apart converges to a point
 * pi/2 from both: the ball rule refuses it. */
START_TEST(test_degenerate_karcher_ball)
{
    rot_quat q[2] = {rz(-0.5 * T_PI), rz(0.5 * T_PI)};
    rot_quat id = {0, 0, 0, 1}, o = {7, 7, 7, 7};
    rot_mean_options opt;
    ck_assert_int_eq(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
    opt.initial = &id;
    rot_mean_info info = {-1, -1};
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_KARCHER, q, NULL, 2, &opt, &o, &info), ROT_EDEGENERATE);
    ck_assert_double_eq(o.x, 7.0);
    ck_assert_int_ge(info.iterations, 1);
    /* Spread beyond pi/2 of the mean (about one axis: -1, 0, +1.7 rad,
     * mean 0.233, farthest 1.467 < pi/2 is fine; add 2.2 -> 1.93 away). */
    rot_quat p[3] = {rz(-1.0), rz(0.0), rz(1.7)};
    ck_assert_int_eq(rot_mean(ROT_MEAN_KARCHER, p, NULL, 3, &o), ROT_OK);
    ck_assert_double_le(qdist(o, rz(0.7 / 3.0)), 1e-15);
    rot_quat p2[3] = {rz(-1.0), rz(0.0), rz(2.2)};
    ck_assert_int_eq(rot_mean(ROT_MEAN_KARCHER, p2, NULL, 3, &o), ROT_EDEGENERATE);
}
END_TEST

/* The L1 median of two samples of equal weight is every point between them:
 * degenerate. With unequal weights it is the heavier sample. */
START_TEST(test_degenerate_median_two)
{
    rot_quat q[2] = {qaxis(1, 0, 0, 0.2), qaxis(0, 1, 1, 0.9)};
    rot_quat o = {7, 7, 7, 7};
    ck_assert_int_eq(rot_mean(ROT_MEAN_MEDIAN, q, NULL, 2, &o), ROT_EDEGENERATE);
    ck_assert_double_eq(o.x, 7.0);
    double w[2] = {1.0, 1.5};
    ck_assert_int_eq(rot_mean(ROT_MEAN_MEDIAN, q, w, 2, &o), ROT_OK);
    ck_assert_double_le(t_quat_diff(&o, &q[1]), 1e-16);
    /* Four samples on one geodesic with balanced weights: flat. */
    rot_quat p[4] = {rz(0.0), rz(0.2), rz(0.5), rz(0.6)};
    ck_assert_int_eq(rot_mean(ROT_MEAN_MEDIAN, p, NULL, 4, &o), ROT_EDEGENERATE);
}
END_TEST

/* Two samples of equal weight, the iteration stopped on one of them (a
 * few iterations, or a sample as the start): still every point between
 * them is a median, so ROT_EDEGENERATE whichever sample it stops on, at
 * every scale of the samples (CI's fuzz: I and Ry(5.5e-4) with
 * max_iterations 4 gave ROT_OK with either sample, by sign). A sample whose
 * pull balances but from off the geodesic (two others at +-60 degrees of
 * its direction) is the unique median: ROT_OK. */
START_TEST(test_degenerate_median_on_sample)
{
    rot_mean_options opt;
    ck_assert_int_eq(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
    static const double sep[5] = {5.5e-4, 1e-7, 1e-3, 0.3, 2.0};
    for (int si = 0; si < 5; si++)
        for (int it = 1; it <= 8; it++)
            for (int flip = 0; flip < 4; flip++)
                for (int start = 0; start < 3; start++) {
                    rot_quat q[2] = {qaxis(0, 1, 0, 0.0), qaxis(0, 1, 0, sep[si])};
                    if (flip & 1)
                        q[0] = (rot_quat){-q[0].x, -q[0].y, -q[0].z, -q[0].w};
                    if (flip & 2)
                        q[1] = (rot_quat){-3e5 * q[1].x, -3e5 * q[1].y, -3e5 * q[1].z,
                                          -3e5 * q[1].w};
                    opt.max_iterations = it;
                    opt.initial = start == 0 ? NULL : &q[start - 1];
                    rot_quat o = {7, 7, 7, 7};
                    rot_mean_info info;
                    rot_status st = rot_mean_ex(ROT_MEAN_MEDIAN, q, NULL, 2, &opt, &o, &info);
                    ck_assert_msg(st == ROT_EDEGENERATE,
                                  "sep %g max_iter %d flip %d start %d: status %d", sep[si], it,
                                  flip, start, (int)st);
                    ck_assert_double_eq(o.x, 7.0);
                }
    /* balance off the geodesic: unique */
    rot_quat c[3] = {qaxis(0, 0, 1, 0.0), qaxis(cos(1.0471975511965976), sin(1.0471975511965976), 0, 0.4),
                     qaxis(cos(1.0471975511965976), -sin(1.0471975511965976), 0, 0.4)};
    rot_quat o;
    ck_assert_int_eq(rot_mean(ROT_MEAN_MEDIAN, c, NULL, 3, &o), ROT_OK);
    ck_assert_double_le(qdist(o, c[0]), 1e-12);
}
END_TEST

/* The MEDIAN ignores outliers beyond pi/2 as long as most weight is near
 * the estimate; with half the weight far away it is refused. A heavy
 * sample a half turn from two light ones: the median is that sample. */
START_TEST(test_median_majority)
{
    rot_quat q[4] = {rz(0.0), rz(0.1), rz(0.2), qaxis(1, 0, 0, 2.8)};
    rot_quat o;
    ck_assert_int_eq(rot_mean(ROT_MEAN_MEDIAN, q, NULL, 4, &o), ROT_OK);
    double w[4] = {1, 1, 1, 3};
    ck_assert_int_eq(rot_mean(ROT_MEAN_MEDIAN, q, w, 4, &o), ROT_EDEGENERATE);
    /* {2 I, Rx(pi)}: Markley's eigenvector is I; the median is I (the
     * majority), QUAT refuses (the half-turn sample has no sign), KARCHER
     * refuses (two minimisers at Rx(+-pi/3)). */
    rot_quat p[2] = {{0, 0, 0, 1}, {1, 0, 0, 0}};
    double wp[2] = {2, 1};
    rot_quat id = {0, 0, 0, 1};
    ck_assert_int_eq(rot_mean(ROT_MEAN_MEDIAN, p, wp, 2, &o), ROT_OK);
    ck_assert(memcmp(&o, &id, sizeof o) == 0);
    ck_assert_int_eq(rot_mean(ROT_MEAN_QUAT, p, wp, 2, &o), ROT_EDEGENERATE);
    ck_assert_int_eq(rot_mean(ROT_MEAN_KARCHER, p, wp, 2, &o), ROT_EDEGENERATE);
    /* SVD: S = diag(2,2,2) + diag(1,-1,-1) = diag(3,1,1): unique, I. */
    ck_assert_int_eq(rot_mean(ROT_MEAN_SVD, p, wp, 2, &o), ROT_OK);
    ck_assert_double_le(t_quat_diff(&o, &id), 1e-16);
}
END_TEST

/* A median at a data point whose pull nearly balances: a duplicated sample
 * (weight 2) and two samples close to each other about 0.3 and 0.5 rad
 * away. At the duplicate the others pull with |u1 + u2| < 2 (computed here
 * from their logs), so it is the median; plain Weiszfeld crawls towards it
 * (it needed more than 1000 iterations before the accelerations). */
START_TEST(test_median_slow_data_point)
{
    rot_quat q[4] = {{-0.055860346035997321, 0.34632394046273385, 0.12137863251372415,
                      0.92855079428763709},
                     {0.12973155631757427, 0.76092601985834574, 0.051520542193854837,
                      0.63364576012943352},
                     {0.18398025266893031, 0.85908684666000801, 0.026663915571212823,
                      0.47687534233807044},
                     {-0.055860346035997321, 0.34632394046273385, 0.12137863251372415,
                      0.92855079428763709}};
    rot_vec3 pull = {0, 0, 0};
    for (int k = 1; k <= 2; k++) {
        rot_quat c, rel;
        rot_quat_conj(&q[0], &c);
        rot_quat_mul(&c, &q[k], &rel);
        rot_vec3 v;
        rot_quat_to_rotvec(&rel, &v);
        double t = t_vnorm(&v);
        pull.x += v.x / t;
        pull.y += v.y / t;
        pull.z += v.z / t;
    }
    ck_assert_double_lt(t_vnorm(&pull), 2.0);
    rot_quat o, e;
    rot_quat_normalize(&q[0], &e);
    rot_mean_info info;
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_MEDIAN, q, NULL, 4, NULL, &o, &info), ROT_OK);
    ck_assert(memcmp(&o, &e, sizeof o) == 0);
    ck_assert_int_le(info.iterations, 100);
}
END_TEST

/* Random sets, compact or wide, weighted or not, with duplicates: MEDIAN
 * converges within the default cap every time (or reports a degenerate
 * set), and its result is a local minimum of the cost: no small rotation
 * about any axis lowers sum w d. */
START_TEST(test_median_random_sets)
{
    t_rng r = {123};
    int degenerate = 0;
    for (int it = 0; it < 3000; it++) {
        size_t n = 1 + (size_t)(t_rng_uniform(&r) * 12);
        rot_quat q[16];
        double w[16];
        double spread = t_rng_uniform(&r) * 3.0;
        rot_quat c = t_rng_quat(&r);
        for (size_t k = 0; k < n; k++) {
            q[k] = cluster_sample(&r, c, spread);
            if (t_rng_uniform(&r) < 0.1)
                q[k] = q[0];
            w[k] = t_rng_uniform(&r) < 0.2 ? 0.0 : t_rng_uniform(&r);
        }
        w[0] = 0.5;
        const double *wp = (it & 1) ? w : NULL;
        rot_quat o;
        rot_status st = rot_mean(ROT_MEAN_MEDIAN, q, wp, n, &o);
        if (st == ROT_EDEGENERATE) {
            degenerate++;
            continue;
        }
        if (st != ROT_OK)
            ck_abort_msg("set %d: status %d", it, st);
        double f0 = 0.0;
        for (size_t k = 0; k < n; k++)
            f0 += (wp ? w[k] : 1.0) * qdist(o, q[k]);
        const double ax[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
        for (int a = 0; a < 6; a++) {
            rot_quat p = qmul(o, qexpv(1e-5 * ax[a][0], 1e-5 * ax[a][1], 1e-5 * ax[a][2]));
            double f = 0.0;
            for (size_t k = 0; k < n; k++)
                f += (wp ? w[k] : 1.0) * qdist(p, q[k]);
            if (!(f >= f0 - 1e-12 * f0))
                ck_abort_msg("set %d: cost %.17g below the median's %.17g", it, f, f0);
        }
    }
    ck_assert_int_lt(degenerate, 3000 / 4);
}
END_TEST

/* ---- properties -------------------------------------------------------------- */

START_TEST(test_shuffle_sign_invariance)
{
    t_rng r = {2024};
    for (int trial = 0; trial < 20; trial++) {
        rot_quat c = t_rng_quat(&r);
        size_t n = 5 + (size_t)(t_rng_uniform(&r) * 40);
        rot_quat q[64], p[64];
        double w[64], wp[64];
        double radius = 0.2 + 1.2 * t_rng_uniform(&r);
        for (size_t k = 0; k < n; k++) {
            q[k] = cluster_sample(&r, c, radius);
            w[k] = 0.1 + t_rng_uniform(&r);
        }
        /* p: a shuffled copy with random signs */
        size_t perm[64];
        for (size_t k = 0; k < n; k++)
            perm[k] = k;
        for (size_t k = n - 1; k > 0; k--) {
            size_t j = (size_t)(t_rng_uniform(&r) * (double)(k + 1));
            size_t tmp = perm[k];
            perm[k] = perm[j];
            perm[j] = tmp;
        }
        for (size_t k = 0; k < n; k++) {
            p[k] = q[perm[k]];
            if (t_rng_uniform(&r) < 0.5)
                p[k] = rot_i_qneg(p[k]);
            wp[k] = w[perm[k]];
        }
        for (int m = 0; m < 4; m++) {
            rot_quat a, b;
            rot_status sa = rot_mean(ALL[m], q, w, n, &a);
            rot_status sb = rot_mean(ALL[m], p, wp, n, &b);
            ck_assert_int_eq(sa, sb);
            if (sa == ROT_OK) {
                double tol = ALL[m] == ROT_MEAN_MEDIAN ? 1e-13 : 4e-15;
                if (!(t_quat_diff(&a, &b) <= tol))
                    ck_abort_msg("trial %d method %d: %g", trial, m, t_quat_diff(&a, &b));
                ck_assert_double_ge(a.w, 0.0);
            }
        }
    }
}
END_TEST

/* Wide sets where the QUAT fast path cannot prove its signs (a sample more
 * than pi/2 from the first one): the result must not depend on which
 * sample comes first. */
START_TEST(test_quat_wide_order)
{
    rot_quat c = qaxis(1, -1, 0.5, 0.4);
    rot_quat q[5];
    const double deg[5] = {-100, -50, 0, 50, 100};
    for (int k = 0; k < 5; k++)
        q[k] = qmul(c, qmul(rz(deg[k] * T_PI / 180.0), qaxis(1, 0, 0, 0.01 * k)));
    rot_quat a, b;
    ck_assert_int_eq(rot_mean(ROT_MEAN_QUAT, q, NULL, 5, &a), ROT_OK);
    rot_quat p[5] = {q[2], q[4], q[0], q[3], q[1]};
    ck_assert_int_eq(rot_mean(ROT_MEAN_QUAT, p, NULL, 5, &b), ROT_OK);
    ck_assert_double_le(t_quat_diff(&a, &b), 4e-16);
    ck_assert_double_le(qdist(a, qmul(c, qaxis(1, 0, 0, 0.02))), 0.02);
}
END_TEST

START_TEST(test_one_element)
{
    rot_quat q = {0.3, -0.2, 0.9, -0.4}; /* not unit, w < 0 */
    rot_quat e;
    rot_quat_normalize(&q, &e);
    e = rot_i_qneg(e);
    for (int m = 0; m < 4; m++) {
        rot_quat o;
        ck_assert_int_eq(rot_mean(ALL[m], &q, NULL, 1, &o), ROT_OK);
        ck_assert(memcmp(&o, &e, sizeof o) == 0);
        /* one sample of non-zero weight among others */
        rot_quat qs[3] = {{1, 0, 0, 0}, q, {0, 1, 0, 0}};
        double w[3] = {0, 2, 0};
        ck_assert_int_eq(rot_mean(ALL[m], qs, w, 3, &o), ROT_OK);
        ck_assert(memcmp(&o, &e, sizeof o) == 0);
    }
}
END_TEST

/* Zero-weight samples take no part: the mean equals the mean of the rest,
 * even when they are far away. */
START_TEST(test_zero_weights_ignored)
{
    rot_quat q[5] = {rz(0.1), qaxis(1, 0, 0, 3.0), rz(0.3), rz(0.4), qaxis(0, 1, 0, 2.9)};
    double w[5] = {1, 0, 1, 1, 0};
    rot_quat r[3] = {rz(0.1), rz(0.3), rz(0.4)};
    for (int m = 0; m < 4; m++) {
        rot_quat a, b;
        ck_assert_int_eq(rot_mean(ALL[m], q, w, 5, &a), ROT_OK);
        ck_assert_int_eq(rot_mean(ALL[m], r, NULL, 3, &b), ROT_OK);
        ck_assert_double_le(t_quat_diff(&a, &b), 2e-16);
    }
}
END_TEST

/* Inputs of any scale, like the 4-decimal quaternions of recorded data. */
START_TEST(test_non_unit_inputs)
{
    rot_quat q[5] = {rz(0.1), rz(0.2), rz(0.35), rz(0.5), qaxis(1, 0, 0, 0.2)};
    rot_quat p[5];
    const double s[5] = {1.00008, 3e-120, 0.99993, 7e150, 1e-300};
    for (int k = 0; k < 5; k++)
        p[k] = rot_i_quat(q[k].x * s[k], q[k].y * s[k], q[k].z * s[k], q[k].w * s[k]);
    for (int m = 0; m < 4; m++) {
        rot_quat a, b;
        ck_assert_int_eq(rot_mean(ALL[m], q, NULL, 5, &a), ROT_OK);
        ck_assert_int_eq(rot_mean(ALL[m], p, NULL, 5, &b), ROT_OK);
        ck_assert_double_le(t_quat_diff(&a, &b), 4e-16);
    }
}
END_TEST

/* ---- errors ------------------------------------------------------------------ */

START_TEST(test_bad_arguments)
{
    rot_quat q[3] = {rz(0.1), rz(0.2), rz(0.3)};
    double w[3] = {1, 1, 1};
    rot_quat o = {5, 5, 5, 5};
    rot_mean_info info = {-7, -7};
    for (int m = 0; m < 4; m++) {
        ck_assert_int_eq(rot_mean(ALL[m], NULL, w, 3, &o), ROT_EINVAL);
        ck_assert_int_eq(rot_mean(ALL[m], q, w, 3, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_mean(ALL[m], q, w, 0, &o), ROT_EINVAL);
        double bad[4][3] = {{1, -1, 1}, {1, ROT_NAN, 1}, {0, 0, 0}, {1, (double)INFINITY, 1}};
        for (int b = 0; b < 4; b++)
            ck_assert_int_eq(rot_mean_ex(ALL[m], q, bad[b], 3, NULL, &o, &info), ROT_EDOM);
        /* weights whose sum overflows, or subnormal ones: only the ratios
         * matter (they are rescaled by a power of two, exactly: equal powers
         * of two give the bits of equal weights) */
        double huge[3] = {0x1p1023, 0x1p1023, 0x1p1023}, tiny[3] = {0x1p-1074, 0x1p-1074, 0x1p-1074};
        rot_quat ref, got;
        ck_assert_int_eq(rot_mean(ALL[m], q, NULL, 3, &ref), ROT_OK);
        ck_assert_int_eq(rot_mean(ALL[m], q, huge, 3, &got), ROT_OK);
        ck_assert(memcmp(&got, &ref, sizeof ref) == 0);
        ck_assert_int_eq(rot_mean(ALL[m], q, tiny, 3, &got), ROT_OK);
        ck_assert(memcmp(&got, &ref, sizeof ref) == 0);
        rot_quat bq[3] = {rz(0.1), {0, 0, 0, 0}, rz(0.3)};
        ck_assert_int_eq(rot_mean(ALL[m], bq, w, 3, &o), ROT_EDOM);
        bq[1] = rot_i_quat(ROT_NAN, 0, 0, 1);
        ck_assert_int_eq(rot_mean(ALL[m], bq, w, 3, &o), ROT_EDOM);
        double w0[3] = {1, 0, 1}; /* refused even with weight 0 */
        ck_assert_int_eq(rot_mean(ALL[m], bq, w0, 3, &o), ROT_EDOM);
        bq[1] = rot_i_quat((double)INFINITY, 0, 0, 1);
        ck_assert_int_eq(rot_mean(ALL[m], bq, NULL, 3, &o), ROT_EDOM);
        rot_mean_options opt;
        ck_assert_int_eq(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
        opt.version = ROT_MEAN_OPTIONS_VERSION + 1;
        ck_assert_int_eq(rot_mean_ex(ALL[m], q, w, 3, &opt, &o, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
        opt.tolerance = 0.0;
        ck_assert_int_eq(rot_mean_ex(ALL[m], q, w, 3, &opt, &o, NULL), ROT_EINVAL);
        opt.tolerance = ROT_NAN;
        ck_assert_int_eq(rot_mean_ex(ALL[m], q, w, 3, &opt, &o, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
        opt.max_iterations = 0;
        ck_assert_int_eq(rot_mean_ex(ALL[m], q, w, 3, &opt, &o, NULL), ROT_EINVAL);
    }
    ck_assert_int_eq(rot_mean((rot_mean_method)4, q, w, 3, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_mean((rot_mean_method)-1, q, w, 3, &o), ROT_EINVAL);
    rot_mean_options opt;
    ck_assert_int_eq(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
    rot_quat zero = {0, 0, 0, 0};
    opt.initial = &zero;
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_KARCHER, q, w, 3, &opt, &o, &info), ROT_EDOM);
    ck_assert_double_eq(o.x, 5.0);
    ck_assert_int_eq(info.iterations, -7);
    ck_assert_int_eq(rot_mean_options_init(NULL, ROT_MEAN_OPTIONS_VERSION), ROT_EINVAL);
}
END_TEST

START_TEST(test_options_and_info)
{
    rot_mean_options opt;
    ck_assert_int_eq(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
    ck_assert_uint_eq(opt.version, ROT_MEAN_OPTIONS_VERSION);
    ck_assert_double_eq(opt.tolerance, 1e-14);
    ck_assert_int_eq(opt.max_iterations, 1000);
    ck_assert_ptr_null(opt.initial);

    t_rng r = {77};
    rot_quat c = t_rng_quat(&r), q[30];
    for (int k = 0; k < 30; k++)
        q[k] = cluster_sample(&r, c, 1.3);
    rot_quat full, o = {5, 5, 5, 5};
    rot_mean_info info, finfo;
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_KARCHER, q, NULL, 30, NULL, &full, &finfo), ROT_OK);
    ck_assert_int_ge(finfo.iterations, 2);
    /* KARCHER stops when the distance still to go, predicted from the last
     * two steps, is <= tolerance (issue 14; before, the last step itself had
     * to be <= tolerance, one more iteration). Checked independently: the
     * Riemannian gradient (1/n) sum Log(full^* q_k) at the result, each Log
     * transcribed here as 2 atan2(|v|, w) v / |v| (w >= 0), is the distance
     * to the fixed point to first order: <= tolerance (plus the rounding of
     * the sums); and the last step was small (the contraction at this
     * spread is far below 1/2). */
    {
        double gx = 0, gy = 0, gz = 0;
        for (int k = 0; k < 30; k++) {
            rot_quat fc = {-full.x, -full.y, -full.z, full.w}, d;
            rot_quat_mul(&fc, &q[k], &d);
            double sg = d.w < 0.0 ? -1.0 : 1.0;
            double vn = sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
            double f = vn > 0.0 ? 2.0 * atan2(vn, sg * d.w) / vn * sg : 2.0;
            gx += f * d.x;
            gy += f * d.y;
            gz += f * d.z;
        }
        double gn = sqrt(gx * gx + gy * gy + gz * gz) / 30.0;
        ck_assert_double_le(gn, 1e-14 + 2e-15);
    }
    ck_assert_double_le(finfo.final_step, 1e-10);
    /* One iteration is not enough: ROT_ENOCONV, and the estimate after one
     * step is written. */
    opt.max_iterations = 1;
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_KARCHER, q, NULL, 30, &opt, &o, &info), ROT_ENOCONV);
    ck_assert_int_eq(info.iterations, 1);
    ck_assert_double_gt(info.final_step, 1e-14);
    ck_assert_double_lt(qdist(o, full), 0.05);
    ck_assert_double_gt(qdist(o, full), 0.0);
    /* A loose tolerance stops earlier; a different start ends at the same
     * mean. */
    ck_assert_int_eq(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
    opt.tolerance = 1e-6;
    rot_mean_info li;
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_KARCHER, q, NULL, 30, &opt, &o, &li), ROT_OK);
    ck_assert_int_lt(li.iterations, finfo.iterations);
    ck_assert_double_lt(qdist(o, full), 1e-5);
    ck_assert_int_eq(rot_mean_options_init(&opt, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
    opt.initial = &q[3];
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_KARCHER, q, NULL, 30, &opt, &o, &info), ROT_OK);
    ck_assert_double_le(qdist(o, full), 1e-14);
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_MEDIAN, q, NULL, 30, NULL, &o, &info), ROT_OK);
    ck_assert_int_ge(info.iterations, 1);
    ck_assert_int_eq(rot_mean_ex(ROT_MEAN_QUAT, q, NULL, 30, NULL, &o, &info), ROT_OK);
    ck_assert_int_eq(info.iterations, 0);
    ck_assert_double_eq(info.final_step, 0.0);
}
END_TEST

/* Large n: the sums keep their accuracy and KARCHER still converges. About
 * one axis the KARCHER mean is the mean of the angles. */
START_TEST(test_large_n)
{
    size_t n = 200000;
    rot_quat *q = malloc(n * sizeof *q);
    ck_assert_ptr_nonnull(q);
    t_rng r = {5};
    double sa = 0.0;
    for (size_t k = 0; k < n; k++) {
        double a = 1.2 * (t_rng_uniform(&r) - 0.5);
        sa += a;
        q[k] = rz(a);
        if (k % 3 == 0)
            q[k] = rot_i_qneg(q[k]);
    }
    rot_quat o;
    ck_assert_int_eq(rot_mean(ROT_MEAN_KARCHER, q, NULL, n, &o), ROT_OK);
    ck_assert_double_le(qdist(o, rz(sa / (double)n)), 1e-14);
    free(q);
}
END_TEST

/* ---- Gramkow (2001) ------------------------------------------------------------ */

/* QUAT and SVD are second-order approximations of the Karcher mean: on sets
 * spread up to 40 degrees about a centre, both are within a few percent of
 * the spread from it, and QUAT is the closer one. */
START_TEST(test_gramkow_accuracy)
{
    t_rng r = {2001};
    const double spreads_deg[4] = {5, 10, 20, 40};
    for (int s = 0; s < 4; s++) {
        double spread = spreads_deg[s] * T_PI / 180.0;
        double sum_q = 0, sum_s = 0, worst_q = 0, worst_s = 0;
        int closer = 0, trials = 50;
        for (int t = 0; t < trials; t++) {
            rot_quat c = t_rng_quat(&r), q[12];
            double w[12];
            for (int k = 0; k < 12; k++) {
                q[k] = cluster_sample(&r, c, spread);
                w[k] = 0.5 + t_rng_uniform(&r);
            }
            rot_quat k_, qu, sv;
            ck_assert_int_eq(rot_mean(ROT_MEAN_KARCHER, q, w, 12, &k_), ROT_OK);
            ck_assert_int_eq(rot_mean(ROT_MEAN_QUAT, q, w, 12, &qu), ROT_OK);
            ck_assert_int_eq(rot_mean(ROT_MEAN_SVD, q, w, 12, &sv), ROT_OK);
            double eq = qdist(qu, k_) / spread, es = qdist(sv, k_) / spread;
            sum_q += eq;
            sum_s += es;
            worst_q = fmax(worst_q, eq);
            worst_s = fmax(worst_s, es);
            closer += eq <= es;
        }
        if (!(worst_q < 0.03 && worst_s < 0.03))
            ck_abort_msg("spread %g deg: worst relative error quat %g svd %g",
                         spreads_deg[s], worst_q, worst_s);
        ck_assert_double_lt(sum_q, sum_s);
        ck_assert_int_ge(closer, trials * 9 / 10);
    }
}
END_TEST


/* ---- the options scheme ----------------------------------------------------- */

START_TEST(test_options_scheme)
{
    rot_quat q[3] = {rz(0.1), rz(0.2), rz(0.4)};
    /* ROT_MEAN_OPTIONS_INIT is what _init writes (a static object: zero
     * padding, as the library's defaults) */
    static const rot_mean_options init = ROT_MEAN_OPTIONS_INIT;
    rot_mean_options o;
    memset(&o, 0xab, sizeof o);
    ck_assert_int_eq(rot_mean_options_init(&o, ROT_MEAN_OPTIONS_VERSION), ROT_OK);
    ck_assert(memcmp(&o, &init, sizeof o) == 0);
    ck_assert_uint_eq(o.version, ROT_MEAN_OPTIONS_VERSION);
    ck_assert_double_eq(o.tolerance, 1e-14);
    ck_assert_int_eq(o.max_iterations, 1000);
    ck_assert_ptr_null(o.initial);
    /* bad init calls, writing nothing */
    ck_assert_int_eq(rot_mean_options_init(NULL, ROT_MEAN_OPTIONS_VERSION), ROT_EINVAL);
    unsigned char buf[sizeof(rot_mean_options) + 64];
    memset(buf, 0x5c, sizeof buf);
    ck_assert_int_eq(rot_mean_options_init((rot_mean_options *)(void *)buf, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_mean_options_init((rot_mean_options *)(void *)buf,
                                           ROT_MEAN_OPTIONS_VERSION + 1),
                     ROT_EINVAL);
    for (size_t i = 0; i < sizeof buf; i++)
        ck_assert_uint_eq(buf[i], 0x5c);
    /* no byte past the version's size */
    ck_assert_int_eq(rot_mean_options_init((rot_mean_options *)(void *)buf,
                                           ROT_MEAN_OPTIONS_VERSION),
                     ROT_OK);
    for (size_t i = sizeof(rot_mean_options); i < sizeof buf; i++)
        ck_assert_uint_eq(buf[i], 0x5c);
    for (int m = 0; m < 4; m++) {
        rot_quat out = rot_i_quat(5, 5, 5, 5);
        rot_mean_info info = {-7, -7.0};
        /* a zero-initialised struct: not initialised; nothing written */
        rot_mean_options z;
        memset(&z, 0, sizeof z);
        ck_assert_int_eq(rot_mean_ex(ALL[m], q, NULL, 3, &z, &out, &info), ROT_ENOTINIT);
        rot_mean_options zc = {0};
        ck_assert_int_eq(rot_mean_ex(ALL[m], q, NULL, 3, &zc, &out, &info), ROT_ENOTINIT);
        /* a newer version than the library's */
        rot_mean_options nv = ROT_MEAN_OPTIONS_INIT;
        nv.version = ROT_MEAN_OPTIONS_VERSION + 1;
        ck_assert_int_eq(rot_mean_ex(ALL[m], q, NULL, 3, &nv, &out, &info), ROT_EINVAL);
        ck_assert_double_eq(out.x, 5.0);
        ck_assert_double_eq(out.w, 5.0);
        ck_assert_int_eq(info.iterations, -7);
        ck_assert_double_eq(info.final_step, -7.0);
        /* the macro's struct works and gives the defaults' result */
        rot_mean_options d = ROT_MEAN_OPTIONS_INIT;
        rot_quat a, b;
        ck_assert_int_eq(rot_mean_ex(ALL[m], q, NULL, 3, &d, &a, NULL), ROT_OK);
        ck_assert_int_eq(rot_mean_ex(ALL[m], q, NULL, 3, NULL, &b, NULL), ROT_OK);
        ck_assert(memcmp(&a, &b, sizeof a) == 0);
    }
}
END_TEST

/* ---- method values -------------------------------------------------------- */

START_TEST(test_method_values)
{
    /* the same method has the same value in both enums, and the counts
     * bound the valid values */
    ck_assert_int_eq(ROT_MEAN_KARCHER, 0);
    ck_assert_int_eq(ROT_MEAN_QUAT, 1);
    ck_assert_int_eq(ROT_MEAN_SVD, 2);
    ck_assert_int_eq(ROT_MEAN_MEDIAN, 3);
    ck_assert_int_eq((int)ROT_SMOOTH_KARCHER, (int)ROT_MEAN_KARCHER);
    ck_assert_int_eq((int)ROT_SMOOTH_QUAT, (int)ROT_MEAN_QUAT);
    ck_assert_int_eq((int)ROT_SMOOTH_SVD, (int)ROT_MEAN_SVD);
    ck_assert_int_eq(ROT_MEAN_METHOD_COUNT, 4);
    rot_quat q[3] = {rz(0.1), rz(0.2), rz(0.4)};
    for (int m = 0; m < ROT_MEAN_METHOD_COUNT; m++) {
        rot_quat o;
        ck_assert_int_eq(rot_mean((rot_mean_method)m, q, NULL, 3, &o), ROT_OK);
        ck_assert_double_lt(qdist(o, rz(0.7 / 3.0)), 0.05); /* mean 0.233, median 0.2 */
    }
    rot_quat o = rot_i_quat(5, 5, 5, 5);
    ck_assert_int_eq(rot_mean((rot_mean_method)ROT_MEAN_METHOD_COUNT, q, NULL, 3, &o), ROT_EINVAL);
    ck_assert_double_eq(o.x, 5.0);
}
END_TEST

/* ---- the canonical sign at w = 0 ------------------------------------------ */

START_TEST(test_canonical_sign_at_w0)
{
    /* Results are written with w >= 0, and where w = 0 with the first
     * non-zero of x, y, z positive (the header's rule). Half turns, w = 0
     * exactly, given with the "wrong" sign. */
    const rot_quat h[4] = {{-0.6, 0.8, 0.0, 0.0}, {0.0, -0.6, 0.8, 0.0}, {0.0, 0.0, -1.0, 0.0},
                           {-0.0, 0.6, -0.8, 0.0}};
    const rot_quat e[4] = {{0.6, -0.8, 0.0, 0.0}, {0.0, 0.6, -0.8, 0.0}, {0.0, 0.0, 1.0, 0.0},
                           {0.0, 0.6, -0.8, 0.0}};
    for (int m = 0; m < 4; m++)
        for (int i = 0; i < 4; i++) {
            /* one sample, and the same sample twice */
            rot_quat two[2] = {h[i], h[i]};
            for (size_t n = 1; n <= 2; n++) {
                rot_quat o;
                ck_assert_int_eq(rot_mean(ALL[m], two, NULL, n, &o), ROT_OK);
                ck_assert_double_eq_tol(o.w, 0.0, 1e-15);
                if (fabs(o.w) == 0.0) {
                    double f = o.x != 0.0 ? o.x : o.y != 0.0 ? o.y : o.z;
                    if (!(f > 0.0))
                        ck_abort_msg("method %d sample %d n %zu: (%g %g %g %g)", m, i, n, o.x,
                                     o.y, o.z, o.w);
                }
                ck_assert_double_eq_tol(o.x, e[i].x, 1e-15);
                ck_assert_double_eq_tol(o.y, e[i].y, 1e-15);
                ck_assert_double_eq_tol(o.z, e[i].z, 1e-15);
            }
        }
}
END_TEST

/* ---- QUAT's one-pass lanes against a plain scalar transcription ----------
 * rot_mean QUAT sums nearly unit samples two at a time in the lanes of
 * src/simd/quat4.h (SSE2, vector extensions or the scalar reference,
 * depending on the build). This is the same computation written plainly,
 * one double at a time: blocks of 256 samples; in a block, samples at even
 * and odd offsets in two accumulators, each sample aligned to the first
 * sample r of non-zero weight and scaled by 1/|q| from its series
 * 1 - e (1/2 - 3/8 e), e = |q|^2 - 1; the two accumulators added, then an
 * odd last sample; blocks added in order; the sum normalised (w >= 0).
 * memcmp equality over a few thousand sets proves the lanes do exactly
 * these IEEE operations in every build. Sets where the fast path does not
 * apply are skipped (the reference says so). */
static int ref_quat_fast(const rot_quat *q, const double *w, size_t n, rot_quat *out)
{
    size_t r0 = 0, active = 0;
    if (w)
        while (r0 < n && !(w[r0] > 0.0))
            r0++;
    for (size_t k = 0; k < n; k++)
        active += !w || w[k] > 0.0;
    rot_quat r;
    if (active < 2 || !rot_i_quat_normalize(q[r0], &r))
        return 0; /* one sample that counts: returned as it is, normalised */
    const double t = 0.70710678118654752440 + 1e-12, t2 = t * t;
    double S[4] = {0, 0, 0, 0};
    for (size_t b = 0; b < n; b += 256) {
        size_t end = n - b > 256 ? b + 256 : n;
        /* two pairs of lanes per step (issue 14): sample b + j goes to
         * chain j % 4 (a last pair to chains 0 and 1, the odd last sample
         * after); the chains are added (0 + 2) + (1 + 3) */
        double acc[4][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
        double blk[4];
        size_t k = b;
        for (; k < end; k++) {
            const rot_quat a = q[k];
            double wk = w ? w[k] : 1.0;
            double n2 = a.x * a.x + a.y * a.y + a.z * a.z + a.w * a.w;
            double d = a.x * r.x + a.y * r.y + a.z * r.z + a.w * r.w;
            double e = n2 - 1.0;
            if (!(fabs(e) <= 0x1p-20))
                return 0; /* that block takes the exact path */
            if (wk > 0.0 && !(d * d - t2 * n2 > 0.0))
                return 0; /* the careful path */
            double f = copysign(wk * (1.0 - e * (0.5 - 0.375 * e)), d);
            double *A = (k + 1 == end && (k - b) % 2 == 0) ? NULL : acc[(k - b) % 4];
            if (!A)
                break; /* the odd last sample, after the lanes */
            A[0] += f * a.x;
            A[1] += f * a.y;
            A[2] += f * a.z;
            A[3] += f * a.w;
        }
        for (int c = 0; c < 4; c++)
            blk[c] = (acc[0][c] + acc[2][c]) + (acc[1][c] + acc[3][c]);
        if (k < end) {
            const rot_quat a = q[k];
            double wk = w ? w[k] : 1.0;
            double n2 = a.x * a.x + a.y * a.y + a.z * a.z + a.w * a.w;
            double d = a.x * r.x + a.y * r.y + a.z * r.z + a.w * r.w;
            double e = n2 - 1.0;
            double f = copysign(wk * (1.0 - e * (0.5 - 0.375 * e)), d);
            blk[0] += f * a.x;
            blk[1] += f * a.y;
            blk[2] += f * a.z;
            blk[3] += f * a.w;
        }
        for (int c = 0; c < 4; c++)
            S[c] += blk[c];
    }
    rot_quat m;
    if (!rot_i_quat_normalize(rot_i_quat(S[0], S[1], S[2], S[3]), &m))
        return 0;
    if (m.w < 0.0 || (m.w == 0.0 && (m.x != 0.0 ? m.x : m.y != 0.0 ? m.y : m.z) < 0.0))
        m = rot_i_qneg(m);
    *out = m;
    return 1;
}

START_TEST(test_quat_lanes_match_scalar_reference)
{
    t_rng r = {777};
    enum { NMAX = 700 };
    static rot_quat q[NMAX];
    static double w[NMAX];
    int checked = 0;
    for (int c = 0; c < 3000; c++) {
        size_t n = 2 + (size_t)(t_rng_uniform(&r) * (c % 10 == 0 ? NMAX - 2 : 40));
        rot_quat centre = t_rng_quat(&r);
        double spread = c % 3 == 0 ? 0.02 : 0.6;
        for (size_t k = 0; k < n; k++) {
            q[k] = cluster_sample(&r, centre, spread);
            double sc = 1.0 + 4e-7 * (t_rng_uniform(&r) - 0.5);
            q[k].x *= sc, q[k].y *= sc, q[k].z *= sc, q[k].w *= sc;
            if (t_rng_uniform(&r) < 0.5)
                q[k] = rot_i_qneg(q[k]);
            w[k] = t_rng_uniform(&r) < 0.2 ? 0.0 : t_rng_uniform(&r);
        }
        w[n / 2] = 1.0;
        const double *wp = c % 2 ? w : NULL;
        rot_quat ref, got;
        if (!ref_quat_fast(q, wp, n, &ref))
            continue;
        ck_assert_int_eq(rot_mean(ROT_MEAN_QUAT, q, wp, n, &got), ROT_OK);
        if (memcmp(&ref, &got, sizeof ref) != 0)
            ck_abort_msg("set %d (n %zu): (%.17g %.17g %.17g %.17g) vs reference (%.17g %.17g "
                         "%.17g %.17g)",
                         c, n, got.x, got.y, got.z, got.w, ref.x, ref.y, ref.z, ref.w);
        checked++;
    }
    ck_assert_int_gt(checked, 2500);
}
END_TEST

/* ---- every dispatch target gives the scalar target's bits ---------------
 * QUAT's one-pass blocks and KARCHER's iteration passes have a kernel per
 * target (src/simd/mean_avx2.c) that promises the portable kernels' IEEE
 * operations (simd/mean_lanes.h). Forced in turn, every available target
 * must return the same status, the same bits of the mean and the same
 * iteration count and final step as the scalar target, over sets that
 * reach every part of the kernels: n from 2 to 700 (every remainder mod 4,
 * several blocks of 256), no weights or weights with zeros, tight and wide
 * clusters (wide ones put samples beyond pi/2 of the estimate: KARCHER's
 * slow Log for that pair), nearly unit and far from unit samples (QUAT's
 * exact path for that block), and a NaN or zero sample (ROT_EDOM). */
static void mean_all_targets(rot_mean_method m, const rot_quat *q, const double *w, size_t n,
                             int set)
{
    rot_quat ref = {9, 9, 9, 9};
    rot_mean_info ref_info = {-1, -1.0};
    ck_assert(rot_i_isa_force(ROT_I_ISA_SCALAR));
    rot_status ref_st = rot_mean_ex(m, q, w, n, NULL, &ref, &ref_info);
    for (int isa = 1; isa < (int)ROT_I_ISA_COUNT; isa++) {
        if (!rot_i_isa_force((rot_i_isa_t)isa))
            continue;
        rot_quat got = {9, 9, 9, 9};
        rot_mean_info info = {-1, -1.0};
        rot_status st = rot_mean_ex(m, q, w, n, NULL, &got, &info);
        ck_assert_msg(st == ref_st, "set %d method %d %s: status %d vs %d", set, (int)m,
                      rot_i_isa_name((rot_i_isa_t)isa), (int)st, (int)ref_st);
        if (memcmp(&got, &ref, sizeof got) != 0)
            ck_abort_msg("set %d (n %zu) method %d %s: (%.17g %.17g %.17g %.17g) vs scalar "
                         "(%.17g %.17g %.17g %.17g)",
                         set, n, (int)m, rot_i_isa_name((rot_i_isa_t)isa), got.x, got.y, got.z,
                         got.w, ref.x, ref.y, ref.z, ref.w);
        ck_assert_int_eq(info.iterations, ref_info.iterations);
        ck_assert(memcmp(&info.final_step, &ref_info.final_step, sizeof(double)) == 0);
    }
    rot_i_isa_reset();
}

START_TEST(test_mean_targets_same_bits)
{
    t_rng r = {4242};
    enum { NMAX = 700 };
    static rot_quat q[NMAX];
    static double w[NMAX];
    for (int c = 0; c < 600; c++) {
        size_t n = 2 + (size_t)(t_rng_uniform(&r) * (c % 8 == 0 ? NMAX - 2 : 30));
        rot_quat centre = t_rng_quat(&r);
        double spread = c % 4 == 0 ? 0.02 : c % 4 == 1 ? 0.6 : c % 4 == 2 ? 1.2 : 1.6;
        for (size_t k = 0; k < n; k++) {
            q[k] = cluster_sample(&r, centre, spread);
            double sc = c % 5 == 0 && t_rng_uniform(&r) < 0.05 ? 3.0 /* exact path */
                                                              : 1.0 + 4e-7 * (t_rng_uniform(&r) - 0.5);
            q[k].x *= sc, q[k].y *= sc, q[k].z *= sc, q[k].w *= sc;
            if (t_rng_uniform(&r) < 0.5)
                q[k] = rot_i_qneg(q[k]);
            w[k] = t_rng_uniform(&r) < 0.2 ? 0.0 : t_rng_uniform(&r);
        }
        w[n / 2] = 1.0;
        if (c % 50 == 7)
            q[n - 1].y = (double)NAN; /* refused: ROT_EDOM on every target */
        if (c % 50 == 17)
            q[0] = rot_i_quat(0, 0, 0, 0);
        const double *wp = c % 2 ? w : NULL;
        mean_all_targets(ROT_MEAN_QUAT, q, wp, n, c);
        mean_all_targets(ROT_MEAN_KARCHER, q, wp, n, c);
    }
}
END_TEST

static Suite *mean_suite(void)
{
    Suite *s = suite_create("mean");
    ADD_CASE(s, test_one_axis_closed_forms);
    ADD_CASE(s, test_median_middle_sample_exact);
    ADD_CASE(s, test_median_heavy_sample_exact);
    ADD_CASE(s, test_symmetric_set);
    ADD_CASE(s, test_mpmath_references);
    ADD_CASE(s, test_degenerate_pi_apart);
    ADD_CASE(s, test_degenerate_three_120);
    ADD_CASE(s, test_degenerate_karcher_ball);
    ADD_CASE(s, test_degenerate_median_two);
    ADD_CASE(s, test_degenerate_median_on_sample);
    ADD_CASE(s, test_median_majority);
    ADD_CASE(s, test_median_slow_data_point);
    ADD_CASE(s, test_median_random_sets);
    ADD_CASE(s, test_shuffle_sign_invariance);
    ADD_CASE(s, test_quat_wide_order);
    ADD_CASE(s, test_one_element);
    ADD_CASE(s, test_zero_weights_ignored);
    ADD_CASE(s, test_non_unit_inputs);
    ADD_CASE(s, test_large_n);
    ADD_CASE(s, test_bad_arguments);
    ADD_CASE(s, test_options_and_info);
    ADD_CASE_T(s, test_gramkow_accuracy, 120);
    ADD_CASE(s, test_options_scheme);
    ADD_CASE(s, test_method_values);
    ADD_CASE(s, test_canonical_sign_at_w0);
    ADD_CASE(s, test_quat_lanes_match_scalar_reference);
    ADD_CASE_T(s, test_mean_targets_same_bits, 120);
    return s;
}

int main(void)
{
    return t_run_suite(mean_suite());
}
