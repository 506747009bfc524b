/* bench_gltf.c -- the glTF CUBICSPLINE sampler (rot_curve_create_gltf,
 * ROT_CURVE_GLTF_CUBICSPLINE) against SPLINE over the same keys, in the
 * same run (issue 12: Hermite and glTF CUBICSPLINE eval at most 1.5x
 * SPLINE's; the review asked for at most 1.3x in every mode of
 * rot_curve_eval and 1.5x for rot_curve_eval_n).
 *
 * Keys: a random walk of unit quaternions (steps up to about 0.9 rad,
 * spacings 0.5 .. 1.5), sign aligned as exporters write them; the glTF
 * tangents are the component-wise Catmull-Rom slopes
 * (v_{k+1} - v_{k-1}) / (t_{k+1} - t_{k-1}) (one-sided at the ends), as a
 * glTF exporter resampling a smooth curve would write. Two sizes: 40 keys
 * (one animated bone) and 1000. Rows: rot_curve_eval at sorted times (10
 * per segment) and at the same times shuffled, and rot_curve_eval_n over
 * the sorted times; q only, +omega, +omega+alpha. Each figure is the best
 * of five rounds that take the two kinds in turn. */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct gb_data {
    rot_curve *c;
    const double *ts;
    size_t ns;
    rot_quat *q;
    rot_vec3 *w, *a;
    int derivs; /* 0: q, 1: +omega, 2: +omega+alpha */
} gb_data;

static void gb_eval(void *arg, size_t it)
{
    gb_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        for (size_t i = 0; i < d->ns; i++)
            (void)rot_curve_eval(d->c, d->ts[i], &d->q[i], d->derivs ? &d->w[i] : NULL,
                                 d->derivs > 1 ? &d->a[i] : NULL);
        s += d->q[k % d->ns].w;
    }
    bench_sink(s);
}

static void gb_eval_n(void *arg, size_t it)
{
    gb_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        (void)rot_curve_eval_n(d->c, d->ts, d->ns, d->q, d->derivs ? d->w : NULL,
                               d->derivs > 1 ? d->a : NULL);
        s += d->q[k % d->ns].w;
    }
    bench_sink(s);
}

static void gb_size(bench_ctx *ctx, size_t nk, uint64_t seed)
{
    uint64_t s = seed;
    size_t ns = (nk - 1) * 10;
    double *times = malloc(nk * sizeof *times), *ts = malloc(ns * sizeof *ts),
           *tr = malloc(ns * sizeof *tr), *vals = malloc(12 * nk * sizeof *vals);
    rot_quat *keys = malloc(nk * sizeof *keys), *q = malloc(ns * sizeof *q);
    rot_vec3 *w = malloc(ns * sizeof *w), *a = malloc(ns * sizeof *a);
    rot_curve *c[2] = {NULL, NULL};
    if (!times || !ts || !tr || !vals || !keys || !q || !w || !a)
        goto done;
    times[0] = 0.0;
    keys[0].x = keys[0].y = keys[0].z = 0.0;
    keys[0].w = 1.0;
    for (size_t i = 1; i < nk; i++) {
        times[i] = times[i - 1] + 0.5 + bench_uniform(&s);
        rot_vec3 v = {bench_uniform(&s) - 0.5, bench_uniform(&s) - 0.5, bench_uniform(&s) - 0.5};
        rot_quat r;
        rot_quat_from_rotvec(&v, &r);
        rot_quat_mul(&keys[i - 1], &r, &keys[i]);
        /* sign aligned, as exporters write them */
        if (keys[i].x * keys[i - 1].x + keys[i].y * keys[i - 1].y + keys[i].z * keys[i - 1].z +
                keys[i].w * keys[i - 1].w < 0.0) {
            keys[i].x = -keys[i].x;
            keys[i].y = -keys[i].y;
            keys[i].z = -keys[i].z;
            keys[i].w = -keys[i].w;
        }
    }
    for (size_t i = 0; i < nk; i++) {
        size_t lo = i > 0 ? i - 1 : 0, hi = i + 1 < nk ? i + 1 : nk - 1;
        const double *vl = &keys[lo].x, *vh = &keys[hi].x, *vi = &keys[i].x;
        double dt = times[hi] - times[lo];
        for (int j = 0; j < 4; j++) {
            double m = (vh[j] - vl[j]) / dt;
            vals[12 * i + (size_t)j] = m;     /* in-tangent */
            vals[12 * i + 4 + (size_t)j] = vi[j];
            vals[12 * i + 8 + (size_t)j] = m; /* out-tangent */
        }
    }
    double span = times[nk - 1] - times[0];
    for (size_t i = 0; i < ns; i++)
        ts[i] = tr[i] = times[0] + span * (double)i / (double)ns;
    for (size_t i = ns - 1; i > 0; i--) {
        size_t j = (size_t)(bench_uniform(&s) * (double)(i + 1));
        double tmp = tr[i];
        tr[i] = tr[j];
        tr[j] = tmp;
    }
    if (rot_curve_create(ROT_CURVE_SPLINE, times, keys, nk, &c[0]) != ROT_OK ||
        rot_curve_create_gltf(ROT_GLTF_CUBICSPLINE, times, vals, nk, &c[1]) != ROT_OK)
        goto done;
    const char *dnames[3] = {"q", "+omega", "+omega+alpha"};
    for (int mode = 0; mode < 3; mode++) {
        const char *g = mode == 0 ? "eval-sorted" : mode == 1 ? "eval-random" : "eval_n";
        double target = mode == 2 ? 1.5 : 1.3;
        for (int dv = 0; dv < 3; dv++) {
            /* the two kinds in turn, five rounds, the best of each: on a
             * loaded machine the ratios of interleaved minima are what
             * holds still */
            double best[2] = {(double)INFINITY, (double)INFINITY};
            bench_ctx c1 = *ctx;
            c1.runs = ctx->runs < 3 ? ctx->runs : 3;
            for (int round = 0; round < 5; round++)
                for (int k = 0; k < 2; k++) {
                    gb_data d = {c[k], mode == 1 ? tr : ts, ns, q, w, a, dv};
                    double t = bench_time(&c1, mode == 2 ? gb_eval_n : gb_eval, &d, (double)ns);
                    if (t < best[k])
                        best[k] = t;
                }
            char name[96], bname[96], note[64];
            const char *fn = mode == 2 ? "rot_curve_eval_n" : "rot_curve_eval";
            snprintf(bname, sizeof bname, "%s SPLINE %s, %zu keys", fn, dnames[dv], nk);
            snprintf(name, sizeof name, "%s GLTF_CUBICSPLINE %s, %zu keys", fn, dnames[dv], nk);
            bench_report(g, bname, best[0], NULL, 0, "baseline");
            snprintf(note, sizeof note, "target <= %.1fx SPLINE: %s", target,
                     best[1] <= target * best[0] ? "MET" : "NOT met");
            bench_report(g, name, best[1], "SPLINE", best[0], note);
        }
    }
done:
    for (int k = 0; k < 2; k++)
        rot_curve_free(c[k]);
    free(times);
    free(ts);
    free(tr);
    free(vals);
    free(keys);
    free(q);
    free(w);
    free(a);
}

void bench_gltf(bench_ctx *ctx);
void bench_gltf(bench_ctx *ctx)
{
    gb_size(ctx, 40, 31);
    gb_size(ctx, ctx->quick ? 100 : 1000, 32);
}
