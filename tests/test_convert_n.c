/*
 * test_convert_n.c -- the batch conversions of src/convert_n.c: every
 * element bit for bit the per-element public function's result (random
 * rotations plus hard cases: identity, tiny and near-pi angles, angles past
 * pi, non-unit, zero, NaN, Inf, huge and tiny scales), aliasing where the
 * header allows it, n = 0, NULL arrays, and rot_quat_from_mat3_n's refusal
 * (first bad index, outputs untouched: sentinels).
 */
#include "testutil.h"
#include "testutil_case.h"

#include <float.h>
#include <string.h>

#define N 64
#define SENT 12345.678

/* N quaternions: random ones and hard cases (rows 0..13). */
static void make_quats(rot_quat *q)
{
    t_rng r = {42};
    for (int i = 0; i < N; i++)
        q[i] = t_rng_quat(&r);
    double h = sqrt(0.5);
    rot_quat hard[] = {
        {0, 0, 0, 1},         {0, 0, 0, -1},     {1e-12, 0, 0, 1}, {1, 0, 0, 0},
        {h, h, 0, 1e-17},     {3, 4, 0, 12},     {0, 0, 0, 0},     {(double)NAN, 0, 0, 1},
        {(double)INFINITY, 0, 0, 1},  {1e300, 1e300, 0, 1e300}, {1e-300, 0, 0, 1e-300},
        {-0.5, 0.5, -0.5, -0.5}, {4e-320, 0, 0, 0}, {0, -1, 0, 1e-9}};
    memcpy(q, hard, sizeof hard);
}

static void make_vecs(rot_vec3 *v)
{
    t_rng r = {7};
    for (int i = 0; i < N; i++) {
        v[i].x = 2.0 * t_rng_normal(&r);
        v[i].y = 2.0 * t_rng_normal(&r);
        v[i].z = 2.0 * t_rng_normal(&r);
    }
    rot_vec3 hard[] = {{0, 0, 0}, {1e-300, 0, 0}, {1e-9, -1e-9, 0}, {T_PI, 0, 0},
                       {0, 0, -T_PI}, {4.0, 3.0, 0}, {(double)NAN, 0, 0}, {0, (double)INFINITY, 0},
                       {1e8, 0, 0}, {0, 0, 2 * T_PI}};
    memcpy(v, hard, sizeof hard);
}

START_TEST(test_rotvec_bits)
{
    rot_vec3 v[N], back[N], one3;
    rot_quat q[N], out[N], one;
    make_vecs(v);
    ck_assert_int_eq(rot_quat_from_rotvec_n(v, N, out), ROT_OK);
    for (int i = 0; i < N; i++) {
        rot_quat_from_rotvec(&v[i], &one);
        ck_assert_msg(memcmp(&one, &out[i], sizeof one) == 0, "from_rotvec element %d", i);
    }
    make_quats(q);
    ck_assert_int_eq(rot_quat_to_rotvec_n(q, N, back), ROT_OK);
    for (int i = 0; i < N; i++) {
        rot_quat_to_rotvec(&q[i], &one3);
        ck_assert_msg(memcmp(&one3, &back[i], sizeof one3) == 0, "to_rotvec element %d", i);
    }
    /* an independent check of one value: Exp(pi/2 z) = (0, 0, sin(pi/4), cos(pi/4)) */
    rot_vec3 z = {0, 0, T_PI / 2};
    ck_assert_int_eq(rot_quat_from_rotvec_n(&z, 1, out), ROT_OK);
    ck_assert(fabs(out[0].z - sqrt(0.5)) < 2 * DBL_EPSILON && fabs(out[0].w - sqrt(0.5)) < 2 * DBL_EPSILON);
}
END_TEST

START_TEST(test_mat3_bits)
{
    rot_quat q[N], back[N], one;
    rot_mat3 m[N], m1;
    make_quats(q);
    ck_assert_int_eq(rot_quat_to_mat3_n(q, N, m), ROT_OK);
    for (int i = 0; i < N; i++) {
        rot_quat_to_mat3(&q[i], &m1);
        ck_assert_msg(memcmp(&m1, &m[i], sizeof m1) == 0, "to_mat3 element %d", i);
    }
    /* from_mat3 on the valid matrices only (rows 6, 7, 8, 12 are not rotations) */
    rot_mat3 good[N];
    size_t k = 0;
    for (int i = 0; i < N; i++)
        if (rot_quat_from_mat3(&m[i], &one) == ROT_OK)
            good[k++] = m[i];
    ck_assert_uint_ge(k, N - 4);
    size_t bad = 777;
    ck_assert_int_eq(rot_quat_from_mat3_n(good, k, back, &bad), ROT_OK);
    ck_assert_uint_eq(bad, 777); /* untouched on success */
    for (size_t i = 0; i < k; i++) {
        ck_assert_int_eq(rot_quat_from_mat3(&good[i], &one), ROT_OK);
        ck_assert_msg(memcmp(&one, &back[i], sizeof one) == 0, "from_mat3 element %zu", i);
    }
}
END_TEST

