/* bench_many.c -- issue 12's engine paths: many curves at one time
 * (rot_curve_eval_many with and without cursors, against a cached-segment
 * Eigen slerp loop over the same keys when Eigen is installed, and against
 * a loop of rot_curve_eval), float32 entry points against their double
 * counterparts (rot_slerp_n_f32, rot_curve_eval_n_f32,
 * rot_curve_eval_many_f32), and rot_slerp's fast path on float-rounded
 * inputs and for t outside [0, 1].
 * Targets (issue 12): eval_many per curve-sample at most 0.8x the Eigen
 * loop; float32 batch entry points within 1.1x of the double ones. */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef ROTKIT_BENCH_EIGEN
void rotkit_bench_eigen_many(const double *const *times, const double *const *keys,
                             const size_t *nk, size_t k, double t, size_t *seg, double *out);
void rotkit_bench_eigen_slerp(const double *a, const double *b, const double *t, size_t n,
                              double *out);
#endif

#define CURVES 100
#define KEYS 40
#define FRAMES 600 /* 10 s at 60 fps */
#define PAIRS 1024

static rot_quat rand_quat(uint64_t *s)
{
    double u1 = bench_uniform(s), u2 = bench_uniform(s), u3 = bench_uniform(s);
    double a = sqrt(1.0 - u1), b = sqrt(u1), tp = 6.283185307179586;
    rot_quat q = {a * sin(tp * u2), a * cos(tp * u2), b * sin(tp * u3), b * cos(tp * u3)};
    return q;
}

/* A key a random step (up to about 1 rad) from the previous one. */
static rot_quat step_quat(uint64_t *s, rot_quat p)
{
    rot_vec3 v = {bench_uniform(s) - 0.5, bench_uniform(s) - 0.5, bench_uniform(s) - 0.5};
    rot_quat e, o;
    rot_quat_from_rotvec(&v, &e);
    rot_quat_mul(&p, &e, &o);
    return o;
}

typedef struct many_data {
    rot_curve *c[CURVES];
    double times[CURVES][KEYS], keys[CURVES][KEYS][4];
    const double *tp[CURVES], *kp[CURVES];
    size_t nk[CURVES], seg[CURVES], cursor[CURVES];
    double frame[FRAMES];
    rot_quat q[CURVES];
    rot_vec3 w[CURVES];
    float fq[CURVES][4], fw[CURVES][3];
    double eo[CURVES][4];
    int with_cursor, with_omega;
} many_data;

static void b_many(void *arg, size_t it)
{
    many_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t f = 0; f < FRAMES; f++) {
            (void)rot_curve_eval_many((const rot_curve *const *)d->c, CURVES, d->frame[f],
                                      d->with_cursor ? d->cursor : NULL, d->q, sizeof(rot_quat),
                                      d->with_omega ? d->w : NULL, sizeof(rot_vec3));
            s += d->q[f % CURVES].w;
        }
    bench_sink(s);
}

static void b_many_f32(void *arg, size_t it)
{
    many_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t f = 0; f < FRAMES; f++) {
            (void)rot_curve_eval_many_f32((const rot_curve *const *)d->c, CURVES, d->frame[f],
                                          d->cursor, &d->fq[0][0], 4 * sizeof(float),
                                          d->with_omega ? &d->fw[0][0] : NULL, 3 * sizeof(float));
            s += (double)d->fq[f % CURVES][3];
        }
    bench_sink(s);
}

static void b_eval_loop(void *arg, size_t it)
{
    many_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t f = 0; f < FRAMES; f++) {
            for (size_t c = 0; c < CURVES; c++)
                (void)rot_curve_eval(d->c[c], d->frame[f], &d->q[c], NULL, NULL);
            s += d->q[f % CURVES].w;
        }
    bench_sink(s);
}

#ifdef ROTKIT_BENCH_EIGEN
static void b_eigen_many(void *arg, size_t it)
{
    many_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t f = 0; f < FRAMES; f++) {
            rotkit_bench_eigen_many(d->tp, d->kp, d->nk, CURVES, d->frame[f], d->seg,
                                    &d->eo[0][0]);
            s += d->eo[f % CURVES][3];
        }
    bench_sink(s);
}
#endif

