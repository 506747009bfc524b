/* bench_main.c -- runs every module's benchmarks and prints one table.
 * Usage: rotkit_bench [--quick] [--runs N] [--filter NAME] */
#define _POSIX_C_SOURCE 199309L
#include "bench.h"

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
    return t[runs / 2];
}

void bench_report(const char *group, const char *name, double ns, const char *baseline,
                  double baseline_ns, const char *note)
{
    if (baseline && baseline_ns > 0)
        printf("| %-10s | %-44s | %10.2f | %6.3fx %-22s | %s\n", group, name, ns,
               ns / baseline_ns, baseline, note ? note : "");
    else
        printf("| %-10s | %-44s | %10.2f | %-30s | %s\n", group, name, ns, "", note ? note : "");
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
            fprintf(stderr, "usage: %s [--quick] [--runs N] [--filter MODULE]\n", argv[0]);
            return 2;
        }
    }
    printf("rotkit benchmarks: median of %d runs, ns per operation; ratios are against\n"
           "a baseline timed in the same run.\n\n", ctx.runs);
    printf("| %-10s | %-44s | %10s | %-30s | %s\n", "group", "operation", "ns/op",
           "ratio to baseline", "note");
    printf("|------------|----------------------------------------------|------------|--------------------------------|-----\n");
#define X(m)                                           \
    if (!ctx.filter || strstr(#m, ctx.filter))         \
        bench_##m(&ctx);
    BENCH_MODULES
#undef X
    return 0;
}
