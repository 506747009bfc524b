/*
 * test_svd.c -- the 3x3 SVD and the nearest rotation (src/svd3.c) against
 * mpmath (tests/gen_core_refs.py: core_svd.txt, singular values by
 * mpmath.svd_r at 50 digits, rotations cross-checked there with Horn's
 * quaternion method), plus structural checks on random matrices:
 * reconstruction, orthogonality, ordering, signs, scales 1e-200 .. 1e200.
 */
#include "testutil.h"
#include "testutil_case.h"
#include "internal.h"

#include <float.h>

#define EPS DBL_EPSILON
#define SENT 12345.678

static inline double mmax(const rot_mat3 *m)
{
    double d = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            d = fmax(d, fabs(m->m[i][j]));
    return d;
}

static inline void report(const char *what, double err, const char *unit)
{
    printf("  max error %-44s %10.3f %s\n", what, err, unit);
}

/* Max over entries of |U^T U - I|. */
static double orth_error(const rot_mat3 *u)
{
    double e = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = u->m[0][i] * u->m[0][j] + u->m[1][i] * u->m[1][j] + u->m[2][i] * u->m[2][j];
            e = fmax(e, fabs(s - (i == j ? 1.0 : 0.0)));
        }
    return e;
}

/* Max |U diag(s) V^T - A| / max|A| (reconstruction done in long double so
 * that only the factors' errors show). */
static double recon_error(const rot_mat3 *a, const rot_mat3 *u, rot_vec3 s, const rot_mat3 *v)
{
    double sv[3] = {s.x, s.y, s.z}, e = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            long double r = 0.0L;
            for (int k = 0; k < 3; k++)
                r += (long double)u->m[i][k] * (long double)sv[k] * (long double)v->m[j][k];
            e = fmax(e, fabs((double)(r - (long double)a->m[i][j])));
        }
    double am = mmax(a);
    return am > 0.0 ? e / am : e;
}

static int is_sentinel_m(const rot_mat3 *m)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (m->m[i][j] != SENT)
                return 0;
    return 1;
}

static void fill_sentinel(rot_mat3 *m)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m->m[i][j] = SENT;
}

/* The structural checks every SVD must pass; returns recon error / eps. */
static double check_svd(const rot_mat3 *a, const char *what, size_t idx)
{
    rot_mat3 u, v;
    rot_vec3 s;
    ck_assert_int_eq(rot_mat3_svd(a, &u, &s, &v), ROT_OK);
    ck_assert_msg(s.x >= s.y && s.y >= s.z && s.z >= 0.0, "%s %zu: order %g %g %g", what, idx,
                  s.x, s.y, s.z);
    double eu = orth_error(&u) / EPS, ev = orth_error(&v) / EPS;
    ck_assert_msg(eu <= 10.0 && ev <= 10.0, "%s %zu: orthogonality U %.2f V %.2f eps", what, idx,
                  eu, ev);
    double du = rot_mat3_det(&u), dv = rot_mat3_det(&v);
    ck_assert(fabs(fabs(du) - 1.0) <= 8 * EPS && fabs(fabs(dv) - 1.0) <= 8 * EPS);
    double er = recon_error(a, &u, s, &v) / EPS;
    ck_assert_msg(er <= 10.0, "%s %zu: reconstruction %.2f eps", what, idx, er);
    /* NULL outputs allowed, same answers */
    rot_vec3 s2;
    ck_assert_int_eq(rot_mat3_svd(a, NULL, &s2, NULL), ROT_OK);
    ck_assert(s2.x == s.x && s2.y == s.y && s2.z == s.z);
    rot_mat3 u2, v2;
    ck_assert_int_eq(rot_mat3_svd(a, &u2, NULL, NULL), ROT_OK);
    ck_assert(memcmp(&u2, &u, sizeof u) == 0);
    ck_assert_int_eq(rot_mat3_svd(a, NULL, NULL, &v2), ROT_OK);
    ck_assert(memcmp(&v2, &v, sizeof v) == 0);
    return er;
}

/* core_svd.txt: A(9) | s(3) | R(9) | expect */
#define SCOLS 22

