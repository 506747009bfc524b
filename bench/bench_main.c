/* bench_main.c -- runs every module's benchmarks and prints one table.
 * Usage: rotkit_bench [--quick] [--runs N] [--filter NAME | --filter =NAME]
 * (NAME: the modules whose name contains it; =NAME: that module only) */
#define _POSIX_C_SOURCE 199309L
#include "bench.h"

#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define X(m) void bench_##m(bench_ctx *ctx);
BENCH_MODULES
#undef X

static volatile double bench_sink_value;

void bench_sink(double v)
{
    bench_sink_value += v;
}

double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

uint64_t bench_rand(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double bench_uniform(uint64_t *s)
{
    return (double)(bench_rand(s) >> 11) * 0x1.0p-53;
}

/* The best-of-runs of the medians bench_time returned lately, so that
 * bench_report can print both for a row (and both ratios) without
 * changing bench_time's signature: a ring of the last BEST_RING results,
 * looked up by the median's exact value (0 when not found: a figure that
 * was computed rather than timed). */
#define BEST_RING 512
static double ring_median[BEST_RING], ring_best[BEST_RING];
static unsigned ring_next;

static void bench_remember(double median, double best)
{
    ring_median[ring_next % BEST_RING] = median;
    ring_best[ring_next % BEST_RING] = best;
    ring_next++;
}

double bench_best_of(double median_ns)
{
    for (unsigned k = 0; k < BEST_RING && k < ring_next; k++) {
        unsigned i = (ring_next - 1 - k) % BEST_RING;
        if (ring_median[i] == median_ns)
            return ring_best[i];
    }
    return 0.0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double bench_time(const bench_ctx *ctx, void (*fn)(void *, size_t), void *arg,
                  double ops_per_call)
{
    size_t iters = 1;
    for (;;) {
        double t0 = bench_now();
        fn(arg, iters);
        double dt = bench_now() - t0;
        if (dt >= ctx->min_time || iters > ((size_t)1 << 40))
            break;
        iters = dt <= 0 ? iters * 10 : (size_t)((double)iters * fmin(10.0, 1.2 * ctx->min_time / dt)) + 1;
    }
    double t[64];
    int runs = ctx->runs < 64 ? ctx->runs : 64;
    for (int r = 0; r < runs; r++) {
        double t0 = bench_now();
        fn(arg, iters);
        t[r] = (bench_now() - t0) * 1e9 / ((double)iters * ops_per_call);
    }
    qsort(t, (size_t)runs, sizeof t[0], cmp_double);
    bench_remember(t[runs / 2], t[0]);
    return t[runs / 2];
}

bench_pair_result bench_pair(const bench_ctx *ctx, void (*fa)(void *, size_t), void *arg_a,
                             double ops_a, void (*fb)(void *, size_t), void *arg_b, double ops_b,
                             int pairs)
{
    enum { MAXP = 15 };
    if (pairs > MAXP)
        pairs = MAXP;
    if (pairs < 1 || ctx->quick)
        pairs = 1;
    double ta[MAXP], tb[MAXP], tr[MAXP];
    bench_pair_result r = {0, 0, HUGE_VAL, HUGE_VAL, 0, 0};
    for (int i = 0; i < pairs; i++) {
        ta[i] = bench_time(ctx, fa, arg_a, ops_a);
        r.a_best = fmin(r.a_best, bench_best_of(ta[i]));
        tb[i] = bench_time(ctx, fb, arg_b, ops_b);
        r.b_best = fmin(r.b_best, bench_best_of(tb[i]));
        tr[i] = tb[i] / ta[i];
    }
    qsort(ta, (size_t)pairs, sizeof ta[0], cmp_double);
    qsort(tb, (size_t)pairs, sizeof tb[0], cmp_double);
    qsort(tr, (size_t)pairs, sizeof tr[0], cmp_double);
    r.a = ta[pairs / 2];
    r.b = tb[pairs / 2];
    r.ratio = tr[pairs / 2];
    r.ratio_min = tr[0];
    return r;
}

void bench_report_pair(const char *group, const char *name, bench_pair_result r,
                       const char *baseline, double target, const char *extra)
{
    char note[200], tgt[64] = "";
    double rb = r.b_best / r.a_best;
    if (target > 0)
        snprintf(tgt, sizeof tgt, "; target <= %gx: %s", target,
                 rb <= target && r.ratio <= target ? "MET" : "NOT met");
    snprintf(note, sizeof note, "paired: best/best %.3fx, pair ratios median %.3fx, min %.3fx%s%s%s",
             rb, r.ratio, r.ratio_min, tgt, extra ? "; " : "", extra ? extra : "");
    bench_report(group, name, r.b, baseline, r.a, note);
}

void bench_report(const char *group, const char *name, double ns, const char *baseline,
                  double baseline_ns, const char *note)
{
    double best = bench_best_of(ns), bbest = baseline_ns > 0 ? bench_best_of(baseline_ns) : 0.0;
    char bcol[32] = "", rcol[32] = "";
    if (best > 0)
        snprintf(bcol, sizeof bcol, "%10.2f", best);
    if (best > 0 && bbest > 0)
        snprintf(rcol, sizeof rcol, "%6.3fx", best / bbest);
    if (baseline && baseline_ns > 0)
        printf("| %-10s | %-44s | %10.2f | %10s | %6.3fx %7s %-22s | %s\n", group, name, ns, bcol,
               ns / baseline_ns, rcol, baseline, note ? note : "");
    else
        printf("| %-10s | %-44s | %10.2f | %10s | %-38s | %s\n", group, name, ns, bcol, "",
               note ? note : "");
    fflush(stdout);
}

int main(int argc, char **argv)
{
    bench_ctx ctx = {7, 0.02, 0, NULL};
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick")) {
            ctx.quick = 1;
            ctx.runs = 3;
            ctx.min_time = 0.002;
        } else if (!strcmp(argv[i], "--runs") && i + 1 < argc) {
            ctx.runs = atoi(argv[++i]);
            if (ctx.runs < 1)
                ctx.runs = 1;
        } else if (!strcmp(argv[i], "--filter") && i + 1 < argc) {
            ctx.filter = argv[++i];
        } else {
            fprintf(stderr, "usage: %s [--quick] [--runs N] [--filter MODULE | --filter =MODULE]\n", argv[0]);
            return 2;
        }
    }
    printf("rotkit benchmarks: ns per operation, median and best of %d runs; ratios are\n"
           "against a baseline timed in the same run (median/median, then best/best).\n"
           "SIMD target: %s\n\n", ctx.runs, rot_simd_target());
    printf("| %-10s | %-44s | %10s | %10s | %-38s | %s\n", "group", "operation", "median",
           "best", "ratio: median, best, to baseline", "note");
    printf("|------------|----------------------------------------------|------------|------------|----------------------------------------|-----\n");
    /* --filter NAME: modules whose name contains NAME; =NAME: that one */
#define X(m)                                                                         \
    if (!ctx.filter || (ctx.filter[0] == '=' ? !strcmp(#m, ctx.filter + 1)          \
                                             : strstr(#m, ctx.filter) != NULL))      \
        bench_##m(&ctx);
    BENCH_MODULES
#undef X
    return 0;
}
