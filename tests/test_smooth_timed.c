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
#include "contract_util.h" /* first: it sets _GNU_SOURCE */

#include "internal.h"
#include "smooth_timed.h"

#include "testutil_case.h"

static const rot_smooth_method ALL[3] = {ROT_SMOOTH_QUAT, ROT_SMOOTH_SVD, ROT_SMOOTH_KARCHER};
static const char *const MNAME[3] = {"QUAT", "SVD", "KARCHER"};
static const rot_time_kernel KERNELS[3] = {ROT_TIME_KERNEL_TRIWEIGHT, ROT_TIME_KERNEL_GAUSSIAN,
                                           ROT_TIME_KERNEL_BOX};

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
    return (double)NAN;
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

/* Positions of the timed pose smoother on uneven times with gaps: the
 * local linear fit of the header, transcribed here independently as the
 * 2x2 normal equations of the weighted line a + b d over k's window,
 * solved in long double (Cramer's rule), evaluated at d = 0. */
START_TEST(test_pose_positions_local_linear)
{
    enum { N = 300 };
    t_rng r = {71};
    rot_quat q[N];
    rot_pose in[N], out[N];
    double t[N];
    walk(&r, q, N, 0.02);
    double tt = 1000.0, x = 0, y = 0, z = 0;
    for (int k = 0; k < N; k++) {
        t[k] = tt;
        double u = t_rng_uniform(&r);
        tt += u < 0.05 ? 0.0 : u > 0.97 ? 0.5 : -0.01 * log(1.0 - t_rng_uniform(&r));
        x += 0.01 + 0.002 * t_rng_normal(&r);
        y += 0.002 * t_rng_normal(&r);
        z -= 0.003 + 0.002 * t_rng_normal(&r);
        in[k].q = q[k];
        in[k].t = V(x, y, z);
    }
    const double H = 0.05, gap = 0.2;
    double worst = 0.0;
    for (int ki = 0; ki < 3; ki++) {
        rot_timed_options o = topt(KERNELS[ki], 0.0, gap);
        ck_assert_int_eq(rot_pose_smooth_timed(ROT_SMOOTH_QUAT, t, in, N, H, NULL, &o, out, NULL),
                         ROT_OK);
        for (int k = 0; k < N; k++) {
            long double s0 = 0, s1 = 0, s2 = 0, p0[3] = {0}, p1[3] = {0};
            for (int j = 0; j < N; j++) {
                int same = 1; /* no step > gap between j and k */
                for (int i = (j < k ? j : k); i < (j < k ? k : j); i++)
                    same &= !(t[i + 1] - t[i] > gap);
                double dd = t[j] - t[k];
                if (!same || fabs(dd) > H)
                    continue;
                long double d = (long double)dd;
                long double w = (long double)ref_kernel(KERNELS[ki], dd, H, 0.0);
                long double pj[3] = {(long double)in[j].t.x, (long double)in[j].t.y,
                                     (long double)in[j].t.z};
                s0 += w;
                s1 += w * d;
                s2 += w * d * d;
                for (int c = 0; c < 3; c++) {
                    p0[c] += w * pj[c];
                    p1[c] += w * d * pj[c];
                }
            }
            long double det = s0 * s2 - s1 * s1;
            double ref[3];
            for (int c = 0; c < 3; c++)
                ref[c] = det > 1e-30L * s0 * s2 ? (double)((s2 * p0[c] - s1 * p1[c]) / det)
                                                : (double)(p0[c] / s0);
            double e = fmax(fmax(fabs(out[k].t.x - ref[0]), fabs(out[k].t.y - ref[1])),
                            fabs(out[k].t.z - ref[2]));
            worst = fmax(worst, e);
            ck_assert_msg(e <= 1e-12, "kernel %d k %d: %g", ki, k, e);
        }
    }
    printf("timed pose positions vs the local linear fit: %.2g m (positions ~%.1f m)\n", worst,
           fabs(x) + fabs(z));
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

/* ---- segments and gaps ------------------------------------------------------
 * Windows never cross a step > max_gap: the whole sequence smoothed at
 * once equals each segment smoothed alone (bit for bit, also for poses),
 * so a sample beyond a gap changes nothing on this side; a step of exactly
 * max_gap does not split; max_gap 0 and +INFINITY do not split at all; a
 * segment of one sample returns that sample. */
START_TEST(test_gaps_split_segments)
{
    enum { N = 300 };
    t_rng r = {5};
    rot_quat in[N], whole[N], part[N];
    rot_pose pin[N], pwhole[N], ppart[N];
    double t[N];
    const double dt = 0.01, gap = 0.05, H = 0.045;
    uneven_times(&r, t, N, dt, 0.03);
    walk(&r, in, N, 0.03);
    for (int k = 0; k < N; k++) {
        pin[k].q = in[k];
        pin[k].t = V(sin(0.05 * k), 0.3 * k * dt, 1.0);
    }
    int segments = 0, singles = 0;
    for (int m = 0; m < 3; m++)
        for (int ki = 0; ki < 3; ki++) {
            rot_timed_options o = topt(KERNELS[ki], 0.0, gap);
            ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, H, &o, whole, NULL), ROT_OK);
            ck_assert_int_eq(rot_pose_smooth_timed(ALL[m], t, pin, N, H, NULL, &o, pwhole, NULL),
                             ROT_OK);
            size_t a = 0;
            while (a < N) {
                size_t b = a + 1;
                while (b < N && !(t[b] - t[b - 1] > gap))
                    b++;
                /* [a, b) is a segment (found here from the rule) */
                ck_assert_int_eq(rot_smooth_timed(ALL[m], t + a, in + a, b - a, H, &o, part, NULL),
                                 ROT_OK);
                ck_assert(memcmp(part, whole + a, (b - a) * sizeof *part) == 0);
                ck_assert_int_eq(
                    rot_pose_smooth_timed(ALL[m], t + a, pin + a, b - a, H, NULL, &o, ppart, NULL),
                    ROT_OK);
                ck_assert(memcmp(ppart, pwhole + a, (b - a) * sizeof *ppart) == 0);
                if (b - a == 1) {
                    /* alone: the sample itself (normalised; canonical for QUAT) */
                    rot_quat u = in[a];
                    double nn = sqrt(u.x * u.x + u.y * u.y + u.z * u.z + u.w * u.w);
                    u = Q(u.x / nn, u.y / nn, u.z / nn, u.w / nn);
                    ck_assert_double_le(t_quat_diff(&whole[a], &u), 2 * DBL_EPSILON);
                    if (ALL[m] == ROT_SMOOTH_QUAT)
                        ck_assert(whole[a].w >= 0.0);
                    ck_assert_double_le(t_vec_diff(&pwhole[a].t, &pin[a].t), 0.0);
                    singles++;
                }
                segments++;
                a = b;
            }
        }
    ck_assert_int_gt(segments, 9 * 5);
    ck_assert_int_gt(singles, 0);

    /* a step of exactly max_gap does not split, one ulp more does: times
     * k/8 (exact), max_gap 1/8 */
    double te[40];
    for (int k = 0; k < 40; k++)
        te[k] = (double)k / 8.0;
    rot_quat x[40], y[40];
    rot_timed_options o = topt(ROT_TIME_KERNEL_TRIWEIGHT, 0.0, 0.125);
    rot_timed_options onone = topt(ROT_TIME_KERNEL_TRIWEIGHT, 0.0, 0.0);
    rot_timed_options oinf = topt(ROT_TIME_KERNEL_TRIWEIGHT, 0.0, (double)INFINITY);
    rot_timed_options osplit = topt(ROT_TIME_KERNEL_TRIWEIGHT, 0.0, nextafter(0.125, 0.0));
    for (int m = 0; m < 3; m++) {
        ck_assert_int_eq(rot_smooth_timed(ALL[m], te, in, 40, 0.5, &o, x, NULL), ROT_OK);
        ck_assert_int_eq(rot_smooth_timed(ALL[m], te, in, 40, 0.5, &onone, y, NULL), ROT_OK);
        ck_assert(memcmp(x, y, sizeof x) == 0);
        ck_assert_int_eq(rot_smooth_timed(ALL[m], te, in, 40, 0.5, &oinf, y, NULL), ROT_OK);
        ck_assert(memcmp(x, y, sizeof x) == 0);
        /* every step splits: each sample alone */
        ck_assert_int_eq(rot_smooth_timed(ALL[m], te, in, 40, 0.5, &osplit, y, NULL), ROT_OK);
        for (int k = 0; k < 40; k++) {
            rot_quat z;
            ck_assert_int_eq(rot_smooth_ex(ALL[m], &in[k], 1, NULL, 1, NULL, &z, NULL), ROT_OK);
            ck_assert(memcmp(&y[k], &z, sizeof z) == 0);
        }
    }
}
END_TEST

/* ---- the recorded trajectory (the "done when") ---------------------------
 * tests/data/fr1xyz_dups_gap.txt: TUM fr1/xyz ground truth (TUM format
 * t tx ty tz qx qy qz qw) with 19 repeated lines, a 1 s cut-out and the
 * recording's own 110 ms gap. Smoothed in seconds (Gaussian, H = 75 ms,
 * about the sample window of width 15 at 100 Hz) with max_gap = 50 ms, and
 * by sample count (rot_pose_smooth, width 15, Gaussian kernel of sigma
 * 7/3 samples). The move of a pose is its change by the smoother; "near a
 * gap" means within H of a sample next to a step > max_gap (where a sample
 * window would reach across).
 *   Rotations: the largest move near a gap is not larger than elsewhere.
 *   Positions: at a segment end the window is one-sided (the truncated and
 *   renormalised window of the contract), so on a moving camera its mean
 *   lies at the window's mean time tbar_k = sum w t / sum w rather than at
 *   t_k (the first sample after the 1 s cut-out moves at 0.24 m/s and lags
 *   by about 20 ms: 5.8 mm, against 4.8 mm at most elsewhere). The move is
 *   therefore measured against the raw trajectory at tbar_k (linear
 *   interpolation between the raw positions, tbar_k = t_k for a symmetric
 *   window), for every sample alike; near a gap it is then not larger than
 *   elsewhere. The raw moves are printed as well.
 *   By sample count the windows reach across the gaps: positions near a gap
 *   move more than ten times as much as elsewhere (and as in time). */
static size_t read_tum(const char *path, double **t_out, rot_pose **p_out)
{
    FILE *f = fopen(path, "r");
    ck_assert_ptr_nonnull(f);
    size_t cap = 4096, n = 0;
    double *t = malloc(cap * sizeof *t);
    rot_pose *p = malloc(cap * sizeof *p);
    ck_assert(t && p);
    char line[512];
    double t0 = 0.0;
    while (fgets(line, sizeof line, f)) {
        double v[8];
        if (line[0] == '#' ||
            sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4],
                   &v[5], &v[6], &v[7]) != 8)
            continue;
        ck_assert_uint_lt(n, cap);
        if (n == 0)
            t0 = v[0];
        t[n] = v[0] - t0; /* exact: both are multiples of the same ulp */
        p[n].t = V(v[1], v[2], v[3]);
        p[n].q = Q(v[4], v[5], v[6], v[7]);
        n++;
    }
    fclose(f);
    *t_out = t;
    *p_out = p;
    return n;
}