START_TEST(test_svd_ref)
{
    size_t n;
    double *d = t_read_table(ROT_TEST_DATA "/core_svd.txt", SCOLS, &n);
    ck_assert(d != NULL && n > 30);
    double worst_s = 0.0, worst_rel = 0.0, worst_recon = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + SCOLS * i;
        rot_mat3 a;
        memcpy(a.m, r, sizeof a.m);
        worst_recon = fmax(worst_recon, check_svd(&a, "ref row", i));
        rot_vec3 s;
        ck_assert_int_eq(rot_mat3_svd(&a, NULL, &s, NULL), ROT_OK);
        double sv[3] = {s.x, s.y, s.z};
        /* normwise: |s_i - ref_i| <= c eps s_1 (Weyl: what any backward
         * stable SVD can promise) */
        for (int k = 0; k < 3; k++) {
            double e = fabs(sv[k] - r[9 + k]) / (EPS * fmax(r[9], DBL_MIN));
            ck_assert_msg(e <= 6.0, "row %zu: s%d = %.17g, ref %.17g (%.2f eps s1)", i, k + 1,
                          sv[k], r[9 + k], e);
            worst_s = fmax(worst_s, e);
        }
        /* rows 21, 22 are graded B diag(1, 1e-8, 1e-16): one-sided Jacobi
         * keeps even the smallest singular value to relative accuracy */
        if (i == 21 || i == 22) {
            for (int k = 0; k < 3; k++) {
                double e = fabs(sv[k] - r[9 + k]) / (EPS * r[9 + k]);
                ck_assert_msg(e <= 64.0, "graded row %zu: s%d relative %.1f eps", i, k + 1, e);
                worst_rel = fmax(worst_rel, e);
            }
        }
    }
    report("rot_mat3_svd singular values (eps s1)", worst_s, "eps");
    report("rot_mat3_svd graded, relative", worst_rel, "eps");
    report("rot_mat3_svd reconstruction (rel. max|A|)", worst_recon, "eps");
    free(d);
}
END_TEST

START_TEST(test_nearest_rotation_ref)
{
    size_t n;
    double *d = t_read_table(ROT_TEST_DATA "/core_svd.txt", SCOLS, &n);
    ck_assert(d != NULL && n > 30);
    double worst = 0.0;
    int seen[3] = {0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        const double *r = d + SCOLS * i;
        rot_mat3 a, ref, out;
        memcpy(a.m, r, sizeof a.m);
        memcpy(ref.m, r + 12, sizeof ref.m);
        int expect = (int)r[21];
        seen[expect]++;
        fill_sentinel(&out);
        rot_status st = rot_mat3_nearest_rotation(&a, &out);
        if (expect == 1) {
            ck_assert_msg(st == ROT_EDEGENERATE, "row %zu: status %d", i, st);
            ck_assert(is_sentinel_m(&out));
            continue;
        }
        if (expect == 2) {
            ck_assert_int_eq(st, ROT_EDOM);
            ck_assert(is_sentinel_m(&out));
            continue;
        }
        ck_assert_msg(st == ROT_OK, "row %zu: status %d", i, st);
        /* conditioning of the rotation factor: s1 / (s2 + d s3) */
        double det = rot_mat3_det(&a);
        double gap = r[10] + (det < 0.0 ? -r[11] : r[11]);
        double cond = r[9] / gap;
        double e = t_mat_diff(&out, &ref) / (EPS * cond);
        ck_assert_msg(e <= 8.0, "row %zu: nearest rotation %.2f eps x cond %.3g", i, e, cond);
        worst = fmax(worst, e);
        /* a rotation to rounding, whatever the conditioning */
        ck_assert(orth_error(&out) <= 8 * EPS);
        ck_assert(fabs(rot_mat3_det(&out) - 1.0) <= 8 * EPS);
        /* aliasing out == m */
        rot_mat3 al = a;
        ck_assert_int_eq(rot_mat3_nearest_rotation(&al, &al), ROT_OK);
        ck_assert(memcmp(&al, &out, sizeof al) == 0);
    }
    ck_assert(seen[0] > 20 && seen[1] >= 3 && seen[2] == 1);
    report("rot_mat3_nearest_rotation (eps x cond)", worst, "eps");
    free(d);
}
END_TEST

