/* test_smooth_timed.c -- smoothing in time: rot_smooth_timed, the streaming
 * rot_timed_smoother_*, rot_pose_smooth_timed and rot_pose_timed_smoother_*.
 *
 * References are independent of the code under test: the kernels are
 * transcribed here from the header's formulas, windows are found here from
 * the documented rule (|t[j] - t[k]| <= H within a segment), and the means
 * come from rot_smooth_ex (evenly spaced times) or rot_mean_ex (any
 * times). Also: segments and gaps, the recorded TUM fr1/xyz trajectory with
 * duplicates and gaps (the "done when"), batch = streaming bit for
 * bit, the documented capacity rule, every error of the contract and the
 * window errors. */
#include "testutil.h"

#include "internal.h"

#include "testutil_case.h"

#include <float.h>

static const rot_smooth_method ALL[3] = {ROT_SMOOTH_QUAT, ROT_SMOOTH_SVD, ROT_SMOOTH_KARCHER};
static const char *const MNAME[3] = {"QUAT", "SVD", "KARCHER"};
static const rot_time_kernel KERNELS[3] = {ROT_TIME_KERNEL_TRIWEIGHT, ROT_TIME_KERNEL_GAUSSIAN,
                                           ROT_TIME_KERNEL_BOX};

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

static double qdiff_max(rot_quat a, rot_quat b)
{
    return fmax(fmax(fabs(a.x - b.x), fabs(a.y - b.y)), fmax(fabs(a.z - b.z), fabs(a.w - b.w)));
}

/* The kernels as the header writes them, transcribed independently:
 * triweight (1 - (d/H)^2)^3 through pow, Gaussian exp(-d^2 / (2 sigma^2)),
 * box 1. */
static double ref_kernel(rot_time_kernel k, double d, double H, double sigma)
{
    switch (k) {
    case ROT_TIME_KERNEL_TRIWEIGHT:
        return pow(1.0 - (d * d) / (H * H), 3.0);
    case ROT_TIME_KERNEL_GAUSSIAN: {
        double s = sigma > 0.0 ? sigma : H / 3.0;
        return exp(-(d * d) / (2.0 * s * s));
    }
    case ROT_TIME_KERNEL_BOX:
        return 1.0;
    }
    return NAN;
}

static rot_timed_options topt(rot_time_kernel k, double sigma, double max_gap)
{
    rot_timed_options o;
    ck_assert_int_eq(rot_timed_options_init(&o, ROT_TIMED_OPTIONS_VERSION), ROT_OK);
    o.kernel = k;
    o.sigma = sigma;
    o.max_gap = max_gap;
    return o;
}

/* A wandering trajectory: steps of about `step` rad, random signs, norms a
 * little off 1. */
static void walk(t_rng *r, rot_quat *q, size_t n, double step)
{
    rot_quat c = t_rng_quat(r);
    for (size_t k = 0; k < n; k++) {
        rot_vec3 v = {step * t_rng_normal(r), step * t_rng_normal(r), step * t_rng_normal(r)};
        rot_quat d;
        rot_quat_from_rotvec(&v, &d);
        c = qmul(c, d);
        q[k] = t_rng_uniform(r) < 0.3 ? rot_i_qneg(c) : c;
        q[k].w *= 1.0 + 1e-6 * t_rng_normal(r);
    }
}

/* ---- evenly spaced times = rot_smooth_ex ------------------------------------
 * t_k = 1000 + k/64 (exact in binary) and H = 7/64: the time offsets are
 * exactly (j - 7)/64, so the timed window of k is rot_smooth_ex's window of
 * width 15 with the kernel weights K((j - 7) dt). The weights are computed
 * here by the header's formulas (another transcription: pow, d^2 / H^2), so
 * they differ from the library's by a few ulps; the means then differ by a
 * few ulps too: bound 4 DBL_EPSILON per component for QUAT and SVD (the
 * weights' relative error of ~3 eps times a window spread below 0.2 rad),
 * and KARCHER's step tolerance 1e-14 (plus 4 eps) since a few-ulp change of
 * the weights can move its stopping point. The box has no weights to round:
 * the bits equal rot_smooth_ex's. Ends: both truncate and renormalise. */
