/* bench_curve.c -- slerp and curves: rot_slerp on random pairs, uniform
 * resampling of each curve kind with rot_curve_eval_n, spline construction
 * per key at 10^3 .. 10^6 keys, evaluation at random times, and memory per
 * key. Baselines are timed in the same run: a plain rot_quat_mul loop, and
 * where installed Eigen 3's Quaterniond::slerp (bench/eigen_slerp.cpp) and
 * cglm's glm_quat_slerp (float). Targets of issue 3 are printed next to
 * the measured ratios (issue 14's: rot_slerp <= 0.75x and rot_slerp_n <=
 * 0.35x Eigen's slerp; the SLERP curve's uniform eval_n <= 0.12x the
 * per-sample Eigen slerp loop, SPLINE's <= 0.25x). With the environment
 * variable ROTKIT_BENCH_ONLY14 set, only the slerp rows and the uniform
 * resampling rows run (no random-time, memory or build rows).
 *
 * Accuracy rows: the worst error against a long-double evaluation of
 * a exp(t log(a^* b)) on the same inputs (the reference is computed in
 * 80-bit arithmetic, so it is ~1000x more accurate than any double result). */
#include "bench.h"
#include "rotkit.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef ROTKIT_BENCH_EIGEN
void rotkit_bench_eigen_slerp(const double *a, const double *b, const double *t, size_t n,
                              double *out);
void rotkit_bench_eigen_resample(const double *times, const double *keys, size_t nk,
                                 const double *ts, size_t ns, double *out);
#endif
#ifdef ROTKIT_BENCH_CGLM
#include <cglm/quat.h>
#endif

#define PAIRS 1024

static const char *kind_names[5] = {"SLERP", "BEZIER", "SQUAD", "SPLINE", "SPLINE_RECURSIVE"};

static rot_quat rand_quat(uint64_t *s)
{
    double u1 = bench_uniform(s), u2 = bench_uniform(s), u3 = bench_uniform(s);
    double a = sqrt(1.0 - u1), b = sqrt(u1), tp = 6.283185307179586;
    rot_quat q = {a * sin(tp * u2), a * cos(tp * u2), b * sin(tp * u3), b * cos(tp * u3)};
    return q;
}

/* ---- slerp on random pairs ------------------------------------------------ */

typedef struct pair_data {
    rot_quat a[PAIRS], b[PAIRS], o[PAIRS];
    double t[PAIRS];
#ifdef ROTKIT_BENCH_CGLM
    float fa[PAIRS][4], fb[PAIRS][4], fo[PAIRS][4];
#endif
} pair_data;

static void b_mul(void *arg, size_t it)
{
    pair_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < PAIRS; i++) {
            rot_quat_mul(&d->a[i], &d->b[i], &d->o[i]);
            s += d->o[i].w;
        }
    bench_sink(s);
}

static void b_slerp(void *arg, size_t it)
{
    pair_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        for (size_t i = 0; i < PAIRS; i++)
            rot_slerp(&d->a[i], &d->b[i], d->t[i], &d->o[i]);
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

#ifdef ROTKIT_BENCH_CGLM
static void b_cglm_slerp(void *arg, size_t it)
{
    pair_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        for (size_t i = 0; i < PAIRS; i++)
            glm_quat_slerp(d->fa[i], d->fb[i], (float)d->t[i], d->fo[i]);
        s += (double)d->fo[k % PAIRS][3];
    }
    bench_sink(s);
}
#endif

