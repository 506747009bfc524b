/* test_smooth.c -- rot_smooth / rot_smooth_ex, the kernel helpers and the
 * streaming smoother: closed forms for rotations about one axis (with
 * truncated, renormalised ends and widths past the sequence), the window
 * rule (which window fails, by an independent closed-form computation),
 * bit-for-bit equality of the streaming smoother, argument errors, and the
 * noisy TUM fr1/xyz trajectory. */
#include "testutil.h"

#include "internal.h"
#include "simd/dispatch.h"

#include "testutil_case.h"

static const rot_smooth_method ALL[3] = {ROT_SMOOTH_QUAT, ROT_SMOOTH_SVD, ROT_SMOOTH_KARCHER};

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

static double qdist(rot_quat a, rot_quat b)
{
    return rot_quat_distance(&a, &b);
}

/* Angle in (-pi, pi]. */
static double wrap(double a)
{
    return atan2(sin(a), cos(a));
}

/* ---- closed forms about one axis ------------------------------------------
 * For samples Rz(a_j) in the window of k with weights v_j (the kernel part
 * that overlaps the sequence):
 *   QUAT:    phi_j = wrap(a_j - a_k) (alignment to the centre keeps the
 *            representative with |phi_j/2| < pi/2), mean = a_k +
 *            2 atan2(sum v sin(phi/2), sum v cos(phi/2));
 *   SVD:     atan2(sum v sin a_j, sum v cos a_j);
 *   KARCHER: a_k + sum v phi_j / sum v, when every sample is within pi/2.
 * The window rule: every sample of non-zero weight less than pi/2 - 1e-9
 * from the result. Returns 0 if the rule fails. */
static int closed_form(rot_smooth_method m, const double *a, size_t n, const double *w,
                       size_t width, size_t k, double *mean)
{
    size_t h = width / 2;
    double sv = 0, s2 = 0, c2 = 0, s1 = 0, c1 = 0, sp = 0;
    for (size_t j = 0; j < width; j++) {
        if (k + j < h || k + j - h >= n)
            continue;
        double v = w ? w[j] : 1.0;
        double aj = a[k + j - h];
        double phi = wrap(aj - a[k]);
        sv += v;
        s2 += v * sin(0.5 * phi);
        c2 += v * cos(0.5 * phi);
        s1 += v * sin(aj);
        c1 += v * cos(aj);
        sp += v * phi;
    }
    double r;
    if (m == ROT_SMOOTH_QUAT)
        r = a[k] + 2.0 * atan2(s2, c2);
    else if (m == ROT_SMOOTH_SVD)
        r = atan2(s1, c1);
    else
        r = a[k] + sp / sv;
    /* KARCHER starts from the QUAT mean: its rule applies too. */
    double rq = a[k] + 2.0 * atan2(s2, c2);
    for (size_t j = 0; j < width; j++) {
        if (k + j < h || k + j - h >= n)
            continue;
        double v = w ? w[j] : 1.0;
        if (v == 0.0)
            continue;
        double aj = a[k + j - h];
        if (!(fabs(wrap(aj - r)) < 0.5 * T_PI - 1e-9))
            return 0;
        if (m == ROT_SMOOTH_KARCHER && !(fabs(wrap(aj - rq)) < 0.5 * T_PI - 1e-9))
            return 0;
    }
    *mean = r;
    return 1;
}

START_TEST(test_one_axis_closed_forms)
{
    double kern5[5], kern7[7], kern9[9];
    ck_assert_int_eq(rot_smooth_kernel_binomial(7, kern7), ROT_OK);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(9, 1.7, kern9), ROT_OK);
    const double skew[5] = {0.5, 0.0, 2.0, 1.0, 0.25}; /* not symmetric on purpose */
    memcpy(kern5, skew, sizeof kern5);
    struct { const double *w; size_t width; } ks[] = {
        {NULL, 1}, {NULL, 5}, {kern5, 5}, {kern7, 7}, {kern9, 9}, {NULL, 31}};
    const size_t ns[3] = {40, 3, 1};
    for (size_t ni = 0; ni < 3; ni++) {
        size_t n = ns[ni];
        double a[40];
        rot_quat in[40], out[40];
        for (size_t k = 0; k < n; k++) {
            a[k] = 0.04 * (double)k + 0.03 * sin(1.7 * (double)k) - 0.5;
            in[k] = rz(a[k]);
            if (k % 3 == 1)
                in[k] = rot_i_qneg(in[k]);
        }
        for (size_t ki = 0; ki < sizeof ks / sizeof ks[0]; ki++)
            for (int m = 0; m < 3; m++) {
                ck_assert_int_eq(rot_smooth(ALL[m], in, n, ks[ki].w, ks[ki].width, out), ROT_OK);
                for (size_t k = 0; k < n; k++) {
                    double e;
                    ck_assert(closed_form(ALL[m], a, n, ks[ki].w, ks[ki].width, k, &e));
                    rot_quat eq = rz(e);
                    double tol = ALL[m] == ROT_SMOOTH_KARCHER ? 1e-14 + 4e-16 : 4e-16;
                    if (!(t_quat_diff(&out[k], &eq) <= tol))
                        ck_abort_msg("n %zu kernel %zu method %d k %zu: off by %g", n, ki, m,
                                     k, t_quat_diff(&out[k], &eq));
                    ck_assert_double_ge(out[k].w, 0.0);
                }
            }
    }
}
END_TEST

/* Width 1 returns the input (normalised, w >= 0); a constant sequence (any
 * signs) is returned unchanged. */
START_TEST(test_identity_cases)
{
    t_rng r = {11};
    rot_quat in[25], out[25];
    for (int k = 0; k < 25; k++) {
        in[k] = t_rng_quat(&r);
        in[k].x *= 1.00007;
    }
    for (int m = 0; m < 3; m++) {
        ck_assert_int_eq(rot_smooth(ALL[m], in, 25, NULL, 1, out), ROT_OK);
        for (int k = 0; k < 25; k++) {
            rot_quat e;
            rot_quat_normalize(&in[k], &e);
            /* normalised twice: one rounding apart at most */
            ck_assert_double_le(t_quat_diff(&out[k], &e), DBL_EPSILON);
            ck_assert_double_ge(out[k].w, 0.0);
        }
    }
    rot_quat c = t_rng_quat(&r);
    for (int k = 0; k < 25; k++)
        in[k] = k % 2 ? rot_i_qneg(c) : c;
    double g[11];
    rot_smooth_kernel_gaussian(11, 3.0, g);
    for (int m = 0; m < 3; m++) {
        ck_assert_int_eq(rot_smooth(ALL[m], in, 25, g, 11, out), ROT_OK);
        for (int k = 0; k < 25; k++)
            ck_assert_double_le(qdist(out[k], c), 1e-15);
    }
}
END_TEST

/* ---- the window rule ------------------------------------------------------ */

/* The example: a box of 21 over a spin of 0.3 rad per sample. The
 * truncated window of k = 0 spans 3 rad, its samples 1.5 rad from its mean
 * (fine); that of k = 1 spans 3.3 rad: the first to fail. */
START_TEST(test_window_too_wide)
{
    rot_quat in[60], out[60];
    for (int k = 0; k < 60; k++)
        in[k] = rz(0.3 * k);
    for (int m = 0; m < 3; m++) {
        for (int k = 0; k < 60; k++)
            out[k] = rot_i_quat(7, 7, 7, 7);
        rot_smooth_info info = {99, -1};
        ck_assert_int_eq(rot_smooth_ex(ALL[m], in, 60, NULL, 21, NULL, out, &info),
                         ROT_EDEGENERATE);
        ck_assert_uint_eq(info.index, 1);
        ck_assert_double_ne(out[0].x, 7.0);
        ck_assert_double_eq(out[1].x, 7.0);
        ck_assert_double_eq(out[59].x, 7.0);
        double a[60], e;
        for (int k = 0; k < 60; k++)
            a[k] = 0.3 * k;
        ck_assert(closed_form(ALL[m], a, 60, NULL, 21, 0, &e));
        ck_assert(!closed_form(ALL[m], a, 60, NULL, 21, 1, &e));
    }
}
END_TEST