START_TEST(test_svd_random)
{
    t_rng g = {17};
    static const double scales[] = {1.0, 1e-200, 1e200, 1e-300, 1e300, 1e-310};
    double worst = 0.0;
    for (size_t sc = 0; sc < sizeof scales / sizeof scales[0]; sc++) {
        for (int k = 0; k < 300; k++) {
            rot_mat3 a;
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    a.m[i][j] = t_rng_normal(&g) * scales[sc];
            if (k % 5 == 1) /* rank 2 by construction: row 2 = row 0 + row 1 */
                for (int j = 0; j < 3; j++)
                    a.m[2][j] = a.m[0][j] + a.m[1][j];
            if (k % 5 == 2) /* rank 1: outer product of small integers */
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++)
                        a.m[i][j] = (double)((i + 1) * (j - 1)) * scales[sc];
            if (k % 5 == 3) /* repeated singular values: a scaled rotation */
            {
                rot_quat q = t_rng_quat(&g);
                rot_quat_to_mat3(&q, &a);
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++)
                        a.m[i][j] *= 3.0 * scales[sc];
            }
            double e = check_svd(&a, "random", (size_t)k);
            worst = fmax(worst, e);
            if (k % 5 == 2) {
                rot_vec3 s;
                ck_assert_int_eq(rot_mat3_svd(&a, NULL, &s, NULL), ROT_OK);
                ck_assert(s.y <= 4 * EPS * s.x && s.z <= 4 * EPS * s.x);
                rot_mat3 out;
                fill_sentinel(&out);
                ck_assert_int_eq(rot_mat3_nearest_rotation(&a, &out), ROT_EDEGENERATE);
                ck_assert(is_sentinel_m(&out));
            }
            if (k % 5 == 3 && scales[sc] > 1e-300) { /* 1e-310: entries lose bits */
                rot_vec3 s;
                ck_assert_int_eq(rot_mat3_svd(&a, NULL, &s, NULL), ROT_OK);
                double s0 = 3.0 * scales[sc];
                ck_assert(fabs(s.x - s0) <= 8 * EPS * s0 && fabs(s.z - s0) <= 8 * EPS * s0);
                /* the nearest rotation of c R is R */
                rot_mat3 out, r = a;
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++)
                        r.m[i][j] /= 3.0 * scales[sc];
                ck_assert_int_eq(rot_mat3_nearest_rotation(&a, &out), ROT_OK);
                ck_assert(t_mat_diff(&out, &r) <= 16 * EPS);
            }
        }
    }
    report("rot_mat3_svd reconstruction, random scaled", worst, "eps");
}
END_TEST

/* Small integer matrices (entries -3..3) and power-of-two column scalings:
 * exactly orthogonal columns are common, and a convergence test tighter
 * than the rounding of the dot product never succeeded on some of them
 * (about 6 in 10^6 returned ROT_ENOCONV before the fix). */
START_TEST(test_svd_integer)
{
    t_rng g = {8};
    double worst = 0.0;
    for (int k = 0; k < 20000; k++) {
        rot_mat3 a;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                a.m[i][j] = (double)((int)(t_rng_next(&g) % 7) - 3);
        if (k % 2)
            for (int j = 0; j < 3; j++) {
                int e = (int)(t_rng_next(&g) % 60);
                for (int i = 0; i < 3; i++)
                    a.m[i][j] = ldexp(a.m[i][j], -e);
            }
        worst = fmax(worst, check_svd(&a, "integer", (size_t)k));
    }
    static const double fail[3][9] = {{-1, -1, 1, -2, 0, 1, 0, 1, -2},
                                      {2, 0, -1, -1, -1, 1, 0, -1, 2},
                                      {-3, -2, -3, -2, -2, 2, -1, 1, 3}};
    for (int k = 0; k < 3; k++) {
        rot_mat3 a;
        memcpy(a.m, fail[k], sizeof a.m);
        check_svd(&a, "regression", (size_t)k);
    }
    report("rot_mat3_svd reconstruction, integer", worst, "eps");
}
END_TEST

START_TEST(test_svd_special)
{
    rot_mat3 zero = {{{0}}}, u, v;
    rot_vec3 s;
    ck_assert_int_eq(rot_mat3_svd(&zero, &u, &s, &v), ROT_OK);
    ck_assert(s.x == 0.0 && s.y == 0.0 && s.z == 0.0);
    ck_assert(orth_error(&u) <= 4 * EPS && orth_error(&v) <= 4 * EPS);
    /* diagonal with mixed signs: exact singular values */
    rot_mat3 dg = {{{-2, 0, 0}, {0, 5, 0}, {0, 0, 0.5}}};
    ck_assert_int_eq(rot_mat3_svd(&dg, &u, &s, &v), ROT_OK);
    ck_assert(s.x == 5 && s.y == 2 && s.z == 0.5);
    /* subnormal entries */
    rot_mat3 sub = {{{3 * 0x1p-1074, 0, 0}, {0, 0x1p-1074, 0}, {0, 0, 2 * 0x1p-1074}}};
    ck_assert_int_eq(rot_mat3_svd(&sub, &u, &s, &v), ROT_OK);
    ck_assert(s.x == 3 * 0x1p-1074 && s.y == 2 * 0x1p-1074 && s.z == 0x1p-1074);
    /* the largest finite entries */
    rot_mat3 big = {{{DBL_MAX, 0, 0}, {0, DBL_MAX / 2, 0}, {0, 0, -DBL_MAX / 4}}};
    ck_assert_int_eq(rot_mat3_svd(&big, &u, &s, &v), ROT_OK);
    ck_assert(s.x == DBL_MAX && s.y == DBL_MAX / 2 && s.z == DBL_MAX / 4);
}
END_TEST

