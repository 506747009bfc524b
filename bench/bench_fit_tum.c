/* bench_fit_tum.c -- the evaluation of issue 13 on recorded data: the
 * B-spline fit (rot_bspline_fit) against the best windowed smoother of the
 * library, on the TUM RGB-D freiburg1_xyz ground truth (examples/data/
 * tum-fr1-xyz/groundtruth.txt = /work/shared/data/tum-fr1-xyz, 3000 poses
 * at ~100 Hz over 30.1 s, one 110 ms gap near t = 10.17 s).
 *
 * Noise: each ground-truth rotation R_k is replaced by R_k Exp(n_k), n_k
 * isotropic Gaussian with per-axis standard deviation 0.5 deg / sqrt(3), so
 * the RMS noise angle is 0.5 deg (fixed seed: splitmix64 + Box-Muller).
 * Error: the angle |Log(R_k^-1 S_k)| between the estimate S_k at the sample
 * times and the noiseless ground truth R_k, RMS over all samples ("all")
 * and over the samples within 0.25 s of either edge of the gap ("gap").
 *
 * The fit's parameters come from rules that never see the truth:
 *   rule A (the headline): dt = 2 median sample spacings, lambda chosen by
 *     5-fold cross-validation on the noisy data (samples k with k mod 5 = f
 *     held out in fold f; the fit of the other 80 % predicts them; the
 *     lambda of the smallest summed squared prediction angle over the grid
 *     1e-7 .. 1e-2, half decades), then fitted on all samples;
 *   rule B: dt = 5 median spacings, lambda = 0 (plain least squares).
 *   rule C: dt in {1, 1.5, 2} median spacings and lambda on a quarter-decade
 *     grid 1e-7 .. 1e-2, chosen together by the same 5-fold cross-validation
 *     (smallest summed squared prediction angle), then fitted on all samples.
 *   rule D: dt in {1, 1.5, 2, 3, 5} median spacings and lambda on the same
 *     grid chosen with the truth (smallest overall RMS error), the way the
 *     smoothers below are chosen: the like-for-like comparison.
 * Rows with other dt and lambda are printed for context (--quick: only the
 * rules, the smoother grid thinned).
 * The smoothers are chosen with the truth (an oracle, which favours them):
 * the best over rot_smooth (QUAT, SVD, KARCHER; box windows of 3 .. 41
 * samples) and rot_smooth_timed (QUAT, SVD, KARCHER; triweight, Gaussian
 * and box kernels; half-widths 10 .. 300 ms; with and without max_gap =
 * 5 median spacings so windows do not cross the gap), by the overall RMS;
 * the best at the gap is printed too.
 * Timing: one fit against one rot_smooth_timed QUAT call (the best-of and
 * the median of 7 runs each, in the same run). */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG 0.017453292519943295

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Read 'timestamp tx ty tz qx qy qz qw' lines (# comments). */
static size_t read_tum(const char *path, double **t, rot_quat **q)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    size_t cap = 4096, n = 0;
    *t = malloc(cap * sizeof **t);
    *q = malloc(cap * sizeof **q);
    char line[512];
    while (*t && *q && fgets(line, sizeof line, f)) {
        if (line[0] == '#')
            continue;
        double v[8];
        if (sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4],
                   &v[5], &v[6], &v[7]) != 8)
            continue;
        if (n == cap)
            break; /* the file has 3000 lines */
        (*t)[n] = v[0];
        rot_quat r = {v[4], v[5], v[6], v[7]};
        if (rot_quat_normalize(&r, &(*q)[n]) != ROT_OK)
            continue;
        n++;
    }
    fclose(f);
    return n;
}

typedef struct errs {
    double all, gap, max;
} errs;

static errs error_to_truth(const double *t, const rot_quat *truth, const rot_quat *est, size_t n,
                           double gap_lo, double gap_hi)
{
    double s = 0, sg = 0, mx = 0;
    size_t ng = 0;
    for (size_t k = 0; k < n; k++) {
        double a = rot_quat_distance(&truth[k], &est[k]);
        s += a * a;
        mx = a > mx ? a : mx;
        if ((t[k] >= gap_lo - 0.25 && t[k] <= gap_lo) || (t[k] >= gap_hi && t[k] <= gap_hi + 0.25)) {
            sg += a * a;
            ng++;
        }
    }
    errs e = {sqrt(s / (double)n), ng ? sqrt(sg / (double)ng) : 0.0, mx};
    return e;
}