static void bench_many_rows(bench_ctx *ctx, rot_curve_kind kind, const char *kname)
{
    many_data *d = calloc(1, sizeof *d);
    if (!d)
        return;
    uint64_t s = 21;
    for (size_t c = 0; c < CURVES; c++) {
        double t = 0.0;
        rot_quat q = rand_quat(&s);
        for (size_t i = 0; i < KEYS; i++) {
            d->times[c][i] = t;
            t += (10.0 / (KEYS - 1)) * (0.5 + bench_uniform(&s)); /* uneven spacing */
            memcpy(d->keys[c][i], &q, sizeof q);
            q = step_quat(&s, q);
        }
        d->tp[c] = d->times[c];
        d->kp[c] = &d->keys[c][0][0];
        d->nk[c] = KEYS;
        if (rot_curve_create(kind, d->times[c], (const rot_quat *)(void *)d->keys[c], KEYS,
                             &d->c[c]) != ROT_OK) {
            printf("many: curve creation failed\n");
            goto done;
        }
    }
    for (size_t f = 0; f < FRAMES; f++) /* inside every curve's domain */
        d->frame[f] = 0.25 + 4.5 * (double)f / FRAMES;
    char g[64], row[128];
    snprintf(g, sizeof g, "many-%s", kname);
    double ops = (double)FRAMES * CURVES;
    d->with_cursor = 1;
    double ours = bench_time(ctx, b_many, d, ops);
    d->with_cursor = 0;
    double nocur = bench_time(ctx, b_many, d, ops);
    double loop = bench_time(ctx, b_eval_loop, d, ops);
    d->with_cursor = 1;
    d->with_omega = 1;
    double ours_w = bench_time(ctx, b_many, d, ops);
    d->with_omega = 0;
    double f32 = bench_time(ctx, b_many_f32, d, ops);
    d->with_omega = 1;
    double f32w = bench_time(ctx, b_many_f32, d, ops);
    d->with_omega = 0;
    snprintf(row, sizeof row, "eval_many %d curves, cursors", CURVES);
    bench_report(g, row, ours, "rot_curve_eval loop", loop, NULL);
    bench_report(g, "eval_many, no cursors", nocur, "rot_curve_eval loop", loop, NULL);
    bench_report(g, "eval_many + omega, cursors", ours_w, "eval_many", ours, NULL);
    bench_report(g, "eval_many_f32, cursors", f32, "eval_many", ours, "target <= 1.1");
    bench_report(g, "eval_many_f32 + omega", f32w, "eval_many + omega", ours_w, "target <= 1.1");
#ifdef ROTKIT_BENCH_EIGEN
    double eig = bench_time(ctx, b_eigen_many, d, ops);
    bench_report(g, "Eigen cached-segment slerp loop", eig, NULL, 0, "baseline");
    bench_report(g, "eval_many vs Eigen loop", ours, "Eigen loop", eig,
                 kind == ROT_CURVE_SLERP ? "target <= 0.8" : NULL);
    bench_report(g, "eval_many + omega vs Eigen loop", ours_w, "Eigen loop", eig, NULL);
    bench_report(g, "eval_many_f32 vs Eigen loop", f32, "Eigen loop", eig, NULL);
#endif
done:
    for (size_t c = 0; c < CURVES; c++)
        rot_curve_free(d->c[c]);
    free(d);
}

/* ---- float32 batch slerp and rot_slerp's fast path ---------------------- */

typedef struct pair_data {
    rot_quat a[PAIRS], b[PAIRS], af[PAIRS], bf[PAIRS], o[PAIRS];
    double t[PAIRS], tx[PAIRS];
    float fa[PAIRS][4], fb[PAIRS][4], fo[PAIRS][4], ft[PAIRS];
    int mode; /* 0: unit double inputs, 1: float-rounded inputs, 2: t in [-0.5, 1.5] */
} pair_data;

static void b_slerp(void *arg, size_t it)
{
    pair_data *d = arg;
    const rot_quat *a = d->mode == 1 ? d->af : d->a, *b = d->mode == 1 ? d->bf : d->b;
    const double *t = d->mode == 2 ? d->tx : d->t;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        for (size_t i = 0; i < PAIRS; i++)
            rot_slerp(&a[i], &b[i], t[i], &d->o[i]);
        s += d->o[k % PAIRS].w;
    }
    bench_sink(s);
}

