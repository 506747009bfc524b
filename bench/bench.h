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

/* Time a (the baseline: fa(arg_a, ...), ops_a per call) and b alternately,
 * `pairs` bench_time calls each, so that both see the same load: each
 * side's median of medians and best run, and the median and smallest of
 * the per-pair ratios b/a. The rows of the issue-14 targets quote these. */
typedef struct bench_pair_result {
    double a, b;             /* medians of the bench_time medians (ns/op) */
    double a_best, b_best;   /* best runs (ns/op) */
    double ratio, ratio_min; /* per-pair ratios b/a of the medians */
} bench_pair_result;

bench_pair_result bench_pair(const bench_ctx *ctx, void (*fa)(void *, size_t), void *arg_a,
                             double ops_a, void (*fb)(void *, size_t), void *arg_b, double ops_b,
                             int pairs);

/* One row for a bench_pair: b's median against a's, and in the note the
 * ratio of the best runs, the median and smallest pair ratios, and (target
 * > 0) whether both the best ratio and the median pair ratio meet
 * "<= target". */
void bench_report_pair(const char *group, const char *name, bench_pair_result r,
                       const char *baseline, double target, const char *extra);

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
