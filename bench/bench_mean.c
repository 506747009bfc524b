/* bench_mean.c -- rot_mean per rotation at n = 10^3 .. 10^7 (quick: 10^3,
 * 10^4). Baseline: a plain sum of the four components over the same array
 * (what reading the memory costs). KARCHER and MEDIAN are also reported
 * per rotation per iteration (the iteration count from rot_mean_info).
 * Targets of issue 4: QUAT <= 5 ns per rotation at 10^6; KARCHER <= 40 ns
 * per rotation per iteration. Issue 14 (rows "mean14", at 10^6, ratios of
 * times in the same run): QUAT <= 1.5x the plain sum, KARCHER <= 12x QUAT. */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct mean_data {
    rot_quat *q;
    size_t n;
    rot_mean_method method;
    int iterations; /* of the last call */
} mean_data;

static void b_plain_sum(void *a, size_t it)
{
    mean_data *d = a;
    for (size_t r = 0; r < it; r++) {
        double sx = 0, sy = 0, sz = 0, sw = 0;
        for (size_t k = 0; k < d->n; k++) {
            sx += d->q[k].x;
            sy += d->q[k].y;
            sz += d->q[k].z;
            sw += d->q[k].w;
        }
        bench_sink(sx + sy + sz + sw);
    }
}

static void b_mean(void *a, size_t it)
{
    mean_data *d = a;
    for (size_t r = 0; r < it; r++) {
        rot_quat o = {0, 0, 0, 1};
        rot_mean_info info = {0, 0.0};
        if (rot_mean_ex(d->method, d->q, NULL, d->n, NULL, &o, &info) == ROT_OK)
            bench_sink(o.w);
        d->iterations = info.iterations;
    }
}


static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* issue 14: QUAT vs the plain sum, KARCHER vs QUAT, best-of and median of
 * R single runs each, the three interleaved, at one n (set
 * ROTKIT_BENCH_ONLY14 for these rows alone). R = 11: on the shared 2-core
 * machine one run in several is slowed by the others' load, the
 * compute-bound KARCHER more than the memory-bound sums. */
static void bench_mean_issue14(bench_ctx *ctx, rot_quat *q, size_t n)
{
    bench_ctx one = *ctx;
    one.runs = 1;
    enum { R = 11 };
    double t[3][R];
    mean_data d = {q, n, ROT_MEAN_QUAT, 0};
    for (int r = 0; r < R; r++) {
        t[0][r] = bench_time(&one, b_plain_sum, &d, (double)n);
        d.method = ROT_MEAN_QUAT;
        t[1][r] = bench_time(&one, b_mean, &d, (double)n);
        d.method = ROT_MEAN_KARCHER;
        t[2][r] = bench_time(&one, b_mean, &d, (double)n);
    }
    for (int i = 0; i < 3; i++)
        qsort(t[i], R, sizeof t[i][0], cmp_d);
    char name[96], note[160];
    snprintf(name, sizeof name, "n=%zu plain sum (best / median)", n);
    snprintf(note, sizeof note, "median %.2f ns", t[0][R / 2]);
    bench_report("mean14", name, t[0][0], NULL, 0, note);
    snprintf(name, sizeof name, "n=%zu QUAT (best)", n);
    snprintf(note, sizeof note, "target <= 1.5x: best %.2fx, median %.2fx", t[1][0] / t[0][0],
             t[1][R / 2] / t[0][R / 2]);
    bench_report("mean14", name, t[1][0], "plain sum (best)", t[0][0], note);
    snprintf(name, sizeof name, "n=%zu KARCHER (best)", n);
    snprintf(note, sizeof note, "target <= 12x QUAT: best %.2fx, median %.2fx; %d iterations",
             t[2][0] / t[1][0], t[2][R / 2] / t[1][R / 2], d.iterations);
    bench_report("mean14", name, t[2][0], "QUAT (best)", t[1][0], note);
}

void bench_mean(bench_ctx *ctx);
void bench_mean(bench_ctx *ctx)
{
    size_t nmax = ctx->quick ? 10000 : 10000000;
    rot_quat *q = malloc(nmax * sizeof *q);
    if (!q)
        return;
    /* A cluster of 0.3 rad about a random centre, signs mixed (the data of
     * an orientation estimate from many noisy measurements). */
    uint64_t st = 7;
    rot_vec3 cv = {1.0, -0.5, 0.3};
    rot_quat c;
    rot_quat_from_rotvec(&cv, &c);
    for (size_t k = 0; k < nmax; k++) {
        rot_vec3 v = {0.3 * (bench_uniform(&st) - 0.5), 0.3 * (bench_uniform(&st) - 0.5),
                      0.3 * (bench_uniform(&st) - 0.5)};
        rot_quat d;
        rot_quat_from_rotvec(&v, &d);
        rot_quat_mul(&c, &d, &q[k]);
        if (bench_uniform(&st) < 0.5) {
            q[k].x = -q[k].x;
            q[k].y = -q[k].y;
            q[k].z = -q[k].z;
            q[k].w = -q[k].w;
        }
    }
    bench_mean_issue14(ctx, q, ctx->quick ? 10000 : 1000000);
    if (getenv("ROTKIT_BENCH_ONLY14")) {
        free(q);
        return;
    }
    const char *g = "mean";
    static const struct { rot_mean_method m; const char *name; } methods[] = {
        {ROT_MEAN_QUAT, "QUAT"}, {ROT_MEAN_SVD, "SVD"}, {ROT_MEAN_KARCHER, "KARCHER"},
        {ROT_MEAN_MEDIAN, "MEDIAN"}};
    for (size_t n = 1000; n <= nmax; n *= 10) {
        mean_data d = {q, n, ROT_MEAN_QUAT, 0};
        char name[96], base_name[64], note[160];
        double base = bench_time(ctx, b_plain_sum, &d, (double)n);
        snprintf(base_name, sizeof base_name, "plain sum n=%zu", n);
        snprintf(name, sizeof name, "plain sum of x,y,z,w, n=%zu", n);
        bench_report(g, name, base, NULL, 0, "baseline: per rotation, same array");
        for (size_t mi = 0; mi < sizeof methods / sizeof methods[0]; mi++) {
            /* MEDIAN at 10^7 would take long; its per-iteration cost is
             * already clear from the smaller sizes. */
            if (methods[mi].m == ROT_MEAN_MEDIAN && n > 1000000)
                continue;
            d.method = methods[mi].m;
            double ns = bench_time(ctx, b_mean, &d, (double)n);
            snprintf(name, sizeof name, "rot_mean %s n=%zu", methods[mi].name, n);
            note[0] = 0;
            if (d.method == ROT_MEAN_QUAT && n == 1000000)
                snprintf(note, sizeof note, "target <= 5 ns: %.2f of target", ns / 5.0);
            bench_report(g, name, ns, base_name, base, note[0] ? note : NULL);
            if (d.method == ROT_MEAN_KARCHER || d.method == ROT_MEAN_MEDIAN) {
                int it = d.iterations > 0 ? d.iterations : 1;
                /* KARCHER's time includes the QUAT start (one more pass). */
                double per = ns / (double)it;
                snprintf(name, sizeof name, "rot_mean %s n=%zu per iteration", methods[mi].name,
                         n);
                if (d.method == ROT_MEAN_KARCHER)
                    snprintf(note, sizeof note, "%d iterations; target <= 40 ns: %.2f of target",
                             it, per / 40.0);
                else
                    snprintf(note, sizeof note, "%d iterations", it);
                bench_report(g, name, per, base_name, base, note);
            }
        }
    }
    free(q);
}
