/* bench_bspline.c -- the SO(3) cumulative B-spline (issue 13's targets):
 * eval with omega and alpha against ROT_CURVE_SPLINE's rot_curve_eval with
 * omega and alpha (target <= 2x), a Jacobian (all three blocks) against an
 * eval with omega and alpha (target <= 4x), and eval_n of sorted times
 * against rot_curve_eval_n. Each ratio is measured in interleaved pairs in
 * the same run; the median and the best pair ratio are printed. */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void bench_bspline(bench_ctx *ctx);

enum { BS_N = 1000, BS_M = 4096 };

typedef struct {
    rot_curve *curve;
    rot_bspline *spline;
    double t[BS_M], ts[BS_M];
    rot_quat q[BS_M];
    rot_vec3 w[BS_M], a[BS_M];
} bs_data;

static void b_curve_eval(void *arg, size_t iters)
{
    bs_data *d = arg;
    double acc = 0;
    for (size_t it = 0; it < iters; it++)
        for (size_t k = 0; k < BS_M; k++) {
            rot_quat q;
            rot_vec3 w, a;
            rot_curve_eval(d->curve, d->t[k], &q, &w, &a);
            acc += q.w + w.x + a.y;
        }
    bench_sink(acc);
}

static void b_bspline_eval(void *arg, size_t iters)
{
    bs_data *d = arg;
    double acc = 0;
    for (size_t it = 0; it < iters; it++)
        for (size_t k = 0; k < BS_M; k++) {
            rot_quat q;
            rot_vec3 w, a;
            rot_bspline_eval(d->spline, d->t[k], &q, &w, &a);
            acc += q.w + w.x + a.y;
        }
    bench_sink(acc);
}

static void b_bspline_jac(void *arg, size_t iters)
{
    bs_data *d = arg;
    double acc = 0;
    for (size_t it = 0; it < iters; it++)
        for (size_t k = 0; k < BS_M; k++) {
            size_t f;
            double jq[3][12], jw[3][12], ja[3][12];
            rot_bspline_jacobian(d->spline, d->t[k], &f, jq, jw, ja);
            acc += jq[0][k % 12] + jw[1][k % 12] + ja[2][k % 12];
        }
    bench_sink(acc);
}

static void b_curve_eval_n(void *arg, size_t iters)
{
    bs_data *d = arg;
    for (size_t it = 0; it < iters; it++) {
        rot_curve_eval_n(d->curve, d->ts, BS_M, d->q, d->w, d->a);
        bench_sink(d->q[it % BS_M].w);
    }
}

static void b_bspline_eval_n(void *arg, size_t iters)
{
    bs_data *d = arg;
    for (size_t it = 0; it < iters; it++) {
        rot_bspline_eval_n(d->spline, d->ts, BS_M, d->q, d->w, d->a);
        bench_sink(d->q[it % BS_M].w);
    }
}

static int cmp_d(const void *x, const void *y)
{
    double u = *(const double *)x, v = *(const double *)y;
    return (u > v) - (u < v);
}

/* interleaved pairs: median of b, and the median and best of b / a */
static void pair(const bench_ctx *ctx, const char *name, const char *base,
                 void (*fa)(void *, size_t), void (*fb)(void *, size_t), void *arg, double target)
{
    enum { MAXP = 9 };
    int pairs = ctx->quick ? 1 : 7;
    double tb[MAXP], tr[MAXP];
    for (int i = 0; i < pairs; i++) {
        double a = bench_time(ctx, fa, arg, BS_M);
        tb[i] = bench_time(ctx, fb, arg, BS_M);
        tr[i] = tb[i] / a;
    }
    qsort(tb, (size_t)pairs, sizeof tb[0], cmp_d);
    qsort(tr, (size_t)pairs, sizeof tr[0], cmp_d);
    char note[128];
    snprintf(note, sizeof note, "ratio best %.2f median %.2f (target <= %.0fx)", tr[0],
             tr[pairs / 2], target);
    bench_report("bspline", name, tb[pairs / 2], base, tb[pairs / 2] / tr[pairs / 2], note);
}

void bench_bspline(bench_ctx *ctx)
{
    bs_data *d = malloc(sizeof *d);
    if (!d)
        return;
    static rot_quat keys[BS_N];
    static double times[BS_N];
    uint64_t st = 12345;
    keys[0] = (rot_quat){0, 0, 0, 1};
    for (size_t k = 0; k < BS_N; k++) {
        times[k] = (double)k;
        if (k) {
            rot_vec3 v = {bench_uniform(&st) - 0.5, bench_uniform(&st) - 0.5,
                          bench_uniform(&st) - 0.5};
            rot_quat e;
            rot_quat_from_rotvec(&v, &e);
            rot_quat_mul(&keys[k - 1], &e, &keys[k]);
        }
    }
    if (rot_curve_create(ROT_CURVE_SPLINE, times, keys, BS_N, &d->curve) != ROT_OK ||
        rot_bspline_create_uniform(1.0, 1.0, keys, BS_N, &d->spline) != ROT_OK) {
        free(d);
        return;
    }
    double span = (double)(BS_N - 4);
    for (size_t k = 0; k < BS_M; k++) {
        d->t[k] = 1.0 + span * bench_uniform(&st);
        d->ts[k] = 1.0 + span * (double)k / BS_M;
    }
    pair(ctx, "rot_bspline_eval q+omega+alpha", "rot_curve_eval SPLINE q+omega+alpha",
         b_curve_eval, b_bspline_eval, d, 2.0);
    pair(ctx, "rot_bspline_jacobian q+omega+alpha", "rot_bspline_eval q+omega+alpha",
         b_bspline_eval, b_bspline_jac, d, 4.0);
    pair(ctx, "rot_bspline_eval_n sorted q+omega+alpha", "rot_curve_eval_n SPLINE sorted",
         b_curve_eval_n, b_bspline_eval_n, d, 2.0);
    rot_curve_free(d->curve);
    rot_bspline_free(d->spline);
    free(d);
}
