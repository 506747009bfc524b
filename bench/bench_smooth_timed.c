/* bench_smooth_timed.c -- smoothing in time against smoothing by sample
 * count at the same width, per sample, on the noisy random walk of
 * bench_smooth.c (10^4 samples; quick: 10^3) sampled evenly at 100 Hz
 * from a recording's epoch: rot_smooth_timed with a Gaussian of sigma =
 * 7/3 dt cut at H = 7.5 dt (every window 15 samples) against rot_smooth_ex
 * with the width-15 Gaussian kernel of sigma 7/3 samples, for QUAT, SVD
 * and KARCHER; also the triweight and box kernels, the streaming smoother,
 * and times with a random jitter (uneven sampling: no time offset repeats,
 * so every weight is computed: for the Gaussian one exponential per pair
 * of samples, the library's own, two at a time; on the grid the offsets
 * repeat and QUAT's weights come from the even-segment table of
 * src/smooth_timed.c), and 15 C-library exp() calls per sample for scale
 * (what one exp per weight costs). Target of issue 11: timed <= 1.5x the
 * sample window. Each ratio is against the baseline timed right before and
 * after its row (see timed_row). */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct timed_data {
    rot_quat *in, *out;
    double *t, *tout;
    size_t n;
    rot_smooth_method method;
    double kernel[15];
    double h;
    rot_timed_options opt;
    rot_timed_smoother *s;
} timed_data;

static void b_sample_window(void *a, size_t it)
{
    timed_data *d = a;
    for (size_t r = 0; r < it; r++)
        if (rot_smooth_ex(d->method, d->in, d->n, d->kernel, 15, NULL, d->out, NULL) == ROT_OK)
            bench_sink(d->out[d->n / 2].w);
}

static void b_timed(void *a, size_t it)
{
    timed_data *d = a;
    for (size_t r = 0; r < it; r++)
        if (rot_smooth_timed(d->method, d->t, d->in, d->n, d->h, &d->opt, d->out, NULL) ==
            ROT_OK)
            bench_sink(d->out[d->n / 2].w);
}

/* One C-library exp() per weight of a Gaussian window whose offsets never
 * repeat: 15 calls per output (jittered offsets), for scale. */
static void b_exp15(void *a, size_t it)
{
    timed_data *d = a;
    for (size_t r = 0; r < it; r++) {
        double acc = 0.0;
        for (size_t k = 7; k + 8 < d->n; k++)
            for (size_t j = k - 7; j <= k + 7; j++) {
                double u = (d->t[j] - d->t[k]) / d->opt.sigma;
                acc += exp(-0.5 * u * u);
            }
        bench_sink(acc);
    }
}

static void b_timed_stream(void *a, size_t it)
{
    timed_data *d = a;
    for (size_t r = 0; r < it; r++) {
        size_t got = 0, c = 0;
        for (size_t k = 0; k < d->n; k++)
            if (rot_timed_smoother_push(d->s, d->t[k], &d->in[k], d->tout + got, d->out + got,
                                        &c, NULL) == ROT_OK)
                got += c;
        if (rot_timed_smoother_flush(d->s, d->tout + got, d->out + got, &c, NULL) == ROT_OK)
            got += c;
        bench_sink((double)got);
    }
}

/* The ns of fn per sample, and in *base the baseline (rot_smooth_ex of the
 * same method) timed right before and right after it, averaged: on a
 * shared machine a ratio of neighbouring measurements drifts much less
 * than one against a baseline timed rows earlier. */
static double timed_row(const bench_ctx *ctx, void (*fn)(void *, size_t), timed_data *d,
                        double *base)
{
    double b0 = bench_time(ctx, b_sample_window, d, (double)d->n);
    double ns = bench_time(ctx, fn, d, (double)d->n);
    double b1 = bench_time(ctx, b_sample_window, d, (double)d->n);
    *base = 0.5 * (b0 + b1);
    return ns;
}

