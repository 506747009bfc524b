/* bench_se3.c -- SE(3): exp/log and screw interpolation per operation, and
 * pose curves next to the rotation-only rot_curve of the same kind, built
 * from the same keys and evaluated at the same times in the same run (the
 * ratio is what the translation part costs; issue 14's target: eval_n at
 * most 1.3x for every kind). Each pair is timed alternately five times
 * (bench_pair: the median and the best of its runs each time).
 *
 * Every kind a pose curve can have (SLERP, BEZIER, SQUAD, SPLINE,
 * SPLINE_RECURSIVE, STEP; HERMITE and GLTF_CUBICSPLINE take per-key data
 * that key poses do not carry, so rot_pose_curve_create refuses them), in
 * DECOUPLED mode, eval_n four ways: with the default body point (the
 * origin) and with one off the origin (the costlier case: R(q) c per
 * sample), each without rates (pose vs rotation alone) and with them (the
 * pose's velocity and omega vs the rotation curve's omega: like with like;
 * pose curves have no acceleration output). Plus the SCREW mode against
 * rot_curve SLERP (a different motion, an SE(3) exp per sample, listed for
 * scale).
 *
 * Columns: the median of the pose's five medians and the best of its
 * runs, and the ratios median/median and best/best against the rotation
 * curve; the note gives the median and the smallest of the five per-pair
 * ratios (interleaving keeps a burst of load on the shared machine from
 * landing on one side only). */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SE3_OPS 1024

typedef struct se3_ops {
    rot_pose a[SE3_OPS], b[SE3_OPS];
    rot_twist xi[SE3_OPS];
    double s[SE3_OPS];
} se3_ops;

static void b_slerp(void *arg, size_t it)
{
    se3_ops *d = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < SE3_OPS; i++) {
            rot_quat o;
            rot_slerp(&d->a[i].q, &d->b[i].q, d->s[i], &o);
            acc += o.w;
        }
    bench_sink(acc);
}

static void b_exp(void *arg, size_t it)
{
    se3_ops *d = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < SE3_OPS; i++) {
            rot_pose o;
            if (rot_se3_exp(&d->xi[i], &o) == ROT_OK)
                acc += o.t.x;
        }
    bench_sink(acc);
}

static void b_log(void *arg, size_t it)
{
    se3_ops *d = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < SE3_OPS; i++) {
            rot_twist o;
            if (rot_se3_log(&d->a[i], &o) == ROT_OK)
                acc += o.rho.x;
        }
    bench_sink(acc);
}

static void b_screw(void *arg, size_t it)
{
    se3_ops *d = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < SE3_OPS; i++) {
            rot_pose o;
            if (rot_pose_interpolate_screw(&d->a[i], &d->b[i], d->s[i], &o) == ROT_OK)
                acc += o.t.x;
        }
    bench_sink(acc);
}

static void b_compose(void *arg, size_t it)
{
    se3_ops *d = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < SE3_OPS; i++) {
            rot_pose o;
            rot_pose_compose(&d->a[i], &d->b[i], &o);
            acc += o.t.x;
        }
    bench_sink(acc);
}

/* ---- curves ------------------------------------------------------------- */

typedef struct curve_case {
    rot_curve_kind kind;
    rot_pose_mode mode;
    size_t n, m;          /* keys, samples */
    double *times, *ts;   /* key times, sample times (sorted) */
    rot_quat *q;          /* key rotations */
    rot_pose *keys;
    rot_pose_curve_options opt;
    rot_curve *rc;
    rot_pose_curve *pc;
    rot_quat *qo;
    rot_pose *po;
    rot_vec3 *w, *v;
    int rates;
} curve_case;

static void b_rot_build(void *arg, size_t it)
{
    curve_case *c = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++) {
        rot_curve *r = NULL;
        if (rot_curve_create_ex(c->kind, c->times, c->q, c->n, &c->opt.rotation, &r) == ROT_OK)
            acc += (double)rot_curve_key_count(r);
        rot_curve_free(r);
    }
    bench_sink(acc);
}

static void b_pose_build(void *arg, size_t it)
{
    curve_case *c = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++) {
        rot_pose_curve *p = NULL;
        if (rot_pose_curve_create_ex(c->kind, c->times, c->keys, c->n, &c->opt, &p) == ROT_OK)
            acc += (double)rot_pose_curve_key_count(p);
        rot_pose_curve_free(p);
    }
    bench_sink(acc);
}

static void b_rot_eval_n(void *arg, size_t it)
{
    curve_case *c = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++)
        if (rot_curve_eval_n(c->rc, c->ts, c->m, c->qo, c->rates ? c->w : NULL, NULL) == ROT_OK)
            acc += c->qo[c->m / 2].w;
    bench_sink(acc);
}

static void b_pose_eval_n(void *arg, size_t it)
{
    curve_case *c = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++)
        if (rot_pose_curve_eval_n(c->pc, c->ts, c->m, c->po, c->rates ? c->v : NULL,
                                  c->rates ? c->w : NULL) == ROT_OK)
            acc += c->po[c->m / 2].t.x;
    bench_sink(acc);
}

