/* bench.h -- the benchmark harness shared by bench_*.c.
 *
 * Each module file defines void bench_<module>(bench_ctx *ctx) and reports
 * rows with bench_report(). Times are the median (and the best) over
 * ctx->runs runs of the nanoseconds per operation; rows that compare against a baseline measured
 * in the same run also print the ratio, which is what to quote (the
 * machines are shared and noisy; absolute figures drift, ratios much less).
 */
#ifndef ROTKIT_BENCH_H
#define ROTKIT_BENCH_H

#include <stddef.h>
#include <stdint.h>

typedef struct bench_ctx {
    int runs;          /* repetitions, the median is reported */
    double min_time;   /* seconds one run should last at least */
    int quick;         /* 1: small sizes only (smoke runs in CI) */
    const char *filter;/* only modules whose name contains this, or NULL */
} bench_ctx;

/* Wall-clock seconds (monotonic). */
double bench_now(void);

/* Time fn(arg, iters) and return the median ns per operation, where one call
 * performs ops_per_call * iters operations; iters is grown until one run
 * lasts ctx->min_time. */
double bench_time(const bench_ctx *ctx, void (*fn)(void *arg, size_t iters), void *arg,
                  double ops_per_call);

/* The best-of-runs time of the bench_time call (among the last few
 * hundred) that returned median_ns; 0 if none did. */
double bench_best_of(double median_ns);

/* Print one table row: group, name, ns/op (the median; the best of runs
 * beside it when ns came from bench_time), and (if baseline_ns > 0) the
 * ratio ns/baseline with the baseline's name (and the ratio of the bests
 * when both were timed); note may be NULL. */
void bench_report(const char *group, const char *name, double ns, const char *baseline,
                  double baseline_ns, const char *note);

/* Keep a value alive so the optimiser cannot drop the work. */
void bench_sink(double v);

/* Deterministic random numbers for inputs. */
uint64_t bench_rand(uint64_t *state);
double bench_uniform(uint64_t *state);

#endif