void bench_smooth_timed(bench_ctx *ctx);
void bench_smooth_timed(bench_ctx *ctx)
{
    size_t n = ctx->quick ? 1000 : 10000;
    timed_data d;
    d.in = malloc(n * sizeof(rot_quat));
    d.out = malloc(n * sizeof(rot_quat));
    d.t = malloc(n * sizeof(double));
    d.tout = malloc(n * sizeof(double));
    d.n = n;
    d.s = NULL;
    if (!d.in || !d.out || !d.t || !d.tout || rot_smooth_kernel_gaussian(15, 7.0 / 3.0, d.kernel) ||
        rot_timed_options_init(&d.opt, ROT_TIMED_OPTIONS_VERSION)) {
        free(d.in);
        free(d.out);
        free(d.t);
        free(d.tout);
        return;
    }
    /* the random walk of bench_smooth.c */
    uint64_t st = 99;
    rot_quat walk = {0, 0, 0, 1};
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
        if (bench_uniform(&st) < 0.5) {
            d.in[k].x = -d.in[k].x;
            d.in[k].y = -d.in[k].y;
            d.in[k].z = -d.in[k].z;
            d.in[k].w = -d.in[k].w;
        }
    }
    /* 100 Hz from a recording's epoch: 1305031102.175304 s, as TUM */
    const double dt = 0.01, t0 = 1305031102.175304;
    for (size_t k = 0; k < n; k++)
        d.t[k] = t0 + (double)k * dt;
    d.h = 7.5 * dt;
    const char *g = "smooth_timed";
    static const struct { rot_smooth_method m; const char *name; } methods[] = {
        {ROT_SMOOTH_QUAT, "QUAT"}, {ROT_SMOOTH_SVD, "SVD"}, {ROT_SMOOTH_KARCHER, "KARCHER"}};
    for (int mi = 0; mi < 3; mi++) {
        char name[128], base_name[64], note[96];
        d.method = methods[mi].m;
        double base = bench_time(ctx, b_sample_window, &d, (double)n);
        snprintf(base_name, sizeof base_name, "rot_smooth_ex %s w=15", methods[mi].name);
        snprintf(name, sizeof name, "rot_smooth_ex %s width 15 gaussian (sigma 7/3)",
                 methods[mi].name);
        bench_report(g, name, base, NULL, 0, "baseline: per sample");
        d.opt.kernel = ROT_TIME_KERNEL_GAUSSIAN;
        d.opt.sigma = 7.0 / 3.0 * dt;
        double ns = timed_row(ctx, b_timed, &d, &base);
        snprintf(name, sizeof name, "rot_smooth_timed %s gaussian H 7.5 dt (15 samples)",
                 methods[mi].name);
        snprintf(note, sizeof note, "target <= 1.5x: %.2fx", ns / base);
        bench_report(g, name, ns, base_name, base, note);
        d.opt.sigma = 0.0;
        d.opt.kernel = ROT_TIME_KERNEL_TRIWEIGHT;
        ns = timed_row(ctx, b_timed, &d, &base);
        snprintf(name, sizeof name, "rot_smooth_timed %s triweight H 7.5 dt", methods[mi].name);
        snprintf(note, sizeof note, "target <= 1.5x: %.2fx", ns / base);
        bench_report(g, name, ns, base_name, base, note);
        d.opt.kernel = ROT_TIME_KERNEL_BOX;
        ns = timed_row(ctx, b_timed, &d, &base);
        snprintf(name, sizeof name, "rot_smooth_timed %s box H 7.5 dt", methods[mi].name);
        snprintf(note, sizeof note, "target <= 1.5x: %.2fx", ns / base);
        bench_report(g, name, ns, base_name, base, note);
        d.opt.kernel = ROT_TIME_KERNEL_GAUSSIAN;
        d.opt.sigma = 7.0 / 3.0 * dt;
        if (rot_timed_smoother_create(d.method, d.h, 17, &d.opt, &d.s) == ROT_OK) {
            ns = timed_row(ctx, b_timed_stream, &d, &base);
            snprintf(name, sizeof name, "rot_timed_smoother_push %s gaussian H 7.5 dt",
                     methods[mi].name);
            bench_report(g, name, ns, base_name, base, NULL);
            rot_timed_smoother_free(d.s);
            d.s = NULL;
        }
    }
    /* uneven sampling: each time jittered by up to +-2 ms (the windows hold
     * 13 to 17 samples) */
    uint64_t sj = 5;
    for (size_t k = 0; k < n; k++)
        d.t[k] = t0 + (double)k * dt + 0.004 * (bench_uniform(&sj) - 0.5);
    for (int mi = 0; mi < 3; mi++) {
        char name[128], base_name[64];
        d.method = methods[mi].m;
        double base = 0.0;
        snprintf(base_name, sizeof base_name, "rot_smooth_ex %s w=15", methods[mi].name);
        d.opt.kernel = ROT_TIME_KERNEL_GAUSSIAN;
        d.opt.sigma = 7.0 / 3.0 * dt;
        double ns = timed_row(ctx, b_timed, &d, &base);
        snprintf(name, sizeof name, "rot_smooth_timed %s gaussian, jittered times",
                 methods[mi].name);
        bench_report(g, name, ns, base_name, base, NULL);
        if (mi == 0) {
            d.opt.kernel = ROT_TIME_KERNEL_TRIWEIGHT;
            d.opt.sigma = 0.0;
            ns = timed_row(ctx, b_timed, &d, &base);
            bench_report(g, "rot_smooth_timed QUAT triweight, jittered times", ns, base_name,
                         base, NULL);
            d.opt.kernel = ROT_TIME_KERNEL_GAUSSIAN;
            d.opt.sigma = 7.0 / 3.0 * dt;
            ns = timed_row(ctx, b_exp15, &d, &base);
            bench_report(g, "15 C-library exp() per sample (one per Gaussian weight)", ns,
                         base_name, base, "for scale: not what the smoother calls");
        }
    }
    free(d.in);
    free(d.out);
    free(d.t);
    free(d.tout);
}