/* Long-double reference slerp a exp(t log(a^* b)), shortest path. */
static void ref_slerp(const rot_quat *pa, const rot_quat *pb, double t, long double r[4])
{
    long double a[4] = {(long double)pa->x, (long double)pa->y, (long double)pa->z, (long double)pa->w};
    long double b[4] = {(long double)pb->x, (long double)pb->y, (long double)pb->z, (long double)pb->w};
    long double na = sqrtl(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
    long double nb = sqrtl(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
    for (int i = 0; i < 4; i++) {
        a[i] /= na;
        b[i] /= nb;
    }
    /* d = a^* b */
    long double d[4] = {a[3] * b[0] - a[0] * b[3] - a[1] * b[2] + a[2] * b[1],
                        a[3] * b[1] + a[0] * b[2] - a[1] * b[3] - a[2] * b[0],
                        a[3] * b[2] - a[0] * b[1] + a[1] * b[0] - a[2] * b[3],
                        a[3] * b[3] + a[0] * b[0] + a[1] * b[1] + a[2] * b[2]};
    if (d[3] < 0)
        for (int i = 0; i < 4; i++)
            d[i] = -d[i];
    long double vn = sqrtl(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    long double half = atan2l(vn, d[3]);
    long double lt = (long double)t;
    long double k = vn > 0 ? sinl(lt * half) / vn : lt;
    long double e[4] = {k * d[0], k * d[1], k * d[2], cosl(lt * half)};
    r[0] = a[3] * e[0] + a[0] * e[3] + a[1] * e[2] - a[2] * e[1];
    r[1] = a[3] * e[1] - a[0] * e[2] + a[1] * e[3] + a[2] * e[0];
    r[2] = a[3] * e[2] + a[0] * e[1] - a[1] * e[0] + a[2] * e[3];
    r[3] = a[3] * e[3] - a[0] * e[0] - a[1] * e[1] - a[2] * e[2];
}

static double err_vs_ref(const rot_quat *o, const long double r[4])
{
    long double d1 = 0, d2 = 0;
    const double *p = &o->x;
    for (int i = 0; i < 4; i++) {
        d1 = fmaxl(d1, fabsl((long double)p[i] - r[i]));
        d2 = fmaxl(d2, fabsl((long double)p[i] + r[i]));
    }
    return (double)fminl(d1, d2);
}

/* Fill pairs: mode 0 random, 1 close (angles 1e-9 .. 1e-2 rad), 2 nearly
 * antipodal quaternions of close rotations (a.b ~ -1). */
static void fill_pairs(pair_data *d, uint64_t *s, int mode)
{
    for (size_t i = 0; i < PAIRS; i++) {
        d->a[i] = rand_quat(s);
        if (mode == 0) {
            d->b[i] = rand_quat(s);
        } else {
            double ang = mode == 1 ? pow(10.0, -9 + 7 * bench_uniform(s)) : 2e-4;
            rot_vec3 ax = {bench_uniform(s) - 0.5, bench_uniform(s) - 0.5, bench_uniform(s) - 0.5};
            rot_quat r;
            (void)rot_quat_from_axis_angle(&ax, ang, &r);
            rot_quat_mul(&d->a[i], &r, &d->b[i]);
            if (mode == 2) {
                d->b[i].x = -d->b[i].x;
                d->b[i].y = -d->b[i].y;
                d->b[i].z = -d->b[i].z;
                d->b[i].w = -d->b[i].w;
            }
        }
        d->t[i] = bench_uniform(s);
#ifdef ROTKIT_BENCH_CGLM
        const double *pa = &d->a[i].x, *pb = &d->b[i].x;
        for (int c = 0; c < 4; c++) {
            d->fa[i][c] = (float)pa[c];
            d->fb[i][c] = (float)pb[c];
        }
#endif
    }
}

static void bench_slerp_rows(bench_ctx *ctx, pair_data *d)
{
    const char *g = "slerp";
    uint64_t s = 7;
    fill_pairs(d, &s, 0);
    double base = bench_time(ctx, b_mul, d, PAIRS);
    bench_report(g, "rot_quat_mul (memory-traffic floor)", base, NULL, 0, "baseline");
    double ours = bench_time(ctx, b_slerp, d, PAIRS);
    bench_report(g, "rot_slerp, random pairs", ours, "rot_quat_mul", base, NULL);
    double ours_n = bench_time(ctx, b_slerp_n, d, PAIRS);
    bench_report(g, "rot_slerp_n, random pairs", ours_n, "rot_quat_mul", base, NULL);
#ifdef ROTKIT_BENCH_EIGEN
    double eig = bench_time(ctx, b_eigen_slerp, d, PAIRS);
    bench_report(g, "Eigen Quaterniond::slerp, random pairs", eig, "rot_quat_mul", base, NULL);
    /* issue 14's targets, timed in alternation with Eigen's loop */
    bench_report_pair(g, "rot_slerp vs Eigen slerp",
                      bench_pair(ctx, b_eigen_slerp, d, PAIRS, b_slerp, d, PAIRS, 7),
                      "Eigen slerp", 0.75, NULL);
    bench_report_pair(g, "rot_slerp_n vs Eigen slerp loop",
                      bench_pair(ctx, b_eigen_slerp, d, PAIRS, b_slerp_n, d, PAIRS, 7),
                      "Eigen slerp", 0.35, NULL);
#endif
#ifdef ROTKIT_BENCH_CGLM
    double cg = bench_time(ctx, b_cglm_slerp, d, PAIRS);
    bench_report(g, "cglm glm_quat_slerp (float), random pairs", cg, "rot_quat_mul", base, NULL);
    bench_report(g, "rot_slerp vs cglm slerp", ours, "cglm slerp", cg, "cglm computes in float");
#endif
    /* accuracy: worst error vs the long-double reference, per input class */
    const char *cls[3] = {"random pairs", "close pairs 1e-9..1e-2 rad", "nearly antipodal q, -q"};
    for (int mode = 0; mode < 3; mode++) {
        fill_pairs(d, &s, mode);
        double e_ours = 0, n_ours = 0;
#ifdef ROTKIT_BENCH_EIGEN
        rot_quat *eo = malloc(PAIRS * sizeof *eo);
        double e_eig = 0, n_eig = 0;
        if (eo)
            rotkit_bench_eigen_slerp(&d->a[0].x, &d->b[0].x, d->t, PAIRS, &eo[0].x);
#endif
#ifdef ROTKIT_BENCH_CGLM
        double e_cg = 0, n_cg = 0;
#endif
        for (size_t i = 0; i < PAIRS; i++) {
            long double r[4];
            ref_slerp(&d->a[i], &d->b[i], d->t[i], r);
            rot_quat o;
            rot_slerp(&d->a[i], &d->b[i], d->t[i], &o);
            e_ours = fmax(e_ours, err_vs_ref(&o, r));
            n_ours = fmax(n_ours, fabs(rot_quat_norm(&o) - 1.0));
#ifdef ROTKIT_BENCH_EIGEN
            if (eo) {
                e_eig = fmax(e_eig, err_vs_ref(&eo[i], r));
                n_eig = fmax(n_eig, fabs(rot_quat_norm(&eo[i]) - 1.0));
            }
#endif
#ifdef ROTKIT_BENCH_CGLM
            float fo[4];
            glm_quat_slerp(d->fa[i], d->fb[i], (float)d->t[i], fo);
            rot_quat co = {(double)fo[0], (double)fo[1], (double)fo[2], (double)fo[3]};
            e_cg = fmax(e_cg, err_vs_ref(&co, r));
            n_cg = fmax(n_cg, fabs(rot_quat_norm(&co) - 1.0));
#endif
        }
        char note[160];
        snprintf(note, sizeof note, "rot_slerp: max err %.2e, max | |q|-1 | %.2e", e_ours, n_ours);
        bench_report("slerp-acc", cls[mode], 0.0, NULL, 0, note);
#ifdef ROTKIT_BENCH_EIGEN
        snprintf(note, sizeof note, "Eigen:     max err %.2e, max | |q|-1 | %.2e", e_eig, n_eig);
        bench_report("slerp-acc", cls[mode], 0.0, NULL, 0, note);
        free(eo);
#endif
#ifdef ROTKIT_BENCH_CGLM
        snprintf(note, sizeof note, "cglm(f32): max err %.2e, max | |q|-1 | %.2e", e_cg, n_cg);
        bench_report("slerp-acc", cls[mode], 0.0, NULL, 0, note);
#endif
    }
}

/* ---- curves ---------------------------------------------------------------- */

typedef struct curve_data {
    size_t nk, ns;
    double *times, *ts;
    rot_quat *keys, *out;
    rot_vec3 *w, *a;
    rot_curve *c;
    rot_curve_kind kind;
    int derivs;
} curve_data;

static void make_walk(uint64_t *s, size_t n, double *t, rot_quat *q)
{
    t[0] = 0.0;
    q[0] = rand_quat(s);
    for (size_t i = 1; i < n; i++) {
        t[i] = t[i - 1] + 0.5 + bench_uniform(s);
        rot_vec3 v = {bench_uniform(s) - 0.5, bench_uniform(s) - 0.5, bench_uniform(s) - 0.5};
        rot_quat r;
        rot_quat_from_rotvec(&v, &r);
        rot_quat_mul(&q[i - 1], &r, &q[i]);
    }
}

static void b_eval_n(void *arg, size_t it)
{
    curve_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        (void)rot_curve_eval_n(d->c, d->ts, d->ns, d->out, d->derivs ? d->w : NULL,
                               d->derivs ? d->a : NULL);
        s += d->out[k % d->ns].w;
    }
    bench_sink(s);
}

static void b_eval_random(void *arg, size_t it)
{
    curve_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        for (size_t i = 0; i < d->ns; i++)
            (void)rot_curve_eval(d->c, d->ts[i], &d->out[i], d->derivs ? &d->w[i] : NULL,
                                 d->derivs ? &d->a[i] : NULL);
        s += d->out[k % d->ns].w;
    }
    bench_sink(s);
}

/* Per-sample rot_slerp with a segment walk: the C baseline when Eigen is
 * not installed. */
static void b_resample_rot_slerp(void *arg, size_t it)
{
    curve_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        size_t i = 1;
        for (size_t j = 0; j < d->ns; j++) {
            double tk = d->ts[j];
            while (i < d->nk - 1 && tk >= d->times[i])
                i++;
            double u = (tk - d->times[i - 1]) / (d->times[i] - d->times[i - 1]);
            rot_slerp(&d->keys[i - 1], &d->keys[i], u, &d->out[j]);
        }
        s += d->out[k % d->ns].w;
    }
    bench_sink(s);
}

