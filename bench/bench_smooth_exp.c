/* bench_smooth_exp.c -- exponential smoothing (rot_smooth_exp, CAUSAL and
 * ZERO_PHASE, and the streaming filter) and the bounded correction
 * (rot_stabilize_bound) per sample, against rot_slerp per sample measured
 * in the same run (the slerp of consecutive samples of the same
 * trajectory, as the filter's step is). Trajectory: a random walk of 10^4
 * samples (quick: 10^3) with noise and random signs, times either evenly
 * spaced (k / 100) or jittered (steps 5 .. 15 ms). Target of issue 11:
 * exponential smoothing at most 2x a slerp per sample. The filter is a
 * recurrence (each step needs the previous output), so its steps cannot
 * overlap as independent slerps do: a second baseline chains the slerps
 * the same way. On a shared machine the load drifts between rows, so the
 * ratios of the filter's rows are paired: the baseline is timed right
 * before each timing of the row, and the ratio is the median of the
 * ctx->runs per-pair ratios. A last row times the filter on a fast turn,
 * where state and sample are farther apart than the close-pair series of
 * the step covers (rot_slerp's general path then). */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct exp_data {
    double *t;
    rot_quat *in, *smooth, *out, *corr;
    size_t n;
    double tau;
    rot_exp_options opt;
    double theta_max, transition;
    rot_exp_smoother *s;
} exp_data;

static void b_slerp_seq(void *a, size_t it)
{
    exp_data *d = a;
    for (size_t r = 0; r < it; r++) {
        for (size_t k = 1; k < d->n; k++)
            rot_slerp(&d->in[k - 1], &d->in[k], 0.1, &d->out[k]);
        bench_sink(d->out[d->n / 2].w);
    }
}

/* The same slerps as a chain: each step's output is the next step's
 * first input, f <- slerp(f, in[k], 0.1), as in the filter's recurrence
 * (so the steps cannot overlap: latency rather than throughput). */
static void b_slerp_chain(void *a, size_t it)
{
    exp_data *d = a;
    for (size_t r = 0; r < it; r++) {
        rot_quat f = d->in[0];
        for (size_t k = 1; k < d->n; k++)
            rot_slerp(&f, &d->in[k], 0.1, &f);
        bench_sink(f.w);
    }
}

static void b_expm1(void *a, size_t it)
{
    exp_data *d = a;
    for (size_t r = 0; r < it; r++) {
        double s = 0;
        for (size_t k = 1; k < d->n; k++)
            s += -expm1(-(d->t[k] - d->t[k - 1]) / d->tau);
        bench_sink(s);
    }
}

static void b_exp(void *a, size_t it)
{
    exp_data *d = a;
    for (size_t r = 0; r < it; r++)
        if (rot_smooth_exp(d->t, d->in, d->n, d->tau, &d->opt, d->out) == ROT_OK)
            bench_sink(d->out[d->n / 2].w);
}

static void b_exp_stream(void *a, size_t it)
{
    exp_data *d = a;
    for (size_t r = 0; r < it; r++) {
        rot_exp_smoother_reset(d->s);
        for (size_t k = 0; k < d->n; k++)
            (void)rot_exp_smoother_push(d->s, d->t[k], &d->in[k], &d->out[k]);
        bench_sink(d->out[d->n / 2].w);
    }
}

static void b_stab(void *a, size_t it)
{
    exp_data *d = a;
    for (size_t r = 0; r < it; r++) {
        rot_stabilize_info info;
        if (rot_stabilize_bound(d->t, d->in, d->smooth, d->n, d->theta_max, d->transition,
                                d->out, d->corr, &info) == ROT_OK)
            bench_sink(info.max_correction + (double)info.n_limited);
    }
}