/* random times, one call per sample */
static void b_rot_eval(void *arg, size_t it)
{
    curve_case *c = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < c->m; i++) {
            rot_quat q;
            if (rot_curve_eval(c->rc, c->ts[i], &q, NULL, NULL) == ROT_OK)
                acc += q.w;
        }
    bench_sink(acc);
}

static void b_pose_eval(void *arg, size_t it)
{
    curve_case *c = arg;
    double acc = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < c->m; i++) {
            rot_pose p;
            if (rot_pose_curve_eval(c->pc, c->ts[i], &p, NULL, NULL) == ROT_OK)
                acc += p.t.x;
        }
    bench_sink(acc);
}

static const char *kind_name(rot_curve_kind k)
{
    switch (k) {
    case ROT_CURVE_SLERP:
        return "SLERP";
    case ROT_CURVE_BEZIER:
        return "BEZIER";
    case ROT_CURVE_SQUAD:
        return "SQUAD";
    case ROT_CURVE_SPLINE:
        return "SPLINE";
    case ROT_CURVE_SPLINE_RECURSIVE:
        return "SPLINE_RECURSIVE";
    case ROT_CURVE_STEP:
        return "STEP";
    case ROT_CURVE_HERMITE:
        return "HERMITE";
    case ROT_CURVE_GLTF_CUBICSPLINE:
        return "GLTF_CUBICSPLINE";
    }
    return "?";
}

static void run_case(const bench_ctx *ctx, rot_curve_kind kind, rot_pose_mode mode, size_t n,
                     size_t per_seg)
{
    curve_case c;
    memset(&c, 0, sizeof c);
    c.kind = kind;
    c.mode = mode;
    c.n = n;
    c.m = (n - 1) * per_seg;
    c.times = malloc(n * sizeof *c.times);
    c.ts = malloc(c.m * sizeof *c.ts);
    c.q = malloc(n * sizeof *c.q);
    c.keys = malloc(n * sizeof *c.keys);
    c.qo = malloc(c.m * sizeof *c.qo);
    c.po = malloc(c.m * sizeof *c.po);
    c.w = malloc(c.m * sizeof *c.w);
    c.v = malloc(c.m * sizeof *c.v);
    double *rnd = malloc(c.m * sizeof *rnd);
    if (!c.times || !c.ts || !c.q || !c.keys || !c.qo || !c.po || !c.w || !c.v || !rnd)
        goto done;
    uint64_t st = 7 + (uint64_t)kind;
    double t = 0;
    rot_vec3 pos = {0, 0, 0};
    rot_quat q = {0, 0, 0, 1};
    for (size_t i = 0; i < n; i++) {
        c.times[i] = t;
        c.q[i] = q;
        c.keys[i].q = q;
        c.keys[i].t = pos;
        t += 0.5 + bench_uniform(&st);
        rot_vec3 step = {0.6 * (bench_uniform(&st) - 0.5), 0.6 * (bench_uniform(&st) - 0.5),
                         0.6 * (bench_uniform(&st) - 0.5)};
        rot_quat dq, nq;
        rot_quat_from_rotvec(&step, &dq);
        rot_quat_mul(&q, &dq, &nq);
        q = nq;
        pos.x += bench_uniform(&st) - 0.5;
        pos.y += bench_uniform(&st) - 0.5;
        pos.z += bench_uniform(&st) - 0.5;
    }
    double t0 = c.times[0], span = c.times[n - 1] - t0;
    for (size_t i = 0; i < c.m; i++) {
        c.ts[i] = t0 + span * (double)i / (double)c.m;
        rnd[i] = t0 + span * bench_uniform(&st);
    }
    (void)rot_pose_curve_options_init(&c.opt, ROT_POSE_CURVE_OPTIONS_VERSION);
    c.opt.mode = mode;
    if (mode == ROT_POSE_DECOUPLED) {
        rot_vec3 com = {0.12, -0.05, 0.3};
        c.opt.body_point = com;
    }
    if (rot_curve_create_ex(kind, c.times, c.q, n, &c.opt.rotation, &c.rc) != ROT_OK ||
        rot_pose_curve_create_ex(kind, c.times, c.keys, n, &c.opt, &c.pc) != ROT_OK) {
        printf("| se3        | %-44s | (curve creation failed)\n", kind_name(kind));
        goto done;
    }
    char name[96], base[64], note[64];
    const char *g = mode == ROT_POSE_SCREW ? "se3 screw" : "se3 curve";
    snprintf(base, sizeof base, "rot_curve %s", kind_name(kind));
    snprintf(note, sizeof note, "%zu keys", n);

    snprintf(name, sizeof name, "%s build, per key", kind_name(kind));
    bench_report_pair(g, name,
                      bench_pair(ctx, b_rot_build, &c, (double)n, b_pose_build, &c, (double)n, 5),
                      base, 0, note);

    snprintf(note, sizeof note, "%zu samples, sorted", c.m);
    /* eval_n: the body point off the origin (c.pc), then at the origin */
    rot_pose_curve *with_c = c.pc, *at_origin = NULL;
    if (mode == ROT_POSE_DECOUPLED) {
        rot_pose_curve_options o0 = c.opt;
        o0.body_point.x = o0.body_point.y = o0.body_point.z = 0.0;
        if (rot_pose_curve_create_ex(kind, c.times, c.keys, n, &o0, &at_origin) != ROT_OK)
            at_origin = NULL;
    }
    for (int bp = 0; bp < 2; bp++) {
        if (mode == ROT_POSE_DECOUPLED && bp == 0 && !at_origin)
            continue;
        if (mode == ROT_POSE_SCREW && bp == 0)
            continue;
        c.pc = bp ? with_c : at_origin;
        const char *what = mode == ROT_POSE_SCREW ? "" : bp ? ", body point c" : ", body point 0";
        c.rates = 0;
        const double tgt = mode == ROT_POSE_SCREW ? 0.0 : 1.3; /* issue 14: decoupled kinds */
        snprintf(name, sizeof name, "%s eval_n%s", kind_name(kind), what);
        bench_report_pair(g, name,
                          bench_pair(ctx, b_rot_eval_n, &c, (double)c.m, b_pose_eval_n, &c,
                                     (double)c.m, 5),
                          base, tgt, note);
        c.rates = 1;
        snprintf(name, sizeof name, "%s eval_n%s + rates", kind_name(kind), what);
        bench_report_pair(g, name,
                          bench_pair(ctx, b_rot_eval_n, &c, (double)c.m, b_pose_eval_n, &c,
                                     (double)c.m, 5),
                          base, tgt, "pose: v, omega; rot: omega");
    }
    c.pc = with_c;
    rot_pose_curve_free(at_origin);
    c.rates = 0;

    double *sorted = c.ts;
    c.ts = rnd;
    snprintf(name, sizeof name, "%s eval at random t", kind_name(kind));
    bench_report_pair(g, name,
                      bench_pair(ctx, b_rot_eval, &c, (double)c.m, b_pose_eval, &c, (double)c.m, 5),
                      base, 0, "one call per sample");
    c.ts = sorted;
done:
    rot_curve_free(c.rc);
    rot_pose_curve_free(c.pc);
    free(c.times);
    free(c.ts);
    free(c.q);
    free(c.keys);
    free(c.qo);
    free(c.po);
    free(c.w);
    free(c.v);
    free(rnd);
}