#ifdef ROTKIT_BENCH_EIGEN
static void b_resample_eigen(void *arg, size_t it)
{
    curve_data *d = arg;
    double s = 0;
    for (size_t k = 0; k < it; k++) {
        rotkit_bench_eigen_resample(d->times, &d->keys[0].x, d->nk, d->ts, d->ns, &d->out[0].x);
        s += d->out[k % d->ns].w;
    }
    bench_sink(s);
}
#endif

static void b_build(void *arg, size_t it)
{
    curve_data *d = arg;
    for (size_t k = 0; k < it; k++) {
        rot_curve *c = NULL;
        if (rot_curve_create(d->kind, d->times, d->keys, d->nk, &c) == ROT_OK) {
            bench_sink((double)rot_curve_key_count(c));
            rot_curve_free(c);
        }
    }
}

static void bench_curve_rows(bench_ctx *ctx)
{
    uint64_t s = 11;
    size_t nk = ctx->quick ? 100 : 1000, per = 10, ns = (nk - 1) * per;
    curve_data d;
    memset(&d, 0, sizeof d);
    d.nk = nk;
    d.ns = ns;
    d.times = malloc(nk * sizeof *d.times);
    d.keys = malloc(nk * sizeof *d.keys);
    d.ts = malloc(ns * sizeof *d.ts);
    d.out = malloc(ns * sizeof *d.out);
    d.w = malloc(ns * sizeof *d.w);
    d.a = malloc(ns * sizeof *d.a);
    if (!d.times || !d.keys || !d.ts || !d.out || !d.w || !d.a)
        goto done;
    make_walk(&s, nk, d.times, d.keys);
    double span = d.times[nk - 1] - d.times[0];
    for (size_t i = 0; i < ns; i++)
        d.ts[i] = d.times[0] + span * (double)i / (double)ns;

    /* Uniform resampling (sorted times, ~10 samples per segment). */
    const char *g = "resample";
    double base_c = bench_time(ctx, b_resample_rot_slerp, &d, (double)ns);
    bench_report(g, "per-sample rot_slerp + segment walk", base_c, NULL, 0, "C baseline");
    double base = base_c;
    const char *base_name = "rot_slerp per sample";
#ifdef ROTKIT_BENCH_EIGEN
    base = bench_time(ctx, b_resample_eigen, &d, (double)ns);
    base_name = "Eigen slerp per sample";
    bench_report(g, "per-sample Eigen slerp + segment walk", base, "rot_slerp per sample", base_c,
                 "baseline of the eval_n targets");
#endif
    int only14 = getenv("ROTKIT_BENCH_ONLY14") != NULL;
    for (int k = 0; k < 5; k++) {
        size_t nn = k == ROT_CURVE_SPLINE_RECURSIVE ? 4 : nk;
        if (only14 && k != ROT_CURVE_SLERP && k != ROT_CURVE_SPLINE)
            continue;
        d.kind = (rot_curve_kind)k;
        if (rot_curve_create(d.kind, d.times, d.keys, nn, &d.c) != ROT_OK)
            continue;
        size_t ns_save = d.ns;
        if (nn != nk) { /* the recursion only takes a few keys: resample those */
            d.ns = (nn - 1) * per;
            for (size_t i = 0; i < d.ns; i++)
                d.ts[i] = d.times[0] + (d.times[nn - 1] - d.times[0]) * (double)i / (double)d.ns;
        }
        for (int dv = 0; dv < 2; dv++) {
            d.derivs = dv;
            char name[96], note[64];
            snprintf(name, sizeof name, "eval_n %s%s", kind_names[k], dv ? " +omega+alpha" : "");
            /* issue 14's targets: SLERP <= 0.12x, SPLINE <= 0.25x the
             * per-sample Eigen slerp loop, timed in alternation with it (no
             * target for the others) */
            double tgt = k == ROT_CURVE_SLERP ? 0.12 : k == ROT_CURVE_SPLINE ? 0.25 : 0.0;
#ifdef ROTKIT_BENCH_EIGEN
            if (!dv && tgt > 0.0) {
                bench_report_pair(g, name,
                                  bench_pair(ctx, b_resample_eigen, &d, (double)d.ns, b_eval_n,
                                             &d, (double)d.ns, 7),
                                  base_name, tgt, NULL);
                continue;
            }
#endif
            double ns_op = bench_time(ctx, b_eval_n, &d, (double)d.ns);
            if (tgt > 0.0)
                snprintf(note, sizeof note, "target <= %.2fx: %s", tgt,
                         ns_op <= tgt * base ? "MET" : "NOT met");
            else
                snprintf(note, sizeof note, "no issue-14 target");
            bench_report(g, name, ns_op, base_name, base, dv ? NULL : note);
        }
        /* random-time evaluation: shuffle the same samples */
        if (!only14 && (k == ROT_CURVE_SPLINE || k == ROT_CURVE_SLERP)) {
            double *saved = malloc(d.ns * sizeof *saved);
            if (saved) {
                memcpy(saved, d.ts, d.ns * sizeof *saved);
                for (size_t i = d.ns - 1; i > 0; i--) {
                    size_t j = (size_t)(bench_uniform(&s) * (double)(i + 1));
                    double tmp = d.ts[i];
                    d.ts[i] = d.ts[j];
                    d.ts[j] = tmp;
                }
                for (int dv = 0; dv < 2; dv++) {
                    d.derivs = dv;
                    char name[96];
                    snprintf(name, sizeof name, "random-time rot_curve_eval %s%s", kind_names[k],
                             dv ? " +omega+alpha" : "");
                    double ns_op = bench_time(ctx, b_eval_random, &d, (double)d.ns);
                    bench_report("eval", name, ns_op, NULL, 0,
                                 k == ROT_CURVE_SPLINE
                                     ? (ns_op <= 50.0 ? "target <= 50 ns: MET" : "target <= 50 ns: NOT met")
                                     : NULL);
                }
                memcpy(d.ts, saved, d.ns * sizeof *saved);
                free(saved);
            }
        }
        if (!only14) {
            char note[64];
            snprintf(note, sizeof note, "%.1f bytes/key (target <= 128)",
                     (double)rot_curve_memory(d.c) / (double)nn);
            bench_report("memory", kind_names[k], 0.0, NULL, 0, note);
        }
        rot_curve_free(d.c);
        d.c = NULL;
        d.ns = ns_save;
        for (size_t i = 0; i < ns; i++)
            d.ts[i] = d.times[0] + span * (double)i / (double)ns;
    }

done:
    free(d.times);
    free(d.keys);
    free(d.ts);
    free(d.out);
    free(d.w);
    free(d.a);
}