/* A slow spin that speeds up: the failing window is the first one the rule
 * (evaluated here in closed form) rejects; the outputs before it are the
 * closed-form means, the rest untouched. */
START_TEST(test_window_rule_index)
{
    enum { N = 120 };
    double a[N], acc = 0.0;
    rot_quat in[N], out[N];
    for (int k = 0; k < N; k++) {
        double rate = k < 60 ? 0.02 : 0.02 + 0.012 * (k - 60);
        acc += rate;
        a[k] = acc;
        in[k] = rz(a[k]);
    }
    double bin[21];
    rot_smooth_kernel_binomial(21, bin);
    const double *kernels[2] = {NULL, bin};
    for (int ki = 0; ki < 2; ki++)
        for (int m = 0; m < 3; m++) {
            size_t expect = N;
            for (size_t k = 0; k < N; k++) {
                double e;
                if (!closed_form(ALL[m], a, N, kernels[ki], 21, k, &e)) {
                    expect = k;
                    break;
                }
            }
            ck_assert_uint_gt(expect, 60);
            ck_assert_uint_lt(expect, N);
            for (int k = 0; k < N; k++)
                out[k] = rot_i_quat(7, 7, 7, 7);
            rot_smooth_info info;
            ck_assert_int_eq(rot_smooth_ex(ALL[m], in, N, kernels[ki], 21, NULL, out, &info),
                             ROT_EDEGENERATE);
            if (info.index != expect)
                ck_abort_msg("kernel %d method %d: index %zu, expected %zu", ki, m,
                             info.index, expect);
            for (size_t k = 0; k < expect; k++) {
                double e;
                closed_form(ALL[m], a, N, kernels[ki], 21, k, &e);
                rot_quat eq = rz(e);
                ck_assert_double_le(t_quat_diff(&out[k], &eq), 1e-14 + 4e-16);
            }
            for (size_t k = expect; k < N; k++)
                ck_assert_double_eq(out[k].x, 7.0);
        }
}
END_TEST

/* A truncated window with no weight: ROT_EDOM at that window. */
START_TEST(test_zero_weight_window)
{
    rot_quat in[6], out[6];
    for (int k = 0; k < 6; k++)
        in[k] = rz(0.1 * k);
    const double left[3] = {1, 0, 0}, right[3] = {0, 0, 1};
    for (int m = 0; m < 3; m++) {
        rot_smooth_info info;
        for (int k = 0; k < 6; k++)
            out[k] = rot_i_quat(7, 7, 7, 7);
        ck_assert_int_eq(rot_smooth_ex(ALL[m], in, 6, left, 3, NULL, out, &info), ROT_EDOM);
        ck_assert_uint_eq(info.index, 0);
        ck_assert_double_eq(out[0].x, 7.0);
        ck_assert_int_eq(rot_smooth_ex(ALL[m], in, 6, right, 3, NULL, out, &info), ROT_EDOM);
        ck_assert_uint_eq(info.index, 5);
        /* out[k] = in[k+1] for k < 5 (a pure advance), out[5] untouched */
        for (int k = 0; k < 5; k++)
            ck_assert_double_le(t_quat_diff(&out[k], &in[k + 1]), DBL_EPSILON);
        ck_assert_double_eq(out[5].x, 7.0);
    }
}
END_TEST

/* KARCHER with an iteration cap too small: ROT_ENOCONV at the first window
 * that needs more; info reports the iterations. */
START_TEST(test_karcher_options)
{
    rot_quat in[30], out[30];
    t_rng r = {3};
    for (int k = 0; k < 30; k++) {
        rot_vec3 v = {0.4 * t_rng_normal(&r), 0.4 * t_rng_normal(&r), 0.4 * t_rng_normal(&r)};
        rot_quat_from_rotvec(&v, &in[k]);
    }
    rot_smooth_options opt;
    ck_assert_int_eq(rot_smooth_options_init(&opt, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
    ck_assert_uint_eq(opt.version, ROT_SMOOTH_OPTIONS_VERSION);
    ck_assert_double_eq(opt.tolerance, 1e-14);
    ck_assert_int_eq(opt.max_iterations, 1000);
    rot_smooth_info info;
    ck_assert_int_eq(rot_smooth_ex(ROT_SMOOTH_KARCHER, in, 30, NULL, 5, &opt, out, &info), ROT_OK);
    ck_assert_uint_eq(info.index, 30);
    ck_assert_int_ge(info.max_iterations, 2);
    opt.max_iterations = 1;
    ck_assert_int_eq(rot_smooth_ex(ROT_SMOOTH_KARCHER, in, 30, NULL, 5, &opt, out, &info),
                     ROT_ENOCONV);
    ck_assert_uint_eq(info.index, 0);
    ck_assert_int_eq(rot_smooth_ex(ROT_SMOOTH_QUAT, in, 30, NULL, 5, &opt, out, &info), ROT_OK);
    ck_assert_int_eq(info.max_iterations, 0);
    opt.version = 0;
    ck_assert_int_eq(rot_smooth_ex(ROT_SMOOTH_QUAT, in, 30, NULL, 5, &opt, out, &info), ROT_ENOTINIT);
}
END_TEST

/* ---- errors ---------------------------------------------------------------- */

START_TEST(test_bad_arguments)
{
    rot_quat in[8], out[8], buf[16];
    for (int k = 0; k < 8; k++)
        in[k] = rz(0.1 * k);
    for (int k = 0; k < 8; k++)
        out[k] = rot_i_quat(7, 7, 7, 7);
    double w3[3] = {1, 2, 1};
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = ALL[m];
        ck_assert_int_eq(rot_smooth(me, NULL, 8, w3, 3, out), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, in, 8, w3, 3, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, in, 0, w3, 3, out), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, in, 8, w3, 0, out), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, in, 8, NULL, 4, out), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, in, 8, w3, 3, in), ROT_EINVAL);
        memcpy(buf, in, sizeof in);
        ck_assert_int_eq(rot_smooth(me, buf, 8, w3, 3, buf + 4), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth(me, buf + 4, 8, w3, 3, buf), ROT_EINVAL);
        double bw[4][3] = {{1, -1, 1}, {1, ROT_NAN, 1}, {0, 0, 0}, {1, (double)INFINITY, 1}};
        for (int b = 0; b < 4; b++)
            ck_assert_int_eq(rot_smooth(me, in, 8, bw[b], 3, out), ROT_EDOM);
        /* weights whose sum overflows, or subnormal ones: only the ratios
         * matter (they are rescaled by a power of two, exactly: equal powers
         * of two give the bits of equal weights) */
        double huge[3] = {0x1p1023, 0x1p1023, 0x1p1023}, tiny[3] = {0x1p-1074, 0x1p-1074, 0x1p-1074};
        rot_quat ref[8], got[8];
        ck_assert_int_eq(rot_smooth(me, in, 8, NULL, 3, ref), ROT_OK);
        ck_assert_int_eq(rot_smooth(me, in, 8, huge, 3, got), ROT_OK);
        ck_assert(memcmp(got, ref, sizeof ref) == 0);
        ck_assert_int_eq(rot_smooth(me, in, 8, tiny, 3, got), ROT_OK);
        ck_assert(memcmp(got, ref, sizeof ref) == 0);
        rot_quat bad[8];
        memcpy(bad, in, sizeof in);
        bad[6] = rot_i_quat(0, 0, 0, 0);
        ck_assert_int_eq(rot_smooth(me, bad, 8, w3, 3, out), ROT_EDOM);
        bad[6] = rot_i_quat(0, ROT_NAN, 0, 1);
        ck_assert_int_eq(rot_smooth(me, bad, 8, w3, 3, out), ROT_EDOM);
        bad[6] = rot_i_quat(0, 0, (double)INFINITY, 1);
        ck_assert_int_eq(rot_smooth(me, bad, 8, w3, 3, out), ROT_EDOM);
    }
    ck_assert_int_eq(rot_smooth((rot_smooth_method)3, in, 8, w3, 3, out), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth((rot_smooth_method)-1, in, 8, w3, 3, out), ROT_EINVAL);
    for (int k = 0; k < 8; k++)
        ck_assert_double_eq(out[k].x, 7.0);
    ck_assert_int_eq(rot_smooth_options_init(NULL, ROT_SMOOTH_OPTIONS_VERSION), ROT_EINVAL);
}
END_TEST

