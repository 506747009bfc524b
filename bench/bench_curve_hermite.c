/* bench_curve_hermite.c -- BEZIER, SQUAD and HERMITE evaluation against
 * SPLINE's, in the same run (issue 12: at most 1.5x SPLINE's rot_curve_eval,
 * values only and with omega). The keys are a random walk (steps up to
 * about 0.9 rad, spacings 0.5 .. 1.5); HERMITE takes the Catmull-Rom rates
 * of rot_curve_tangents, so it is the BEZIER curve. Rows: rot_curve_eval at
 * sorted times (10 per segment) and at the same times shuffled, and
 * rot_curve_eval_n over the sorted times; q only, +omega, +omega+alpha.
 * Each figure is the best of five rounds that take the four kinds in turn. */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct hb_data {
    rot_curve *c;
    const double *ts;
    size_t ns;
    rot_quat *q;
    rot_vec3 *w, *a;
    int derivs; /* 0: q, 1: +omega, 2: +omega+alpha */
} hb_data;

static void hb_eval(void *arg, size_t it)
{
    hb_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        for (size_t i = 0; i < d->ns; i++)
            (void)rot_curve_eval(d->c, d->ts[i], &d->q[i], d->derivs ? &d->w[i] : NULL,
                                 d->derivs > 1 ? &d->a[i] : NULL);
        s += d->q[k % d->ns].w;
    }
    bench_sink(s);
}

static void hb_eval_n(void *arg, size_t it)
{
    hb_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        (void)rot_curve_eval_n(d->c, d->ts, d->ns, d->q, d->derivs ? d->w : NULL,
                               d->derivs > 1 ? d->a : NULL);
        s += d->q[k % d->ns].w;
    }
    bench_sink(s);
}

void bench_curve_hermite(bench_ctx *ctx);
void bench_curve_hermite(bench_ctx *ctx)
{
    uint64_t s = 21;
    size_t nk = ctx->quick ? 100 : 1000, ns = (nk - 1) * 10;
    double *times = malloc(nk * sizeof *times), *ts = malloc(ns * sizeof *ts),
           *tr = malloc(ns * sizeof *tr);
    rot_quat *keys = malloc(nk * sizeof *keys), *q = malloc(ns * sizeof *q);
    rot_vec3 *w = malloc(ns * sizeof *w), *a = malloc(ns * sizeof *a),
             *ri = malloc(nk * sizeof *ri), *ro = malloc(nk * sizeof *ro);
    rot_curve *c[4] = {NULL, NULL, NULL, NULL};
    if (!times || !ts || !tr || !keys || !q || !w || !a || !ri || !ro)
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
    const char *names[4] = {"SPLINE", "BEZIER", "SQUAD", "HERMITE"};
    const rot_curve_kind kinds[3] = {ROT_CURVE_SPLINE, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD};
    for (int k = 0; k < 3; k++)
        if (rot_curve_create(kinds[k], times, keys, nk, &c[k]) != ROT_OK)
            goto done;
    if (rot_curve_tangents(ROT_CURVE_BEZIER, times, keys, nk, NULL, ri, ro) != ROT_OK ||
        rot_curve_create_hermite(times, keys, ri, ro, nk, NULL, &c[3]) != ROT_OK)
        goto done;
    const char *dnames[3] = {"q", "+omega", "+omega+alpha"};
    for (int mode = 0; mode < 3; mode++) {
        const char *g = mode == 0 ? "eval-sorted" : mode == 1 ? "eval-random" : "eval_n";
        for (int dv = 0; dv < 3; dv++) {
            /* the four kinds in turn, five rounds, the best of each: on a
             * loaded machine the ratios of interleaved minima are what
             * holds still */
            double best[4] = {(double)INFINITY, (double)INFINITY, (double)INFINITY, (double)INFINITY};
            bench_ctx c1 = *ctx;
            c1.runs = ctx->runs < 3 ? ctx->runs : 3;
            for (int round = 0; round < 5; round++)
                for (int k = 0; k < 4; k++) {
                    hb_data d = {c[k], mode == 1 ? tr : ts, ns, q, w, a, dv};
                    double t = bench_time(&c1, mode == 2 ? hb_eval_n : hb_eval, &d, (double)ns);
                    if (t < best[k])
                        best[k] = t;
                }
            for (int k = 0; k < 4; k++) {
                char name[96], note[64];
                snprintf(name, sizeof name, "%s %s %s",
                         mode == 2 ? "rot_curve_eval_n" : "rot_curve_eval", names[k], dnames[dv]);
                if (k == 0) {
                    bench_report(g, name, best[0], NULL, 0, "baseline");
                } else {
                    snprintf(note, sizeof note, "target <= 1.5x SPLINE: %s",
                             best[k] <= 1.5 * best[0] ? "MET" : "NOT met");
                    bench_report(g, name, best[k], "SPLINE", best[0], note);
                }
            }
        }
    }
done:
    for (int k = 0; k < 4; k++)
        rot_curve_free(c[k]);
    free(times);
    free(ts);
    free(tr);
    free(keys);
    free(q);
    free(w);
    free(a);
    free(ri);
    free(ro);
}