static void bench_build_rows(bench_ctx *ctx)
{
    size_t nmax = ctx->quick ? 1000 : 1000000;
    curve_data d;
    memset(&d, 0, sizeof d);
    d.times = malloc(nmax * sizeof *d.times);
    d.keys = malloc(nmax * sizeof *d.keys);
    if (!d.times || !d.keys) {
        free(d.times);
        free(d.keys);
        return;
    }
    uint64_t s = 13;
    make_walk(&s, nmax, d.times, d.keys);
    bench_ctx c1 = *ctx;
    for (size_t n = 1000; n <= nmax; n *= 10) {
        d.nk = n;
        if (n >= 100000) { /* one build is already long: fewer runs */
            c1.runs = ctx->runs < 3 ? ctx->runs : 3;
            c1.min_time = 0.0;
        }
        d.kind = ROT_CURVE_SLERP;
        double base = bench_time(&c1, b_build, &d, (double)n);
        d.kind = ROT_CURVE_SPLINE;
        double sp = bench_time(&c1, b_build, &d, (double)n);
        char name[64], note[64];
        snprintf(name, sizeof name, "SPLINE create, %zu keys (per key)", n);
        snprintf(note, sizeof note, "target <= 300 ns/key: %s", sp <= 300.0 ? "MET" : "NOT met");
        bench_report("build", name, sp, "SLERP create", base, note);
        d.kind = ROT_CURVE_BEZIER;
        snprintf(name, sizeof name, "BEZIER create, %zu keys (per key)", n);
        bench_report("build", name, bench_time(&c1, b_build, &d, (double)n), "SLERP create", base,
                     NULL);
    }
    free(d.times);
    free(d.keys);
}