/* ---- kernels --------------------------------------------------------------- */

START_TEST(test_kernels)
{
    double w[201];
    ck_assert_int_eq(rot_smooth_kernel_box(5, w), ROT_OK);
    for (int j = 0; j < 5; j++)
        ck_assert_double_eq(w[j], 0.2);
    ck_assert_int_eq(rot_smooth_kernel_binomial(5, w), ROT_OK);
    const double b5[5] = {1.0 / 16, 4.0 / 16, 6.0 / 16, 4.0 / 16, 1.0 / 16};
    for (int j = 0; j < 5; j++)
        ck_assert_double_eq(w[j], b5[j]);
    ck_assert_int_eq(rot_smooth_kernel_binomial(1, w), ROT_OK);
    ck_assert_double_eq(w[0], 1.0);
    /* C(200, j) / 2^200, from lgamma */
    ck_assert_int_eq(rot_smooth_kernel_binomial(201, w), ROT_OK);
    double sum = 0.0;
    for (int j = 0; j < 201; j++) {
        double e = exp(lgamma(201.0) - lgamma(j + 1.0) - lgamma(201.0 - j) - 200.0 * log(2.0));
        ck_assert_double_le(t_relerr(w[j], e, 1e-300), 1e-11);
        ck_assert_double_eq(w[j], w[200 - j]);
        sum += w[j];
    }
    ck_assert_double_le(fabs(sum - 1.0), 1e-15);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(9, 1.5, w), ROT_OK);
    sum = 0.0;
    for (int j = 0; j < 9; j++) {
        ck_assert_double_eq(w[j], w[8 - j]);
        ck_assert_double_le(t_relerr(w[j] / w[4], exp(-(j - 4) * (j - 4) / (2 * 2.25)), 0), 1e-15);
        sum += w[j];
    }
    ck_assert_double_le(fabs(sum - 1.0), 1e-15);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(3, 1e-3, w), ROT_OK); /* tails underflow */
    ck_assert_double_eq(w[1], 1.0);
    ck_assert_double_eq(w[0], 0.0);
    ck_assert_int_eq(rot_smooth_kernel_box(4, w), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_box(0, w), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_box(3, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_binomial(6, w), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_binomial(3, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(2, 1.0, w), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(3, 0.0, w), ROT_EDOM);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(3, -1.0, w), ROT_EDOM);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(3, ROT_NAN, w), ROT_EDOM);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(3, (double)INFINITY, w), ROT_EDOM);
    ck_assert_int_eq(rot_smooth_kernel_gaussian(3, 1.0, NULL), ROT_EINVAL);
}
END_TEST

/* ---- streaming ------------------------------------------------------------- */

/* Push everything, flush, compare bit for bit with rot_smooth_ex. */
static void stream_matches(rot_smooth_method m, const rot_quat *in, size_t n, const double *w,
                           size_t width)
{
    rot_quat *a = malloc(n * sizeof *a), *b = malloc((n + width) * sizeof *b);
    ck_assert(a && b);
    rot_status sa = rot_smooth_ex(m, in, n, w, width, NULL, a, NULL);
    ck_assert_int_eq(sa, ROT_OK);
    rot_smoother *s = NULL;
    ck_assert_int_eq(rot_smoother_create(m, w, width, NULL, &s), ROT_OK);
    for (int round = 0; round < 2; round++) { /* the smoother is reusable */
        size_t got = 0;
        for (size_t k = 0; k < n; k++) {
            size_t c = 9;
            ck_assert_int_eq(rot_smoother_push(s, &in[k], &b[got], &c, NULL), ROT_OK);
            ck_assert_uint_eq(c, k >= width / 2 ? 1u : 0u);
            got += c;
        }
        size_t c = 9;
        ck_assert_int_eq(rot_smoother_flush(s, b + got, &c, NULL), ROT_OK);
        ck_assert_uint_eq(c, n < width / 2 ? n : width / 2);
        got += c;
        ck_assert_uint_eq(got, n);
        ck_assert(memcmp(a, b, n * sizeof *a) == 0);
    }
    rot_smoother_free(s);
    free(a);
    free(b);
}

START_TEST(test_streaming_equals_batch)
{
    t_rng r = {99};
    rot_quat in[60];
    rot_quat q = t_rng_quat(&r);
    for (int k = 0; k < 60; k++) {
        rot_vec3 v = {0.05 * t_rng_normal(&r), 0.05 * t_rng_normal(&r), 0.05 * t_rng_normal(&r)};
        rot_quat d;
        rot_quat_from_rotvec(&v, &d);
        q = qmul(q, d);
        in[k] = t_rng_uniform(&r) < 0.3 ? rot_i_qneg(q) : q;
        in[k].w *= 1.00003;
    }
    double bin[41];
    const size_t widths[5] = {1, 3, 5, 21, 41};
    const size_t ns[4] = {1, 2, 7, 60};
    for (int m = 0; m < 3; m++)
        for (int wi = 0; wi < 5; wi++)
            for (int ni = 0; ni < 4; ni++) {
                stream_matches(ALL[m], in, ns[ni], NULL, widths[wi]);
                rot_smooth_kernel_binomial(widths[wi], bin);
                stream_matches(ALL[m], in, ns[ni], bin, widths[wi]);
            }
}
END_TEST

/* ---- QUAT: the definition, bit for bit ---------------------------------------
 * rot_smooth QUAT stores each sample once with a sign chained to its
 * neighbour and sums windows without dot products where a chain test allows
 * it (src/smooth.c). This checks it against the definition in the header,
 * transcribed directly: each sample normalised, aligned to the window's
 * centre by the sign of its dot product, convolved in window order (from 0,
 * lane by lane), renormalised to w >= 0; the window rule by the quick test
 * against the centre (cos((pi/4 - 5e-10)/2)) or against the result
 * (cos((pi/2 - 1e-9)/2)). Sequences: random signs, rotations about one axis
 * with +0 and -0 components, steps on both sides of the chain test's
 * threshold, outliers, zero weights, scales far from 1. */

/* The documented canonical sign: that of w, or where w = 0 that of the
 * first non-zero of x, y, z (+1 for zero). */
static double def_canon_sign(rot_quat q)
{
    if (q.w != 0.0)
        return q.w < 0.0 ? -1.0 : 1.0;
    if (q.x != 0.0)
        return q.x < 0.0 ? -1.0 : 1.0;
    if (q.y != 0.0)
        return q.y < 0.0 ? -1.0 : 1.0;
    return q.z < 0.0 ? -1.0 : 1.0;
}

static int ref_quat_window(const rot_quat *in, size_t n, const double *w, size_t width,
                           size_t k, rot_quat *out)
{
    const double cos_quick = cos(0.5 * (0.25 * T_PI - 0.5e-9));
    const double cos_rule = cos(0.5 * (0.5 * T_PI - 1e-9));
    size_t h = width / 2, lo = k >= h ? k - h : 0, hi = k + h < n ? k + h : n - 1;
    rot_quat c;
    ck_assert(rot_i_quat_normalize_near_unit(in[k], &c));
    double sx = 0, sy = 0, sz = 0, sw = 0, wsum = 0, cmin = 1.0;
    for (size_t j = lo; j <= hi; j++) {
        rot_quat u;
        ck_assert(rot_i_quat_normalize_near_unit(in[j], &u));
        double wj = w ? w[j + h - k] : 1.0;
        double d = (u.x * c.x + u.y * c.y) + (u.z * c.z + u.w * c.w);
        /* d == 0 (a half turn from the centre): the documented tie-break by
         * the canonical signs of the sample and the centre */
        double f = d < 0.0 ? -wj : wj;
        if (d == 0.0)
            f = wj * def_canon_sign(u) * def_canon_sign(c);
        sx += f * u.x;
        sy += f * u.y;
        sz += f * u.z;
        sw += f * u.w;
        wsum += wj;
        if (wj > 0.0 && fabs(d) < cmin)
            cmin = fabs(d);
    }
    if (!(wsum > 0.0))
        return ROT_EDOM;
    double s2 = sx * sx + sy * sy + sz * sz + sw * sw;
    ck_assert(s2 > 1e-290 && s2 < 1e290);
    double kk = (1.0 / sqrt(s2)) * def_canon_sign(rot_i_quat(sx, sy, sz, sw));
    rot_quat r = rot_i_quat(sx * kk, sy * kk, sz * kk, sw * kk);
    if (!(cmin > cos_quick)) {
        for (size_t j = lo; j <= hi; j++) {
            rot_quat u;
            ck_assert(rot_i_quat_normalize_near_unit(in[j], &u));
            if ((w ? w[j + h - k] : 1.0) > 0.0 && !(fabs(rot_i_qdot(u, r)) > cos_rule))
                return ROT_EDEGENERATE;
        }
    }
    *out = r;
    return ROT_OK;
}

