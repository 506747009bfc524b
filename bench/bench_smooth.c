/* bench_smooth.c -- rot_smooth per sample at widths 5, 21 and 101 (and QUAT
 * with a binomial kernel at width 5), and the streaming smoother at width
 * 5, on a noisy random-walk trajectory of
 * 10^4 samples (quick: 10^3). Baseline per width: a plain box sum of the
 * raw quaternions over the window plus one normalisation (no alignment, no
 * checks; the least a windowed average costs). Targets of issue 4 at width
 * 5: QUAT <= 8 ns, SVD <= 150 ns, KARCHER <= 600 ns per sample. */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct smooth_data {
    rot_quat *in, *out;
    size_t n, width;
    rot_smooth_method method;
    rot_smoother *s;
    const double *kernel; /* NULL: a box */
} smooth_data;

static void b_plain_window(void *a, size_t it)
{
    smooth_data *d = a;
    size_t h = d->width / 2;
    for (size_t r = 0; r < it; r++) {
        for (size_t k = 0; k < d->n; k++) {
            size_t lo = k >= h ? k - h : 0, hi = k + h < d->n ? k + h : d->n - 1;
            double sx = 0, sy = 0, sz = 0, sw = 0;
            for (size_t j = lo; j <= hi; j++) {
                sx += d->in[j].x;
                sy += d->in[j].y;
                sz += d->in[j].z;
                sw += d->in[j].w;
            }
            double inv = 1.0 / sqrt(sx * sx + sy * sy + sz * sz + sw * sw);
            d->out[k].x = sx * inv;
            d->out[k].y = sy * inv;
            d->out[k].z = sz * inv;
            d->out[k].w = sw * inv;
        }
        bench_sink(d->out[d->n / 2].w);
    }
}

static void b_smooth(void *a, size_t it)
{
    smooth_data *d = a;
    for (size_t r = 0; r < it; r++) {
        if (rot_smooth(d->method, d->in, d->n, d->kernel, d->width, d->out) == ROT_OK)
            bench_sink(d->out[d->n / 2].w);
    }
}

static void b_stream(void *a, size_t it)
{
    smooth_data *d = a;
    for (size_t r = 0; r < it; r++) {
        size_t got = 0, c = 0;
        for (size_t k = 0; k < d->n; k++) {
            if (rot_smoother_push(d->s, &d->in[k], &d->out[got], &c, NULL) == ROT_OK)
                got += c;
        }
        if (rot_smoother_flush(d->s, &d->out[got], &c, NULL) == ROT_OK)
            got += c;
        bench_sink((double)got);
    }
}


/* ---- issue 14: width 5, a smooth random walk + 0.5 degree noise --------
 * The data: the angular rate itself a random walk (a smooth path, about
 * 0.01 rad per sample), each sample perturbed by a rotation vector of
 * normal components with an rms angle of 0.5 degree, random signs. The
 * baseline: a plain 5-tap weighted sum (binomial weights 1 4 6 4 1 / 16)
 * of the raw quaternions plus one normalisation, per sample (truncated at
 * the ends as the smoothers are; no alignment, no checks). The methods run
 * with the same binomial kernel. Each row is timed `reps` times (one run
 * each): best-of and median of those, ratios against the baseline's
 * best-of and median of the same run. */
