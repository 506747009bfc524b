/*
 * test_euler.c -- Euler angles (src/euler.c), all 12 sequences, intrinsic
 * and extrinsic, against mpmath references cross-checked with
 * scipy.spatial.transform.Rotation (tests/gen_core_refs.py:
 * core_euler_from.txt, core_euler_to.txt); round trips for random q and at
 * and near gimbal lock (flag set, third angle 0, rotation reproduced).
 */
#include "testutil.h"
#include "testutil_case.h"
#include "internal.h"

#include <float.h>

#define EPS DBL_EPSILON
#define SENT 12345.678

static const char *seq_name[12] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX",
                                   "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"};

static inline int is_proper(int seq)
{
    return seq >= ROT_EULER_XYX;
}

static inline void report(const char *what, double err, const char *unit)
{
    printf("  max error %-40s %8.3f %s\n", what, err, unit);
}

/* Angle difference modulo 2 pi (pi and -pi are the same angle). */
static inline double adiff(double a, double b)
{
    return fabs(remainder(a - b, 2.0 * T_PI));
}

static void check_ranges(const double ang[3], int seq, const char *what)
{
    ck_assert_msg(ang[0] > -T_PI && ang[0] <= T_PI, "%s: a0 = %.17g", what, ang[0]);
    ck_assert_msg(ang[2] > -T_PI && ang[2] <= T_PI, "%s: a2 = %.17g", what, ang[2]);
    if (is_proper(seq))
        ck_assert_msg(ang[1] >= 0.0 && ang[1] <= T_PI, "%s: a1 = %.17g", what, ang[1]);
    else
        ck_assert_msg(ang[1] >= -T_PI / 2 && ang[1] <= T_PI / 2, "%s: a1 = %.17g", what, ang[1]);
}

START_TEST(test_from_euler_ref)
{
    size_t n;
    double *d = t_read_table(ROT_TEST_DATA "/core_euler_from.txt", 9, &n);
    ck_assert(d != NULL && n == 144);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + 9 * i;
        int seq = (int)r[0], frame = (int)r[1];
        rot_quat q = {SENT, SENT, SENT, SENT}, ref = {r[5], r[6], r[7], r[8]};
        ck_assert_int_eq(rot_quat_from_euler(r + 2, (rot_euler_seq)seq, (rot_euler_frame)frame, &q),
                         ROT_OK);
        double e = t_quat_diff(&q, &ref) / EPS;
        ck_assert_msg(e <= 4.0, "row %zu %s frame %d: from_euler %.2f eps", i, seq_name[seq],
                      frame, e);
        worst = fmax(worst, e);
        ck_assert(fabs(rot_quat_norm(&q) - 1.0) <= 4 * EPS);
    }
    report("rot_quat_from_euler (abs, |q| = 1)", worst, "eps");
    free(d);
}
END_TEST

START_TEST(test_to_euler_ref)
{
    size_t n;
    double *d = t_read_table(ROT_TEST_DATA "/core_euler_to.txt", 9, &n);
    ck_assert(d != NULL && n == 192);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + 9 * i;
        int seq = (int)r[0], frame = (int)r[1];
        rot_quat q = {r[2], r[3], r[4], r[5]};
        double ang[3], ref[3] = {r[6], r[7], r[8]};
        int lock = 7;
        ck_assert_int_eq(rot_quat_to_euler(&q, (rot_euler_seq)seq, (rot_euler_frame)frame, ang, &lock),
                         ROT_OK);
        ck_assert_int_eq(lock, 0); /* the references are >= 1e-2 from lock */
        check_ranges(ang, seq, seq_name[seq]);
        /* angles are as well conditioned as 1/sin(distance to lock) <=
         * 100 here; the measured error is in eps absolute */
        for (int k = 0; k < 3; k++) {
            double e = adiff(ang[k], ref[k]) / EPS;
            ck_assert_msg(e <= 8.0, "row %zu %s frame %d: a%d = %.17g ref %.17g (%.1f eps)", i,
                          seq_name[seq], frame, k, ang[k], ref[k], e);
            worst = fmax(worst, e);
        }
        /* non-unit q gives the same angles */
        rot_quat q2 = {q.x * 1e-200, q.y * 1e-200, q.z * 1e-200, q.w * 1e-200};
        rot_quat q3 = {-q.x * 3.0, -q.y * 3.0, -q.z * 3.0, -q.w * 3.0};
        double a2[3], a3[3];
        ck_assert_int_eq(rot_quat_to_euler(&q2, (rot_euler_seq)seq, (rot_euler_frame)frame, a2, NULL),
                         ROT_OK);
        ck_assert_int_eq(rot_quat_to_euler(&q3, (rot_euler_seq)seq, (rot_euler_frame)frame, a3, NULL),
                         ROT_OK);
        for (int k = 0; k < 3; k++)
            ck_assert(adiff(a2[k], ang[k]) <= 1e-13 && adiff(a3[k], ang[k]) <= 1e-13);
    }
    report("rot_quat_to_euler (abs)", worst, "eps");
    free(d);
}
END_TEST