START_TEST(test_quat_chain_matches_definition)
{
    enum { N = 97 };
    t_rng r = {2024};
    rot_quat in[N], out[N], ref[N];
    const size_t widths[9] = {1, 3, 5, 7, 9, 15, 21, 31, 33};
    int checked_fail = 0, checked_ok = 0;
    for (int kind = 0; kind < 6; kind++)
        for (int wi = 0; wi < 9; wi++)
            for (int ki = 0; ki < 3; ki++) {
                size_t width = widths[wi];
                double kern[33];
                const double *w = NULL;
                if (ki == 1) {
                    rot_smooth_kernel_binomial(width, kern);
                    w = kern;
                } else if (ki == 2) {
                    for (size_t j = 0; j < width; j++)
                        kern[j] = t_rng_uniform(&r) < 0.25 ? 0.0 : t_rng_uniform(&r);
                    kern[width / 2] = 1.0;
                    w = kern;
                }
                /* steps: kind 0 smooth, 1 near the chain threshold for
                 * h = 2 (links of 0.3 to 0.45 rad), 2 about z only, 3 with
                 * outliers, 4 non-unit, 5 fast spin (windows fail) */
                double step = kind == 1 ? 0.38 : kind == 5 ? 0.9 : 0.03;
                rot_quat q = t_rng_quat(&r);
                if (kind == 2)
                    q = rot_i_quat(0.0, 0.0, sin(0.3), cos(0.3));
                for (int k = 0; k < N; k++) {
                    rot_vec3 v = {step * (t_rng_uniform(&r) - 0.5), step * (t_rng_uniform(&r) - 0.5),
                                  step * (t_rng_uniform(&r) - 0.5)};
                    if (kind == 1)
                        v.x = step * (0.8 + 0.4 * t_rng_uniform(&r));
                    if (kind == 2)
                        v = (rot_vec3){0.0, 0.0, step * (t_rng_uniform(&r) - 0.2)};
                    rot_quat d;
                    rot_quat_from_rotvec(&v, &d);
                    q = qmul(q, d);
                    in[k] = q;
                    if (kind == 3 && k % 17 == 5)
                        in[k] = qmul(q, rz(2.8));
                    if (kind == 4)
                        in[k].x *= 1.0 + 1e-9 * (double)(k % 5), in[k].w *= k % 7 ? 1.0 : 3.0;
                    if (t_rng_uniform(&r) < 0.5)
                        in[k] = rot_i_qneg(in[k]);
                }
                rot_status expect = ROT_OK;
                size_t fail = N;
                for (size_t k = 0; k < N; k++) {
                    expect = ref_quat_window(in, N, w, width, k, &ref[k]);
                    if (expect != ROT_OK) {
                        fail = k;
                        break;
                    }
                }
                for (int k = 0; k < N; k++)
                    out[k] = rot_i_quat(7, 7, 7, 7);
                rot_smooth_info info;
                rot_status st = rot_smooth_ex(ROT_SMOOTH_QUAT, in, N, w, width, NULL, out, &info);
                if (st != expect || info.index != fail)
                    ck_abort_msg("kind %d width %zu kernel %d: status %d index %zu, expected %d %zu",
                                 kind, width, ki, st, info.index, expect, fail);
                if (memcmp(out, ref, fail * sizeof out[0]) != 0)
                    ck_abort_msg("kind %d width %zu kernel %d: outputs differ", kind, width, ki);
                for (size_t k = fail; k < N; k++)
                    ck_assert_double_eq(out[k].x, 7.0);
                if (st == ROT_OK) {
                    stream_matches(ROT_SMOOTH_QUAT, in, N, w, width);
                    checked_ok++;
                } else {
                    checked_fail++;
                }
            }
    /* both outcomes were exercised */
    ck_assert_int_gt(checked_ok, 50);
    ck_assert_int_gt(checked_fail, 10);
}
END_TEST