static double bench_normal(uint64_t *st)
{
    double u1 = bench_uniform(st), u2 = bench_uniform(st);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

static void b_plain_w5(void *a, size_t it)
{
    smooth_data *d = a;
    const double *kw = d->kernel;
    for (size_t r = 0; r < it; r++) {
        for (size_t k = 0; k < d->n; k++) {
            double sx = 0, sy = 0, sz = 0, sw = 0;
            for (size_t j = 0; j < 5; j++) {
                if (k + j < 2 || k + j - 2 >= d->n)
                    continue;
                const rot_quat *q = &d->in[k + j - 2];
                sx += kw[j] * q->x;
                sy += kw[j] * q->y;
                sz += kw[j] * q->z;
                sw += kw[j] * q->w;
            }
            double inv = 1.0 / sqrt(sx * sx + sy * sy + sz * sz + sw * sw);
            d->out[k].x = sx * inv;
            d->out[k].y = sy * inv;
            d->out[k].z = sz * inv;
            d->out[k].w = sw * inv;
        }
        bench_sink(d->out[d->n / 2].w);
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* best-of and median of reps single runs */
static void time_best_median(const bench_ctx *ctx, void (*fn)(void *, size_t), void *arg,
                             double ops, int reps, double *best, double *med)
{
    bench_ctx one = *ctx;
    one.runs = 1;
    double t[32];
    if (reps > 32)
        reps = 32;
    for (int i = 0; i < reps; i++)
        t[i] = bench_time(&one, fn, arg, ops);
    qsort(t, (size_t)reps, sizeof t[0], cmp_double);
    *best = t[0];
    *med = t[reps / 2];
}

static void bench_smooth_issue14(bench_ctx *ctx)
{
    size_t n = ctx->quick ? 1000 : 10000;
    double kernel[5];
    if (rot_smooth_kernel_binomial(5, kernel) != ROT_OK)
        return;
    smooth_data d = {malloc(n * sizeof(rot_quat)), malloc(n * sizeof(rot_quat)), n, 5,
                     ROT_SMOOTH_QUAT, NULL, kernel};
    if (!d.in || !d.out) {
        free(d.in);
        free(d.out);
        return;
    }
    uint64_t st = 1414;
    rot_quat walk = {0, 0, 0, 1};
    rot_vec3 rate = {0.006, -0.004, 0.005};
    const double sig = 0.5 * 3.141592653589793 / 180.0 / sqrt(3.0); /* rms angle 0.5 deg */
    for (size_t k = 0; k < n; k++) {
        rate.x = 0.98 * rate.x + 0.002 * bench_normal(&st);
        rate.y = 0.98 * rate.y + 0.002 * bench_normal(&st);
        rate.z = 0.98 * rate.z + 0.002 * bench_normal(&st);
        rot_quat step;
        rot_quat_from_rotvec(&rate, &step);
        rot_quat_mul(&walk, &step, &walk);
        rot_vec3 e = {sig * bench_normal(&st), sig * bench_normal(&st), sig * bench_normal(&st)};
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
    static const struct { rot_smooth_method m; const char *name; double target; } methods[] = {
        {ROT_SMOOTH_QUAT, "QUAT", 1.2}, {ROT_SMOOTH_SVD, "SVD", 8.0},
        {ROT_SMOOTH_KARCHER, "KARCHER", 15.0}};
    int reps = ctx->runs > 3 ? ctx->runs : 3;
    double bb, bm;
    time_best_median(ctx, b_plain_w5, &d, (double)n, reps, &bb, &bm);
    bench_report("smooth14", "plain 5-tap weighted sum + normalise (best)", bb, NULL, 0,
                 "baseline: per sample, binomial 1 4 6 4 1");
    bench_report("smooth14", "plain 5-tap weighted sum + normalise (median)", bm, NULL, 0, NULL);
    for (int mi = 0; mi < 3; mi++) {
        d.method = methods[mi].m;
        double b, m;
        time_best_median(ctx, b_smooth, &d, (double)n, reps, &b, &m);
        char name[96], note[128];
        snprintf(note, sizeof note, "target <= %.1fx: best %.2fx, median %.2fx",
                 methods[mi].target, b / bb, m / bm);
        snprintf(name, sizeof name, "rot_smooth %s w5 binomial (best)", methods[mi].name);
        bench_report("smooth14", name, b, "plain 5-tap (best)", bb, note);
        snprintf(name, sizeof name, "rot_smooth %s w5 binomial (median)", methods[mi].name);
        bench_report("smooth14", name, m, "plain 5-tap (median)", bm, NULL);
    }
    free(d.in);
    free(d.out);
}

void bench_smooth(bench_ctx *ctx);
void bench_smooth(bench_ctx *ctx)
{
    bench_smooth_issue14(ctx);
    if (getenv("ROTKIT_BENCH_ONLY14"))
        return; /* only the issue-14 rows */
    size_t n = ctx->quick ? 1000 : 10000;
    smooth_data d = {malloc(n * sizeof(rot_quat)), malloc(n * sizeof(rot_quat)), n, 5,
                     ROT_SMOOTH_QUAT, NULL, NULL};
    if (!d.in || !d.out) {
        free(d.in);
        free(d.out);
        return;
    }
    /* A slow random walk (0.01 rad per sample) with 0.01 rad noise and
     * random signs, as a gyro-integrated camera path. */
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
    const char *g = "smooth";
    static const struct { rot_smooth_method m; const char *name; double target; } methods[] = {
        {ROT_SMOOTH_QUAT, "QUAT", 8.0}, {ROT_SMOOTH_SVD, "SVD", 150.0},
        {ROT_SMOOTH_KARCHER, "KARCHER", 600.0}};
    static const size_t widths[3] = {5, 21, 101};
    for (int wi = 0; wi < 3; wi++) {
        d.width = widths[wi];
        char name[96], base_name[64], note[128];
        double base = bench_time(ctx, b_plain_window, &d, (double)n);
        snprintf(base_name, sizeof base_name, "plain window w=%zu", d.width);
        snprintf(name, sizeof name, "plain box sum + normalise, width %zu", d.width);
        bench_report(g, name, base, NULL, 0, "baseline: per sample");
        for (int mi = 0; mi < 3; mi++) {
            d.method = methods[mi].m;
            double ns = bench_time(ctx, b_smooth, &d, (double)n);
            snprintf(name, sizeof name, "rot_smooth %s width %zu", methods[mi].name, d.width);
            note[0] = 0;
            if (d.width == 5)
                snprintf(note, sizeof note, "target <= %.0f ns: %.2f of target",
                         methods[mi].target, ns / methods[mi].target);
            bench_report(g, name, ns, base_name, base, note[0] ? note : NULL);
        }
    }
    /* QUAT with a binomial kernel (the weighted loop) at width 5. */
    d.width = 5;
    double base = bench_time(ctx, b_plain_window, &d, (double)n);
    double bin5[5];
    if (rot_smooth_kernel_binomial(5, bin5) == ROT_OK) {
        d.method = ROT_SMOOTH_QUAT;
        d.kernel = bin5;
        double ns = bench_time(ctx, b_smooth, &d, (double)n);
        d.kernel = NULL;
        bench_report(g, "rot_smooth QUAT width 5, binomial kernel", ns, "plain window w=5", base,
                     NULL);
    }
    /* The streaming smoother: the same engine one sample at a time. */
    for (int mi = 0; mi < 3; mi++) {
        d.method = methods[mi].m;
        if (rot_smoother_create(d.method, NULL, 5, NULL, &d.s) != ROT_OK)
            continue;
        double ns = bench_time(ctx, b_stream, &d, (double)n);
        char name[96];
        snprintf(name, sizeof name, "rot_smoother_push %s width 5", methods[mi].name);
        bench_report(g, name, ns, "plain window w=5", base, NULL);
        rot_smoother_free(d.s);
        d.s = NULL;
    }
    free(d.in);
    free(d.out);
}