START_TEST(test_even_spacing_equals_sample_window)
{
    enum { N = 120, W = 15, HS = 7 };
    const double dt = 1.0 / 64.0, H = HS * dt;
    t_rng r = {11};
    rot_quat in[N], a[N], b[N];
    double t[N];
    walk(&r, in, N, 0.02);
    for (int k = 0; k < N; k++)
        t[k] = 1000.0 + (double)k * dt;
    const double sigmas[2] = {0.0, 0.05};
    double worst[3][3] = {{0}};
    for (int m = 0; m < 3; m++)
        for (int ki = 0; ki < 3; ki++)
            for (int si = 0; si < (KERNELS[ki] == ROT_TIME_KERNEL_GAUSSIAN ? 2 : 1); si++) {
                rot_timed_options o = topt(KERNELS[ki], sigmas[si], 0.0);
                ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, H, &o, a, NULL), ROT_OK);
                double w[W];
                for (int j = 0; j < W; j++)
                    w[j] = ref_kernel(KERNELS[ki], (double)(j - HS) * dt, H, sigmas[si]);
                const double *wk = KERNELS[ki] == ROT_TIME_KERNEL_BOX ? NULL : w;
                ck_assert_int_eq(rot_smooth_ex(ALL[m], in, N, wk, W, NULL, b, NULL), ROT_OK);
                if (!wk) {
                    ck_assert_msg(memcmp(a, b, sizeof a) == 0, "%s box: not the same bits",
                                  MNAME[m]);
                    continue;
                }
                double tol = 4 * DBL_EPSILON + (ALL[m] == ROT_SMOOTH_KARCHER ? 1e-14 : 0.0);
                for (int k = 0; k < N; k++) {
                    double e = qdiff_max(a[k], b[k]);
                    worst[m][ki] = fmax(worst[m][ki], e);
                    ck_assert_msg(e <= tol, "%s kernel %d sigma %g k %d: %g", MNAME[m], ki,
                                  sigmas[si], k, e);
                }
            }
    for (int m = 0; m < 3; m++)
        printf("even spacing vs rot_smooth_ex, %s: triweight %.2g eps, gaussian %.2g eps\n",
               MNAME[m], worst[m][0] / DBL_EPSILON, worst[m][1] / DBL_EPSILON);
}
END_TEST

/* ---- uneven times = rot_mean_ex of the window -------------------------------
 * Random uneven times (exponential steps, some repeated times), random
 * half-widths; each output against rot_mean_ex of the window found here
 * (|t[j] - t[k]| <= H) with the weights K(t[j] - t[k]) computed here. The
 * smoothers' window means equal rot_mean's to rounding (header): QUAT's
 * one-pass sum and SVD's power iteration against rot_mean's own paths, 8
 * DBL_EPSILON per component (measured below 2); KARCHER both to the step
 * tolerance 1e-14. */
