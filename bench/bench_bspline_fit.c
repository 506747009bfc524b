/* bench_bspline_fit.c -- rot_bspline_fit on 10^5 samples and 10^4 knots
 * (issue 13: under 1 s on this machine), with lambda = 0 and lambda > 0,
 * SQUARED and HUBER; the baseline is one rot_bspline_eval_n pass over the
 * same sample times on the fitted spline (what one evaluation of the data
 * term costs), so the ratio says how many such passes a fit takes.
 * Memory: the peak resident set added by one fit, measured in a forked
 * child (Linux ru_maxrss), at 10^4, 10^5 and 10^6 samples with 10 samples
 * per knot: linear in n means a constant number of bytes per sample.
 * Quick mode: 10^4 samples only. */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#if defined(__linux__)
#include <sys/wait.h>
#include <unistd.h>
#define FIT_BENCH_RSS 1
#endif

static void make_data(size_t n, double dt_sample, double *t, rot_quat *q)
{
    uint64_t st = 99;
    for (size_t k = 0; k < n; k++) {
        double tk = dt_sample * (double)k;
        t[k] = tk;
        rot_vec3 a = {0.8 * sin(0.3 * tk), 0.5 * sin(0.71 * tk + 1.0), 0.2 * tk};
        rot_vec3 e = {0.0087 * (bench_uniform(&st) - 0.5) * 3.46,
                      0.0087 * (bench_uniform(&st) - 0.5) * 3.46,
                      0.0087 * (bench_uniform(&st) - 0.5) * 3.46}; /* 0.5 deg rms */
        rot_quat qa, qe;
        rot_quat_from_rotvec(&a, &qa);
        rot_quat_from_rotvec(&e, &qe);
        rot_quat_mul(&qa, &qe, &q[k]);
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#ifdef FIT_BENCH_RSS
/* A "Key:  N kB" line of /proc/self/status, in kB (-1 if absent). */
static double status_kb(const char *key)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (!f)
        return -1.0;
    char line[256];
    double v = -1.0;
    size_t kl = strlen(key);
    while (fgets(line, sizeof line, f))
        if (strncmp(line, key, kl) == 0) {
            v = strtod(line + kl, NULL);
            break;
        }
    fclose(f);
    return v;
}

/* Peak RSS (bytes) added by one fit of n samples, in a child process. */
static double fit_peak_bytes(size_t n)
{
    int fd[2];
    if (pipe(fd) != 0)
        return -1.0;
    pid_t pid = fork();
    if (pid < 0)
        return -1.0;
    if (pid == 0) {
        close(fd[0]);
        double *t = malloc(n * sizeof *t);
        rot_quat *q = malloc(n * sizeof *q);
        double out = -1.0;
        if (t && q) {
            make_data(n, 0.001, t, q);
            /* the child inherits the parent's high-water mark: reset it
             * (Linux >= 4.0: "5" > /proc/self/clear_refs), then the peak
             * VmHWM minus the resident size VmRSS before the fit */
            FILE *cr = fopen("/proc/self/clear_refs", "w");
            if (cr) {
                fputs("5", cr);
                fclose(cr);
            }
            double rss0 = status_kb("VmRSS:");
            rot_bspline *s = NULL;
            rot_bspline_fit_options o = ROT_BSPLINE_FIT_OPTIONS_INIT;
            o.lambda = 1e-6;
            if (cr && rss0 >= 0.0 &&
                rot_bspline_fit(t, q, NULL, n, 0.01, &o, &s, NULL) == ROT_OK)
                out = 1024.0 * (status_kb("VmHWM:") - rss0);
            rot_bspline_free(s);
        }
        if (write(fd[1], &out, sizeof out) != (ssize_t)sizeof out)
            _exit(1);
        _exit(0);
    }
    close(fd[1]);
    double v = -1.0;
    if (read(fd[0], &v, sizeof v) != (ssize_t)sizeof v)
        v = -1.0;
    close(fd[0]);
    int status;
    waitpid(pid, &status, 0);
    return v;
}
#endif

void bench_bspline_fit(bench_ctx *ctx);
void bench_bspline_fit(bench_ctx *ctx)
{
#ifdef FIT_BENCH_RSS
    /* first, while this process's heap is fresh: the forked child must not
     * reuse resident pages freed by earlier runs (they would not count) */
    double prev = 0.0;
    size_t nmax = ctx->quick ? 100000 : 1000000;
    for (size_t m = 10000; m <= nmax; m *= 10) {
        double b = fit_peak_bytes(m);
        printf("bspline_fit  memory: %zu samples (%zu knots): peak RSS added %.2f MB, "
               "%.0f B/sample",
               m, m / 10, b / 1e6, b / (double)m);
        if (prev > 0.0)
            printf(", ratio to the previous size %.2f (10x samples)", b / prev);
        printf("\n");
        prev = b;
    }
#endif
    size_t n = ctx->quick ? 10000 : 100000;
    double dt = 0.01, dts = 0.001; /* 10 samples per knot: n/10 knots */
    double *t = malloc(n * sizeof *t);
    rot_quat *q = malloc(n * sizeof *q), *qe = malloc(n * sizeof *qe);
    if (!t || !q || !qe)
        return;
    make_data(n, dts, t, q);
    static const struct {
        const char *name;
        double lambda;
        rot_robust_loss loss;
    } cases[] = {{"lambda 0, SQUARED", 0.0, ROT_LOSS_SQUARED},
                 {"lambda 1e-6, SQUARED", 1e-6, ROT_LOSS_SQUARED},
                 {"lambda 1e-6, HUBER", 1e-6, ROT_LOSS_HUBER}};
    int runs = ctx->runs < 3 ? 3 : ctx->runs;
    if (runs > 7)
        runs = 7;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double sec[7], base[7], cpu[7];
        rot_bspline_fit_info info = {0};
        int ok = 1;
        for (int r = 0; r < runs; r++) {
            rot_bspline_fit_options o = ROT_BSPLINE_FIT_OPTIONS_INIT;
            o.lambda = cases[c].lambda;
            o.loss = cases[c].loss;
            rot_bspline *s = NULL;
            double a = bench_now();
            clock_t c0 = clock();
            rot_status st = rot_bspline_fit(t, q, NULL, n, dt, &o, &s, &info);
            cpu[r] = (double)(clock() - c0) / (double)CLOCKS_PER_SEC;
            sec[r] = bench_now() - a;
            if (st != ROT_OK) {
                ok = 0;
                rot_bspline_free(s);
                break;
            }
            a = bench_now();
            (void)rot_bspline_eval_n(s, t, n, qe, NULL, NULL);
            base[r] = bench_now() - a;
            bench_sink(qe[n / 2].w);
            rot_bspline_free(s);
        }
        if (!ok) {
            printf("bspline_fit  %s: fit failed\n", cases[c].name);
            continue;
        }
        qsort(sec, (size_t)runs, sizeof sec[0], cmp_double);
        qsort(base, (size_t)runs, sizeof base[0], cmp_double);
        qsort(cpu, (size_t)runs, sizeof cpu[0], cmp_double);
        printf("bspline_fit  %zu samples, %zu ctrl, %s: wall best %.3f s, median %.3f s, "
               "CPU best %.3f s median %.3f s (%u iterations, rms %.3f deg); eval_n pass best %.4f s median %.4f s: "
               "ratio best %.1f median %.1f\n",
               n, info.n_ctrl, cases[c].name, sec[0], sec[runs / 2], cpu[0], cpu[runs / 2],
               info.iterations,
               info.rms_residual * 180.0 / 3.14159265358979, base[0], base[runs / 2],
               sec[0] / base[0], sec[runs / 2] / base[runs / 2]);
    }
    free(t);
    free(q);
    free(qe);
}