/* cglm's failure on nearly antipodal, un-negated inputs, and rot_slerp on
 * the same inputs (the "norm 3e-4 instead of 1"). */
static void bench_antipodal_demo(void)
{
#ifdef ROTKIT_BENCH_CGLM
    rot_quat a = {0.1, 0.2, 0.3, 0.9273618495495703}, r, b, o;
    rot_vec3 ax = {0.0, 0.0, 1.0};
    (void)rot_quat_from_axis_angle(&ax, 6e-4, &r);
    rot_quat_mul(&a, &r, &b);
    b.x = -b.x;
    b.y = -b.y;
    b.z = -b.z;
    b.w = -b.w;
    versor fa = {(float)a.x, (float)a.y, (float)a.z, (float)a.w};
    versor fb = {(float)b.x, (float)b.y, (float)b.z, (float)b.w}, fo;
    glm_quat_slerp(fa, fb, 0.5f, fo);
    rot_slerp(&a, &b, 0.5, &o);
    double cn = sqrt((double)(fo[0] * fo[0] + fo[1] * fo[1] + fo[2] * fo[2] + fo[3] * fo[3]));
    char note[128];
    snprintf(note, sizeof note, "|out| at t=0.5: cglm %.2e, rot_slerp %.17g", cn, rot_quat_norm(&o));
    bench_report("slerp-acc", "nearly antipodal demo (cglm lerp branch)", 0.0, NULL, 0, note);
#endif
}

void bench_curve(bench_ctx *ctx);
void bench_curve(bench_ctx *ctx)
{
    pair_data *d = malloc(sizeof *d);
    if (d) {
        bench_slerp_rows(ctx, d);
        free(d);
    }
    bench_antipodal_demo();
    bench_curve_rows(ctx);
    if (!getenv("ROTKIT_BENCH_ONLY14"))
        bench_build_rows(ctx);
}