START_TEST(test_uneven_equals_window_mean)
{
    enum { N = 200 };
    t_rng r = {7};
    rot_quat in[N], out[N];
    double t[N];
    double worst[3] = {0};
    for (int trial = 0; trial < 6; trial++) {
        walk(&r, in, N, 0.03);
        double tt = 5.0 * t_rng_uniform(&r);
        for (int k = 0; k < N; k++) {
            t[k] = tt;
            if (t_rng_uniform(&r) > 0.1) /* 10 % repeated times */
                tt += -0.01 * log(1.0 - t_rng_uniform(&r));
        }
        double H = 0.02 + 0.06 * t_rng_uniform(&r);
        for (int m = 0; m < 3; m++)
            for (int ki = 0; ki < 3; ki++) {
                double sigma = ki == 1 && trial % 2 ? 0.5 * H : 0.0;
                rot_timed_options o = topt(KERNELS[ki], sigma, 0.0);
                ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, H, &o, out, NULL), ROT_OK);
                for (int k = 0; k < N; k++) {
                    rot_quat win[N];
                    double w[N];
                    size_t c = 0;
                    for (int j = 0; j < N; j++) {
                        double d = t[j] - t[k];
                        if (fabs(d) <= H) {
                            win[c] = in[j];
                            w[c++] = ref_kernel(KERNELS[ki], d, H, sigma);
                        }
                    }
                    rot_quat ref;
                    ck_assert_int_eq(rot_mean_ex((rot_mean_method)ALL[m], win, w, c, NULL, &ref,
                                                 NULL),
                                     ROT_OK);
                    double e = t_quat_diff(&out[k], &ref);
                    if (ALL[m] != ROT_SMOOTH_KARCHER)
                        worst[m] = fmax(worst[m], e);
                    double tol = ALL[m] == ROT_SMOOTH_KARCHER ? 1e-14 + 8 * DBL_EPSILON
                                                              : 8 * DBL_EPSILON;
                    ck_assert_msg(e <= tol, "trial %d %s kernel %d k %d (window %zu): %g", trial,
                                  MNAME[m], ki, k, c, e);
                }
            }
    }
    printf("uneven times vs rot_mean_ex of the window: QUAT %.2g eps, SVD %.2g eps\n",
           worst[0] / DBL_EPSILON, worst[1] / DBL_EPSILON);
}
END_TEST

/* ---- the documented capacity rule ---------------------------------------------
 * The streaming ring holds every sample from the start of the oldest
 * pending output's window to the newest sample. Before sample i is
 * pushed, the pending outputs are those whose windows hold sample i - 1;
 * the smallest capacity that takes the whole sequence is the largest
 * (i + 1) - lo(e_i), e_i the first of them and lo(e_i) the first sample
 * of its window. Found here by a plain search. */
static int same_segment(const double *t, size_t a, size_t b, double gap)
{
    for (size_t j = a; j < b; j++)
        if (t[j + 1] - t[j] > gap)
            return 0;
    return 1;
}

static size_t min_capacity(const double *t, size_t n, double H, double max_gap)
{
    double gap = max_gap > 0.0 ? max_gap : (double)INFINITY;
    size_t need = 1;
    for (size_t i = 1; i < n; i++) {
        size_t e = 0;
        while (!(same_segment(t, e, i - 1, gap) && t[i - 1] - t[e] <= H))
            e++;
        size_t lo = 0;
        while (!(same_segment(t, lo, e, gap) && t[e] - t[lo] <= H))
            lo++;
        if (i + 1 - lo > need)
            need = i + 1 - lo;
    }
    return need;
}

/* The most samples in a closed time span of 2H (the header's bound is this
 * plus one). */
static size_t most_in_span(const double *t, size_t n, double H)
{
    size_t best = 0;
    for (size_t a = 0; a < n; a++) {
        size_t c = 0;
        for (size_t j = a; j < n && t[j] - t[a] <= 2.0 * H; j++)
            c++;
        if (c > best)
            best = c;
    }
    return best;
}

/* Random uneven times with repeated times and gaps. */
static void uneven_times(t_rng *r, double *t, size_t n, double dt, double gap_every)
{
    double tt = 100.0 * t_rng_uniform(r);
    for (size_t k = 0; k < n; k++) {
        t[k] = tt;
        double u = t_rng_uniform(r);
        if (u < 0.08)
            continue; /* a repeated time */
        if (u < 0.08 + gap_every)
            tt += 30.0 * dt * (1.0 + t_rng_uniform(r)); /* a gap */
        else
            tt += dt * (0.2 + 1.6 * t_rng_uniform(r));
    }
}

/* ---- batch = streaming, bit for bit --------------------------------------------- */

