/* bench_core.c -- the quaternion and SO(3) core, per operation. The baseline
 * is a plain Hamilton product over the same arrays (the cheapest useful
 * operation: it bounds what memory traffic costs). */
#include "bench.h"
#include "rotkit.h"

#include <math.h>
#include <stdlib.h>

#define CORE_N 1024

typedef struct core_data {
    rot_quat q[CORE_N], p[CORE_N];
    rot_vec3 v[CORE_N];
    rot_mat3 m[CORE_N];
} core_data;

static void b_mul(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++) {
            rot_quat o;
            rot_quat_mul(&d->q[i], &d->p[i], &o);
            s += o.w;
        }
    bench_sink(s);
}

static void b_exp(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++) {
            rot_quat o;
            rot_quat_from_rotvec(&d->v[i], &o);
            s += o.w;
        }
    bench_sink(s);
}

static void b_log(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++) {
            rot_vec3 o;
            rot_quat_to_rotvec(&d->q[i], &o);
            s += o.x;
        }
    bench_sink(s);
}

static void b_to_mat(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++) {
            rot_mat3 o;
            rot_quat_to_mat3(&d->q[i], &o);
            s += o.m[1][2];
        }
    bench_sink(s);
}

static void b_from_mat(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++) {
            rot_quat o;
            if (rot_quat_from_mat3(&d->m[i], &o) == ROT_OK)
                s += o.x;
        }
    bench_sink(s);
}

static void b_so3_log(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++) {
            rot_vec3 o;
            if (rot_so3_log(&d->m[i], &o) == ROT_OK)
                s += o.x;
        }
    bench_sink(s);
}

static void b_jr(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++) {
            rot_mat3 o;
            rot_so3_jacobian_right(&d->v[i], &o);
            s += o.m[0][1];
        }
    bench_sink(s);
}

static void b_svd(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++) {
            rot_vec3 sv;
            if (rot_mat3_svd(&d->m[i], NULL, &sv, NULL) == ROT_OK)
                s += sv.x;
        }
    bench_sink(s);
}

static void b_nearest(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++) {
            rot_mat3 o;
            if (rot_mat3_nearest_rotation(&d->m[i], &o) == ROT_OK)
                s += o.m[0][0];
        }
    bench_sink(s);
}

static void b_dist(void *a, size_t it)
{
    core_data *d = a;
    double s = 0;
    for (size_t k = 0; k < it; k++)
        for (size_t i = 0; i < CORE_N; i++)
            s += rot_quat_distance(&d->q[i], &d->p[i]);
    bench_sink(s);
}

void bench_core(bench_ctx *ctx);
void bench_core(bench_ctx *ctx)
{
    core_data *d = malloc(sizeof *d);
    if (!d)
        return;
    uint64_t st = 42;
    for (size_t i = 0; i < CORE_N; i++) {
        rot_vec3 v = {bench_uniform(&st) * 2 - 1, bench_uniform(&st) * 2 - 1,
                      bench_uniform(&st) * 2 - 1};
        rot_vec3 w = {bench_uniform(&st) * 2 - 1, bench_uniform(&st) * 2 - 1,
                      bench_uniform(&st) * 2 - 1};
        d->v[i] = v;
        rot_quat_from_rotvec(&v, &d->q[i]);
        rot_quat_from_rotvec(&w, &d->p[i]);
        rot_quat_to_mat3(&d->q[i], &d->m[i]);
    }
    const char *g = "core";
    double base = bench_time(ctx, b_mul, d, CORE_N);
    bench_report(g, "rot_quat_mul", base, NULL, 0, "baseline for this group");
    struct { const char *name; void (*fn)(void *, size_t); } rows[] = {
        {"rot_quat_from_rotvec (Exp)", b_exp},
        {"rot_quat_to_rotvec (Log)", b_log},
        {"rot_quat_to_mat3", b_to_mat},
        {"rot_quat_from_mat3 (checked)", b_from_mat},
        {"rot_so3_log", b_so3_log},
        {"rot_so3_jacobian_right", b_jr},
        {"rot_quat_distance", b_dist},
        {"rot_mat3_svd (values only)", b_svd},
        {"rot_mat3_nearest_rotation", b_nearest},
    };
    for (size_t r = 0; r < sizeof rows / sizeof rows[0]; r++)
        bench_report(g, rows[r].name, bench_time(ctx, rows[r].fn, d, CORE_N), "rot_quat_mul",
                     base, NULL);
    free(d);
}