static void b_slerp_n(void *arg, size_t it)
{
    pair_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        (void)rot_slerp_n(d->a, d->b, d->t, PAIRS, d->o);
        s += d->o[k % PAIRS].w;
    }
    bench_sink(s);
}

static void b_slerp_n_same(void *arg, size_t it) /* the float data held in doubles */
{
    pair_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        (void)rot_slerp_n(d->af, d->bf, d->t, PAIRS, d->o);
        s += d->o[k % PAIRS].w;
    }
    bench_sink(s);
}

static void b_slerp_n_f32(void *arg, size_t it)
{
    pair_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        (void)rot_slerp_n_f32(&d->fa[0][0], &d->fb[0][0], d->ft, PAIRS, &d->fo[0][0]);
        s += (double)d->fo[k % PAIRS][3];
    }
    bench_sink(s);
}

#ifdef ROTKIT_BENCH_EIGEN
static void b_eigen_slerp(void *arg, size_t it)
{
    pair_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        rotkit_bench_eigen_slerp(&d->a[0].x, &d->b[0].x, d->t, PAIRS, &d->o[0].x);
        s += d->o[k % PAIRS].w;
    }
    bench_sink(s);
}
#endif

static void bench_slerp_f32_rows(bench_ctx *ctx)
{
    pair_data *d = calloc(1, sizeof *d);
    if (!d)
        return;
    uint64_t s = 5;
    for (size_t i = 0; i < PAIRS; i++) {
        d->a[i] = rand_quat(&s);
        d->b[i] = rand_quat(&s);
        d->ft[i] = (float)bench_uniform(&s);
        d->t[i] = (double)d->ft[i];
        d->tx[i] = -0.5 + 2.0 * bench_uniform(&s);
        const double *pa = &d->a[i].x, *pb = &d->b[i].x;
        for (int j = 0; j < 4; j++) {
            d->fa[i][j] = (float)pa[j];
            d->fb[i][j] = (float)pb[j];
        }
        rot_quat af = {(double)d->fa[i][0], (double)d->fa[i][1], (double)d->fa[i][2],
                       (double)d->fa[i][3]};
        rot_quat bf = {(double)d->fb[i][0], (double)d->fb[i][1], (double)d->fb[i][2],
                       (double)d->fb[i][3]};
        d->af[i] = af;
        d->bf[i] = bf;
    }
    const char *g = "slerp-f32";
    d->mode = 0;
    double unit = bench_time(ctx, b_slerp, d, PAIRS);
    d->mode = 1;
    double flt = bench_time(ctx, b_slerp, d, PAIRS);
    d->mode = 2;
    double outside = bench_time(ctx, b_slerp, d, PAIRS);
    double n64 = bench_time(ctx, b_slerp_n, d, PAIRS);
    double n32 = bench_time(ctx, b_slerp_n_f32, d, PAIRS);
    double nsame = bench_time(ctx, b_slerp_n_same, d, PAIRS);
    bench_report(g, "rot_slerp, unit double inputs, t in (0, 1)", unit, NULL, 0, NULL);
    bench_report(g, "rot_slerp, float-rounded inputs", flt, "unit inputs", unit, NULL);
    bench_report(g, "rot_slerp, t in [-0.5, 1.5]", outside, "t in (0, 1)", unit, NULL);
    bench_report(g, "rot_slerp_n_f32", n32, "rot_slerp_n (unit doubles)", n64, "target <= 1.1");
    bench_report(g, "rot_slerp_n_f32 vs same data in double", n32, "rot_slerp_n (float data)", nsame,
                 "target <= 1.1");
#ifdef ROTKIT_BENCH_EIGEN
    double eig = bench_time(ctx, b_eigen_slerp, d, PAIRS);
    bench_report(g, "Eigen slerp, random pairs", eig, NULL, 0, "baseline");
    bench_report(g, "rot_slerp float-rounded vs Eigen", flt, "Eigen slerp", eig, NULL);
    bench_report(g, "rot_slerp t in [-0.5, 1.5] vs Eigen", outside, "Eigen slerp", eig, NULL);
#endif
    free(d);
}