/* q -> angles -> q for random q, every sequence and frame. */
START_TEST(test_round_trip_random)
{
    t_rng g = {23};
    double worst = 0.0;
    for (int seq = 0; seq < 12; seq++) {
        for (int frame = 0; frame < 2; frame++) {
            for (int k = 0; k < 300; k++) {
                rot_quat q = t_rng_quat(&g), q2;
                double ang[3];
                int lock = 7;
                ck_assert_int_eq(rot_quat_to_euler(&q, (rot_euler_seq)seq, (rot_euler_frame)frame,
                                                   ang, &lock),
                                 ROT_OK);
                check_ranges(ang, seq, seq_name[seq]);
                double sing = is_proper(seq) ? fmin(ang[1], T_PI - ang[1])
                                             : T_PI / 2 - fabs(ang[1]);
                ck_assert_int_eq(lock, sing <= 1e-7);
                ck_assert_int_eq(rot_quat_from_euler(ang, (rot_euler_seq)seq, (rot_euler_frame)frame,
                                                     &q2),
                                 ROT_OK);
                double e = t_quat_diff(&q, &q2) / EPS;
                ck_assert_msg(e <= 8.0, "%s frame %d: round trip %.2f eps", seq_name[seq], frame, e);
                worst = fmax(worst, e);
            }
        }
    }
    report("q -> euler -> q, random", worst, "eps");
}
END_TEST

/* Gimbal lock: middle angle exactly at its singular value, and 1e-9 from
 * it (inside the documented 1e-7 band): flag set, angles[2] = 0, the
 * rotation reproduced (exactly at lock to rounding; within the band to
 * about the distance from the lock, the price of setting angles[2] = 0). */