void bench_se3(bench_ctx *ctx);
void bench_se3(bench_ctx *ctx)
{
    se3_ops *d = malloc(sizeof *d);
    if (!d)
        return;
    uint64_t st = 99;
    for (size_t i = 0; i < SE3_OPS; i++) {
        rot_vec3 p = {2 * bench_uniform(&st) - 1, 2 * bench_uniform(&st) - 1,
                      2 * bench_uniform(&st) - 1};
        rot_vec3 r = {2 * bench_uniform(&st) - 1, 2 * bench_uniform(&st) - 1,
                      2 * bench_uniform(&st) - 1};
        d->xi[i].phi = p;
        d->xi[i].rho = r;
        rot_se3_exp(&d->xi[i], &d->a[i]);
        rot_vec3 p2 = {p.y, -p.x, 0.5 * p.z};
        rot_twist x2 = {p, p2};
        rot_se3_exp(&x2, &d->b[i]);
        d->s[i] = bench_uniform(&st);
    }
    const char *g = "se3";
    double base = bench_time(ctx, b_slerp, d, SE3_OPS);
    bench_report(g, "rot_slerp", base, NULL, 0, "baseline for this group");
    bench_report(g, "rot_pose_compose", bench_time(ctx, b_compose, d, SE3_OPS), "rot_slerp",
                 base, NULL);
    bench_report(g, "rot_se3_exp", bench_time(ctx, b_exp, d, SE3_OPS), "rot_slerp", base, NULL);
    bench_report(g, "rot_se3_log", bench_time(ctx, b_log, d, SE3_OPS), "rot_slerp", base, NULL);
    bench_report(g, "rot_pose_interpolate_screw", bench_time(ctx, b_screw, d, SE3_OPS),
                 "rot_slerp", base, NULL);
    free(d);

    size_t n = ctx->quick ? 100 : 1000;
    size_t per = ctx->quick ? 4 : 20;
    const rot_curve_kind kinds[] = {ROT_CURVE_SLERP, ROT_CURVE_BEZIER, ROT_CURVE_SQUAD,
                                    ROT_CURVE_SPLINE, ROT_CURVE_STEP};
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++)
        run_case(ctx, kinds[k], ROT_POSE_DECOUPLED, n, per);
    /* the recursion refuses long key sets: five keys */
    run_case(ctx, ROT_CURVE_SPLINE_RECURSIVE, ROT_POSE_DECOUPLED, 5, ctx->quick ? 40 : 400);
    run_case(ctx, ROT_CURVE_SLERP, ROT_POSE_SCREW, n, per);
}