/* ---- rot_curve_eval_n_f32 against rot_curve_eval_n ---------------------- */

#define NS 6000

typedef struct n_data {
    rot_curve *c;
    double t[NS];
    float ft[NS];
    rot_quat q[NS];
    rot_vec3 w[NS];
    float fq[NS][4], fw[NS][3];
    int omega;
} n_data;

static void b_eval_n(void *arg, size_t it)
{
    n_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        (void)rot_curve_eval_n(d->c, d->t, NS, d->q, d->omega ? d->w : NULL, NULL);
        s += d->q[k % NS].w;
    }
    bench_sink(s);
}

static void b_eval_n_f32(void *arg, size_t it)
{
    n_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        (void)rot_curve_eval_n_f32(d->c, d->ft, NS, &d->fq[0][0], d->omega ? &d->fw[0][0] : NULL,
                                   NULL);
        s += (double)d->fq[k % NS][3];
    }
    bench_sink(s);
}

static void b_eval_n_strided(void *arg, size_t it)
{
    n_data *d = arg;
    double s = 0;
    /* an interleaved {q, omega} layout inside the n_data arrays' space */
    typedef struct bone { rot_quat q; rot_vec3 w; } bone;
    bone *b = (bone *)(void *)d->q; /* NS bones fit in q and w (56 <= 32 + 24) */
    for (size_t k = 0; k < it; k++) {
        (void)rot_curve_eval_n_strided(d->c, d->t, NS, &b[0].q, sizeof(bone),
                                       d->omega ? &b[0].w : NULL, sizeof(bone), NULL, 0);
        s += b[k % NS].q.w;
    }
    bench_sink(s);
}

static void bench_eval_n_f32_rows(bench_ctx *ctx)
{
    n_data *d = calloc(1, sizeof *d);
    if (!d)
        return;
    uint64_t s = 9;
    double times[KEYS];
    rot_quat keys[KEYS];
    rot_quat q = rand_quat(&s);
    for (size_t i = 0; i < KEYS; i++) {
        times[i] = (double)(float)(0.25 * (double)i);
        keys[i] = q;
        q = step_quat(&s, q);
    }
    for (size_t i = 0; i < NS; i++) {
        d->ft[i] = (float)(times[KEYS - 1] * (double)i / NS);
        d->t[i] = (double)d->ft[i];
    }
    const char *names[2] = {"SLERP", "SPLINE"};
    rot_curve_kind kinds[2] = {ROT_CURVE_SLERP, ROT_CURVE_SPLINE};
    for (int k = 0; k < 2; k++) {
        if (rot_curve_create(kinds[k], times, keys, KEYS, &d->c) != ROT_OK)
            continue;
        for (int w = 0; w < 2; w++) {
            d->omega = w;
            double n64 = bench_time(ctx, b_eval_n, d, NS);
            double n32 = bench_time(ctx, b_eval_n_f32, d, NS);
            double ns = bench_time(ctx, b_eval_n_strided, d, NS);
            char g[64], row[96];
            snprintf(g, sizeof g, "eval_n-f32-%s", names[k]);
            snprintf(row, sizeof row, "rot_curve_eval_n_f32%s", w ? " + omega" : "");
            bench_report(g, row, n32, "rot_curve_eval_n", n64, "target <= 1.1");
            snprintf(row, sizeof row, "rot_curve_eval_n_strided {q, omega}%s", w ? " + omega" : "");
            bench_report(g, row, ns, "rot_curve_eval_n", n64, NULL);
        }
        rot_curve_free(d->c);
        d->c = NULL;
    }
    free(d);
}

void bench_many(bench_ctx *ctx);
void bench_many(bench_ctx *ctx)
{
    bench_many_rows(ctx, ROT_CURVE_SLERP, "SLERP");
    bench_many_rows(ctx, ROT_CURVE_SPLINE, "SPLINE");
    bench_many_rows(ctx, ROT_CURVE_BEZIER, "BEZIER");
    bench_slerp_f32_rows(ctx);
    bench_eval_n_f32_rows(ctx);
}