START_TEST(test_gimbal_lock)
{
    t_rng g = {29};
    double worst = 0.0;
    for (int seq = 0; seq < 12; seq++) {
        double locks[2] = {is_proper(seq) ? 0.0 : -T_PI / 2, is_proper(seq) ? T_PI : T_PI / 2};
        for (int frame = 0; frame < 2; frame++) {
            for (int l = 0; l < 2; l++) {
                static const double offs[] = {0.0, 1e-9, -1e-9, 5e-8};
                for (size_t o = 0; o < sizeof offs / sizeof offs[0]; o++) {
                    double off = offs[o];
                    /* keep the middle angle inside its range */
                    if ((is_proper(seq) && ((l == 0 && off < 0) || (l == 1 && off > 0))) ||
                        (!is_proper(seq) && ((l == 0 && off < 0) || (l == 1 && off > 0))))
                        off = -off;
                    for (int k = 0; k < 20; k++) {
                        double in[3] = {(2 * t_rng_uniform(&g) - 1) * T_PI, locks[l] + off,
                                        (2 * t_rng_uniform(&g) - 1) * T_PI};
                        rot_quat q, q2;
                        ck_assert_int_eq(rot_quat_from_euler(in, (rot_euler_seq)seq,
                                                             (rot_euler_frame)frame, &q),
                                         ROT_OK);
                        double ang[3] = {SENT, SENT, SENT};
                        int lock = 7;
                        ck_assert_int_eq(rot_quat_to_euler(&q, (rot_euler_seq)seq,
                                                           (rot_euler_frame)frame, ang, &lock),
                                         ROT_OK);
                        ck_assert_msg(lock == 1, "%s frame %d lock %d off %g: flag %d", seq_name[seq],
                                      frame, l, off, lock);
                        ck_assert(ang[2] == 0.0);
                        check_ranges(ang, seq, "lock");
                        ck_assert_msg(fabs(ang[1] - in[1]) <= 1e-7 + 1e-15, "%s: middle %.17g vs %.17g",
                                      seq_name[seq], ang[1], in[1]);
                        ck_assert_int_eq(rot_quat_from_euler(ang, (rot_euler_seq)seq,
                                                             (rot_euler_frame)frame, &q2),
                                         ROT_OK);
                        double e = t_quat_diff(&q, &q2);
                        ck_assert_msg(e <= fabs(off) + 8 * EPS,
                                      "%s frame %d lock %d off %g: rotation lost by %.3g",
                                      seq_name[seq], frame, l, off, e);
                        if (off == 0.0)
                            worst = fmax(worst, e / EPS);
                        /* NULL flag pointer is allowed */
                        double a2[3];
                        ck_assert_int_eq(rot_quat_to_euler(&q, (rot_euler_seq)seq,
                                                           (rot_euler_frame)frame, a2, NULL),
                                         ROT_OK);
                        ck_assert(a2[0] == ang[0] && a2[1] == ang[1] && a2[2] == ang[2]);
                    }
                }
            }
            /* away from lock (1e-6 > 1e-7): no flag, full accuracy */
            for (int l = 0; l < 2; l++) {
                double in[3] = {0.7, locks[l] + (l == 0 ? 1e-6 : -1e-6), -2.1};
                rot_quat q, q2;
                ck_assert_int_eq(rot_quat_from_euler(in, (rot_euler_seq)seq, (rot_euler_frame)frame,
                                                     &q),
                                 ROT_OK);
                double ang[3];
                int lock = 7;
                ck_assert_int_eq(rot_quat_to_euler(&q, (rot_euler_seq)seq, (rot_euler_frame)frame,
                                                   ang, &lock),
                                 ROT_OK);
                ck_assert_int_eq(lock, 0);
                ck_assert_int_eq(rot_quat_from_euler(ang, (rot_euler_seq)seq,
                                                     (rot_euler_frame)frame, &q2),
                                 ROT_OK);
                ck_assert(t_quat_diff(&q, &q2) <= 8 * EPS);
                /* the outer angles are conditioned like 1/1e-6 */
                ck_assert(adiff(ang[0], in[0]) <= 1e-8 && adiff(ang[2], in[2]) <= 1e-8);
            }
        }
    }
    report("round trip at exact gimbal lock", worst, "eps");
}
END_TEST

/* Intrinsic ZYX (a, b, c) = extrinsic XYZ (c, b, a), as the header says;
 * and single-axis closed forms. */
START_TEST(test_conventions)
{
    double a[3] = {0.3, -0.4, 1.2}, r[3] = {1.2, -0.4, 0.3};
    rot_quat qi, qe;
    ck_assert_int_eq(rot_quat_from_euler(a, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, &qi), ROT_OK);
    ck_assert_int_eq(rot_quat_from_euler(r, ROT_EULER_XYZ, ROT_EULER_EXTRINSIC, &qe), ROT_OK);
    ck_assert(t_quat_diff(&qi, &qe) <= 2 * EPS);
    /* intrinsic R = R1(a0) R2(a1) R3(a2): compose the axis rotations */
    rot_vec3 x = {1, 0, 0}, y = {0, 1, 0}, z = {0, 0, 1};
    rot_quat qz, qy, qx, t, w;
    rot_quat_from_axis_angle(&z, a[0], &qz);
    rot_quat_from_axis_angle(&y, a[1], &qy);
    rot_quat_from_axis_angle(&x, a[2], &qx);
    rot_quat_mul(&qz, &qy, &t);
    rot_quat_mul(&t, &qx, &w);
    ck_assert(t_quat_diff(&qi, &w) <= 2 * EPS);
    /* a single angle about the first axis */
    double one[3] = {0.9, 0.0, 0.0}, ang[3];
    ck_assert_int_eq(rot_quat_from_euler(one, ROT_EULER_YXZ, ROT_EULER_EXTRINSIC, &w), ROT_OK);
    ck_assert(w.x == 0.0 && w.z == 0.0 && w.y == sin(0.45) && w.w == cos(0.45));
    int lock;
    ck_assert_int_eq(rot_quat_to_euler(&w, ROT_EULER_YXZ, ROT_EULER_EXTRINSIC, ang, &lock), ROT_OK);
    ck_assert(lock == 0 && fabs(ang[0] - 0.9) <= 2 * EPS && fabs(ang[1]) <= 2 * EPS &&
              fabs(ang[2]) <= 2 * EPS);
    /* outer angles of exactly pi come out as +pi (the range is (-pi, pi]) */
    rot_quat xpi = {1, 0, 0, 0}, zpi = {0, 0, 1, 0};
    for (int frame = 0; frame < 2; frame++) {
        ck_assert_int_eq(rot_quat_to_euler(&xpi, ROT_EULER_XYZ, (rot_euler_frame)frame, ang, &lock),
                         ROT_OK);
        ck_assert(lock == 0 && ang[0] == T_PI && fabs(ang[1]) <= 2 * EPS && fabs(ang[2]) <= 2 * EPS);
        ck_assert_int_eq(rot_quat_to_euler(&zpi, ROT_EULER_XYZ, (rot_euler_frame)frame, ang, &lock),
                         ROT_OK);
        ck_assert(lock == 0 && fabs(ang[0]) <= 2 * EPS && fabs(ang[1]) <= 2 * EPS && ang[2] == T_PI);
    }
    /* the identity in a proper sequence is a lock (middle angle 0) */
    rot_quat id = {0, 0, 0, 1};
    ck_assert_int_eq(rot_quat_to_euler(&id, ROT_EULER_ZXZ, ROT_EULER_INTRINSIC, ang, &lock), ROT_OK);
    ck_assert(lock == 1 && ang[0] == 0.0 && ang[1] == 0.0 && ang[2] == 0.0);
}
END_TEST