/* Iterations of fn lasting at least ctx->min_time. */
static size_t calibrate(const bench_ctx *ctx, void (*fn)(void *, size_t), void *arg)
{
    size_t iters = 1;
    for (;;) {
        double t0 = bench_now();
        fn(arg, iters);
        double dt = bench_now() - t0;
        if (dt >= ctx->min_time || iters > ((size_t)1 << 40))
            return iters;
        iters = dt <= 0 ? iters * 10
                        : (size_t)((double)iters * fmin(10.0, 1.2 * ctx->min_time / dt)) + 1;
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* fn timed ctx->runs times, each right after a timing of the baseline
 * base: *ns is the median ns per op of fn, and the return value the median
 * of the per-pair ratios. */
static double paired_ratio(const bench_ctx *ctx, void (*fn)(void *, size_t), double ops,
                           void (*base)(void *, size_t), double base_ops, void *arg, double *ns)
{
    size_t it = calibrate(ctx, fn, arg), ib = calibrate(ctx, base, arg);
    double t[64], r[64];
    int runs = ctx->runs < 64 ? ctx->runs : 64;
    for (int k = 0; k < runs; k++) {
        double t0 = bench_now();
        base(arg, ib);
        double t1 = bench_now();
        fn(arg, it);
        double t2 = bench_now();
        double b = (t1 - t0) / ((double)ib * base_ops), f = (t2 - t1) / ((double)it * ops);
        t[k] = f * 1e9;
        r[k] = f / b;
    }
    qsort(t, (size_t)runs, sizeof t[0], cmp_double);
    qsort(r, (size_t)runs, sizeof r[0], cmp_double);
    *ns = t[runs / 2];
    return r[runs / 2];
}

void bench_smooth_exp(bench_ctx *ctx);
void bench_smooth_exp(bench_ctx *ctx)
{
    size_t n = ctx->quick ? 1000 : 10000;
    exp_data d = {malloc(n * sizeof(double)), malloc(n * sizeof(rot_quat)),
                  malloc(n * sizeof(rot_quat)), malloc(n * sizeof(rot_quat)),
                  malloc(n * sizeof(rot_quat)), n, 0.2, ROT_EXP_OPTIONS_INIT, 0.0, 0.0, NULL};
    double *t_even = malloc(n * sizeof(double));
    rot_quat *fast = malloc(n * sizeof(rot_quat));
    if (!d.t || !d.in || !d.smooth || !d.out || !d.corr || !t_even || !fast ||
        rot_exp_smoother_create(d.tau, NULL, &d.s) != ROT_OK) {
        free(d.t);
        free(d.in);
        free(d.smooth);
        free(d.out);
        free(d.corr);
        free(t_even);
        free(fast);
        return;
    }
    uint64_t st = 1234;
    rot_quat walk = {0, 0, 0, 1};
    double tt = 0.0;
    for (size_t k = 0; k < n; k++) {
        rot_vec3 v = {0.02 * (bench_uniform(&st) - 0.5), 0.02 * (bench_uniform(&st) - 0.5),
                      0.02 * (bench_uniform(&st) - 0.5)};
        rot_quat step;
        rot_quat_from_rotvec(&v, &step);
        rot_quat_mul(&walk, &step, &walk);
        rot_vec3 e = {0.02 * (bench_uniform(&st) - 0.5), 0.02 * (bench_uniform(&st) - 0.5),
                      0.02 * (bench_uniform(&st) - 0.5)};
        rot_quat noise;
        rot_quat_from_rotvec(&e, &noise);
        rot_quat_mul(&walk, &noise, &d.in[k]);
        /* unit samples: rot_slerp's fast path applies to the baseline */
        (void)rot_quat_normalize(&walk, &walk);
        (void)rot_quat_normalize(&d.in[k], &d.in[k]);
        if (bench_uniform(&st) < 0.5) {
            d.in[k].x = -d.in[k].x;
            d.in[k].y = -d.in[k].y;
            d.in[k].z = -d.in[k].z;
            d.in[k].w = -d.in[k].w;
        }
        d.t[k] = tt;
        tt += 0.005 + 0.01 * bench_uniform(&st);
        t_even[k] = (double)k / 100.0;
        /* the same on a fast turn, 3 rad/s about z: the causal filter
         * lags by about 3 tau = 0.6 rad */
        rot_vec3 turn = {0.0, 0.0, 3.0 * d.t[k]};
        rot_quat tq;
        rot_quat_from_rotvec(&turn, &tq);
        rot_quat_mul(&tq, &d.in[k], &fast[k]);
    }
    const char *g = "smooth_exp";
    double base = bench_time(ctx, b_slerp_seq, &d, (double)(n - 1));
    bench_report(g, "rot_slerp, consecutive samples", base, NULL, 0, "baseline: per sample");
    double chain = bench_time(ctx, b_slerp_chain, &d, (double)(n - 1));
    bench_report(g, "rot_slerp, chained (f = slerp(f, in[k], 0.1))", chain, "rot_slerp", base,
                 "baseline 2: per sample");
    bench_report(g, "-expm1(-dt/tau) alone", bench_time(ctx, b_expm1, &d, (double)(n - 1)),
                 "rot_slerp", base, "part of every step");
    static const struct { rot_exp_mode mode; const char *name; } modes[2] = {
        {ROT_EXP_CAUSAL, "CAUSAL"}, {ROT_EXP_ZERO_PHASE, "ZERO_PHASE"}};
    double *times[2] = {d.t, t_even};
    static const char *tnames[2] = {"jittered times", "even times"};
    double *t_saved = d.t;
    for (int ti = 0; ti < 2; ti++) {
        d.t = times[ti];
        for (int mi = 0; mi < 2; mi++) {
            char name[96], note[96];
            d.opt.mode = modes[mi].mode;
            double ns;
            double ratio = paired_ratio(ctx, b_exp, (double)n, b_slerp_seq, (double)(n - 1), &d,
                                        &ns);
            snprintf(name, sizeof name, "rot_smooth_exp %s, %s", modes[mi].name, tnames[ti]);
            snprintf(note, sizeof note, "paired; target <= 2x slerp: %s",
                     ratio <= 2.0 ? "met" : "NOT met");
            bench_report(g, name, ns, "rot_slerp", ns / ratio, note);
            if (ti == 0) {
                ratio = paired_ratio(ctx, b_exp, (double)n, b_slerp_chain, (double)(n - 1), &d,
                                     &ns);
                snprintf(name, sizeof name, "  the same against chained slerps");
                bench_report(g, name, ns, "rot_slerp chained", ns / ratio,
                             "paired; the recurrence waits for each step");
            }
        }
        char name[96];
        double ns;
        double ratio = paired_ratio(ctx, b_exp_stream, (double)n, b_slerp_seq, (double)(n - 1),
                                    &d, &ns);
        snprintf(name, sizeof name, "rot_exp_smoother_push, %s", tnames[ti]);
        bench_report(g, name, ns, "rot_slerp", ns / ratio, "paired");
    }
    d.t = t_saved;
    {
        rot_quat *in_saved = d.in;
        d.in = fast;
        d.opt.mode = ROT_EXP_ZERO_PHASE;
        double ns;
        double ratio =
            paired_ratio(ctx, b_exp, (double)n, b_slerp_seq, (double)(n - 1), &d, &ns);
        bench_report(g, "rot_smooth_exp ZERO_PHASE, fast turn (lag 0.6 rad)", ns, "rot_slerp",
                     ns / ratio, "paired; steps beyond 20 deg: rot_slerp's path");
        d.in = in_saved;
    }
    /* The bounded correction of the ZERO_PHASE result: a bound that never
     * binds, and one that binds on part of the path, with T = 0 (plain
     * clamp) and T = 0.1 (about 10 samples). */
    d.opt.mode = ROT_EXP_ZERO_PHASE;
    if (rot_smooth_exp(d.t, d.in, n, d.tau, &d.opt, d.smooth) == ROT_OK) {
        static const struct { double theta, tr; const char *name; } cases[] = {
            {0.5, 0.0, "bound never binds, T = 0"},
            {0.5, 0.1, "bound never binds, T = 0.1 s"},
            {0.012, 0.0, "bound binds often, T = 0"},
            {0.012, 0.1, "bound binds often, T = 0.1 s"},
        };
        for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
            d.theta_max = cases[c].theta;
            d.transition = cases[c].tr;
            rot_stabilize_info info = {0, 0, 0};
            (void)rot_stabilize_bound(d.t, d.in, d.smooth, n, d.theta_max, d.transition, d.out,
                                      d.corr, &info);
            char name[96], note[96];
            snprintf(name, sizeof name, "rot_stabilize_bound, %s", cases[c].name);
            snprintf(note, sizeof note, "%.0f%% of samples limited",
                     100.0 * (double)info.n_limited / (double)n);
            bench_report(g, name, bench_time(ctx, b_stab, &d, (double)n), "rot_slerp", base,
                         note);
        }
    }
    rot_exp_smoother_free(d.s);
    free(d.t);
    free(d.in);
    free(d.smooth);
    free(d.out);
    free(d.corr);
    free(t_even);
    free(fast);
}