START_TEST(test_recorded_gaps_done_when)
{
    double *t;
    rot_pose *in;
    size_t n = read_tum(ROT_TEST_DATA "/fr1xyz_dups_gap.txt", &t, &in);
    ck_assert_uint_gt(n, 2900);
    const double H = 0.075, gap = 0.05;
    int dups = 0, gaps = 0;
    for (size_t k = 1; k < n; k++) {
        dups += t[k] == t[k - 1];
        gaps += t[k] - t[k - 1] > gap;
    }
    ck_assert_int_eq(dups, 19);
    ck_assert_int_eq(gaps, 2);
    unsigned char *near = calloc(n, 1);
    ck_assert_ptr_nonnull(near);
    for (size_t j = 0; j + 1 < n; j++)
        if (t[j + 1] - t[j] > gap)
            for (size_t k = 0; k < n; k++)
                if (fabs(t[k] - t[j]) <= H || fabs(t[k] - t[j + 1]) <= H)
                    near[k] = 1;
    rot_pose *out = malloc(n * sizeof *out), *cnt = malloc(n * sizeof *cnt);
    ck_assert(out && cnt);
    double kern[15];
    ck_assert_int_eq(rot_smooth_kernel_gaussian(15, 7.0 / 3.0, kern), ROT_OK);
    for (int m = 0; m < 3; m++) {
        rot_timed_options o = topt(ROT_TIME_KERNEL_GAUSSIAN, 0.0, gap);
        ck_assert_int_eq(rot_pose_smooth_timed(ALL[m], t, in, n, H, NULL, &o, out, NULL), ROT_OK);
        ck_assert_int_eq(rot_pose_smooth(ALL[m], in, n, kern, 15, NULL, NULL, cnt, NULL), ROT_OK);
        /* [near][0: rotation, 1: position] */
        double tm[2][2] = {{0}}, cm[2][2] = {{0}};
        for (size_t k = 0; k < n; k++) {
            int nr = near[k];
            rot_vec3 d = V(out[k].t.x - in[k].t.x, out[k].t.y - in[k].t.y, out[k].t.z - in[k].t.z);
            rot_vec3 dc = V(cnt[k].t.x - in[k].t.x, cnt[k].t.y - in[k].t.y, cnt[k].t.z - in[k].t.z);
            tm[nr][0] = fmax(tm[nr][0], qdist(out[k].q, in[k].q));
            tm[nr][1] = fmax(tm[nr][1], t_vnorm(&d));
            cm[nr][0] = fmax(cm[nr][0], qdist(cnt[k].q, in[k].q));
            cm[nr][1] = fmax(cm[nr][1], t_vnorm(&dc));
        }
        const double deg = 180.0 / T_PI;
        printf("fr1/xyz %s, largest move near a gap / elsewhere:\n"
               "  in time:      %.3f / %.3f deg, %.2f / %.2f mm\n"
               "  sample count: %.3f / %.3f deg, %.1f / %.1f mm\n",
               MNAME[m], tm[1][0] * deg, tm[0][0] * deg, 1e3 * tm[1][1], 1e3 * tm[0][1],
               cm[1][0] * deg, cm[0][0] * deg, 1e3 * cm[1][1], 1e3 * cm[0][1]);
        /* the "done when": no pose next to a gap moves more than
         * poses elsewhere, rotation and position (positions by the local
         * linear fit, which has no lag at the truncated windows) */
        ck_assert_double_le(tm[1][0], tm[0][0]);
        ck_assert_double_le(tm[1][1], tm[0][1]);
        ck_assert_double_gt(cm[1][0], tm[1][0]);
        ck_assert_double_gt(cm[1][1], 10.0 * cm[0][1]);
        ck_assert_double_gt(cm[1][1], 10.0 * tm[1][1]);
    }
    free(near);
    free(out);
    free(cnt);
    free(t);
    free(in);
}
END_TEST

/* ---- tiny weights ------------------------------------------------------------
 * A Gaussian much narrower than H: weights from 1 (the centre) down
 * through 1e-22, 1e-300, subnormals and 0. The largest weight of every
 * window is K(0) = 1, so no window needs the scaled copy of extreme
 * weights: the result is rot_mean_ex's of the same weights (which does
 * not scale them either, its largest being 1), to its rounding. */
START_TEST(test_tiny_gaussian_weights)
{
    enum { N = 60 };
    t_rng r = {3};
    rot_quat in[N], out[N];
    double t[N];
    walk(&r, in, N, 0.05);
    for (int k = 0; k < N; k++)
        t[k] = 0.01 * k + 0.004 * t_rng_uniform(&r);
    const double H = 0.1, sigma = 0.001;
    int tiny = 0, subnormal = 0;
    for (int m = 0; m < 3; m++) {
        rot_timed_options o = topt(ROT_TIME_KERNEL_GAUSSIAN, sigma, 0.0);
        ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, H, &o, out, NULL), ROT_OK);
        for (int k = 0; k < N; k++) {
            rot_quat win[N];
            double w[N];
            size_t c = 0;
            for (int j = 0; j < N; j++) {
                double d = t[j] - t[k];
                if (fabs(d) <= H) {
                    win[c] = in[j];
                    w[c] = ref_kernel(ROT_TIME_KERNEL_GAUSSIAN, d, H, sigma);
                    tiny += w[c] > 0.0 && w[c] < 1e-200;
                    subnormal += w[c] > 0.0 && w[c] < DBL_MIN;
                    c++;
                }
            }
            rot_quat ref;
            ck_assert_int_eq(rot_mean_ex((rot_mean_method)ALL[m], win, w, c, NULL, &ref, NULL),
                             ROT_OK);
            double tol = ALL[m] == ROT_SMOOTH_KARCHER ? 1e-14 + 8 * DBL_EPSILON : 8 * DBL_EPSILON;
            ck_assert_double_le(t_quat_diff(&out[k], &ref), tol);
        }
    }
    ck_assert_int_gt(tiny, 0);
    ck_assert_int_gt(subnormal, 0);
}
END_TEST

/* Extreme half-widths and sigmas (any finite value > 0 is valid): a
 * subnormal H (windows of repeated times only), a huge H (one window of
 * every sample), subnormal and huge sigma; each output against rot_mean_ex
 * of the window with the weights computed here. */
START_TEST(test_extreme_scales)
{
    enum { N = 12 };
    double t[N];
    rot_quat in[N], out[N];
    t_rng r = {21};
    walk(&r, in, N, 0.05);
    for (int k = 0; k < N; k++)
        t[k] = 0.25 * (k / 2); /* pairs of repeated times */
    const struct { rot_time_kernel k; double H, sigma; } cases[] = {
        {ROT_TIME_KERNEL_TRIWEIGHT, D_SUB, 0.0},   {ROT_TIME_KERNEL_TRIWEIGHT, 1e-310, 0.0},
        {ROT_TIME_KERNEL_TRIWEIGHT, DBL_MAX, 0.0}, {ROT_TIME_KERNEL_TRIWEIGHT, 1e300, 0.0},
        {ROT_TIME_KERNEL_GAUSSIAN, 1.0, D_SUB},    {ROT_TIME_KERNEL_GAUSSIAN, 1.0, 1e-300},
        {ROT_TIME_KERNEL_GAUSSIAN, DBL_MAX, 0.0},  {ROT_TIME_KERNEL_GAUSSIAN, 1.0, DBL_MAX},
        {ROT_TIME_KERNEL_BOX, D_SUB, 0.0},         {ROT_TIME_KERNEL_BOX, DBL_MAX, 0.0},
    };
    for (size_t ci = 0; ci < sizeof cases / sizeof cases[0]; ci++)
        for (int m = 0; m < 3; m++) {
            rot_timed_options o = topt(cases[ci].k, cases[ci].sigma, 0.0);
            ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, cases[ci].H, &o, out, NULL),
                             ROT_OK);
            for (int k = 0; k < N; k++) {
                rot_quat win[N];
                double w[N];
                size_t c = 0;
                for (int j = 0; j < N; j++) {
                    double d = t[j] - t[k];
                    if (fabs(d) <= cases[ci].H) {
                        win[c] = in[j];
                        /* the header's formulas, with the quotients taken
                         * as such (d/H, d/sigma: no overflowing squares) */
                        double u = d / (cases[ci].k == ROT_TIME_KERNEL_GAUSSIAN
                                            ? (cases[ci].sigma > 0.0 ? cases[ci].sigma
                                                                     : cases[ci].H / 3.0)
                                            : cases[ci].H);
                        w[c++] = cases[ci].k == ROT_TIME_KERNEL_BOX        ? 1.0
                                 : cases[ci].k == ROT_TIME_KERNEL_GAUSSIAN ? exp(-0.5 * u * u)
                                                                           : pow(1.0 - u * u, 3.0);
                    }
                }
                rot_quat ref;
                ck_assert_int_eq(
                    rot_mean_ex((rot_mean_method)ALL[m], win, w, c, NULL, &ref, NULL), ROT_OK);
                double tol = ALL[m] == ROT_SMOOTH_KARCHER ? 1e-14 + 8 * DBL_EPSILON
                                                          : 8 * DBL_EPSILON;
                ck_assert_msg(t_quat_diff(&out[k], &ref) <= tol, "case %zu %s k %d: %g", ci,
                              MNAME[m], k, t_quat_diff(&out[k], &ref));
            }
        }
}
END_TEST

/* ---- streaming: sequences, flush, reset --------------------------------------- */

START_TEST(test_stream_sequences)
{
    enum { N = 150 };
    t_rng r = {17};
    rot_quat in[N], a[N], b[N], buf[64];
    rot_pose pin[N], pa[N], pbuf[64];
    double t[N], tb[64];
    uneven_times(&r, t, N, 0.01, 0.02);
    walk(&r, in, N, 0.02);
    for (int k = 0; k < N; k++) {
        pin[k].q = in[k];
        pin[k].t = V(0.01 * k, 1.0, -2.0);
    }
    const double H = 0.04;
    rot_timed_options o = topt(ROT_TIME_KERNEL_TRIWEIGHT, 0.0, 0.05);
    for (int m = 0; m < 3; m++) {
        rot_timed_smoother *s;
        rot_pose_timed_smoother *ps;
        ck_assert_int_eq(rot_timed_smoother_create(ALL[m], H, 64, &o, &s), ROT_OK);
        ck_assert_int_eq(rot_pose_timed_smoother_create(ALL[m], H, 64, &o, NULL, &ps), ROT_OK);
        /* three sequences: [0, 50) then flush; [50, 80) then reset (its
         * outputs dropped); [80, N) then flush, with t_out NULL */
        size_t got = 0, pgot = 0, c;
        for (int k = 0; k < N; k++) {
            if (k == 80) {
                rot_timed_smoother_reset(s);
                rot_pose_timed_smoother_reset(ps);
                got = pgot = 80;
            }
            ck_assert_int_eq(rot_timed_smoother_push(s, t[k], &in[k], k < 50 ? tb : NULL, buf, &c,
                                                     NULL),
                             ROT_OK);
            memcpy(b + got, buf, c * sizeof *buf);
            got += c;
            ck_assert_int_eq(rot_pose_timed_smoother_push(ps, t[k], &pin[k], NULL, pbuf, &c, NULL),
                             ROT_OK);
            memcpy(pa + pgot, pbuf, c * sizeof *pbuf);
            pgot += c;
            if (k == 49) {
                rot_smooth_info info = {0, 0};
                ck_assert_int_eq(rot_timed_smoother_flush(s, tb, buf, &c, &info), ROT_OK);
                ck_assert_uint_eq(info.index, 50);
                memcpy(b + got, buf, c * sizeof *buf);
                got += c;
                ck_assert_uint_eq(got, 50);
                ck_assert_int_eq(rot_pose_timed_smoother_flush(ps, NULL, pbuf, &c, &info),
                                 ROT_OK);
                memcpy(pa + pgot, pbuf, c * sizeof *pbuf);
                pgot += c;
            }
        }
        rot_smooth_info info = {0, 0};
        ck_assert_int_eq(rot_timed_smoother_flush(s, NULL, buf, &c, &info), ROT_OK);
        ck_assert_uint_eq(info.index, N - 80);
        memcpy(b + got, buf, c * sizeof *buf);
        got += c;
        ck_assert_uint_eq(got, N);
        ck_assert_int_eq(rot_pose_timed_smoother_flush(ps, NULL, pbuf, &c, NULL), ROT_OK);
        memcpy(pa + pgot, pbuf, c * sizeof *pbuf);
        pgot += c;
        ck_assert_uint_eq(pgot, N);
        /* flush of an empty smoother: nothing, out may be NULL */
        ck_assert_int_eq(rot_timed_smoother_flush(s, NULL, NULL, &c, &info), ROT_OK);
        ck_assert_uint_eq(c, 0);
        ck_assert_uint_eq(info.index, 0);
        ck_assert_int_eq(rot_pose_timed_smoother_flush(ps, NULL, NULL, &c, NULL), ROT_OK);
        ck_assert_uint_eq(c, 0);
        /* the sequences as batches */
        ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, 50, H, &o, a, NULL), ROT_OK);
        ck_assert_int_eq(rot_smooth_timed(ALL[m], t + 80, in + 80, N - 80, H, &o, a + 80, NULL),
                         ROT_OK);
        ck_assert(memcmp(a, b, 50 * sizeof *a) == 0);
        ck_assert(memcmp(a + 80, b + 80, (N - 80) * sizeof *a) == 0);
        rot_pose pref[N];
        ck_assert_int_eq(rot_pose_smooth_timed(ALL[m], t, pin, 50, H, NULL, &o, pref, NULL),
                         ROT_OK);
        ck_assert_int_eq(rot_pose_smooth_timed(ALL[m], t + 80, pin + 80, N - 80, H, NULL, &o,
                                               pref + 80, NULL),
                         ROT_OK);
        ck_assert(memcmp(pref, pa, 50 * sizeof *pa) == 0);
        ck_assert(memcmp(pref + 80, pa + 80, (N - 80) * sizeof *pa) == 0);
        rot_timed_smoother_free(s);
        rot_pose_timed_smoother_free(ps);
    }
    rot_timed_smoother_free(NULL);
    rot_timed_smoother_reset(NULL);
    rot_pose_timed_smoother_free(NULL);
    rot_pose_timed_smoother_reset(NULL);
}
END_TEST