typedef struct stream_run {
    size_t got, most_per_push;
    int erange;
} stream_run;

/* Push t/in through a rotation smoother of capacity cap, collecting the
 * outputs and their times (bit-for-bit checks are the caller's). */
static stream_run run_rot_stream(rot_smooth_method m, const double *t, const rot_quat *in,
                                 size_t n, double H, const rot_timed_options *o, size_t cap,
                                 rot_quat *out, double *tout)
{
    stream_run res = {0, 0, 0};
    rot_timed_smoother *s = NULL;
    ck_assert_int_eq(rot_timed_smoother_create(m, H, cap, o, &s), ROT_OK);
    rot_quat *buf = malloc(cap * sizeof *buf);
    double *tb = malloc(cap * sizeof *tb);
    ck_assert(buf && tb);
    for (size_t i = 0; i < n; i++) {
        size_t c = 99;
        rot_status st = rot_timed_smoother_push(s, t[i], &in[i], tb, buf, &c, NULL);
        if (st == ROT_ERANGE) {
            res.erange = 1;
            break;
        }
        ck_assert_int_eq(st, ROT_OK);
        ck_assert_uint_le(c, cap);
        memcpy(out + res.got, buf, c * sizeof *buf);
        memcpy(tout + res.got, tb, c * sizeof *tb);
        res.got += c;
        if (c > res.most_per_push)
            res.most_per_push = c;
    }
    if (!res.erange) {
        size_t c = 99;
        rot_smooth_info info = {0, 0};
        ck_assert_int_eq(rot_timed_smoother_flush(s, tb, buf, &c, &info), ROT_OK);
        ck_assert_uint_eq(info.index, n);
        memcpy(out + res.got, buf, c * sizeof *buf);
        memcpy(tout + res.got, tb, c * sizeof *tb);
        res.got += c;
    }
    free(buf);
    free(tb);
    rot_timed_smoother_free(s);
    return res;
}

static stream_run run_pose_stream(rot_smooth_method m, const double *t, const rot_pose *in,
                                  size_t n, double H, const rot_vec3 *bp,
                                  const rot_timed_options *o, size_t cap, rot_pose *out,
                                  double *tout)
{
    stream_run res = {0, 0, 0};
    rot_pose_timed_smoother *s = NULL;
    ck_assert_int_eq(rot_pose_timed_smoother_create(m, H, cap, o, bp, &s), ROT_OK);
    rot_pose *buf = malloc(cap * sizeof *buf);
    double *tb = malloc(cap * sizeof *tb);
    ck_assert(buf && tb);
    for (size_t i = 0; i < n; i++) {
        size_t c = 99;
        rot_status st = rot_pose_timed_smoother_push(s, t[i], &in[i], tb, buf, &c, NULL);
        if (st == ROT_ERANGE) {
            res.erange = 1;
            break;
        }
        ck_assert_int_eq(st, ROT_OK);
        memcpy(out + res.got, buf, c * sizeof *buf);
        memcpy(tout + res.got, tb, c * sizeof *tb);
        res.got += c;
        if (c > res.most_per_push)
            res.most_per_push = c;
    }
    if (!res.erange) {
        size_t c = 99;
        ck_assert_int_eq(rot_pose_timed_smoother_flush(s, tb, buf, &c, NULL), ROT_OK);
        memcpy(out + res.got, buf, c * sizeof *buf);
        memcpy(tout + res.got, tb, c * sizeof *tb);
        res.got += c;
    }
    free(buf);
    free(tb);
    rot_pose_timed_smoother_free(s);
    return res;
}