START_TEST(test_streaming_errors)
{
    rot_smoother *s = (rot_smoother *)&s; /* must stay as is on error */
    rot_smoother *keep = s;
    double w3[3] = {1, 2, 1}, bad[3] = {1, -1, 1};
    ck_assert_int_eq(rot_smoother_create(ROT_SMOOTH_QUAT, w3, 3, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_create(ROT_SMOOTH_QUAT, w3, 2, NULL, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_create(ROT_SMOOTH_QUAT, w3, 0, NULL, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_create((rot_smooth_method)5, w3, 3, NULL, &s), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_create(ROT_SMOOTH_QUAT, bad, 3, NULL, &s), ROT_EDOM);
    rot_smooth_options opt;
    ck_assert_int_eq(rot_smooth_options_init(&opt, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
    opt.tolerance = -1;
    ck_assert_int_eq(rot_smoother_create(ROT_SMOOTH_QUAT, w3, 3, &opt, &s), ROT_EINVAL);
    ck_assert_ptr_eq(s, keep);
    rot_smoother_free(NULL);
    rot_smoother_reset(NULL);

    ck_assert_int_eq(rot_smoother_create(ROT_SMOOTH_SVD, w3, 3, NULL, &s), ROT_OK);
    rot_quat q = rz(0.1), o = {7, 7, 7, 7}, nanq = {ROT_NAN, 0, 0, 1};
    size_t c = 5;
    ck_assert_int_eq(rot_smoother_push(NULL, &q, &o, &c, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_push(s, NULL, &o, &c, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_push(s, &q, NULL, &c, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_push(s, &q, &o, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_push(s, &nanq, &o, &c, NULL), ROT_EDOM);
    ck_assert_uint_eq(c, 5); /* nothing changed */
    ck_assert_int_eq(rot_smoother_push(s, &q, &o, &c, NULL), ROT_OK);
    ck_assert_uint_eq(c, 0);
    ck_assert_int_eq(rot_smoother_flush(s, NULL, &c, NULL), ROT_EINVAL); /* 1 pending */
    ck_assert_int_eq(rot_smoother_flush(s, &o, NULL, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_flush(NULL, &o, &c, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_smoother_flush(s, &o, &c, NULL), ROT_OK);
    ck_assert_uint_eq(c, 1);
    ck_assert_double_le(t_quat_diff(&o, &q), 2e-16);
    ck_assert_int_eq(rot_smoother_flush(s, NULL, &c, NULL), ROT_OK); /* nothing pending */
    ck_assert_uint_eq(c, 0);
    rot_smoother_free(s);

    /* A window error in the stream: that output is skipped, the stream
     * goes on; the index names the sample. */
    ck_assert_int_eq(rot_smoother_create(ROT_SMOOTH_QUAT, NULL, 5, NULL, &s), ROT_OK);
    const double a[8] = {0, 0.1, 0.2, 3.0, 0.3, 0.4, 0.5, 0.6};
    int errors = 0;
    size_t outs = 0;
    for (int k = 0; k < 8; k++) {
        rot_quat in = rz(a[k]);
        rot_smooth_info info = {77, 0};
        rot_status st = rot_smoother_push(s, &in, &o, &c, &info);
        if (st != ROT_OK) {
            ck_assert_int_eq(st, ROT_EDEGENERATE);
            ck_assert_uint_eq(c, 0);
            ck_assert_uint_eq(info.index, (size_t)k - 2);
            errors++;
        }
        outs += c;
    }
    /* the windows of outputs 1..5 hold the sample at 3.0 rad, more than
     * pi/2 from their mean (about 0.8 to 1.0 rad); output 0 (0, 0.1, 0.2)
     * and outputs 6, 7 are fine */
    ck_assert_int_eq(errors, 5);
    ck_assert_uint_eq(outs, 1);
    rot_quat rest[2];
    rot_smooth_info info;
    ck_assert_int_eq(rot_smoother_flush(s, rest, &c, &info), ROT_OK);
    ck_assert_uint_eq(c, 2);
    ck_assert_uint_eq(info.index, 8);

    /* A failure inside flush: {0, 0.1, 0.2, 0.3, 3.0}; the windows of
     * outputs 2, 3 and 4 hold the 3.0 sample. Output 2 fails at its push,
     * output 3 in flush (nothing written, index 3), and the smoother is
     * reset. */
    const double b[5] = {0, 0.1, 0.2, 0.3, 3.0};
    outs = 0;
    for (int k = 0; k < 5; k++) {
        rot_quat in = rz(b[k]);
        rot_status stp = rot_smoother_push(s, &in, &o, &c, &info);
        ck_assert_int_eq(stp, k == 4 ? ROT_EDEGENERATE : ROT_OK);
        outs += c;
    }
    ck_assert_uint_eq(outs, 2);
    c = 9;
    ck_assert_int_eq(rot_smoother_flush(s, rest, &c, &info), ROT_EDEGENERATE);
    ck_assert_uint_eq(c, 0);
    ck_assert_uint_eq(info.index, 3);
    /* reset: a new sequence starts from scratch */
    rot_quat z = rz(0.0);
    ck_assert_int_eq(rot_smoother_push(s, &z, &o, &c, NULL), ROT_OK);
    ck_assert_uint_eq(c, 0);
    ck_assert_int_eq(rot_smoother_flush(s, rest, &c, NULL), ROT_OK);
    ck_assert_uint_eq(c, 1);
    ck_assert_double_le(t_quat_diff(&rest[0], &z), DBL_EPSILON);
    rot_smoother_free(s);
}
END_TEST

/* ---- recorded trajectory ---------------------------------------------------- */

/* TUM fr1/xyz ground truth (3000 poses at ~100 Hz; 4-decimal quaternions,
 * normalised here) as the clean trajectory; a noisy copy with 0.02 rad
 * per-axis noise (fixed seed) and random sign flips. Every smoother must
 * reduce the RMS error by a similar amount. */
START_TEST(test_tum_noisy_trajectory)
{
    size_t rows = 0;
    double *t = t_read_table(ROT_EXAMPLE_DATA "/tum-fr1-xyz/groundtruth.txt", 8, &rows);
    ck_assert_ptr_nonnull(t);
    ck_assert_uint_ge(rows, 2900);
    size_t n = rows;
    rot_quat *clean = malloc(n * sizeof *clean), *noisy = malloc(n * sizeof *noisy),
             *out = malloc(n * sizeof *out);
    ck_assert(clean && noisy && out);
    t_rng r = {20120101};
    double e0 = 0.0;
    for (size_t k = 0; k < n; k++) {
        rot_quat q = rot_i_quat(t[8 * k + 4], t[8 * k + 5], t[8 * k + 6], t[8 * k + 7]);
        ck_assert_int_eq(rot_quat_normalize(&q, &clean[k]), ROT_OK);
        rot_vec3 v = {0.02 * t_rng_normal(&r), 0.02 * t_rng_normal(&r), 0.02 * t_rng_normal(&r)};
        rot_quat d;
        rot_quat_from_rotvec(&v, &d);
        noisy[k] = qmul(clean[k], d);
        if (t_rng_uniform(&r) < 0.5)
            noisy[k] = rot_i_qneg(noisy[k]);
        double dd = qdist(noisy[k], clean[k]);
        e0 += dd * dd;
    }
    e0 = sqrt(e0 / (double)n);
    double g[13];
    rot_smooth_kernel_gaussian(13, 2.5, g);
    double ratio[3];
    for (int m = 0; m < 3; m++) {
        ck_assert_int_eq(rot_smooth(ALL[m], noisy, n, g, 13, out), ROT_OK);
        double e = 0.0;
        for (size_t k = 0; k < n; k++) {
            double dd = qdist(out[k], clean[k]);
            e += dd * dd;
        }
        ratio[m] = sqrt(e / (double)n) / e0;
    }
    /* White noise through a Gaussian of sigma 2.5 samples keeps
     * sqrt(sum g^2) ~ 1/sqrt(2 sqrt(pi) 2.5) = 0.34 of it; the motion adds
     * a little bias. */
    for (int m = 0; m < 3; m++)
        if (!(ratio[m] < 0.45))
            ck_abort_msg("method %d: error ratio %g", m, ratio[m]);
    double lo = fmin(ratio[0], fmin(ratio[1], ratio[2]));
    double hi = fmax(ratio[0], fmax(ratio[1], ratio[2]));
    if (!(hi / lo < 1.02))
        ck_abort_msg("ratios differ: %g %g %g", ratio[0], ratio[1], ratio[2]);
    free(clean);
    free(noisy);
    free(out);
    free(t);
}
END_TEST


/* ---- QUAT: the lane kernels against the definition ----------------------
 * rot_smooth_ex's QUAT loop takes 4 samples (first pass) and 4 outputs
 * (chained windows) at a time on AVX2 and leaves groups it cannot take to
 * the scalar loops: a sample with | |q|^2 - 1 | > 2^-20, a window sum with
 * w = 0, the last < 4 of a run or block. Here such events sit at every
 * position mod 4, on both sides of the 128-sample block boundaries, with
 * lengths that end at every phase: under every available dispatch target
 * the outputs are the definition's (ref_quat_window above) bit for bit,
 * the same bits on every target, and the streaming smoother's. */
START_TEST(test_quat_lanes_match_definition)
{
    enum { NMAX = 300 };
    static const size_t ns[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 127, 128, 129, 130, 131, 259, 300};
    static const size_t widths[] = {3, 5, 7, 9};
    rot_quat in[NMAX], ref[NMAX], out[NMAX], first[NMAX];
    t_rng r = {4141};
    int zero_w_windows = 0;
    for (int kind = 0; kind < 3; kind++) {
        /* kind 0: non-unit samples at positions p with p % 4 == phase;
         * kind 1: jumps of 0.7 rad (links that fail the chain test);
         * kind 2: half turns about an axis turning in the x-y plane
         * (w = 0 exactly, so every window sum has w = 0) */
        rot_quat q = t_rng_quat(&r);
        for (size_t k = 0; k < NMAX; k++) {
            rot_vec3 v = {0.02 * t_rng_normal(&r), 0.02 * t_rng_normal(&r),
                          0.02 * t_rng_normal(&r)};
            if (kind == 1 && k % 37 == (size_t)(k / 37) % 4)
                v.x += 0.7;
            rot_quat d;
            rot_quat_from_rotvec(&v, &d);
            q = qmul(q, d);
            in[k] = q;
            if (kind == 0 && k % 29 == (size_t)(k / 29) % 4)
                in[k].y *= 1.0 + 1e-5 * (1.0 + (double)(k % 3)); /* |q|^2 - 1 > 2^-20 */
            if (kind == 2) {
                double a = 0.01 * (double)k + 0.002 * t_rng_normal(&r);
                in[k] = rot_i_quat(cos(a), sin(a), 0.0, 0.0);
            }
            if (t_rng_uniform(&r) < 0.5)
                in[k] = rot_i_qneg(in[k]);
        }
        for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++)
            for (size_t wi = 0; wi < sizeof widths / sizeof widths[0]; wi++)
                for (int ki = 0; ki < 2; ki++) {
                    size_t n = ns[ni], width = widths[wi];
                    double kern[9];
                    const double *w = NULL;
                    if (ki == 1) {
                        rot_smooth_kernel_binomial(width, kern);
                        w = kern;
                    }
                    size_t fail = n;
                    for (size_t k = 0; k < n; k++)
                        if (ref_quat_window(in, n, w, width, k, &ref[k]) != ROT_OK) {
                            fail = k;
                            break;
                        }
                    if (kind == 2 && fail == n)
                        zero_w_windows++;
                    int targets = 0;
                    for (int isa = 0; isa < (int)ROT_I_ISA_COUNT; isa++) {
                        if (!rot_i_isa_force((rot_i_isa_t)isa))
                            continue;
                        for (size_t k = 0; k < n; k++)
                            out[k] = rot_i_quat(7, 7, 7, 7);
                        rot_smooth_info info;
                        rot_status st =
                            rot_smooth_ex(ROT_SMOOTH_QUAT, in, n, w, width, NULL, out, &info);
                        if ((fail == n) != (st == ROT_OK) || info.index != fail)
                            ck_abort_msg("kind %d n %zu width %zu kernel %d isa %d: status %d "
                                         "index %zu, expected index %zu",
                                         kind, n, width, ki, isa, st, info.index, fail);
                        if (memcmp(out, ref, fail * sizeof out[0]) != 0)
                            ck_abort_msg("kind %d n %zu width %zu kernel %d isa %d: outputs "
                                         "differ from the definition",
                                         kind, n, width, ki, isa);
                        if (targets++ == 0)
                            memcpy(first, out, n * sizeof out[0]);
                        else
                            ck_assert(memcmp(first, out, n * sizeof out[0]) == 0);
                        if (st == ROT_OK)
                            stream_matches(ROT_SMOOTH_QUAT, in, n, w, width);
                    }
                    ck_assert_int_ge(targets, 1);
                }
    }
    rot_i_isa_reset();
    ck_assert_int_gt(zero_w_windows, 20); /* the w = 0 sums were exercised */
}
END_TEST

/* ---- batch = stream: the README's Gaussian kernel of width 9 -------------
 * A noisy trajectory of 3000 samples (random walk, 0.02 rad noise, random
 * signs, slightly non-unit), a Gaussian kernel of width 9 (the README's
 * rot_smooth_kernel_gaussian(9, sigma, w)), for every method: the streaming
 * outputs are the batch outputs bit for bit. */
START_TEST(test_stream_equals_batch_gaussian9)
{
    enum { N = 3000 };
    t_rng r = {4242};
    rot_quat *in = malloc(N * sizeof *in);
    ck_assert_ptr_nonnull(in);
    rot_quat q = t_rng_quat(&r);
    for (int k = 0; k < N; k++) {
        rot_vec3 v = {0.01 * t_rng_normal(&r), 0.01 * t_rng_normal(&r), 0.01 * t_rng_normal(&r)};
        rot_vec3 e = {0.02 * t_rng_normal(&r), 0.02 * t_rng_normal(&r), 0.02 * t_rng_normal(&r)};
        rot_quat d, noise;
        rot_quat_from_rotvec(&v, &d);
        rot_quat_from_rotvec(&e, &noise);
        q = qmul(q, d);
        in[k] = qmul(q, noise);
        if (t_rng_uniform(&r) < 0.5)
            in[k] = rot_i_qneg(in[k]);
        in[k].y *= 1.0 + 1e-6 * (t_rng_uniform(&r) - 0.5);
    }
    const double sigmas[3] = {1.0, 2.0, 1.5}; /* the README uses 2 */
    for (int si = 0; si < 3; si++) {
        double g[9];
        ck_assert_int_eq(rot_smooth_kernel_gaussian(9, sigmas[si], g), ROT_OK);
        for (int m = 0; m < ROT_SMOOTH_METHOD_COUNT; m++)
            stream_matches((rot_smooth_method)m, in, N, g, 9);
    }
    free(in);
}
END_TEST

/* ---- the options scheme and the method values ------------------------------ */

START_TEST(test_options_scheme)
{
    rot_quat in[30], out[30];
    for (int k = 0; k < 30; k++)
        in[k] = rz(0.01 * k);
    static const rot_smooth_options init = ROT_SMOOTH_OPTIONS_INIT;
    rot_smooth_options o;
    memset(&o, 0xab, sizeof o);
    ck_assert_int_eq(rot_smooth_options_init(&o, ROT_SMOOTH_OPTIONS_VERSION), ROT_OK);
    ck_assert(memcmp(&o, &init, sizeof o) == 0);
    ck_assert_double_eq(o.tolerance, 1e-14);
    ck_assert_int_eq(o.max_iterations, 1000);
    ck_assert_int_eq(rot_smooth_options_init(NULL, ROT_SMOOTH_OPTIONS_VERSION), ROT_EINVAL);
    unsigned char buf[sizeof(rot_smooth_options) + 64];
    memset(buf, 0x5c, sizeof buf);
    ck_assert_int_eq(rot_smooth_options_init((rot_smooth_options *)(void *)buf, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_options_init((rot_smooth_options *)(void *)buf,
                                             ROT_SMOOTH_OPTIONS_VERSION + 1),
                     ROT_EINVAL);
    for (size_t i = 0; i < sizeof buf; i++)
        ck_assert_uint_eq(buf[i], 0x5c);
    ck_assert_int_eq(rot_smooth_options_init((rot_smooth_options *)(void *)buf,
                                             ROT_SMOOTH_OPTIONS_VERSION),
                     ROT_OK);
    for (size_t i = sizeof(rot_smooth_options); i < sizeof buf; i++)
        ck_assert_uint_eq(buf[i], 0x5c);
    for (int m = 0; m < ROT_SMOOTH_METHOD_COUNT; m++) {
        rot_smooth_method me = (rot_smooth_method)m;
        rot_smooth_options z;
        memset(&z, 0, sizeof z);
        rot_smooth_options nv = ROT_SMOOTH_OPTIONS_INIT;
        nv.version = ROT_SMOOTH_OPTIONS_VERSION + 1;
        for (int k = 0; k < 30; k++)
            out[k] = rot_i_quat(5, 5, 5, 5);
        rot_smooth_info info = {77, -7};
        ck_assert_int_eq(rot_smooth_ex(me, in, 30, NULL, 5, &z, out, &info), ROT_ENOTINIT);
        ck_assert_int_eq(rot_smooth_ex(me, in, 30, NULL, 5, &nv, out, &info), ROT_EINVAL);
        for (int k = 0; k < 30; k++)
            ck_assert_double_eq(out[k].x, 5.0);
        ck_assert_uint_eq(info.index, 77);
        ck_assert_int_eq(info.max_iterations, -7);
        rot_smoother *sm = (rot_smoother *)(void *)buf;
        ck_assert_int_eq(rot_smoother_create(me, NULL, 5, &z, &sm), ROT_ENOTINIT);
        ck_assert_int_eq(rot_smoother_create(me, NULL, 5, &nv, &sm), ROT_EINVAL);
        ck_assert_ptr_eq(sm, (rot_smoother *)(void *)buf);
        /* the macro's struct gives the defaults' outputs */
        rot_smooth_options d = ROT_SMOOTH_OPTIONS_INIT;
        rot_quat a[30];
        ck_assert_int_eq(rot_smooth_ex(me, in, 30, NULL, 5, &d, a, NULL), ROT_OK);
        ck_assert_int_eq(rot_smooth_ex(me, in, 30, NULL, 5, NULL, out, NULL), ROT_OK);
        ck_assert(memcmp(a, out, sizeof a) == 0);
    }
}
END_TEST

static rot_quat qaxis_x(double a)
{
    return rot_i_quat(sin(0.5 * a), 0.0, 0.0, cos(0.5 * a));
}

START_TEST(test_method_values)
{
    ck_assert_int_eq(ROT_SMOOTH_KARCHER, 0);
    ck_assert_int_eq(ROT_SMOOTH_QUAT, 1);
    ck_assert_int_eq(ROT_SMOOTH_SVD, 2);
    ck_assert_int_eq(ROT_SMOOTH_METHOD_COUNT, 3);
    rot_quat in[9], out[9], ref;
    for (int k = 0; k < 9; k++)
        in[k] = qmul(rz(0.03 * k * k), qaxis_x(0.02 * k));
    /* each smoothing method's window mean is the averaging method of the
     * same value (width 9 over 9 samples: the centre's window is all) */
    for (int m = 0; m < ROT_SMOOTH_METHOD_COUNT; m++) {
        ck_assert_int_eq(rot_smooth((rot_smooth_method)m, in, 9, NULL, 9, out), ROT_OK);
        ck_assert_int_eq(rot_mean((rot_mean_method)m, in, NULL, 9, &ref), ROT_OK);
        ck_assert_double_lt(qdist(out[4], ref), 1e-13);
        /* and not that of another value */
        rot_quat other;
        ck_assert_int_eq(rot_mean((rot_mean_method)((m + 1) % 3), in, NULL, 9, &other), ROT_OK);
        ck_assert_double_gt(qdist(out[4], other), 1e-9);
    }
    rot_smoother *sm = NULL;
    ck_assert_int_eq(rot_smooth((rot_smooth_method)ROT_SMOOTH_METHOD_COUNT, in, 9, NULL, 3, out),
                     ROT_EINVAL);
    ck_assert_int_eq(
        rot_smoother_create((rot_smooth_method)ROT_SMOOTH_METHOD_COUNT, NULL, 3, NULL, &sm),
        ROT_EINVAL);
    ck_assert_ptr_null(sm);
}
END_TEST

/* ---- SVD: rot_smooth_ex's pair loop against the streaming window and an
 * independent eigenvector ------------------------------------------------
 * rot_smooth_ex takes full SVD windows two at a time in lanes
 * (src/smooth_window.c); the streaming smoother one at a time. Over a
 * sequence of several blocks with a smooth section (one power step, the
 * rule's loop skipped), a wider one (several steps or the SVD itself),
 * samples far from unit norm and random signs, each output must equal the
 * streaming one bit for bit and the top eigenvector of M = sum w q q^T
 * (the q-method; Markley 1988), here by 400 power steps in long double from
 * the centre sample, to 1e-14 rad. An outlier more than pi/2 from its
 * windows' means must stop both at the same window, with the same outputs
 * before it. */
static double ref_svd_angle(const rot_quat *in, size_t n, const double *w, size_t width, size_t k,
                            rot_quat got)
{
    size_t h = width / 2, lo = k >= h ? k - h : 0, hi = k + h < n ? k + h : n - 1;
    long double m[4][4] = {{0}};
    for (size_t j = lo; j <= hi; j++) {
        long double u[4] = {(long double)in[j].x, (long double)in[j].y, (long double)in[j].z,
                            (long double)in[j].w};
        long double nn = sqrtl(u[0] * u[0] + u[1] * u[1] + u[2] * u[2] + u[3] * u[3]);
        long double wj = (long double)(w ? w[j + h - k] : 1.0);
        for (int a = 0; a < 4; a++)
            for (int b = 0; b < 4; b++)
                m[a][b] += wj * (u[a] / nn) * (u[b] / nn);
    }
    long double x[4] = {(long double)in[k].x, (long double)in[k].y, (long double)in[k].z,
                        (long double)in[k].w};
    for (int it = 0; it < 400; it++) {
        long double y[4] = {0, 0, 0, 0}, s = 0;
        for (int a = 0; a < 4; a++) {
            for (int b = 0; b < 4; b++)
                y[a] += m[a][b] * x[b];
            s += y[a] * y[a];
        }
        s = sqrtl(s);
        for (int a = 0; a < 4; a++)
            x[a] = y[a] / s;
    }
    long double e2 = 0; /* |x - sign(d) got|, the chord: the angle for small ones */
    long double g[4] = {(long double)got.x, (long double)got.y, (long double)got.z,
                        (long double)got.w};
    long double sg = x[0] * g[0] + x[1] * g[1] + x[2] * g[2] + x[3] * g[3] < 0 ? -1 : 1;
    for (int a = 0; a < 4; a++)
        e2 += (x[a] - sg * g[a]) * (x[a] - sg * g[a]);
    return (double)(2.0L * sqrtl(e2)); /* rotation angle ~ twice the S^3 chord */
}

/* The SVD batch loop's outputs (widths and kernels of the two tests below):
 * the streaming smoother's bits, within 1e-14 rad of the window's top
 * eigenvector (ref_svd_angle), canonical sign (w >= 0). */
static void svd_stream_and_eigenvector(const rot_quat *in, size_t N, const double *w,
                                       size_t width, int ki, rot_quat *a)
{
    stream_matches(ROT_SMOOTH_SVD, in, N, w, width);
    ck_assert_int_eq(rot_smooth_ex(ROT_SMOOTH_SVD, in, N, w, width, NULL, a, NULL), ROT_OK);
    for (size_t k = 0; k < N; k++) {
        double err = ref_svd_angle(in, N, w, width, k, a[k]);
        if (!(err <= 1e-14))
            ck_abort_msg("width %zu kernel %d k %zu: %g rad from the eigenvector", width, ki, k,
                         err);
        ck_assert(a[k].w >= 0.0);
    }
}

START_TEST(test_svd_pairs_match_stream_and_eigenvector)
{
    enum { N = 700 };
    t_rng r = {777};
    rot_quat *in = malloc(N * sizeof *in), *a = malloc(N * sizeof *a);
    ck_assert(in && a);
    rot_quat q = t_rng_quat(&r);
    for (int k = 0; k < N; k++) {
        double step = k >= 300 && k < 420 ? 0.08 : 0.01;
        rot_vec3 v = {step * t_rng_normal(&r), step * t_rng_normal(&r), step * t_rng_normal(&r)};
        rot_quat d;
        rot_quat_from_rotvec(&v, &d);
        q = qmul(q, d);
        rot_vec3 e = {0.005 * t_rng_normal(&r), 0.005 * t_rng_normal(&r),
                      0.005 * t_rng_normal(&r)};
        rot_quat noise;
        rot_quat_from_rotvec(&e, &noise);
        in[k] = qmul(q, noise);
        if (t_rng_uniform(&r) < 0.4)
            in[k] = rot_i_qneg(in[k]);
        double sc = k >= 500 && k < 530 ? 1e-3 * (1.0 + (double)(k % 7)) : 1.0;
        in[k] = rot_i_quat(sc * in[k].x, sc * in[k].y, sc * in[k].z, sc * in[k].w);
    }
    const size_t widths[4] = {3, 5, 9, 31};
    double kw[31];
    for (int wi = 0; wi < 4; wi++) {
        size_t width = widths[wi];
        for (int ki = 0; ki < 4; ki++) {
            const double *w = NULL;
            if (ki > 0) {
                rot_smooth_kernel_binomial(width, kw);
                if (ki == 2) /* zero ends: the smallest non-zero weight is inside */
                    kw[0] = kw[width - 1] = 0.0;
                if (ki == 3) /* tiny ends: the rule's loop is not skipped */
                    kw[0] = kw[width - 1] = 1e-9;
                w = kw;
            }
            if (ki == 2 && width == 3)
                continue; /* two zero ends of three leave truncated windows no weight */
            svd_stream_and_eigenvector(in, N, w, width, ki, a);
        }
    }
    /* an outlier 2.2 rad off the path at sample 260 */
    rot_vec3 big = {0.0, 2.2, 0.0};
    rot_quat bq;
    rot_quat_from_rotvec(&big, &bq);
    in[260] = qmul(in[260], bq);
    rot_quat *b = malloc((N + 31) * sizeof *b);
    ck_assert(b);
    for (int wi = 0; wi < 4; wi++) {
        size_t width = widths[wi];
        rot_smooth_kernel_binomial(width, kw);
        for (int ki = 0; ki < 2; ki++) {
            const double *w = ki ? kw : NULL;
            for (size_t k = 0; k < N; k++)
                a[k] = b[k] = rot_i_quat(7, 7, 7, 7);
            rot_smooth_info ia, ib;
            rot_status sa = rot_smooth_ex(ROT_SMOOTH_SVD, in, N, w, width, NULL, a, &ia);
            ck_assert_int_eq(sa, ROT_EDEGENERATE);
            ck_assert_uint_ge(ia.index, 260 - width / 2);
            ck_assert_uint_le(ia.index, 260 + width / 2);
            rot_smoother *s = NULL;
            ck_assert_int_eq(rot_smoother_create(ROT_SMOOTH_SVD, w, width, NULL, &s), ROT_OK);
            size_t got = 0, c = 0;
            rot_status sb = ROT_OK;
            for (size_t k = 0; k < N && sb == ROT_OK; k++) {
                sb = rot_smoother_push(s, &in[k], &b[got], &c, &ib);
                if (sb == ROT_OK)
                    got += c;
            }
            ck_assert_int_eq(sb, ROT_EDEGENERATE);
            ck_assert_uint_eq(ib.index, ia.index);
            ck_assert_uint_eq(got, ia.index);
            ck_assert(memcmp(a, b, got * sizeof *a) == 0);
            for (size_t k = ia.index; k < N; k++)
                ck_assert_double_eq(a[k].x, 7.0);
            rot_smoother_free(s);
        }
    }
    free(in);
    free(a);
    free(b);
}
END_TEST

/* ---- SVD: neighbouring windows that need different numbers of power
 * steps -------------------------------------------------------------------
 * rot_smooth_ex's pair loop gives each lane the steps its own window's
 * bound needs (src/smooth_window.c: one step for a tight window, more as
 * the spread grows), so a pair often mixes a one-step window with a
 * two- or three-step one. Blocks of 40 samples with noise from 0.1 to 8
 * degrees rms (the spread, hence the step count, changes inside and across
 * blocks) on a smooth walk: every output must equal the streaming one bit
 * for bit and the independent long-double eigenvector (ref_svd_angle) to
 * 1e-14 rad, for widths 3 to 15, box and binomial kernels. */
/* A smooth walk (about 0.01 rad per sample) with blocks of 40 samples of
 * noise from 0.1 to 8 degrees rms (with wide = 1, the 11th block 25
 * degrees: windows the power iteration does not take), random signs. */
static void svd_mixed_input(rot_quat *in, size_t n, uint64_t seed, int wide)
{
    static const double noise_deg[12] = {0.1, 0.5, 0.3, 1.0, 0.5, 2.0, 0.2, 4.0, 0.7, 8.0, 0.5, 3.0};
    t_rng r = {seed};
    rot_quat q = t_rng_quat(&r);
    for (size_t k = 0; k < n; k++) {
        rot_vec3 v = {0.006 + 0.002 * t_rng_normal(&r), -0.004 + 0.002 * t_rng_normal(&r),
                      0.005 + 0.002 * t_rng_normal(&r)};
        rot_quat d;
        rot_quat_from_rotvec(&v, &d);
        q = qmul(q, d);
        double deg = wide && (k / 40) % 12 == 10 ? 25.0 : noise_deg[(k / 40) % 12];
        double sig = deg * 3.141592653589793 / 180.0 / sqrt(3.0);
        rot_vec3 e = {sig * t_rng_normal(&r), sig * t_rng_normal(&r), sig * t_rng_normal(&r)};
        rot_quat noise;
        rot_quat_from_rotvec(&e, &noise);
        in[k] = qmul(q, noise);
        if (t_rng_uniform(&r) < 0.5)
            in[k] = rot_i_qneg(in[k]);
    }
}

START_TEST(test_svd_pairs_mixed_steps)
{
    enum { N = 480 };
    rot_quat *in = malloc(N * sizeof *in), *a = malloc(N * sizeof *a);
    ck_assert(in && a);
    svd_mixed_input(in, N, 4242, 0);
    const size_t widths[5] = {3, 5, 7, 9, 15};
    double kw[15];
    for (int wi = 0; wi < 5; wi++) {
        size_t width = widths[wi];
        for (int ki = 0; ki < 2; ki++) {
            const double *w = NULL;
            if (ki) {
                rot_smooth_kernel_binomial(width, kw);
                w = kw;
            }
            svd_stream_and_eigenvector(in, N, w, width, ki, a);
        }
    }
    free(in);
    free(a);
}
END_TEST

/* ---- SVD: every dispatch target, the same bits -------------------------
 * Under AVX2 rot_smooth_ex takes four full SVD windows at a time
 * (src/simd/smooth_svd_avx2.c), otherwise two (src/smooth_window.c); both
 * promise each window the same IEEE operations. Forced in turn, every
 * available target must give the scalar target's status, failing index and
 * output bits, batch and streaming (stream_matches under each target),
 * over lengths that leave every remainder mod 4 and cross the 128-sample
 * blocks, widths 3 to 31, box and binomial kernels, noise blocks needing
 * one to several power steps and a 25 degree block (windows that take the
 * SVD itself, next to ones that do not), and an outlier past pi/2
 * (ROT_EDEGENERATE at the same window). */
START_TEST(test_svd_targets_same_bits)
{
    enum { N = 600 };
    rot_quat *in = malloc(N * sizeof *in), *ref = malloc(N * sizeof *ref),
             *got = malloc(N * sizeof *got);
    ck_assert(in && ref && got);
    static const size_t ns[5] = {37, 130, 261, 514, 600};
    const size_t widths[5] = {3, 5, 9, 15, 31};
    double kw[31];
    for (int set = 0; set < 2; set++) {
        svd_mixed_input(in, N, 99 + (uint64_t)set, 1);
        if (set == 1) { /* an outlier 2.2 rad off the path */
            rot_vec3 big = {0.0, 2.2, 0.0};
            rot_quat bq;
            rot_quat_from_rotvec(&big, &bq);
            in[203] = qmul(in[203], bq);
        }
        for (int ni = 0; ni < 5; ni++)
            for (int wi = 0; wi < 5; wi++)
                for (int ki = 0; ki < 2; ki++) {
                    size_t n = ns[ni], width = widths[wi];
                    const double *w = NULL;
                    if (ki) {
                        rot_smooth_kernel_binomial(width, kw);
                        w = kw;
                    }
                    for (size_t k = 0; k < n; k++)
                        ref[k] = rot_i_quat(7, 7, 7, 7);
                    rot_smooth_info ri = {0}, gi = {0};
                    ck_assert(rot_i_isa_force(ROT_I_ISA_SCALAR));
                    rot_status rs = rot_smooth_ex(ROT_SMOOTH_SVD, in, n, w, width, NULL, ref, &ri);
                    if (set == 0 || n < 190)
                        ck_assert_int_eq(rs, ROT_OK);
                    else
                        ck_assert_int_eq(rs, ROT_EDEGENERATE);
                    for (int isa = 0; isa < (int)ROT_I_ISA_COUNT; isa++) {
                        if (!rot_i_isa_force((rot_i_isa_t)isa))
                            continue;
                        for (size_t k = 0; k < n; k++)
                            got[k] = rot_i_quat(7, 7, 7, 7);
                        rot_status gs =
                            rot_smooth_ex(ROT_SMOOTH_SVD, in, n, w, width, NULL, got, &gi);
                        ck_assert_int_eq(gs, rs);
                        ck_assert_uint_eq(gi.index, ri.index);
                        if (memcmp(got, ref, n * sizeof *got) != 0)
                            ck_abort_msg("set %d n %zu width %zu kernel %d %s: bits differ from "
                                         "the scalar target",
                                         set, n, width, ki, rot_i_isa_name((rot_i_isa_t)isa));
                        if (rs == ROT_OK)
                            stream_matches(ROT_SMOOTH_SVD, in, n, w, width);
                    }
                }
    }
    rot_i_isa_reset();
    free(in);
    free(ref);
    free(got);
}
END_TEST

static Suite *smooth_suite(void)
{
    Suite *s = suite_create("smooth");
    ADD_CASE(s, test_one_axis_closed_forms);
    ADD_CASE(s, test_identity_cases);
    ADD_CASE(s, test_window_too_wide);
    ADD_CASE(s, test_window_rule_index);
    ADD_CASE(s, test_zero_weight_window);
    ADD_CASE(s, test_karcher_options);
    ADD_CASE(s, test_bad_arguments);
    ADD_CASE(s, test_kernels);
    ADD_CASE(s, test_streaming_equals_batch);
    ADD_CASE(s, test_streaming_errors);
    ADD_CASE(s, test_quat_chain_matches_definition);
    ADD_CASE(s, test_quat_lanes_match_definition);
    ADD_CASE_T(s, test_tum_noisy_trajectory, 120);
    ADD_CASE(s, test_stream_equals_batch_gaussian9);
    ADD_CASE(s, test_svd_pairs_match_stream_and_eigenvector);
    ADD_CASE(s, test_svd_pairs_mixed_steps);
    ADD_CASE(s, test_svd_targets_same_bits);
    ADD_CASE(s, test_options_scheme);
    ADD_CASE(s, test_method_values);
    return s;
}

int main(void)
{
    return t_run_suite(smooth_suite());
}