static double gauss(uint64_t *st)
{
    double u1 = bench_uniform(st), u2 = bench_uniform(st);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

typedef struct fit_arg {
    const double *t;
    const rot_quat *noisy;
    size_t n;
    double dt;
    rot_quat *out;
    rot_smooth_method m;
    double h;
} fit_arg;

static void run_fit(void *p, size_t it)
{
    fit_arg *a = p;
    for (size_t r = 0; r < it; r++) {
        rot_bspline *s = NULL;
        if (rot_bspline_fit(a->t, a->noisy, NULL, a->n, a->dt, NULL, &s, NULL) == ROT_OK)
            bench_sink(rot_bspline_eval(s, a->t[0], a->out, NULL, NULL));
        rot_bspline_free(s);
    }
}

static void run_smooth(void *p, size_t it)
{
    fit_arg *a = p;
    for (size_t r = 0; r < it; r++)
        if (rot_smooth_timed(a->m, a->t, a->noisy, a->n, a->h, NULL, a->out, NULL) == ROT_OK)
            bench_sink(a->out[0].w);
}

/* best-of and median of 7 single calls, seconds */
static void time7(void (*fn)(void *, size_t), void *arg, double *best, double *med)
{
    double v[7];
    for (int i = 0; i < 7; i++) {
        double t0 = bench_now();
        fn(arg, 1);
        v[i] = bench_now() - t0;
    }
    qsort(v, 7, sizeof v[0], cmp_double);
    *best = v[0];
    *med = v[3];
}

/* Fit (times t, rotations q, n) with knot spacing dt and lambda; write the
 * spline's rotations at the m times te into out. */
static rot_status fit_eval(const double *t, const rot_quat *q, size_t n, double dt, double lambda,
                           const double *te, size_t m, rot_quat *out, unsigned *iters)
{
    rot_bspline_fit_options opt = ROT_BSPLINE_FIT_OPTIONS_INIT;
    opt.lambda = lambda;
    rot_bspline *s = NULL;
    rot_bspline_fit_info info;
    rot_status st = rot_bspline_fit(t, q, NULL, n, dt, &opt, &s, &info);
    if (st == ROT_OK) {
        st = rot_bspline_eval_n(s, te, m, out, NULL, NULL);
        if (iters)
            *iters = info.iterations;
    }
    rot_bspline_free(s);
    return st;
}

/* 5-fold cross-validation of lambda at knot spacing dt over the grid
 * lambda = 1e-7 * step^i up to 1.5e-2 (rules A and C); *score (if not NULL)
 * gets the best summed squared prediction angle. */
static double cv_lambda_grid(const double *t, const rot_quat *q, size_t n, double dt, double step,
                             double *score)
{
    double *tin = malloc(n * sizeof *tin), *tout = malloc(n * sizeof *tout);
    rot_quat *qin = malloc(n * sizeof *qin), *qout = malloc(n * sizeof *qout),
             *pred = malloc(n * sizeof *pred);
    double best = 1e-5, bestcv = (double)INFINITY;
    if (tin && tout && qin && qout && pred) {
        for (double lambda = 1e-7; lambda < 1.5e-2; lambda *= step) {
            double cv = 0.0;
            int ok = 1;
            for (size_t f = 0; f < 5 && ok; f++) {
                size_t ni = 0, no = 0;
                for (size_t k = 0; k < n; k++) {
                    if (k % 5 == f) {
                        tout[no] = t[k];
                        qout[no++] = q[k];
                    } else {
                        tin[ni] = t[k];
                        qin[ni++] = q[k];
                    }
                }
                if (fit_eval(tin, qin, ni, dt, lambda, tout, no, pred, NULL) != ROT_OK) {
                    ok = 0;
                    break;
                }
                for (size_t k = 0; k < no; k++) {
                    double a = rot_quat_distance(&qout[k], &pred[k]);
                    cv += a * a;
                }
            }
            if (ok && cv < bestcv) {
                bestcv = cv;
                best = lambda;
            }
        }
    }
    free(tin);
    free(tout);
    free(qin);
    free(qout);
    free(pred);
    if (score)
        *score = bestcv;
    return best;
}

static double cv_lambda(const double *t, const rot_quat *q, size_t n, double dt)
{
    return cv_lambda_grid(t, q, n, dt, 3.1622776601683795, NULL);
}

void bench_fit_tum(bench_ctx *ctx);
void bench_fit_tum(bench_ctx *ctx)
{
    double *tabs = NULL;
    rot_quat *truth = NULL;
    size_t n = read_tum(ROT_EXAMPLE_DATA "/tum-fr1-xyz/groundtruth.txt", &tabs, &truth);
    if (n < 100) {
        printf("fit_tum: cannot read %s\n", ROT_EXAMPLE_DATA "/tum-fr1-xyz/groundtruth.txt");
        free(tabs);
        free(truth);
        return;
    }
    double *t = malloc(n * sizeof *t), *sp = malloc(n * sizeof *sp);
    rot_quat *noisy = malloc(n * sizeof *noisy), *est = malloc(n * sizeof *est);
    if (!t || !sp || !noisy || !est)
        goto done;
    for (size_t k = 0; k < n; k++)
        t[k] = tabs[k] - tabs[0];
    /* the gap: the longest step */
    size_t ig = 0;
    for (size_t k = 0; k + 1 < n; k++) {
        sp[k] = t[k + 1] - t[k];
        if (sp[k] > sp[ig])
            ig = k;
    }
    double gap_lo = t[ig], gap_hi = t[ig + 1];
    qsort(sp, n - 1, sizeof *sp, cmp_double);
    double med = sp[(n - 1) / 2];
    uint64_t seed = 20240613u;
    const double sigma = 0.5 * DEG / sqrt(3.0);
    for (size_t k = 0; k < n; k++) {
        rot_vec3 e = {sigma * gauss(&seed), sigma * gauss(&seed), sigma * gauss(&seed)};
        rot_quat d;
        rot_quat_from_rotvec(&e, &d);
        rot_quat_mul(&truth[k], &d, &noisy[k]);
    }
    errs e0 = error_to_truth(t, truth, noisy, n, gap_lo, gap_hi);
    printf("\nfit_tum: TUM fr1/xyz ground truth, %zu samples over %.2f s, median spacing %.2f "
           "ms, gap %.0f ms at t = %.2f s; noise 0.5 deg RMS (seed 20240613)\n",
           n, t[n - 1], med * 1e3, (gap_hi - gap_lo) * 1e3, gap_lo);
    printf("  %-52s %9s %9s %9s\n", "estimate", "RMS deg", "gap deg", "max deg");
    printf("  %-52s %9.4f %9.4f %9.4f\n", "noisy input", e0.all / DEG, e0.gap / DEG, e0.max / DEG);

    /* ---- rule A: dt = 2 median spacings, lambda by cross-validation ---- */
    errs efit = {0, 0, 0}, efitb = {0, 0, 0};
    double lam_cv = cv_lambda(t, noisy, n, 2 * med);
    unsigned it_a = 0;
    if (fit_eval(t, noisy, n, 2 * med, lam_cv, t, n, est, &it_a) == ROT_OK) {
        efit = error_to_truth(t, truth, est, n, gap_lo, gap_hi);
        char name[96];
        snprintf(name, sizeof name, "A fit dt = 2 x median, CV lambda = %.2g (%u it)", lam_cv,
                 it_a);
        printf("  %-52s %9.4f %9.4f %9.4f\n", name, efit.all / DEG, efit.gap / DEG,
               efit.max / DEG);
    } else {
        printf("  rule A: the fit failed\n");
    }
    /* ---- rule C: dt in {1, 1.5, 2} median spacings and lambda (quarter
     * decades) chosen together by the same 5-fold cross-validation ---- */
    errs efitc = {0, 0, 0};
    {
        const double cmult[] = {1.0, 1.5, 2.0};
        double best_cv = (double)INFINITY, c_lam = 1e-5, c_mult = 2.0;
        for (int i = 0; i < 3; i++) {
            double sc;
            double lam = cv_lambda_grid(t, noisy, n, cmult[i] * med, 1.7782794100389228, &sc);
            if (sc < best_cv) {
                best_cv = sc;
                c_lam = lam;
                c_mult = cmult[i];
            }
        }
        unsigned it_c = 0;
        if (fit_eval(t, noisy, n, c_mult * med, c_lam, t, n, est, &it_c) == ROT_OK) {
            efitc = error_to_truth(t, truth, est, n, gap_lo, gap_hi);
            char name[96];
            snprintf(name, sizeof name, "C fit CV dt = %g x median, lambda = %.2g (%u it)",
                     c_mult, c_lam, it_c);
            printf("  %-52s %9.4f %9.4f %9.4f\n", name, efitc.all / DEG, efitc.gap / DEG,
                   efitc.max / DEG);
        } else {
            printf("  rule C: the fit failed\n");
        }
    }
    /* ---- rule D: dt and lambda chosen with the truth, as the smoothers
     * are (an oracle; the like-for-like comparison) ---- */
    errs efitd = {(double)INFINITY, (double)INFINITY, (double)INFINITY};
    {
        const double dmult[] = {1.0, 1.5, 2.0, 3.0, 5.0};
        double d_lam = 0, d_mult = 0;
        for (int i = 0; i < (ctx->quick ? 1 : 5); i++)
            for (double lam = 1e-7; lam < 1.5e-2; lam *= 1.7782794100389228) {
                if (fit_eval(t, noisy, n, dmult[i] * med, lam, t, n, est, NULL) != ROT_OK)
                    continue;
                errs e = error_to_truth(t, truth, est, n, gap_lo, gap_hi);
                if (e.all < efitd.all) {
                    efitd = e;
                    d_lam = lam;
                    d_mult = dmult[i];
                }
            }
        char name[96];
        snprintf(name, sizeof name, "D fit oracle dt = %g x median, lambda = %.2g", d_mult, d_lam);
        printf("  %-52s %9.4f %9.4f %9.4f\n", name, efitd.all / DEG, efitd.gap / DEG,
               efitd.max / DEG);
    }
    /* ---- rule B and context rows ---- */
    const double mult[] = {5, 3, 8, 10};
    const double lambdas[] = {0.0, 1e-6, 1e-5, 1e-4};
    for (int im = 0; im < 4; im++)
        for (int il = 0; il < 4; il++) {
            if ((im > 0 && il > 0) || (ctx->quick && (im > 0 || il > 0)))
                continue;
            double dt = mult[im] * med;
            rot_bspline_fit_options opt = ROT_BSPLINE_FIT_OPTIONS_INIT;
            opt.lambda = lambdas[il];
            rot_bspline *s = NULL;
            rot_bspline_fit_info info;
            rot_status st = rot_bspline_fit(t, noisy, NULL, n, dt, &opt, &s, &info);
            if (st != ROT_OK) {
                printf("  fit dt = %g x median, lambda = %g: %s\n", mult[im], lambdas[il],
                       rot_strerror(st));
                rot_bspline_free(s);
                continue;
            }
            st = rot_bspline_eval_n(s, t, n, est, NULL, NULL);
            rot_bspline_free(s);
            if (st != ROT_OK)
                continue;
            errs e = error_to_truth(t, truth, est, n, gap_lo, gap_hi);
            char name[96];
            snprintf(name, sizeof name, "%sfit dt = %g x median, lambda = %g (%u it)",
                     im == 0 && il == 0 ? "B " : "  ", mult[im], lambdas[il], info.iterations);
            printf("  %-52s %9.4f %9.4f %9.4f\n", name, e.all / DEG, e.gap / DEG, e.max / DEG);
            if (im == 0 && il == 0)
                efitb = e;
        }

    /* ---- the smoothers over a grid, best by the truth ---- */
    static const char *const mname[3] = {"karcher", "quat", "svd"};
    static const char *const kname[3] = {"triweight", "gaussian", "box"};
    errs best = {(double)INFINITY, (double)INFINITY, (double)INFINITY}, bestg = best;
    char bname[96] = "", bgname[96] = "";
    for (int m = 0; m < ROT_SMOOTH_METHOD_COUNT; m++) {
        for (size_t w = 3; w <= 41; w += 2) {
            if (rot_smooth((rot_smooth_method)m, noisy, n, NULL, w, est) != ROT_OK)
                continue;
            errs e = error_to_truth(t, truth, est, n, gap_lo, gap_hi);
            char name[96];
            snprintf(name, sizeof name, "rot_smooth %s box width %zu", mname[m], w);
            if (e.all < best.all) {
                best = e;
                snprintf(bname, sizeof bname, "%s", name);
            }
            if (e.gap < bestg.gap) {
                bestg = e;
                snprintf(bgname, sizeof bgname, "%s", name);
            }
        }
        for (int kk = 0; kk < 3; kk++)
            for (int g = 0; g < 2; g++)
                for (double h = 0.010; h <= 0.3001; h += ctx->quick ? 0.050 : 0.005) {
                    rot_timed_options opt = ROT_TIMED_OPTIONS_INIT;
                    opt.kernel = (rot_time_kernel)kk;
                    opt.max_gap = g ? 5 * med : 0.0;
                    if (rot_smooth_timed((rot_smooth_method)m, t, noisy, n, h, &opt, est, NULL) !=
                        ROT_OK)
                        continue;
                    errs e = error_to_truth(t, truth, est, n, gap_lo, gap_hi);
                    char name[96];
                    snprintf(name, sizeof name, "rot_smooth_timed %s %s H %.0f ms%s", mname[m],
                             kname[kk], h * 1e3, g ? " max_gap" : "");
                    if (e.all < best.all) {
                        best = e;
                        snprintf(bname, sizeof bname, "%s", name);
                    }
                    if (e.gap < bestg.gap) {
                        bestg = e;
                        snprintf(bgname, sizeof bgname, "%s", name);
                    }
                }
    }
    printf("  %-52s %9.4f %9.4f %9.4f\n", "best smoother (overall):", best.all / DEG,
           best.gap / DEG, best.max / DEG);
    printf("    = %s\n", bname);
    printf("  %-52s %9.4f %9.4f %9.4f\n", "best smoother (at the gap):", bestg.all / DEG,
           bestg.gap / DEG, bestg.max / DEG);
    printf("    = %s\n", bgname);
    printf("  rule A / best smoother: overall %.3f, at the gap %.3f (vs the best at the gap "
           "%.3f); rule A gap / rule A overall %.3f (best smoother: %.3f)\n",
           efit.all / best.all, efit.gap / best.gap, efit.gap / bestg.gap, efit.gap / efit.all,
           best.gap / best.all);
    printf("  rule B / best smoother: overall %.3f, at the gap %.3f\n", efitb.all / best.all,
           efitb.gap / best.gap);
    printf("  rule C / best smoother: overall %.3f, at the gap %.3f (vs the best at the gap "
           "%.3f)\n",
           efitc.all / best.all, efitc.gap / best.gap, efitc.gap / bestg.gap);

    printf("  rule D (oracle, as the smoothers) / best smoother: overall %.3f, at the gap %.3f "
           "(vs the best at the gap %.3f)\n",
           efitd.all / best.all, efitd.gap / best.gap, efitd.gap / bestg.gap);

    /* ---- time ---- */
    fit_arg fa = {t, noisy, n, 5 * med, est, ROT_SMOOTH_QUAT, 0.05};
    /* (the timed fit is rule B's: lambda 0, dt = 5 spacings) */
    double fb, fm, sb, sm;
    time7(run_fit, &fa, &fb, &fm);
    time7(run_smooth, &fa, &sb, &sm);
    printf("  time: fit %.2f ms best-of / %.2f ms median; rot_smooth_timed QUAT H 50 ms %.3f / "
           "%.3f ms; ratio %.1f best-of, %.1f median\n",
           fb * 1e3, fm * 1e3, sb * 1e3, sm * 1e3, fb / sb, fm / sm);
done:
    free(tabs);
    free(truth);
    free(t);
    free(sp);
    free(noisy);
    free(est);
}