START_TEST(test_from_mat3_refuses)
{
    rot_quat q[N], out[N];
    rot_mat3 m[N];
    t_rng r = {3};
    for (int i = 0; i < N; i++)
        q[i] = t_rng_quat(&r);
    ck_assert_int_eq(rot_quat_to_mat3_n(q, N, m), ROT_OK);
    for (int i = 0; i < N; i++)
        out[i].x = out[i].y = out[i].z = out[i].w = SENT;
    m[40].m[1][1] = (double)NAN;
    m[50].m[0][0] *= 1.01; /* not orthogonal within 1e-6 */
    size_t bad = 777;
    ck_assert_int_eq(rot_quat_from_mat3_n(m, N, out, &bad), ROT_EDOM);
    ck_assert_uint_eq(bad, 40);
    for (int i = 0; i < N; i++)
        ck_assert(out[i].x == SENT && out[i].y == SENT && out[i].z == SENT && out[i].w == SENT);
    /* a reflection (det -1) is refused too; NULL bad_index is allowed */
    m[40] = m[41];
    for (int j = 0; j < 3; j++)
        m[50].m[2][j] = -m[51].m[2][j], m[50].m[0][j] = m[51].m[0][j],
        m[50].m[1][j] = m[51].m[1][j];
    ck_assert_int_eq(rot_quat_from_mat3_n(m, N, out, &bad), ROT_EDOM);
    ck_assert_uint_eq(bad, 50);
    ck_assert_int_eq(rot_quat_from_mat3_n(m, N, out, NULL), ROT_EDOM);
    ck_assert(out[0].x == SENT);
}
END_TEST

START_TEST(test_mul_rotate_bits_and_alias)
{
    rot_quat a[N], b[N], out[N], one, al[N];
    rot_vec3 v[N], vo[N], v1;
    make_quats(a);
    t_rng r = {9};
    for (int i = 0; i < N; i++)
        b[N - 1 - i] = a[i], v[i].x = t_rng_normal(&r), v[i].y = t_rng_normal(&r),
        v[i].z = t_rng_normal(&r);
    b[3] = (rot_quat){0.1, 0.2, 0.3, 0.4};
    ck_assert_int_eq(rot_quat_mul_n(a, b, N, out), ROT_OK);
    for (int i = 0; i < N; i++) {
        rot_quat_mul(&a[i], &b[i], &one);
        ck_assert_msg(memcmp(&one, &out[i], sizeof one) == 0, "mul element %d", i);
    }
    memcpy(al, a, sizeof a);
    ck_assert_int_eq(rot_quat_mul_n(al, b, N, al), ROT_OK); /* out = a */
    ck_assert(memcmp(al, out, sizeof out) == 0);
    memcpy(al, b, sizeof b);
    ck_assert_int_eq(rot_quat_mul_n(a, al, N, al), ROT_OK); /* out = b */
    ck_assert(memcmp(al, out, sizeof out) == 0);
    ck_assert_int_eq(rot_quat_rotate_n(a, v, N, vo), ROT_OK);
    for (int i = 0; i < N; i++) {
        rot_quat_rotate(&a[i], &v[i], &v1);
        ck_assert_msg(memcmp(&v1, &vo[i], sizeof v1) == 0, "rotate element %d", i);
    }
    ck_assert_int_eq(rot_quat_rotate_n(a, v, N, v), ROT_OK); /* out = v */
    ck_assert(memcmp(v, vo, sizeof vo) == 0);
    /* independent value: Rz(90) x = y */
    rot_quat qz = {0, 0, sqrt(0.5), sqrt(0.5)};
    rot_vec3 ex = {1, 0, 0};
    ck_assert_int_eq(rot_quat_rotate_n(&qz, &ex, 1, &v1), ROT_OK);
    ck_assert(fabs(v1.x) < 4 * DBL_EPSILON && fabs(v1.y - 1) < 4 * DBL_EPSILON);
}
END_TEST

START_TEST(test_null_and_empty)
{
    rot_quat q[2] = {{0, 0, 0, 1}, {0, 0, 0, 1}}, o[2];
    rot_vec3 v[2] = {{0, 0, 0}, {0, 0, 0}}, vo[2];
    rot_mat3 m[2];
    o[0].x = SENT;
    vo[0].x = SENT;
    m[0].m[0][0] = SENT;
    size_t bad = 777;
    /* n = 0: a no-op, NULL allowed */
    ck_assert_int_eq(rot_quat_from_rotvec_n(NULL, 0, NULL), ROT_OK);
    ck_assert_int_eq(rot_quat_to_rotvec_n(NULL, 0, NULL), ROT_OK);
    ck_assert_int_eq(rot_quat_to_mat3_n(NULL, 0, NULL), ROT_OK);
    ck_assert_int_eq(rot_quat_from_mat3_n(NULL, 0, NULL, NULL), ROT_OK);
    ck_assert_int_eq(rot_quat_mul_n(NULL, NULL, 0, NULL), ROT_OK);
    ck_assert_int_eq(rot_quat_rotate_n(NULL, NULL, 0, NULL), ROT_OK);
    /* NULL with n > 0: ROT_EINVAL, nothing written */
    ck_assert_int_eq(rot_quat_from_rotvec_n(NULL, 2, o), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_rotvec_n(v, 2, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_rotvec_n(NULL, 2, vo), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_rotvec_n(q, 2, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_mat3_n(NULL, 2, m), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_mat3_n(q, 2, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_mat3_n(NULL, 2, o, &bad), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_mat3_n(m, 2, NULL, &bad), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_mul_n(NULL, q, 2, o), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_mul_n(q, NULL, 2, o), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_mul_n(q, q, 2, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_rotate_n(NULL, v, 2, vo), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_rotate_n(q, NULL, 2, vo), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_rotate_n(q, v, 2, NULL), ROT_EINVAL);
    ck_assert(o[0].x == SENT && vo[0].x == SENT && m[0].m[0][0] == SENT && bad == 777);
}
END_TEST

static Suite *convert_n_suite(void)
{
    Suite *s = suite_create("convert_n");
    ADD_CASE(s, test_rotvec_bits);
    ADD_CASE(s, test_mat3_bits);
    ADD_CASE(s, test_from_mat3_refuses);
    ADD_CASE(s, test_mul_rotate_bits_and_alias);
    ADD_CASE(s, test_null_and_empty);
    return s;
}

int main(void)
{
    return t_run_suite(convert_n_suite());
}
