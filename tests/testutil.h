/* testutil.h -- small helpers shared by the Check suites. */
#ifndef ROTKIT_TESTUTIL_H
#define ROTKIT_TESTUTIL_H

#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rotkit.h"

#define T_PI 3.14159265358979323846

/* Distance in units in the last place between two finite doubles: the
 * difference of their positions on the ordered integer line of doubles
 * (exact, computed in 64-bit integers; INFINITY for non-finite input). */
static inline double t_ulps(double a, double b)
{
    if (a == b)
        return 0.0;
    if (!isfinite(a) || !isfinite(b))
        return (double)INFINITY;
    int64_t ia, ib;
    memcpy(&ia, &a, 8);
    memcpy(&ib, &b, 8);
    if (ia < 0)
        ia = INT64_MIN - ia;
    if (ib < 0)
        ib = INT64_MIN - ib;
    uint64_t d = ia > ib ? (uint64_t)ia - (uint64_t)ib : (uint64_t)ib - (uint64_t)ia;
    return (double)d;
}

/* Relative error |a - b| / max(|b|, floor). */
static inline double t_relerr(double a, double b, double floor_)
{
    return fabs(a - b) / fmax(fabs(b), floor_);
}

/* Max abs difference between quaternions up to sign. */
static inline double t_quat_diff(const rot_quat *a, const rot_quat *b)
{
    double d1 = fmax(fmax(fabs(a->x - b->x), fabs(a->y - b->y)),
                     fmax(fabs(a->z - b->z), fabs(a->w - b->w)));
    double d2 = fmax(fmax(fabs(a->x + b->x), fabs(a->y + b->y)),
                     fmax(fabs(a->z + b->z), fabs(a->w + b->w)));
    return fmin(d1, d2);
}

static inline double t_vec_diff(const rot_vec3 *a, const rot_vec3 *b)
{
    return fmax(fabs(a->x - b->x), fmax(fabs(a->y - b->y), fabs(a->z - b->z)));
}

static inline double t_mat_diff(const rot_mat3 *a, const rot_mat3 *b)
{
    double d = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            d = fmax(d, fabs(a->m[i][j] - b->m[i][j]));
    return d;
}

static inline double t_vnorm(const rot_vec3 *v)
{
    return sqrt(v->x * v->x + v->y * v->y + v->z * v->z);
}

/* Deterministic generator (splitmix64) so every run sees the same cases. */
typedef struct t_rng { uint64_t s; } t_rng;

static inline uint64_t t_rng_next(t_rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1). */
static inline double t_rng_uniform(t_rng *r)
{
    return (double)(t_rng_next(r) >> 11) * 0x1.0p-53;
}

/* Standard normal (Box-Muller). */
static inline double t_rng_normal(t_rng *r)
{
    double u1 = t_rng_uniform(r), u2 = t_rng_uniform(r);
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * T_PI * u2);
}

/* Uniformly distributed unit quaternion (Shoemake 1992). */
static inline rot_quat t_rng_quat(t_rng *r)
{
    double u1 = t_rng_uniform(r), u2 = t_rng_uniform(r), u3 = t_rng_uniform(r);
    double a = sqrt(1.0 - u1), b = sqrt(u1);
    rot_quat q = {a * sin(2 * T_PI * u2), a * cos(2 * T_PI * u2),
                  b * sin(2 * T_PI * u3), b * cos(2 * T_PI * u3)};
    return q;
}

/* Run one suite and return the process exit status. */
static inline int t_run_suite(Suite *s)
{
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

/* Read a whitespace-separated numeric table (lines starting with '#' are
 * comments). Returns a malloc'd array of rows*cols doubles, or NULL. */
static inline double *t_read_table(const char *path, int cols, size_t *rows)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    size_t cap = 1024, n = 0;
    double *d = malloc(cap * (size_t)cols * sizeof *d);
    char line[4096];
    while (d && fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == '\n')
            continue;
        if (n == cap) {
            cap *= 2;
            double *nd = realloc(d, cap * (size_t)cols * sizeof *d);
            if (!nd) {
                free(d);
                d = NULL;
                break;
            }
            d = nd;
        }
        char *p = line;
        for (int c = 0; c < cols; c++) {
            char *end;
            d[n * (size_t)cols + (size_t)c] = strtod(p, &end);
            p = end;
        }
        n++;
    }
    fclose(f);
    *rows = n;
    return d;
}

#endif