/* ---- window errors -------------------------------------------------------------
 * Times 0 .. 10 (step 1) and 100, H = 2, triweight, max_gap 5: samples
 * 0 .. 9 and 11 are the identity, sample 10 a half turn about z (pi from
 * the others). A window holding both with non-zero weight breaks the
 * window rule: output 8's window reaches sample 10 at |d| = H, weight 0,
 * so it is fine; output 9 (weight 27/64 on sample 10) fails; so does 10;
 * 11 (alone after the gap) is fine. */
static void window_error_data(double *t, rot_quat *q, rot_pose *p)
{
    for (int k = 0; k < 12; k++) {
        t[k] = k < 11 ? (double)k : 100.0;
        q[k] = k == 10 ? Q(0.0, 0.0, 1.0, 0.0) : Q(0.0, 0.0, 0.0, 1.0);
        p[k].q = q[k];
        p[k].t = V((double)k, 0.0, 0.0);
    }
}

START_TEST(test_window_errors)
{
    double t[12];
    rot_quat q[12], out[12], ref[12];
    rot_pose p[12], pout[12];
    window_error_data(t, q, p);
    rot_timed_options o = topt(ROT_TIME_KERNEL_TRIWEIGHT, 0.0, 5.0);
    for (int m = 0; m < 3; m++) {
        /* batch: out[0 .. 8] written, the rest untouched, index 9 */
        sent(out, sizeof out);
        rot_smooth_info info = {77, 77};
        ck_assert_int_eq(rot_smooth_timed(ALL[m], t, q, 12, 2.0, &o, out, &info), ROT_EDEGENERATE);
        ck_assert_uint_eq(info.index, 9);
        ck_assert(is_sent(out + 9, 3 * sizeof *out));
        for (int k = 0; k < 9; k++)
            ck_assert_double_le(t_quat_diff(&out[k], &q[0]), 2 * DBL_EPSILON);
        memcpy(ref, out, sizeof ref);
        sent(pout, sizeof pout);
        info.index = 77;
        ck_assert_int_eq(rot_pose_smooth_timed(ALL[m], t, p, 12, 2.0, NULL, &o, pout, &info),
                         ROT_EDEGENERATE);
        ck_assert_uint_eq(info.index, 9);
        ck_assert(is_sent(pout + 9, 3 * sizeof *pout));
        for (int k = 0; k < 9; k++)
            ck_assert(memcmp(&pout[k].q, &ref[k], sizeof ref[k]) == 0);
        /* in place: the same outputs */
        rot_pose pin[12];
        memcpy(pin, p, sizeof pin);
        ck_assert_int_eq(rot_pose_smooth_timed(ALL[m], t, pin, 12, 2.0, NULL, &o, pin, &info),
                         ROT_EDEGENERATE);
        ck_assert(memcmp(pin, pout, 9 * sizeof *pin) == 0);
        ck_assert(memcmp(pin + 9, p + 9, 3 * sizeof *pin) == 0);

        /* streaming, capacity 8 */
        rot_timed_smoother *s;
        ck_assert_int_eq(rot_timed_smoother_create(ALL[m], 2.0, 8, &o, &s), ROT_OK);
        rot_quat buf[8];
        double tb[8];
        size_t c, got = 0;
        for (int k = 0; k < 11; k++) {
            ck_assert_int_eq(rot_timed_smoother_push(s, t[k], &q[k], tb, buf, &c, &info), ROT_OK);
            memcpy(out + got, buf, c * sizeof *buf);
            got += c;
        }
        ck_assert_uint_eq(got, 8); /* outputs 0 .. 7 */
        /* the push after the gap makes 8, 9, 10 due: 8 is written, 9
         * fails, 10 stays pending */
        sent(buf, sizeof buf);
        sent(tb, sizeof tb);
        info.index = 77;
        ck_assert_int_eq(rot_timed_smoother_push(s, t[11], &q[11], tb, buf, &c, &info),
                         ROT_EDEGENERATE);
        ck_assert_uint_eq(c, 1);
        ck_assert_uint_eq(info.index, 9);
        ck_assert_double_eq(tb[0], t[8]);
        ck_assert(is_sent(buf + 1, sizeof buf - sizeof buf[0]));
        memcpy(out + got, buf, sizeof buf[0]);
        got++;
        ck_assert(memcmp(out, ref, 9 * sizeof *out) == 0);
        /* the next push: 10 (due) fails, nothing written; 11 pending */
        rot_quat id = Q(0.0, 0.0, 0.0, 1.0);
        ck_assert_int_eq(rot_timed_smoother_push(s, 101.0, &id, tb, buf, &c, &info),
                         ROT_EDEGENERATE);
        ck_assert_uint_eq(c, 0);
        ck_assert_uint_eq(info.index, 10);
        /* flush: 11 and 12 */
        ck_assert_int_eq(rot_timed_smoother_flush(s, tb, buf, &c, &info), ROT_OK);
        ck_assert_uint_eq(c, 2);
        ck_assert_uint_eq(info.index, 13);
        ck_assert_double_eq(tb[0], 100.0);
        ck_assert_double_eq(tb[1], 101.0);
        ck_assert_double_le(t_quat_diff(&buf[0], &id), 2 * DBL_EPSILON);
        /* a failure inside flush: the outputs before it, then reset */
        for (int k = 0; k < 11; k++)
            ck_assert_int_eq(rot_timed_smoother_push(s, t[k], &q[k], tb, buf, &c, &info), ROT_OK);
        sent(buf, sizeof buf);
        ck_assert_int_eq(rot_timed_smoother_flush(s, tb, buf, &c, &info), ROT_EDEGENERATE);
        ck_assert_uint_eq(c, 1); /* output 8 */
        ck_assert_uint_eq(info.index, 9);
        ck_assert(memcmp(&buf[0], &ref[8], sizeof buf[0]) == 0);
        ck_assert_int_eq(rot_timed_smoother_flush(s, tb, buf, &c, &info), ROT_OK);
        ck_assert_uint_eq(c, 0); /* reset */
        rot_timed_smoother_free(s);

        /* the pose smoother: the same rules */
        rot_pose_timed_smoother *ps;
        ck_assert_int_eq(rot_pose_timed_smoother_create(ALL[m], 2.0, 8, &o, NULL, &ps), ROT_OK);
        rot_pose pb[8];
        got = 0;
        for (int k = 0; k < 11; k++) {
            ck_assert_int_eq(rot_pose_timed_smoother_push(ps, t[k], &p[k], tb, pb, &c, &info),
                             ROT_OK);
            got += c;
        }
        ck_assert_uint_eq(got, 8);
        ck_assert_int_eq(rot_pose_timed_smoother_push(ps, t[11], &p[11], tb, pb, &c, &info),
                         ROT_EDEGENERATE);
        ck_assert_uint_eq(c, 1);
        ck_assert_uint_eq(info.index, 9);
        ck_assert(memcmp(&pb[0], &pout[8], sizeof pb[0]) == 0);
        ck_assert_int_eq(rot_pose_timed_smoother_flush(ps, tb, pb, &c, &info), ROT_EDEGENERATE);
        ck_assert_uint_eq(c, 0);
        ck_assert_uint_eq(info.index, 10);
        rot_pose_timed_smoother_free(ps);
    }
}
END_TEST

/* KARCHER's iteration cap: ROT_ENOCONV at the first window that needs more,
 * out[index] not written; info->max_iterations the most a window used. */
START_TEST(test_karcher_no_convergence)
{
    enum { N = 30 };
    double t[N];
    rot_quat q[N], out[N];
    for (int k = 0; k < N; k++) {
        t[k] = (double)k;
        /* identical samples (converged at once), then a wobbling turn */
        rot_vec3 v = V(0.0, 0.0, 0.0);
        if (k >= 15)
            v = V(0.05 * (k - 14), 0.03 * sin(1.0 * k), 0.02 * cos(3.0 * k));
        rot_quat_from_rotvec(&v, &q[k]);
    }
    rot_timed_options o = topt(ROT_TIME_KERNEL_BOX, 0.0, 0.0);
    o.max_iterations = 1;
    sent(out, sizeof out);
    rot_smooth_info info = {77, 77};
    rot_status st = rot_smooth_timed(ROT_SMOOTH_KARCHER, t, q, N, 2.0, &o, out, &info);
    ck_assert_int_eq(st, ROT_ENOCONV);
    ck_assert_uint_ge(info.index, 12);
    ck_assert_uint_le(info.index, 13);
    ck_assert(is_sent(out + info.index, (N - info.index) * sizeof *out));
    ck_assert_int_le(info.max_iterations, 1);
    o.max_iterations = 1000;
    ck_assert_int_eq(rot_smooth_timed(ROT_SMOOTH_KARCHER, t, q, N, 2.0, &o, out, &info), ROT_OK);
    ck_assert_uint_eq(info.index, N);
    ck_assert_int_gt(info.max_iterations, 1);
}
END_TEST
/* ---- bad input: every error of the contract ---------------------------------------
 * Outputs and info are pre-filled with a sentinel and must be untouched;
 * inputs are compared with a copy. */

/* The option fields that must be refused with ROT_EINVAL (bad opt). */
static int bad_options(int i, rot_timed_options *o)
{
    *o = topt(ROT_TIME_KERNEL_TRIWEIGHT, 0.0, 0.0);
    switch (i) {
    case 0:
        o->version = ROT_TIMED_OPTIONS_VERSION + 1;
        return 1;
    case 1:
        o->kernel = (rot_time_kernel)ROT_TIME_KERNEL_COUNT;
        return 1;
    case 2:
        o->kernel = (rot_time_kernel)-1;
        return 1;
    case 3:
    case 4:
    case 5:
    case 6:
        o->kernel = ROT_TIME_KERNEL_GAUSSIAN;
        o->sigma = i == 3 ? -1.0 : i == 4 ? D_NAN : i == 5 ? D_INF : -D_SUB;
        return 1;
    case 7:
        o->sigma = 0.5; /* sigma with the triweight */
        return 1;
    case 8:
        o->kernel = ROT_TIME_KERNEL_BOX;
        o->sigma = 0.5;
        return 1;
    case 9:
    case 10:
    case 11:
        o->max_gap = i == 9 ? -1.0 : i == 10 ? D_NAN : -D_INF;
        return 1;
    case 12:
    case 13:
    case 14:
    case 15:
        o->tolerance = i == 12 ? 0.0 : i == 13 ? -1e-14 : i == 14 ? D_NAN : D_INF;
        return 1;
    case 16:
    case 17:
        o->max_iterations = i == 16 ? 0 : -3;
        return 1;
    default:
        return 0;
    }
}