START_TEST(test_euler_errors)
{
    double ang[3] = {0.1, 0.2, 0.3}, out[3] = {SENT, SENT, SENT};
    rot_quat q = {0.1, 0.2, 0.3, 0.9}, o = {SENT, SENT, SENT, SENT};
    int lock = 7;
    static const int bad_seq[] = {-1, 12, 100};
    static const int bad_frame[] = {-1, 2, 7};
    for (int k = 0; k < 3; k++) {
        ck_assert_int_eq(rot_quat_from_euler(ang, (rot_euler_seq)bad_seq[k], ROT_EULER_INTRINSIC, &o),
                         ROT_EINVAL);
        ck_assert_int_eq(rot_quat_from_euler(ang, ROT_EULER_XYZ, (rot_euler_frame)bad_frame[k], &o),
                         ROT_EINVAL);
        ck_assert_int_eq(rot_quat_to_euler(&q, (rot_euler_seq)bad_seq[k], ROT_EULER_EXTRINSIC, out,
                                           &lock),
                         ROT_EINVAL);
        ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_ZYZ, (rot_euler_frame)bad_frame[k], out,
                                           &lock),
                         ROT_EINVAL);
    }
    ck_assert_int_eq(rot_quat_from_euler(NULL, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_euler(ang, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_euler(NULL, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, out, &lock),
                     ROT_EINVAL);
    ck_assert_int_eq(rot_quat_to_euler(&q, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, NULL, &lock),
                     ROT_EINVAL);
    for (int k = 0; k < 3; k++) {
        double b[3] = {0.1, 0.2, 0.3};
        b[k] = k == 1 ? (double)INFINITY : ROT_NAN;
        ck_assert_int_eq(rot_quat_from_euler(b, ROT_EULER_XZX, ROT_EULER_EXTRINSIC, &o), ROT_EDOM);
    }
    rot_quat zero = {0, 0, 0, 0}, nanq = {ROT_NAN, 0, 0, 1}, infq = {0, 0, (double)INFINITY, 1};
    ck_assert_int_eq(rot_quat_to_euler(&zero, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, out, &lock), ROT_EDOM);
    ck_assert_int_eq(rot_quat_to_euler(&nanq, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, out, &lock), ROT_EDOM);
    ck_assert_int_eq(rot_quat_to_euler(&infq, ROT_EULER_XYZ, ROT_EULER_INTRINSIC, out, &lock), ROT_EDOM);
    ck_assert(o.x == SENT && o.y == SENT && o.z == SENT && o.w == SENT);
    ck_assert(out[0] == SENT && out[1] == SENT && out[2] == SENT && lock == 7);
}
END_TEST

static Suite *euler_suite(void)
{
    Suite *s = suite_create("euler");
    ADD_CASE(s, test_from_euler_ref);
    ADD_CASE(s, test_to_euler_ref);
    ADD_CASE(s, test_round_trip_random);
    ADD_CASE(s, test_gimbal_lock);
    ADD_CASE(s, test_conventions);
    ADD_CASE(s, test_euler_errors);
    return s;
}

int main(void)
{
    return t_run_suite(euler_suite());
}
