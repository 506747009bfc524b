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
    return s;
}

int main(void)
{
    return t_run_suite(suite());
}