/* rot_smooth_timed and rot_pose_smooth_timed on (t, q) with the expected
 * status: nothing written (out, info), inputs unchanged. */
static void expect_batch(rot_status want, rot_smooth_method m, const double *t,
                         const rot_quat *q, size_t n, double H, const rot_timed_options *o,
                         const char *what)
{
    rot_quat out[16];
    rot_pose pin[16], pout[16];
    double tc[16];
    rot_quat qc_[16];
    ck_assert_uint_le(n, 16);
    for (size_t k = 0; k < n; k++) {
        pin[k].q = q[k];
        pin[k].t = V(0.1 * (double)k, 0.0, 1.0);
    }
    memcpy(tc, t, n * sizeof *t);
    memcpy(qc_, q, n * sizeof *q);
    rot_smooth_info info;
    sent(out, sizeof out);
    sent(&info, sizeof info);
    rot_status st = rot_smooth_timed(m, t, q, n, H, o, out, &info);
    ck_assert_msg(st == want, "%s: rot_smooth_timed %d, expected %d", what, st, want);
    ck_assert_msg(is_sent(out, sizeof out) && SENT_OK(info), "%s: output written", what);
    sent(pout, sizeof pout);
    st = rot_pose_smooth_timed(m, t, pin, n, H, NULL, o, pout, &info);
    ck_assert_msg(st == want, "%s: rot_pose_smooth_timed %d, expected %d", what, st, want);
    ck_assert_msg(is_sent(pout, sizeof pout) && SENT_OK(info), "%s: pose output written", what);
    ck_assert(memcmp(tc, t, n * sizeof *t) == 0 && memcmp(qc_, q, n * sizeof *q) == 0);
}