START_TEST(test_batch_equals_stream)
{
    enum { N = 400 };
    t_rng r = {31};
    rot_quat *in = malloc(N * sizeof *in), *a = malloc(N * sizeof *a), *b = malloc(N * sizeof *b);
    rot_pose *pin = malloc(N * sizeof *pin), *pa = malloc(N * sizeof *pa),
             *pb = malloc(N * sizeof *pb);
    double *t = malloc(N * sizeof *t), *tout = malloc(N * sizeof *tout);
    ck_assert(in && a && b && pin && pa && pb && t && tout);
    const rot_vec3 bp = {0.3, -0.2, 0.1};
    int multi = 0, tight = 0;
    for (int trial = 0; trial < 4; trial++) {
        const double dt = 0.01, H = (2.0 + 6.0 * t_rng_uniform(&r)) * dt;
        uneven_times(&r, t, N, dt, 0.02);
        walk(&r, in, N, 0.02);
        for (int k = 0; k < N; k++) {
            pin[k].q = in[k];
            pin[k].t = rot_i_vec3(1e3 + sin(0.1 * k), 2.0 * cos(0.07 * k), 0.01 * k);
        }
        for (int m = 0; m < 3; m++)
            for (int ki = 0; ki < 3; ki++) {
                rot_timed_options o = topt(KERNELS[ki], 0.0, trial % 2 ? 5.0 * dt : 0.0);
                double gap = trial % 2 ? 5.0 * dt : 0.0;
                ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, H, &o, a, NULL), ROT_OK);
                ck_assert_int_eq(rot_pose_smooth_timed(ALL[m], t, pin, N, H, &bp, &o, pa, NULL),
                                 ROT_OK);
                size_t cmin = min_capacity(t, N, H, gap);
                ck_assert_uint_le(cmin, most_in_span(t, N, H) + 1);
                const size_t caps[4] = {cmin, cmin + 1, 2 * cmin + 3, 1000};
                for (int ci = 0; ci < 4; ci++) {
                    stream_run sr = run_rot_stream(ALL[m], t, in, N, H, &o, caps[ci], b, tout);
                    ck_assert(!sr.erange);
                    ck_assert_uint_eq(sr.got, N);
                    ck_assert_msg(memcmp(a, b, N * sizeof *a) == 0,
                                  "%s kernel %d cap %zu: stream != batch", MNAME[m], ki,
                                  caps[ci]);
                    ck_assert(memcmp(t, tout, N * sizeof *t) == 0);
                    multi |= sr.most_per_push > 1;
                    sr = run_pose_stream(ALL[m], t, pin, N, H, &bp, &o, caps[ci], pb, tout);
                    ck_assert(!sr.erange);
                    ck_assert_uint_eq(sr.got, N);
                    ck_assert_msg(memcmp(pa, pb, N * sizeof *pa) == 0,
                                  "%s kernel %d cap %zu: pose stream != batch", MNAME[m], ki,
                                  caps[ci]);
                    ck_assert(memcmp(t, tout, N * sizeof *t) == 0);
                }
                /* one less than the minimum: refused (ROT_ERANGE) at some push */
                if (cmin > 1) {
                    stream_run sr = run_rot_stream(ALL[m], t, in, N, H, &o, cmin - 1, b, tout);
                    ck_assert(sr.erange);
                    sr = run_pose_stream(ALL[m], t, pin, N, H, &bp, &o, cmin - 1, pb, tout);
                    ck_assert(sr.erange);
                    tight++;
                }
                /* the pose rotations are the rotation smoother's */
                for (int k = 0; k < N; k++)
                    ck_assert(memcmp(&pa[k].q, &a[k], sizeof a[k]) == 0);
            }
    }
    ck_assert(multi);
    ck_assert_int_gt(tight, 0);
    free(in);
    free(a);
    free(b);
    free(pin);
    free(pa);
    free(pb);
    free(t);
    free(tout);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("smooth_timed");
    ADD_CASE(s, test_even_spacing_equals_sample_window);
    ADD_CASE_T(s, test_uneven_equals_window_mean, 60);
    ADD_CASE_T(s, test_batch_equals_stream, 120);
    return s;
}

int main(void)
{
    return t_run_suite(suite());
}