START_TEST(test_nearest_rotation_cases)
{
    rot_mat3 out, want;
    rot_mat3_identity(&want);
    /* diag(1, 1, -1) and diag(2, 1, -1): det < 0 with s2 = s3, not unique */
    rot_mat3 r1 = {{{1, 0, 0}, {0, 1, 0}, {0, 0, -1}}};
    rot_mat3 r2 = {{{2, 0, 0}, {0, 1, 0}, {0, 0, -1}}};
    rot_mat3 r3 = {{{3, 0, 0}, {0, 2, 0}, {0, 0, -1}}};
    fill_sentinel(&out);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&r1, &out), ROT_EDEGENERATE);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&r2, &out), ROT_EDEGENERATE);
    ck_assert(is_sentinel_m(&out));
    /* diag(3, 2, -1): unique, the identity */
    ck_assert_int_eq(rot_mat3_nearest_rotation(&r3, &out), ROT_OK);
    ck_assert(t_mat_diff(&out, &want) <= 4 * EPS);
    /* diag(1, 1, -(1 - 1e-6)): s2 - s3 = 1e-6 > 1e-12 s1, unique: I */
    rot_mat3 r4 = {{{1, 0, 0}, {0, 1, 0}, {0, 0, -(1 - 1e-6)}}};
    ck_assert_int_eq(rot_mat3_nearest_rotation(&r4, &out), ROT_OK);
    ck_assert(t_mat_diff(&out, &want) <= 1e-9);
    /* s2 - s3 below / above 1e-12 s1 with det < 0: the documented cut */
    rot_mat3 r5 = {{{1, 0, 0}, {0, 1, 0}, {0, 0, -(1 - 1e-13)}}};
    fill_sentinel(&out);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&r5, &out), ROT_EDEGENERATE);
    ck_assert(is_sentinel_m(&out));
    rot_mat3 r6 = {{{1, 0, 0}, {0, 1, 0}, {0, 0, -(1 - 1e-11)}}};
    ck_assert_int_eq(rot_mat3_nearest_rotation(&r6, &out), ROT_OK);
    ck_assert(t_mat_diff(&out, &want) <= 1e-4); /* conditioned like 1e11 */
    /* a rotation is its own nearest rotation */
    rot_quat q = {0.1, -0.7, 0.2, 0.5};
    rot_mat3 R;
    rot_quat_to_mat3(&q, &R);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&R, &out), ROT_OK);
    ck_assert(t_mat_diff(&out, &R) <= 4 * EPS);
    /* rank 2 (s3 = 0, s2 > 0) is still unique */
    rot_mat3 rk2 = {{{1, 0, 0}, {0, 2, 0}, {0, 0, 0}}};
    ck_assert_int_eq(rot_mat3_nearest_rotation(&rk2, &out), ROT_OK);
    ck_assert(t_mat_diff(&out, &want) <= 4 * EPS);
    /* rank 1 and 0 */
    rot_mat3 rk1 = {{{1, 0, 0}, {0, 0, 0}, {0, 0, 0}}}, zero = {{{0}}};
    fill_sentinel(&out);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&rk1, &out), ROT_EDEGENERATE);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&zero, &out), ROT_EDOM);
    ck_assert(is_sentinel_m(&out));
}
END_TEST

START_TEST(test_svd_errors)
{
    rot_mat3 a = {{{1, 2, 3}, {4, 5, 6}, {7, 8, 10}}}, u, v, out;
    rot_vec3 s = {SENT, SENT, SENT};
    fill_sentinel(&u);
    fill_sentinel(&v);
    fill_sentinel(&out);
    ck_assert_int_eq(rot_mat3_svd(NULL, &u, &s, &v), ROT_EINVAL);
    ck_assert_int_eq(rot_mat3_nearest_rotation(NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_mat3_nearest_rotation(&a, NULL), ROT_EINVAL);
    for (int k = 0; k < 9; k++) {
        rot_mat3 b = a;
        b.m[k / 3][k % 3] = k % 2 ? ROT_NAN : (double)INFINITY;
        ck_assert_int_eq(rot_mat3_svd(&b, &u, &s, &v), ROT_EDOM);
        ck_assert_int_eq(rot_mat3_nearest_rotation(&b, &out), ROT_EDOM);
    }
    ck_assert(is_sentinel_m(&u) && is_sentinel_m(&v) && is_sentinel_m(&out));
    ck_assert(s.x == SENT && s.y == SENT && s.z == SENT);
}
END_TEST

static Suite *svd_suite(void)
{
    Suite *s = suite_create("svd");
    ADD_CASE(s, test_svd_ref);
    ADD_CASE(s, test_nearest_rotation_ref);
    ADD_CASE(s, test_svd_random);
    ADD_CASE(s, test_svd_integer);
    ADD_CASE(s, test_svd_special);
    ADD_CASE(s, test_nearest_rotation_cases);
    ADD_CASE(s, test_svd_errors);
    return s;
}

int main(void)
{
    return t_run_suite(svd_suite());
}