START_TEST(test_errors_batch)
{
    enum { N = 8 };
    double t[N];
    rot_quat q[N];
    for (int k = 0; k < N; k++) {
        t[k] = 0.1 * k;
        q[k] = rz(0.05 * k);
    }
    rot_quat out[N];
    rot_pose pin[N], pout[N];
    for (int k = 0; k < N; k++) {
        pin[k].q = q[k];
        pin[k].t = V(0.0, 0.0, 0.0);
    }
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = ALL[m];
        /* ROT_EINVAL: NULL, n = 0, method, half-width */
        sent(out, sizeof out);
        sent(pout, sizeof pout);
        ck_assert_int_eq(rot_smooth_timed(me, NULL, q, N, 0.2, NULL, out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_timed(me, t, NULL, N, 0.2, NULL, out, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_timed(me, t, q, N, 0.2, NULL, NULL, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth_timed(me, NULL, pin, N, 0.2, NULL, NULL, pout, &info),
                         ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth_timed(me, t, NULL, N, 0.2, NULL, NULL, pout, &info),
                         ROT_EINVAL);
        ck_assert_int_eq(rot_pose_smooth_timed(me, t, pin, N, 0.2, NULL, NULL, NULL, &info),
                         ROT_EINVAL);
        ck_assert(is_sent(out, sizeof out) && is_sent(pout, sizeof pout));
        expect_batch(ROT_EINVAL, me, t, q, 0, 0.2, NULL, "n = 0");
        const double badh[5] = {0.0, -0.1, D_NAN, D_INF, -D_INF};
        for (int i = 0; i < 5; i++)
            expect_batch(ROT_EINVAL, me, t, q, N, badh[i], NULL, "half-width");
        /* bad option fields, and the newer version */
        rot_timed_options o;
        for (int i = 0; bad_options(i, &o); i++) {
            char what[64];
            snprintf(what, sizeof what, "bad option %d", i);
            expect_batch(ROT_EINVAL, me, t, q, N, 0.2, &o, what);
        }
        /* ROT_ENOTINIT: a zero-initialised struct */
        rot_timed_options z;
        memset(&z, 0, sizeof z);
        expect_batch(ROT_ENOTINIT, me, t, q, N, 0.2, &z, "version 0");
        /* ROT_EDOM: times (NaN, Inf, before the predecessor), samples (zero,
         * NaN, Inf) at several positions */
        for (int pos = 0; pos < N; pos += 3) {
            for (int b = 0; b < 3; b++) {
                double tb[N];
                memcpy(tb, t, sizeof tb);
                tb[pos] = BAD[b];
                expect_batch(ROT_EDOM, me, tb, q, N, 0.2, NULL, "bad time");
                rot_quat qb[N];
                for (int c = 0; c < 4; c++) {
                    memcpy(qb, q, sizeof qb);
                    *qc(&qb[pos], c) = BAD[b];
                    expect_batch(ROT_EDOM, me, t, qb, N, 0.2, NULL, "bad sample");
                }
            }
            if (pos > 0) {
                double tb[N];
                memcpy(tb, t, sizeof tb);
                tb[pos] = nextafter(tb[pos - 1], -1.0);
                expect_batch(ROT_EDOM, me, tb, q, N, 0.2, NULL, "time before its predecessor");
            }
            rot_quat qb[N];
            memcpy(qb, q, sizeof qb);
            qb[pos] = Q(0.0, 0.0, 0.0, 0.0);
            expect_batch(ROT_EDOM, me, t, qb, N, 0.2, NULL, "zero sample");
        }
        /* precedence: a bad argument before bad data */
        double tn[N];
        memcpy(tn, t, sizeof tn);
        tn[2] = D_NAN;
        expect_batch(ROT_EINVAL, me, tn, q, N, -1.0, NULL, "bad half-width and a NaN time");
        /* repeated times and +INFINITY max_gap are fine */
        double tr[N];
        memcpy(tr, t, sizeof tr);
        tr[3] = tr[2];
        o = topt(ROT_TIME_KERNEL_GAUSSIAN, 0.0, D_INF);
        ck_assert_int_eq(rot_smooth_timed(me, tr, q, N, 0.2, &o, out, &info), ROT_OK);
        ck_assert_uint_eq(info.index, N);
        /* overlapping arrays: out over in, out over t (rotations); poses:
         * out == in is fine, any other overlap with in or t is not */
        rot_quat big[2 * N];
        memcpy(big, q, sizeof q);
        sent(big + N, N * sizeof *big);
        ck_assert_int_eq(rot_smooth_timed(me, t, big, N, 0.2, NULL, big + 1, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_smooth_timed(me, t, big, N, 0.2, NULL, big, &info), ROT_EINVAL);
        ck_assert(memcmp(big, q, sizeof q) == 0 && is_sent(big + N, N * sizeof *big));
        rot_quat tq[N];
        double *tt = (double *)(void *)tq; /* t inside out's bytes */
        memcpy(tt, t, sizeof t);
        ck_assert_int_eq(rot_smooth_timed(me, tt, q, N, 0.2, NULL, tq, &info), ROT_EINVAL);
        ck_assert(memcmp(tt, t, sizeof t) == 0);
        rot_pose pbig[2 * N];
        memcpy(pbig, pin, sizeof pin);
        ck_assert_int_eq(rot_pose_smooth_timed(me, t, pbig, N, 0.2, NULL, NULL, pbig + 1, &info),
                         ROT_EINVAL);
        ck_assert(memcmp(pbig, pin, sizeof pin) == 0);
        rot_pose tp[N];
        tt = (double *)(void *)tp;
        memcpy(tt, t, sizeof t);
        ck_assert_int_eq(rot_pose_smooth_timed(me, tt, pin, N, 0.2, NULL, NULL, tp, &info),
                         ROT_EINVAL);
        /* poses: ROT_EDOM for a non-finite translation, body point or
         * body-point position (t + R(q) c overflowing) */
        const rot_vec3 bp_bad = V(0.0, D_NAN, 0.0), bp_big = V(DBL_MAX, 0.0, 0.0);
        sent(pout, sizeof pout);
        sent(&info, sizeof info);
        ck_assert_int_eq(rot_pose_smooth_timed(me, t, pin, N, 0.2, &bp_bad, NULL, pout, &info),
                         ROT_EDOM);
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 3; c++) {
                rot_pose pb[N];
                memcpy(pb, pin, sizeof pb);
                *vc(&pb[5].t, c) = BAD[b];
                ck_assert_int_eq(rot_pose_smooth_timed(me, t, pb, N, 0.2, NULL, NULL, pout, &info),
                                 ROT_EDOM);
            }
        rot_pose pf[N];
        memcpy(pf, pin, sizeof pf);
        pf[4].t = V(DBL_MAX, 0.0, 0.0);
        ck_assert_int_eq(rot_pose_smooth_timed(me, t, pf, N, 0.2, &bp_big, NULL, pout, &info),
                         ROT_EDOM);
        ck_assert(is_sent(pout, sizeof pout) && SENT_OK(info));
        /* out == in: the same as out of place */
        rot_pose pa[N];
        ck_assert_int_eq(rot_pose_smooth_timed(me, t, pin, N, 0.2, NULL, NULL, pa, &info), ROT_OK);
        memcpy(pf, pin, sizeof pf);
        ck_assert_int_eq(rot_pose_smooth_timed(me, t, pf, N, 0.2, NULL, NULL, pf, &info), ROT_OK);
        ck_assert(memcmp(pf, pa, sizeof pa) == 0);
    }
    ck_assert_int_eq(rot_smooth_timed((rot_smooth_method)ROT_SMOOTH_METHOD_COUNT, t, q, N, 0.2,
                                      NULL, out, &info),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_smooth_timed((rot_smooth_method)-1, t, q, N, 0.2, NULL, out, &info),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_smooth_timed((rot_smooth_method)ROT_SMOOTH_METHOD_COUNT, t, pin, N,
                                           0.2, NULL, NULL, pout, &info),
                     ROT_EINVAL);
}
END_TEST

/* Huge counts with a small valid array: ROT_EINVAL before any array is
 * read past its end, no allocation (forked child, guard page). */
static int child_timed_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    rot_smooth_info info;
    for (int m = 0; m < 3; m++) {
        sent(&info, sizeof info);
        rot_status st = rot_smooth_timed(ALL[m], s.t, s.q, n, 1.0, NULL, s.out, &info);
        if (st != ROT_EINVAL || !is_sent(s.out, 3 * sizeof(rot_quat)) || !SENT_OK(info)) {
            fprintf(stderr, "rot_smooth_timed method %d n = %zu: status %d\n", m, n, st);
            ok = 0;
        }
    }
    return ok;
}

static int child_pose_timed_n(size_t n)
{
    small_in s;
    if (!small_alloc(&s))
        return 0;
    int ok = 1;
    rot_pose out[3];
    sent(out, sizeof out);
    for (int m = 0; m < 3; m++) {
        rot_status st = rot_pose_smooth_timed(ALL[m], s.t, s.pose, n, 1.0, NULL, NULL, out, NULL);
        if (st != ROT_EINVAL || !is_sent(out, sizeof out)) {
            fprintf(stderr, "rot_pose_smooth_timed method %d n = %zu: status %d\n", m, n, st);
            ok = 0;
        }
    }
    return ok;
}

START_TEST(test_huge_counts)
{
    CHECK_HUGE(child_timed_n, sizeof(rot_quat));
    CHECK_HUGE(child_pose_timed_n, sizeof(rot_pose));
}
END_TEST

START_TEST(test_errors_stream)
{
    rot_timed_smoother *s = (rot_timed_smoother *)&s, *keep = s;
    rot_pose_timed_smoother *ps = (rot_pose_timed_smoother *)&ps, *pkeep = ps;
    const rot_vec3 bp_nan = V(D_NAN, 0.0, 0.0);
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = ALL[m];
        /* create: ROT_EINVAL, ROT_ENOTINIT, ROT_EDOM (pose body point);
         * *out untouched */
        ck_assert_int_eq(rot_timed_smoother_create(me, 0.1, 8, NULL, NULL), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_timed_smoother_create(me, 0.1, 8, NULL, NULL, NULL), ROT_EINVAL);
        const double badh[5] = {0.0, -0.1, D_NAN, D_INF, -D_INF};
        for (int i = 0; i < 5; i++) {
            ck_assert_int_eq(rot_timed_smoother_create(me, badh[i], 8, NULL, &s), ROT_EINVAL);
            ck_assert_int_eq(rot_pose_timed_smoother_create(me, badh[i], 8, NULL, NULL, &ps),
                             ROT_EINVAL);
        }
        /* capacity 0, and rings whose byte count overflows size_t */
        const size_t badc[3] = {0, SIZE_MAX, SIZE_MAX / 64};
        for (int i = 0; i < 3; i++) {
            ck_assert_int_eq(rot_timed_smoother_create(me, 0.1, badc[i], NULL, &s), ROT_EINVAL);
            ck_assert_int_eq(rot_pose_timed_smoother_create(me, 0.1, badc[i], NULL, NULL, &ps),
                             ROT_EINVAL);
        }
        rot_timed_options o;
        for (int i = 0; bad_options(i, &o); i++) {
            ck_assert_int_eq(rot_timed_smoother_create(me, 0.1, 8, &o, &s), ROT_EINVAL);
            ck_assert_int_eq(rot_pose_timed_smoother_create(me, 0.1, 8, &o, NULL, &ps),
                             ROT_EINVAL);
        }
        rot_timed_options z;
        memset(&z, 0, sizeof z);
        ck_assert_int_eq(rot_timed_smoother_create(me, 0.1, 8, &z, &s), ROT_ENOTINIT);
        ck_assert_int_eq(rot_pose_timed_smoother_create(me, 0.1, 8, &z, NULL, &ps), ROT_ENOTINIT);
        ck_assert_int_eq(rot_pose_timed_smoother_create(me, 0.1, 8, NULL, &bp_nan, &ps),
                         ROT_EDOM);
        ck_assert_ptr_eq(s, keep);
        ck_assert_ptr_eq(ps, pkeep);
    }
    ck_assert_int_eq(rot_timed_smoother_create((rot_smooth_method)3, 0.1, 8, NULL, &s),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_pose_timed_smoother_create((rot_smooth_method)3, 0.1, 8, NULL, NULL, &ps),
                     ROT_EINVAL);
    ck_assert_ptr_eq(s, keep);
    ck_assert_ptr_eq(ps, pkeep);

    /* push and flush. Times 0, 0.1, ... with H = 0.15: capacity 3 holds
     * every window (3 samples) but not four samples within 2H, which a
     * repeated time asks for. */
    for (int m = 0; m < 3; m++) {
        rot_smooth_method me = ALL[m];
        ck_assert_int_eq(rot_timed_smoother_create(me, 0.15, 3, NULL, &s), ROT_OK);
        ck_assert_int_eq(rot_pose_timed_smoother_create(me, 0.15, 3, NULL, NULL, &ps), ROT_OK);
        rot_quat q = rz(0.1), out[3], outc[3];
        rot_pose p = {rz(0.1), {1.0, 2.0, 3.0}}, pout[3], poutc[3];
        double to[3], toc[3];
        size_t c = 77, cc = 77;
        rot_smooth_info info, infoc;
        sent(out, sizeof out);
        sent(pout, sizeof pout);
        sent(to, sizeof to);
        sent(&info, sizeof info);
        memcpy(outc, out, sizeof out);
        memcpy(poutc, pout, sizeof pout);
        memcpy(toc, to, sizeof to);
        memcpy(&infoc, &info, sizeof info);
#define UNTOUCHED()                                                                          \
    ck_assert(memcmp(out, outc, sizeof out) == 0 && memcmp(pout, poutc, sizeof pout) == 0 && \
              memcmp(to, toc, sizeof to) == 0 && memcmp(&info, &infoc, sizeof info) == 0 && \
              c == cc)
        ck_assert_int_eq(rot_timed_smoother_push(NULL, 0.0, &q, to, out, &c, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_timed_smoother_push(s, 0.0, NULL, to, out, &c, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_timed_smoother_push(s, 0.0, &q, to, NULL, &c, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_timed_smoother_push(s, 0.0, &q, to, out, NULL, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_timed_smoother_push(NULL, 0.0, &p, to, pout, &c, &info),
                         ROT_EINVAL);
        ck_assert_int_eq(rot_pose_timed_smoother_push(ps, 0.0, NULL, to, pout, &c, &info),
                         ROT_EINVAL);
        ck_assert_int_eq(rot_pose_timed_smoother_push(ps, 0.0, &p, to, NULL, &c, &info),
                         ROT_EINVAL);
        ck_assert_int_eq(rot_pose_timed_smoother_push(ps, 0.0, &p, to, pout, NULL, &info),
                         ROT_EINVAL);
        UNTOUCHED();
        /* the accepted sequence, with refused pushes in between that
         * must change nothing */
        const double ts[7] = {0.0, 0.1, 0.2, 0.2, 0.3, 0.4, 0.5};
        rot_quat qs[7];
        rot_pose pss[7];
        for (int k = 0; k < 7; k++) {
            qs[k] = rz(0.1 * k);
            pss[k].q = qs[k];
            pss[k].t = V(0.1 * k, 0.0, 0.0);
        }
        rot_quat got[7];
        rot_pose pgot[7];
        size_t ng = 0, npg = 0, erange = 0;
        for (int k = 0; k < 7; k++) {
            /* EDOM: a bad time (NaN, Inf, before the last), a zero or
             * non-finite sample; poses also a non-finite translation */
            for (int b = 0; b < 3; b++) {
                ck_assert_int_eq(rot_timed_smoother_push(s, BAD[b], &qs[k], to, out, &c, &info),
                                 ROT_EDOM);
                ck_assert_int_eq(rot_pose_timed_smoother_push(ps, BAD[b], &pss[k], to, pout, &c,
                                                              &info),
                                 ROT_EDOM);
                rot_quat qb = qs[k];
                *qc(&qb, b) = BAD[b];
                ck_assert_int_eq(rot_timed_smoother_push(s, ts[k], &qb, to, out, &c, &info),
                                 ROT_EDOM);
                rot_pose pb = pss[k];
                *vc(&pb.t, b) = BAD[b];
                ck_assert_int_eq(rot_pose_timed_smoother_push(ps, ts[k], &pb, to, pout, &c, &info),
                                 ROT_EDOM);
                pb = pss[k];
                pb.q = qb;
                ck_assert_int_eq(rot_pose_timed_smoother_push(ps, ts[k], &pb, to, pout, &c, &info),
                                 ROT_EDOM);
            }
            rot_quat zq = Q(0.0, 0.0, 0.0, 0.0);
            ck_assert_int_eq(rot_timed_smoother_push(s, ts[k], &zq, to, out, &c, &info),
                             ROT_EDOM);
            if (k > 0) {
                double before = nextafter(ts[k - 1], -1.0);
                ck_assert_int_eq(rot_timed_smoother_push(s, before, &qs[k], to, out, &c, &info),
                                 ROT_EDOM);
                ck_assert_int_eq(
                    rot_pose_timed_smoother_push(ps, before, &pss[k], to, pout, &c, &info),
                    ROT_EDOM);
            }
            UNTOUCHED();
            size_t pc = 77;
            rot_status st = rot_timed_smoother_push(s, ts[k], &qs[k], to, out, &c, &info);
            if (st == ROT_ERANGE)
                UNTOUCHED();
            rot_status pst = rot_pose_timed_smoother_push(ps, ts[k], &pss[k], to, pout, &pc, &info);
            ck_assert_int_eq(st, pst);
            if (st == ROT_ERANGE) {
                /* refused (the pending windows from 0.0 plus this sample
                 * are 4 samples): nothing changed, and the sample is not
                 * taken: flush gives the outputs of samples 0 .. 2 */
                UNTOUCHED();
                erange++;
                ck_assert_int_eq(k, 3);
                size_t nf = 0;
                ck_assert_int_eq(rot_timed_smoother_flush(s, to, got + ng, &nf, &info), ROT_OK);
                ck_assert_uint_eq(info.index, 3);
                ng += nf;
                ck_assert_int_eq(rot_pose_timed_smoother_flush(ps, to, pgot + npg, &nf, &info),
                                 ROT_OK);
                npg += nf;
                break;
            }
            ck_assert_int_eq(st, ROT_OK);
            ck_assert_uint_eq(c, pc);
            memcpy(got + ng, out, c * sizeof *out);
            ng += c;
            memcpy(pgot + npg, pout, pc * sizeof *pout);
            npg += pc;
            sent(out, sizeof out);
            sent(pout, sizeof pout);
            sent(to, sizeof to);
            sent(&info, sizeof info);
            memcpy(outc, out, sizeof out);
            memcpy(poutc, pout, sizeof pout);
            memcpy(toc, to, sizeof to);
            memcpy(&infoc, &info, sizeof info);
            cc = c;
        }
        ck_assert_uint_eq(erange, 1);
        ck_assert_uint_eq(ng, 3);
        ck_assert_uint_eq(npg, 3);
        rot_quat ref[3];
        rot_pose pref[3];
        ck_assert_int_eq(rot_smooth_timed(me, ts, qs, 3, 0.15, NULL, ref, NULL), ROT_OK);
        ck_assert_int_eq(rot_pose_smooth_timed(me, ts, pss, 3, 0.15, NULL, NULL, pref, NULL),
                         ROT_OK);
        ck_assert(memcmp(ref, got, sizeof ref) == 0);
        ck_assert(memcmp(pref, pgot, sizeof pref) == 0);
        /* flush: ROT_EINVAL for NULL s or n_out, and for NULL out while
         * outputs are pending (nothing changes: a flush with out after it
         * writes them) */
        ck_assert_int_eq(rot_timed_smoother_flush(NULL, to, out, &c, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_timed_smoother_flush(s, to, out, NULL, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_timed_smoother_flush(NULL, to, pout, &c, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_timed_smoother_flush(ps, to, pout, NULL, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_timed_smoother_push(s, 0.0, &qs[0], to, out, &c, &info), ROT_OK);
        ck_assert_int_eq(rot_pose_timed_smoother_push(ps, 0.0, &pss[0], to, pout, &c, &info),
                         ROT_OK);
        ck_assert_uint_eq(c, 0);
        c = 77;
        ck_assert_int_eq(rot_timed_smoother_flush(s, to, NULL, &c, &info), ROT_EINVAL);
        ck_assert_int_eq(rot_pose_timed_smoother_flush(ps, to, NULL, &c, &info), ROT_EINVAL);
        ck_assert_uint_eq(c, 77);
        ck_assert_int_eq(rot_timed_smoother_flush(s, to, out, &c, &info), ROT_OK);
        ck_assert_uint_eq(c, 1);
        ck_assert_int_eq(rot_pose_timed_smoother_flush(ps, to, pout, &c, &info), ROT_OK);
        ck_assert_uint_eq(c, 1);
        rot_timed_smoother_free(s);
        rot_pose_timed_smoother_free(ps);
        s = keep;
        ps = pkeep;
#undef UNTOUCHED
    }
    /* a body-point position that overflows: EDOM at the push */
    const rot_vec3 bp = V(DBL_MAX, 0.0, 0.0);
    ck_assert_int_eq(rot_pose_timed_smoother_create(ROT_SMOOTH_QUAT, 0.1, 4, NULL, &bp, &ps),
                     ROT_OK);
    rot_pose big = {Q(0.0, 0.0, 0.0, 1.0), {DBL_MAX, 0.0, 0.0}}, pout[4];
    size_t c = 77;
    sent(pout, sizeof pout);
    ck_assert_int_eq(rot_pose_timed_smoother_push(ps, 0.0, &big, NULL, pout, &c, NULL), ROT_EDOM);
    ck_assert_uint_eq(c, 77);
    ck_assert(is_sent(pout, sizeof pout));
    rot_pose_timed_smoother_free(ps);
}
END_TEST

/* ---- the options scheme ------------------------------------------------------ */

START_TEST(test_options_scheme)
{
    static const rot_timed_options init = ROT_TIMED_OPTIONS_INIT;
    rot_timed_options o;
    memset(&o, 0xab, sizeof o);
    ck_assert_int_eq(rot_timed_options_init(&o, ROT_TIMED_OPTIONS_VERSION), ROT_OK);
    ck_assert(memcmp(&o, &init, sizeof o) == 0);
    /* the documented defaults */
    ck_assert_uint_eq(o.version, ROT_TIMED_OPTIONS_VERSION);
    ck_assert_int_eq(o.kernel, ROT_TIME_KERNEL_TRIWEIGHT);
    ck_assert_double_eq(o.sigma, 0.0);
    ck_assert_double_eq(o.max_gap, 0.0);
    ck_assert_double_eq(o.tolerance, 1e-14);
    ck_assert_int_eq(o.max_iterations, 1000);
    ck_assert_int_eq(ROT_TIME_KERNEL_TRIWEIGHT, 0);
    ck_assert_int_eq(ROT_TIME_KERNEL_GAUSSIAN, 1);
    ck_assert_int_eq(ROT_TIME_KERNEL_BOX, 2);
    ck_assert_int_eq(ROT_TIME_KERNEL_COUNT, 3);
    /* init: NULL, version 0, a newer version: ROT_EINVAL, nothing written;
     * the current version writes no byte past its size */
    ck_assert_int_eq(rot_timed_options_init(NULL, ROT_TIMED_OPTIONS_VERSION), ROT_EINVAL);
    unsigned char buf[sizeof(rot_timed_options) + 64];
    memset(buf, 0x5c, sizeof buf);
    ck_assert_int_eq(rot_timed_options_init((rot_timed_options *)(void *)buf, 0), ROT_EINVAL);
    ck_assert_int_eq(rot_timed_options_init((rot_timed_options *)(void *)buf,
                                            ROT_TIMED_OPTIONS_VERSION + 1),
                     ROT_EINVAL);
    for (size_t i = 0; i < sizeof buf; i++)
        ck_assert_uint_eq(buf[i], 0x5c);
    ck_assert_int_eq(rot_timed_options_init((rot_timed_options *)(void *)buf,
                                            ROT_TIMED_OPTIONS_VERSION),
                     ROT_OK);
    ck_assert(memcmp(buf, &init, sizeof init) == 0);
    for (size_t i = sizeof(rot_timed_options); i < sizeof buf; i++)
        ck_assert_uint_eq(buf[i], 0x5c);
    /* NULL options = the defaults = the macro's struct (same outputs) */
    enum { N = 40 };
    double t[N];
    rot_quat in[N], a[N], b[N];
    t_rng r = {4};
    walk(&r, in, N, 0.03);
    for (int k = 0; k < N; k++)
        t[k] = 0.01 * k + 0.003 * t_rng_uniform(&r);
    for (int m = 0; m < 3; m++) {
        rot_timed_options d = ROT_TIMED_OPTIONS_INIT;
        ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, 0.05, &d, a, NULL), ROT_OK);
        ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, 0.05, NULL, b, NULL), ROT_OK);
        ck_assert(memcmp(a, b, sizeof a) == 0);
        /* the default kernel is the triweight */
        d.kernel = ROT_TIME_KERNEL_GAUSSIAN;
        ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, 0.05, &d, a, NULL), ROT_OK);
        ck_assert(memcmp(a, b, sizeof a) != 0);
        /* sigma 0 = H/3 */
        d.sigma = 0.05 / 3.0;
        ck_assert_int_eq(rot_smooth_timed(ALL[m], t, in, N, 0.05, &d, b, NULL), ROT_OK);
        ck_assert(memcmp(a, b, sizeof a) == 0);
    }
}
END_TEST
/* ---- the Gaussian kernel's exponential ------------------------------------------
 * rot_i_timed_exp (src/smooth_timed.c) is the library's own exp: within 1
 * ulp (the header's notes). Against mpmath (300 bits, the table below,
 * made by an mpmath script: hard cases of the range reduction, the ends of
 * its fast range, the subnormal results, random arguments): at most 0.55
 * ulp where exp(x) is normal, the correctly rounded subnormal or a
 * neighbour below that; against libm over the whole range: the same double
 * or a neighbour; the pair path (rot_i_timed_exp2) the same bits as the
 * scalar one; exp(+-0) = 1 exactly (K(0) = 1), 0 below the subnormals. */
/* x, exp(x) = hi + lo (mpmath, 300 bits) */
static const double EXP_REF[][3] = {
    {0x0.0p+0, 0x1.0000000000000p+0, 0x0.0p+0},
    {-0x0.0p+0, 0x1.0000000000000p+0, 0x0.0p+0},
    {-0x0.0000000000001p-1022, 0x1.0000000000000p+0, 0x0.0p+0},
    {-0x1.0000000000000p-60, 0x1.0000000000000p+0, -0x1.0000000000000p-60},
    {-0x1.0000000000000p-54, 0x1.0000000000000p+0, -0x1.0000000000000p-54},
    {-0x1.0000000000000p-53, 0x1.fffffffffffffp-1, 0x1.0000000000000p-107},
    {-0x1.56e1fc2f8f359p-997, 0x1.0000000000000p+0, 0x0.0p+0},
    {-0x1.70ef54646d497p-57, 0x1.0000000000000p+0, -0x1.70ef54646d497p-57},
    {-0x1.b7cdfd9d7bdbbp-34, 0x1.ffffffff24190p-1, 0x1.31714b6a191dcp-57},
    {-0x1.9310c1fb19e58p+2, 0x1.e263a85c1482fp-10, -0x1.dcc8a01f198b5p-64},
    {-0x1.61aef7ae5dd7cp+9, 0x1.665a0f294ff2bp-1021, -0x0.0000000000001p-1022},
    {-0x1.623b7d57e9a9dp+9, 0x0.ef16a076ff26bp-1022, 0x0.0p+0},
    {-0x1.5e00000000000p+9, 0x1.14f2b0fb9307fp-1010, 0x0.00000000000acp-1022},
    {-0x1.5dfffffffffffp+9, 0x1.14f2b0fb932a9p-1010, -0x0.00000000000fep-1022},
    {-0x1.5e00000000001p+9, 0x1.14f2b0fb92e55p-1010, 0x0.0000000000256p-1022},
    {-0x1.6200000000000p+9, 0x1.7c8ab2288c9abp-1022, 0x0.0p+0},
    {-0x1.6232bdd7abcd2p+9, 0x1.000000000007cp-1022, -0x0.0p+0},
    {-0x1.6232bdd7abcd3p+9, 0x0.ffffffffffe7cp-1022, -0x0.0p+0},
    {-0x1.6280000000000p+9, 0x0.8bfe55de02338p-1022, 0x0.0p+0},
    {-0x1.6800000000000p+9, 0x0.0000993b4dc95p-1022, 0x0.0p+0},
    {-0x1.7200000000000p+9, 0x0.0000000000055p-1022, -0x0.0p+0},
    {-0x1.74385446d71c3p+9, 0x0.0000000000001p-1022, 0x0.0p+0},
    {-0x1.7480000000000p+9, 0x0.0000000000001p-1022, -0x0.0p+0},
    {-0x1.74910d52d3051p+9, 0x0.0000000000001p-1022, -0x0.0p+0},
    {-0x1.74910d52d3052p+9, 0x0.0p+0, 0x0.0p+0},
    {-0x1.7499999999999p+9, 0x0.0p+0, 0x0.0p+0},
    {-0x1.2000000000000p+2, 0x1.6c0504695c417p-7, 0x1.e90d1f9ce8f2cp-62},
    {-0x1.0000000000000p-1, 0x1.368b2fc6f960ap-1, -0x1.85314b9559e64p-61},
    {-0x1.0000000000000p+0, 0x1.78b56362cef38p-2, -0x1.ca8a4270fadf5p-57},
    {-0x1.0000000000000p+1, 0x1.152aaa3bf81ccp-3, -0x1.809224547b4bfp-57},
    {-0x1.8000000000000p+1, 0x1.97db0ccceb0afp-5, -0x1.b5becfe6e37bfp-60},
    {-0x1.62e42fefa39efp-1, 0x1.0000000000000p-1, 0x1.abc9e3b39803fp-57},
    {-0x1.62e42fefa39efp-8, 0x1.fd3c22b8f71f1p-1, 0x1.3c031d02a5050p-58},
    {-0x1.62e42fefa39efp-7, 0x1.fa7c1819e90d8p-1, 0x1.7b21f80e9c2fdp-56},
    {-0x1.8000000000000p+3, 0x1.9c54c3b43bc8bp-18, -0x1.cde27c98071b8p-75},
    {-0x1.9000000000000p+6, 0x1.a8c1f14e2af5dp-145, -0x1.43089bb228e2cp-199},
    {-0x1.62e42fefa39efp+8, 0x1.0000000000035p-512, 0x1.e4f1d9cc035efp-566},
    {-0x1.0a2b23f3bab73p-6, 0x1.f7bfdad9cbe14p-1, -0x1.cee37e29612f0p-55},
    {-0x1.0a2b23f3bab74p-6, 0x1.f7bfdad9cbe14p-1, -0x1.ee5f7bd6fded1p-55},
    {-0x1.0a2b23f3bab72p-6, 0x1.f7bfdad9cbe14p-1, -0x1.af67807bc470ep-55},
    {-0x1.bb9d3beb8c86bp-6, 0x1.f252b376bba97p-1, 0x1.3a72df79c525dp-55},
    {-0x1.bb9d3beb8c86dp-6, 0x1.f252b376bba97p-1, 0x1.f8511215db615p-56},
    {-0x1.bb9d3beb8c869p-6, 0x1.f252b376bba97p-1, 0x1.78bd35e89c9b0p-55},
    {-0x1.3687a9f1af2b1p-5, 0x1.ecf482d8e67f1p-1, -0x1.b648471f4b312p-55},
    {-0x1.3687a9f1af2b2p-5, 0x1.ecf482d8e67f1p-1, -0x1.f3e6d77a68010p-55},
    {-0x1.3687a9f1af2b0p-5, 0x1.ecf482d8e67f1p-1, -0x1.78a9b6c42e614p-55},
    {-0x1.8429946e1af5ep-3, 0x1.a799e1330b358p-1, 0x1.6f59c31d8cff7p-55},
    {-0x1.8429946e1af60p-3, 0x1.a799e1330b358p-1, -0x1.c200f0abf1b06p-58},
    {-0x1.8429946e1af5cp-3, 0x1.a799e1330b359p-1, -0x1.d218b75ecf960p-56},
    {-0x1.601e678fc457bp-1, 0x1.0163da9fb3336p-1, -0x1.9adecc073e291p-55},
    {-0x1.601e678fc457cp-1, 0x1.0163da9fb3335p-1, 0x1.8965fae56dc12p-57},
    {-0x1.601e678fc457ap-1, 0x1.0163da9fb3336p-1, 0x1.9fa3a4e0a0f6cp-57},
    {-0x1.65a9f84f82e63p-1, 0x1.fd3c22b8f71f1p-2, 0x1.d3e690b025963p-58},
    {-0x1.65a9f84f82e64p-1, 0x1.fd3c22b8f71f0p-2, 0x1.ea057ae86c9dep-58},
    {-0x1.65a9f84f82e62p-1, 0x1.fd3c22b8f71f2p-2, 0x1.bdc7a677de8f0p-58},
    {-0x1.6b35890f4174bp-1, 0x1.f7bfdad9cbe13p-2, 0x1.6a4331f4d1843p-56},
    {-0x1.6b35890f4174cp-1, 0x1.f7bfdad9cbe12p-2, 0x1.7ac37c4139c1dp-56},
    {-0x1.6b35890f4174ap-1, 0x1.f7bfdad9cbe14p-2, 0x1.59c2e7a86946bp-56},
    {-0x1.15f3b78b2fa60p+1, 0x1.d2f87080d89f1p-4, -0x1.030c8f91a599ap-63},
    {-0x1.15f3b78b2fa61p+1, 0x1.d2f87080d89edp-4, 0x1.6024177caddbap-58},
    {-0x1.15f3b78b2fa5fp+1, 0x1.d2f87080d89f5p-4, -0x1.7054e075c8336p-58},
    {-0x1.5abf335603bdbp+3, 0x1.4a32af0d7d3ddp-16, -0x1.a288ebbd82e00p-71},
    {-0x1.5abf335603bdcp+3, 0x1.4a32af0d7d3d2p-16, 0x1.e865a87196e0cp-70},
    {-0x1.5abf335603bdap+3, 0x1.4a32af0d7d3e7p-16, 0x1.d445af43994fap-72},
    {-0x1.b142a3a586b8ap+5, 0x1.d2f87080d8a04p-79, -0x1.4661606584006p-134},
    {-0x1.b142a3a586b8cp+5, 0x1.d2f87080d898fp-79, 0x1.917b3bd285a13p-135},
    {-0x1.b142a3a586b88p+5, 0x1.d2f87080d8a79p-79, -0x1.aac02f5a1e1cdp-133},
    {-0x1.44eb0c47355c5p+8, 0x1.2ecafa93e2edep-469, 0x1.2458e41c1ad78p-526},
    {-0x1.44eb0c47355c6p+8, 0x1.2ecafa93e2dafp-469, 0x1.f14199efe3641p-524},
    {-0x1.44eb0c47355c4p+8, 0x1.2ecafa93e300dp-469, -0x1.5f1527e13e92dp-524},
    {-0x1.5ffdd39d5dd83p+9, 0x1.4a32af0d7d3edp-1016, -0x0.000000000000ap-1022},
    {-0x1.5ffdd39d5dd84p+9, 0x1.4a32af0d7d158p-1016, 0x0.000000000001dp-1022},
    {-0x1.5ffdd39d5dd82p+9, 0x1.4a32af0d7d681p-1016, 0x0.000000000000fp-1022},
    {-0x1.c4f569f83c472p+8, 0x1.6ec9d9504eddfp-654, 0x1.09790a0cd8a6ep-713},
    {-0x1.1f3d96f659183p+9, 0x1.25d5edb0645c5p-829, 0x1.85c99ad96a001p-883},
    {-0x1.81c9dd07468b0p+7, 0x1.a376a4550cc64p-279, 0x1.23d845b3ce88ep-333},
    {-0x1.bea4ca9404194p+6, 0x1.e0258dc5255b8p-162, -0x1.058b5251423c7p-216},
    {-0x1.0b9e130daa945p+9, 0x1.c3b01d296d876p-773, 0x1.6abc50af9d1e4p-827},
    {-0x1.424ce79f53be0p+9, 0x1.06c2460f6b0c6p-930, 0x1.4f2512a3f9957p-984},
    {-0x1.f2c5b2af64ad1p+7, 0x1.287ef6a1cff18p-360, 0x1.952680eb7995cp-414},
    {-0x1.592dd9c2b28bcp+7, 0x1.010cfb9f04726p-249, -0x1.bd64f7aadf287p-303},
    {-0x1.f93eb60f17a14p+8, 0x1.0fa5d9c4559aep-729, 0x1.4d39ad1c3fa75p-783},
    {-0x1.4fd10d378780dp+9, 0x1.06d9553dc1e75p-969, -0x0.0289065275c11p-1022},
    {-0x1.72677f92e7e6dp+6, 0x1.52f0fb7ce7cd1p-134, 0x1.c2cbbaa7844f4p-191},
    {-0x1.29b49fb2882f4p+5, 0x1.3df61de151449p-54, -0x1.887f441f6bfdep-109},
    {-0x1.0ae037a0e85a6p+8, 0x1.f8c9f5296c2edp-386, 0x1.d1913e0a59435p-441},
    {-0x1.be4b61d76b360p+7, 0x1.0c18233da52b8p-322, 0x1.090cc27490a0fp-377},
    {-0x1.c06939014aa7cp+8, 0x1.0e874716b6db7p-647, 0x1.8594b10deb32cp-701},
    {-0x1.0ec55b328ba28p+7, 0x1.9a2aa68c5f022p-196, -0x1.0a9b129cb703dp-251},
    {-0x1.71d5793ce8acap+4, 0x1.92727e5b5f5acp-34, -0x1.7602be40f6683p-88},
    {-0x1.e6ebdc88eb69ep+7, 0x1.b1af5138b1df4p-352, -0x1.4ac66c5151f0ep-407},
    {-0x1.5e1d398bc34ebp+7, 0x1.5cbe22f1c1e4fp-253, 0x1.4de8852d80f26p-307},
    {-0x1.c0c1f2874a4d1p+7, 0x1.38f490ba43f1ep-324, 0x1.34790fc873a6ap-379},
    {-0x1.355003bfc4173p+8, 0x1.b06cea7b19d79p-447, -0x1.f49f08ec49468p-501},
    {-0x1.39253ca309cf6p+7, 0x1.14ea56e9515d4p-226, 0x1.7980ba43cb14ep-281},
    {-0x1.6ad2ae7d94c36p+9, 0x0.0000008a8aebbp-1022, -0x0.0p+0},
    {-0x1.cf5e81ff28e35p+8, 0x1.69efded484979p-669, 0x1.1e2b0b4b3ae57p-725},
    {-0x1.10105acc74b46p+9, 0x1.fc4f37e9263c7p-786, -0x1.17548a1b5f142p-840},
    {-0x1.170161f51503dp+8, 0x1.652066b920eaep-403, 0x1.4f20d59a22546p-458},
    {-0x1.5c9234cf13a60p+9, 0x1.2d9219805f2f0p-1006, 0x0.00000000040c3p-1022},
    {-0x1.38e5800da863ep+9, 0x1.2054e1f2aee96p-903, -0x1.b0918a673c06cp-957},
    {-0x1.6f81f0b1a4e76p+7, 0x1.dd7ccd5cb0099p-266, 0x1.69571e9f3929ap-322},
    {-0x1.08dcfc0ecc1f9p+9, 0x1.b36d72b22e57fp-765, -0x1.2f5c35e4c320fp-820},
    {-0x1.602292c09220ap+9, 0x1.ef980068d7b4bp-1017, -0x0.0000000000002p-1022},
    {-0x1.a9d2e54f20453p+8, 0x1.9636fb2a96d1fp-615, -0x1.1c06114ca4352p-671},
    {-0x1.13ffe2090697dp+8, 0x1.c2f39319befa7p-399, -0x1.0099cd3139aafp-453},
    {-0x1.18ff54572e939p+8, 0x1.85c4a545a3c5dp-406, -0x1.727fb22de5dadp-462},
    {-0x1.36bae31e2cb25p+9, 0x1.57242c521f29ep-897, 0x1.338500cecc21ep-952},
    {-0x1.8e194e762c57bp+8, 0x1.95d6652d8d2a2p-575, -0x1.d054cfe6a9bfbp-633},
    {-0x1.5c6fc091e398bp+9, 0x1.8ab856488734cp-1006, 0x0.0000000006adap-1022},
    {-0x1.ff955ef00f967p+8, 0x1.eb80422775380p-739, 0x1.0ac57e5080416p-793},
    {-0x1.30dd88e000d61p+9, 0x1.450af2541a1b1p-880, 0x1.4824979a08458p-938},
    {-0x1.f02962162378bp+8, 0x1.240b5cd28b1d6p-716, -0x1.02a789a7cedf1p-771},
    {-0x1.184d62a4c4405p+8, 0x1.86871d6db434bp-405, 0x1.4c0118ea86940p-459},
    {-0x1.ea5364d7ef755p+7, 0x1.3c35478729135p-354, -0x1.0ea07afde74a0p-408},
    {-0x1.65592a3f36638p+9, 0x0.0078526fe4af7p-1022, -0x0.0p+0},
    {-0x1.0463592f637b4p+9, 0x1.99cfd1a453932p-752, 0x1.a97ffbf30e327p-806},
    {-0x1.2eb4ee900f213p+8, 0x1.383a1631b3421p-437, 0x1.d9bbf16900471p-491},
    {-0x1.1c2839508d6e4p+6, 0x1.6d0ed0ee1ee64p-103, -0x1.3f25cdb416b17p-162},
    {-0x1.355204a006bf1p+8, 0x1.ad0df763f328cp-447, -0x1.696252db89360p-503},
    {-0x1.0b29b7bc8141ap+9, 0x1.1843b95a51ad6p-771, 0x1.001000f46d8d8p-825},
    {-0x1.d199faf152325p-40, 0x1.fffffffffc5cdp-1, -0x1.faf1508ae7a0ep-56},
    {-0x1.4bc4fba9050fbp-5, 0x1.ebadbe43b0291p-1, -0x1.282f5fb5ed63cp-56},
    {-0x1.43caae7640efdp-53, 0x1.fffffffffffffp-1, -0x1.0f2ab9d903bf2p-55},
    {-0x1.0171bb712f623p-22, 0x1.fffff7f47234ap-1, 0x1.3769b47ebf35ep-55},
    {-0x1.10e27247f937cp-17, 0x1.fffeef1dd6708p-1, -0x1.d659ecc7a16dfp-55},
    {-0x1.e599f16d809d6p-57, 0x1.0000000000000p+0, -0x1.e599f16d809d6p-57},
    {-0x1.886056b6ee7f3p-19, 0x1.ffff9de7f3b7ep-1, 0x1.f760a1e125151p-59},
    {-0x1.27fb31f4e5171p-18, 0x1.ffff6c027c68ep-1, -0x1.984e94f721d23p-55},
    {-0x1.f4184e67959f7p-16, 0x1.fffc17d3341d5p-1, -0x1.67b2985f26d84p-56},
    {-0x1.b3416f3585e88p-15, 0x1.fff93305d33a9p-1, -0x1.560762529db32p-60},
    {-0x1.2eea79db3dea7p-16, 0x1.fffda22c72b70p-1, 0x1.440bac6f84eb5p-55},
    {-0x1.59a71ef3b8e60p+1, 0x1.132904176eaccp-4, -0x1.75b50482a6e38p-58},
    {-0x1.63c270aaaebcep-3, 0x1.ae5b430e2a961p-1, 0x1.7ff2582bb82bfp-55},
    {-0x1.0c9c1ed578359p-39, 0x1.fffffffffbcd9p-1, -0x1.ed5771bb8c03bp-59},
    {-0x1.1b34e99f953b7p-26, 0x1.ffffff72658b4p-1, 0x1.e5215ecd7e776p-56},
    {-0x1.cf6d86ba2fb0ep-1, 0x1.9e322d96fd3dbp-2, 0x1.54aedc4614eb4p-56},
    {-0x1.901785087e2dep-45, 0x1.ffffffffffe70p-1, -0x1.785087e241adap-57},
    {-0x1.8f534071ff52ep-38, 0x1.fffffffff3856p-1, 0x1.7f1c0b15d277ep-55},
    {-0x1.8bc32044710c4p-12, 0x1.ffce89ffb7782p-1, -0x1.48d64c2da6f4fp-55},
    {-0x1.af4c78af33e39p-15, 0x1.fff942d977c0cp-1, 0x1.31c11c8a3ad41p-55},
    {-0x1.c83d8291a4b62p-34, 0x1.ffffffff1be14p-1, -0x1.489f895d01222p-57},
    {-0x1.d45dcc55ca9a9p-58, 0x1.0000000000000p+0, -0x1.d45dcc55ca9a9p-58},
    {-0x1.3b40d674c8387p-12, 0x1.ffd899696011ap-1, -0x1.abb949ccd201fp-55},
    {-0x1.9e462b32eff23p-3, 0x1.a23c0a254249fp-1, 0x1.cf508f59948dap-56},
};

static uint64_t bits_of(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

START_TEST(test_gaussian_exp)
{
    double worst = 0.0;
    for (size_t i = 0; i < sizeof EXP_REF / sizeof EXP_REF[0]; i++) {
        double x = EXP_REF[i][0], hi = EXP_REF[i][1], lo = EXP_REF[i][2];
        double y = rot_i_timed_exp(x);
        if (hi >= DBL_MIN) {
            double ulp = ldexp(1.0, ilogb(hi) - 52);
            double e = fabs((y - hi) - lo) / ulp; /* y - hi: exact (neighbours) */
            worst = fmax(worst, e);
            ck_assert_msg(e <= 0.55, "exp(%a) = %a: %g ulp", x, y, e);
        } else {
            ck_assert_msg(fabs(y - hi) <= D_SUB, "exp(%a) = %a, not %a", x, y, hi);
        }
    }
    printf("own exp vs mpmath: %.3f ulp at most (%zu points)\n", worst,
           sizeof EXP_REF / sizeof EXP_REF[0]);
    t_rng r = {77};
    long differ = 0;
    for (int i = 0; i < 300000; i++) {
        double x;
        switch (i % 4) {
        case 0:
            x = -745.2 * t_rng_uniform(&r);
            break;
        case 1:
            x = -ldexp(1.0 + t_rng_uniform(&r), -(int)(64.0 * t_rng_uniform(&r)));
            break;
        case 2:
            x = -700.0 + 0.01 * (t_rng_uniform(&r) - 0.5); /* the fast range's end */
            break;
        default:
            x = -708.0 - 37.2 * t_rng_uniform(&r); /* subnormal results */
            break;
        }
        double y = rot_i_timed_exp(x), z = exp(x);
        uint64_t a = bits_of(y), b = bits_of(z);
        ck_assert_msg(a - b + 1 <= 2, "exp(%a): %a, libm %a", x, y, z); /* |a - b| <= 1 */
        differ += a != b;
        double xs[2] = {x, -10.0 * t_rng_uniform(&r)}, ys[2];
        rot_i_timed_exp2(xs, ys);
        ck_assert(bits_of(ys[0]) == a);
        ck_assert(bits_of(ys[1]) == bits_of(rot_i_timed_exp(xs[1])));
    }
    printf("own exp vs libm: %ld of 300000 differ by one ulp\n", differ);
    ck_assert(rot_i_timed_exp(0.0) == 1.0 && rot_i_timed_exp(-0.0) == 1.0);
    ck_assert(rot_i_timed_exp(-745.21) == 0.0 && rot_i_timed_exp(-D_INF) == 0.0);
    ck_assert(isnan(rot_i_timed_exp(D_NAN)));
}
END_TEST

/* ---- the QUAT batch loop's paths ----------------------------------------------
 * rot_smooth_timed for QUAT has a loop of its own (src/smooth_timed.c):
 * evenly sampled segments take window weights from a cache keyed by the
 * window's steps (and, where the bounds are certain, no search), other
 * segments weights computed once per pair of samples into rows; windows
 * whose links fail the chain test go through the common window. Each is
 * checked here against the streaming smoother (bit for bit) and, where no
 * outliers are mixed in, against rot_mean_ex of the window found here with
 * the weights computed here (8 DBL_EPSILON, as test_uneven_equals_window_mean),
 * on: a 100 Hz grid at a recording's epoch (the bench's) with H = 7.5 dt
 * (certain bounds) and 7 dt (offsets at H within an ulp: searched), the
 * grid cut into segments of many lengths by gaps (many window shapes in
 * the cache), the limits of the cache (hmax 31, 32) and of the loop (64,
 * 65), jittered times (the Gaussian cache skipped and retried), repeated
 * times, times from 0 (offsets repeat, but not in one binade), outliers
 * that break the chain, a grid whose steps are an ulp longer at random
 * (a new weight pattern at almost every window: the table's replacement)
 * and a subnormal H or sigma (the quotients). */
typedef struct path_case {
    const char *name;
    double t0, jitter, hsteps, gap_every, repeat, outliers;
    size_t n;
    int extreme; /* 1: H subnormal, pairs of repeated times; 2: sigma subnormal;
                    3: a grid whose steps are one ulp longer at random (every
                    window a new pattern for the table) */
} path_case;

/* ref_kernel with the quotients taken as such (d/H, d/sigma): no square
 * that underflows for a subnormal H or sigma (as test_extreme_scales) */
static double ref_kernel_q(rot_time_kernel k, double d, double H, double sigma)
{
    double u = d / (k == ROT_TIME_KERNEL_GAUSSIAN ? (sigma > 0.0 ? sigma : H / 3.0) : H);
    return k == ROT_TIME_KERNEL_BOX        ? 1.0
           : k == ROT_TIME_KERNEL_GAUSSIAN ? exp(-0.5 * u * u)
                                           : pow(1.0 - u * u, 3.0);
}

static void path_times(t_rng *r, const path_case *pc, double dt, double *t)
{
    double base = pc->t0;
    for (size_t k = 0; k < pc->n; k++) {
        if (pc->extreme == 1) {
            t[k] = 0.25 * (double)(k / 2);
            continue;
        }
        if (pc->extreme == 3) { /* in [2^30, 2^31): steps of 41943 or 41944 ulps */
            const double u = 0x1p-22;
            t[k] = k == 0 ? pc->t0 : t[k - 1] + (41943.0 + (t_rng_uniform(r) < 0.5)) * u;
            continue;
        }
        if (pc->gap_every > 0.0 && k > 0 && t_rng_uniform(r) < 1.0 / pc->gap_every)
            base += 1.0; /* a gap (max_gap 0.1 s) */
        t[k] = base + (double)k * dt + pc->jitter * dt * (t_rng_uniform(r) - 0.5);
        if (k > 0 && (t[k] < t[k - 1] || t_rng_uniform(r) < pc->repeat))
            t[k] = t[k - 1];
    }
}

START_TEST(test_quat_batch_paths)
{
    static const path_case cases[] = {
        {"grid 7.5 dt", 1305031102.175304, 0.0, 7.5, 0.0, 0.0, 0.0, 3000, 0},
        {"grid 7 dt", 1305031102.175304, 0.0, 7.0, 0.0, 0.0, 0.0, 3000, 0},
        {"grid, gaps", 1403636579.763555, 0.0, 5.5, 60.0, 0.0, 0.0, 3000, 0},
        {"grid hmax 31", 1305031102.175304, 0.0, 31.5, 0.0, 0.0, 0.0, 1500, 0},
        {"grid hmax 32", 1305031102.175304, 0.0, 32.5, 0.0, 0.0, 0.0, 1500, 0},
        {"grid hmax 64", 1305031102.175304, 0.0, 64.5, 0.0, 0.0, 0.0, 1200, 0},
        {"grid hmax 65", 1305031102.175304, 0.0, 65.5, 0.0, 0.0, 0.0, 1200, 0},
        {"jittered", 1305031102.175304, 0.8, 7.5, 0.0, 0.0, 0.0, 6000, 0},
        {"jittered, gaps, repeats", 1305031102.175304, 0.8, 5.0, 80.0, 0.1, 0.0, 3000, 0},
        {"from 0", 0.0, 0.0, 6.5, 0.0, 0.0, 0.0, 3000, 0},
        {"grid, outliers", 1305031102.175304, 0.0, 7.5, 0.0, 0.0, 0.01, 3000, 0},
        {"jittered, outliers", 1305031102.175304, 0.8, 7.5, 0.0, 0.0, 0.01, 3000, 0},
        {"grid, random ulps", 1305031102.175304, 0.0, 7.5, 0.0, 0.0, 0.0, 3000, 3},
        {"grid, random ulps, 4.5 dt", 1305031102.175304, 0.0, 4.5, 0.0, 0.0, 0.02, 3000, 3},
        {"H subnormal", 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 600, 1},
        {"sigma subnormal", 1305031102.175304, 0.8, 4.5, 0.0, 0.0, 0.0, 1000, 2},
    };
    const double dt = 0.01;
    t_rng r = {2024};
    for (size_t ci = 0; ci < sizeof cases / sizeof cases[0]; ci++) {
        const path_case *pc = &cases[ci];
        size_t n = pc->n;
        double *t = malloc(n * sizeof *t), *tout = malloc(n * sizeof *tout);
        rot_quat *in = malloc(n * sizeof *in), *a = malloc(n * sizeof *a),
                 *b = malloc(n * sizeof *b);
        ck_assert(t && tout && in && a && b);
        path_times(&r, pc, dt, t);
        walk(&r, in, n, 0.02);
        for (size_t k = 0; k < n; k++)
            if (t_rng_uniform(&r) < pc->outliers) {
                rot_vec3 v = {1.0, -0.4, 0.3};
                rot_quat j;
                rot_quat_from_rotvec(&v, &j);
                in[k] = qmul(in[k], j);
            }
        double H = pc->extreme == 1 ? 1e-310 : pc->hsteps * dt;
        double gap = pc->gap_every > 0.0 ? 0.1 : 0.0;
        for (int ki = 0; ki < 3; ki++) {
            if (pc->extreme == 2 && KERNELS[ki] != ROT_TIME_KERNEL_GAUSSIAN)
                continue;
            double sigma = pc->extreme == 2 ? 1e-310 : 0.0;
            rot_timed_options o = topt(KERNELS[ki], sigma, gap);
            ck_assert_int_eq(rot_smooth_timed(ROT_SMOOTH_QUAT, t, in, n, H, &o, a, NULL),
                             ROT_OK);
            stream_run sr = run_rot_stream(ROT_SMOOTH_QUAT, t, in, n, H, &o,
                                           most_in_span(t, n, H) + 1, b, tout);
            ck_assert(!sr.erange);
            ck_assert_uint_eq(sr.got, n);
            ck_assert_msg(memcmp(a, b, n * sizeof *a) == 0, "%s kernel %d: stream != batch",
                          pc->name, ki);
            if (pc->outliers > 0.0)
                continue;
            double worst = 0.0;
            for (size_t k = 0; k < n; k += 5) {
                size_t c = 0, lo = k;
                while (lo > 0 && same_segment(t, lo - 1, k, gap > 0.0 ? gap : D_INF) &&
                       t[k] - t[lo - 1] <= H)
                    lo--;
                rot_quat win[160];
                double w[160];
                for (size_t j = lo; j < n && t[j] - t[k] <= H; j++) {
                    if (!same_segment(t, k, j, gap > 0.0 ? gap : D_INF))
                        break;
                    ck_assert_uint_lt(c, 160);
                    win[c] = in[j];
                    w[c++] = ref_kernel_q(KERNELS[ki], t[j] - t[k], H, sigma);
                }
                rot_quat ref;
                rot_status ms = rot_mean_ex(ROT_MEAN_QUAT, win, w, c, NULL, &ref, NULL);
                ck_assert_msg(ms == ROT_OK, "%s kernel %d k %zu: rot_mean_ex %d (window %zu)",
                              pc->name, ki, k, ms, c);
                double e = t_quat_diff(&a[k], &ref);
                worst = fmax(worst, e);
                ck_assert_msg(e <= 8 * DBL_EPSILON, "%s kernel %d k %zu (window %zu): %g",
                              pc->name, ki, k, c, e);
            }
            if (ki == 1)
                printf("QUAT batch, %s: vs rot_mean_ex %.2g eps\n", pc->name,
                       worst / DBL_EPSILON);
        }
        free(t);
        free(tout);
        free(in);
        free(a);
        free(b);
    }
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("smooth_timed");
    ADD_CASE(s, test_even_spacing_equals_sample_window);
    ADD_CASE_T(s, test_uneven_equals_window_mean, 60);
    ADD_CASE_T(s, test_batch_equals_stream, 120);
    ADD_CASE(s, test_gaps_split_segments);
    ADD_CASE_T(s, test_recorded_gaps_done_when, 120);
    ADD_CASE(s, test_tiny_gaussian_weights);
    ADD_CASE(s, test_extreme_scales);
    ADD_CASE(s, test_stream_sequences);
    ADD_CASE(s, test_pose_positions_local_linear);
    ADD_CASE(s, test_window_errors);
    ADD_CASE(s, test_karcher_no_convergence);
    ADD_CASE(s, test_errors_batch);
    ADD_CASE_T(s, test_huge_counts, 60);
    ADD_CASE(s, test_errors_stream);
    ADD_CASE(s, test_options_scheme);
    ADD_CASE_T(s, test_gaussian_exp, 60);
    ADD_CASE_T(s, test_quat_batch_paths, 300);
    return s;
}

int main(void)
{
    return t_run_suite(suite());
}
