/* test_align.c -- Wahba's problem (rot_align_vectors) and Umeyama's
 * similarity (rot_align_umeyama).
 *
 * References: tests/data/align_vec_*.txt (scipy 1.10
 * Rotation.align_vectors, tests/gen_align_refs.py), tests/data/
 * align_ume_*.txt (an independent numpy transcription of Umeyama 1991 eq.
 * (34)-(42), same script), closed forms (exact recovery of a known R, c, t
 * from noiseless data; a single pair: the shortest rotation and
 * rssd = ||a| - |b||; planar mirror images: the rotation by pi that equals
 * the reflection on the plane), optimality against perturbed rotations,
 * and bad input with sentinels. */
#include "testutil.h"

#include "internal.h"

#include "testutil_case.h"

static rot_vec3 v3(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    return v;
}

/* Deterministic uniform [0, 1) (splitmix64). */
static uint64_t rng_state = 0x9e3779b97f4a7c15u;
static double urand(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1p-53;
}

static rot_vec3 rand_vec(double s)
{
    return v3(s * (2 * urand() - 1), s * (2 * urand() - 1), s * (2 * urand() - 1));
}

static rot_quat rand_quat(void)
{
    rot_quat q;
    ck_assert_int_eq(rot_quat_random(urand(), urand(), urand(), &q), ROT_OK);
    return q;
}

/* R(q) v written out (Rodrigues form of q v q*), independent of the
 * library's matrix path. */
static rot_vec3 qrot(rot_quat q, rot_vec3 v)
{
    rot_vec3 u = v3(q.x, q.y, q.z);
    rot_vec3 t = rot_i_scale(rot_i_cross(u, v), 2.0);
    return rot_i_add(rot_i_add(v, rot_i_scale(t, q.w)), rot_i_cross(u, t));
}

/* Angle between two unit quaternions' rotations. */
static double qangle(rot_quat a, rot_quat b)
{
    double d = fabs(a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w);
    rot_quat c = rot_i_qmul(rot_i_qconj(a), b);
    double s = sqrt(c.x * c.x + c.y * c.y + c.z * c.z);
    return 2.0 * atan2(s, d);
}

static double wahba_loss(const rot_vec3 *a, const rot_vec3 *b, const double *w, size_t n,
                         rot_quat q)
{
    double l = 0.0;
    for (size_t k = 0; k < n; k++) {
        rot_vec3 d = rot_i_sub(a[k], qrot(q, b[k]));
        l += (w ? w[k] : 1.0) * rot_i_dot3(d, d);
    }
    return 0.5 * l;
}

/* ---- Wahba against scipy ------------------------------------------------ */

START_TEST(test_vectors_match_scipy)
{
    size_t rin = 0, rout = 0;
    double *in = t_read_table(ROT_TEST_DATA "/align_vec_in.txt", 8, &rin);
    double *ref = t_read_table(ROT_TEST_DATA "/align_vec_out.txt", 15, &rout);
    ck_assert_ptr_nonnull(in);
    ck_assert_ptr_nonnull(ref);
    ck_assert_uint_ge(rout, 20);
    rot_vec3 *a = malloc(rin * sizeof *a), *b = malloc(rin * sizeof *b);
    double *w = malloc(rin * sizeof *w);
    ck_assert(a && b && w);
    size_t row = 0;
    for (size_t c = 0; c < rout; c++) {
        const double *r = ref + 15 * c;
        size_t n = 0;
        int null_w = 0;
        while (row < rin && in[8 * row] == r[0]) {
            const double *x = in + 8 * row;
            null_w = x[1] < 0.0;
            w[n] = x[1];
            a[n] = v3(x[2], x[3], x[4]);
            b[n] = v3(x[5], x[6], x[7]);
            n++;
            row++;
        }
        ck_assert_uint_ge(n, 2);
        rot_quat q;
        double rssd;
        rot_mat3 sens;
        ck_assert_int_eq(rot_align_vectors(a, b, null_w ? NULL : w, n, &q, &rssd, &sens), ROT_OK);
        rot_quat qs = rot_i_quat(r[1], r[2], r[3], r[4]);
        ck_assert_double_le(qangle(q, qs), 1e-12);
        ck_assert_double_ge(q.w, 0.0);
        /* scipy's rssd = sqrt(sum w (|a|^2 + |b|^2) - 2 tr S): an absolute
         * error of about sqrt(eps * that sum); ours is summed directly. */
        double tot = 0.0;
        for (size_t k = 0; k < n; k++)
            tot += (null_w ? 1.0 : w[k]) * (rot_i_dot3(a[k], a[k]) + rot_i_dot3(b[k], b[k]));
        ck_assert_double_le(fabs(rssd - r[5]), 1e-9 * r[5] + 3e-8 * sqrt(tot));
        /* the rssd is what it says: sqrt(2 L(R)) of the returned rotation */
        double l = wahba_loss(a, b, null_w ? NULL : w, n, q);
        ck_assert_double_le(fabs(rssd - sqrt(2.0 * l)), 1e-12 * sqrt(tot));
        double sn = 0.0;
        for (int i = 0; i < 9; i++)
            sn = fmax(sn, fabs(r[6 + i]));
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                ck_assert_double_le(fabs(sens.m[i][j] - r[6 + 3 * i + j]), 1e-10 * sn);
    }
    ck_assert_uint_eq(row, rin);
    free(a);
    free(b);
    free(w);
    free(in);
    free(ref);
}
END_TEST

/* ---- Wahba closed forms ----------------------------------------------------- */

START_TEST(test_vectors_exact_recovery)
{
    for (int trial = 0; trial < 200; trial++) {
        rot_quat r = rand_quat();
        size_t n = 2 + (size_t)(urand() * 20);
        rot_vec3 a[24], b[24];
        double w[24];
        for (size_t k = 0; k < n; k++) {
            b[k] = rand_vec(3.0);
            a[k] = qrot(r, b[k]);
            w[k] = 0.1 + urand();
        }
        rot_quat q;
        double rssd;
        ck_assert_int_eq(rot_align_vectors(a, b, w, n, &q, &rssd, NULL), ROT_OK);
        ck_assert_double_le(qangle(q, r), 1e-13);
        ck_assert_double_le(rssd, 1e-13);
        /* a common factor on the weights changes only rssd's scale; far
         * outside the usual range too */
        double w2[24];
        const double f[2] = {0x1p-1000, 0x1p1000};
        for (int i = 0; i < 2; i++) {
            for (size_t k = 0; k < n; k++)
                w2[k] = w[k] * f[i];
            rot_quat q2;
            ck_assert_int_eq(rot_align_vectors(a, b, w2, n, &q2, NULL, NULL), ROT_OK);
            ck_assert_double_le(qangle(q2, q), 1e-15);
        }
    }
}
END_TEST

START_TEST(test_vectors_optimal_and_reflection)
{
    /* b a generic set, a its mirror image plus noise: the best orthogonal
     * map is a reflection; the function gives the best ROTATION: no
     * perturbation of it lowers the loss. */
    for (int trial = 0; trial < 50; trial++) {
        rot_vec3 a[10], b[10];
        double w[10];
        rot_quat r = rand_quat();
        for (int k = 0; k < 10; k++) {
            b[k] = rand_vec(2.0);
            rot_vec3 m = qrot(r, b[k]);
            a[k] = rot_i_add(v3(m.x, m.y, -m.z), rand_vec(0.05));
            w[k] = 0.5 + urand();
        }
        rot_quat q;
        double rssd;
        ck_assert_int_eq(rot_align_vectors(a, b, w, 10, &q, &rssd, NULL), ROT_OK);
        double nq = sqrt(rot_i_qdot(q, q));
        ck_assert_double_le(fabs(nq - 1.0), 4e-16);
        double l0 = wahba_loss(a, b, w, 10, q);
        ck_assert_double_le(fabs(sqrt(2 * l0) - rssd), 1e-12 * (1 + rssd));
        for (int p = 0; p < 40; p++) {
            rot_vec3 d = rand_vec(p < 20 ? 1e-3 : 1.0);
            rot_quat qp = rot_i_qmul(q, rot_i_quat_exp(d));
            ck_assert_double_ge(wahba_loss(a, b, w, 10, qp), l0 * (1 - 1e-12));
        }
    }
}
END_TEST

START_TEST(test_vectors_one_pair_shortest)
{
    for (int trial = 0; trial < 200; trial++) {
        rot_vec3 a = rand_vec(2.0), b = rand_vec(0.5);
        double w = 0.3 + urand();
        rot_quat q, ref;
        double rssd;
        rot_mat3 sens;
        ck_assert_int_eq(rot_align_vectors(&a, &b, &w, 1, &q, &rssd, &sens), ROT_OK);
        ck_assert_int_eq(rot_quat_from_two_vectors(&b, &a, &ref), ROT_OK);
        /* shortest: the angle between a and b (closed form) */
        double na = rot_i_norm3(a), nb = rot_i_norm3(b);
        double theta = atan2(rot_i_norm3(rot_i_cross(a, b)), rot_i_dot3(a, b));
        /* the axis of a near-antiparallel pair is ill-conditioned: a
         * rounding d of the directions turns it by about d / (pi - theta)
         * (rot_quat_from_two_vectors' contract) */
        ck_assert_double_le(qangle(q, ref), 1e-14 + 4e-16 / (T_PI - theta));
        rot_quat id = ROT_QUAT_IDENTITY;
        ck_assert_double_le(fabs(qangle(q, id) - theta), 1e-14);
        /* rssd^2 = w (|a| - |b|)^2 */
        ck_assert_double_le(fabs(rssd - sqrt(w) * fabs(na - nb)), 1e-14 * (na + nb));
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                ck_assert(isinf(sens.m[i][j]) && sens.m[i][j] > 0);
    }
    /* a pair with a zero-weight second pair is still one pair */
    rot_vec3 a2[2] = {{0, 1, 0}, {5, 5, 5}}, b2[2] = {{1, 0, 0}, {1, 2, 3}};
    double w2[2] = {1.0, 0.0};
    rot_quat q;
    ck_assert_int_eq(rot_align_vectors(a2, b2, w2, 2, &q, NULL, NULL), ROT_OK);
    const double h = sqrt(0.5);
    rot_quat z90 = {0, 0, h, h};
    ck_assert_double_le(qangle(q, z90), 1e-15);
    /* antiparallel: rot_quat_from_two_vectors' documented axis, here the
     * rotation by pi about z */
    rot_vec3 ax = {-1, 0, 0}, bx = {1, 0, 0};
    ck_assert_int_eq(rot_align_vectors(&ax, &bx, NULL, 1, &q, NULL, NULL), ROT_OK);
    rot_quat zpi = {0, 0, 1, 0};
    ck_assert_double_le(qangle(q, zpi), 1e-15);
}
END_TEST

START_TEST(test_vectors_collinear)
{
    /* all a_i along u, all b_i along v (with signs): the shortest v -> u */
    rot_vec3 u = {1, 2, 2}, v = {0, 0, 3};
    rot_vec3 a[3], b[3];
    const double s[3] = {1.0, -2.0, 0.5};
    for (int k = 0; k < 3; k++) {
        a[k] = rot_i_scale(u, s[k]);
        b[k] = rot_i_scale(v, s[k] * 0.7);
    }
    rot_quat q, ref;
    double rssd;
    ck_assert_int_eq(rot_align_vectors(a, b, NULL, 3, &q, &rssd, NULL), ROT_OK);
    ck_assert_int_eq(rot_quat_from_two_vectors(&v, &u, &ref), ROT_OK);
    ck_assert_double_le(qangle(q, ref), 1e-14);
    double e = 0.0; /* sum (|a| - |b|)^2 with |u| = |v| = 3 */
    for (int k = 0; k < 3; k++)
        e += (3.0 * fabs(s[k]) * 0.3) * (3.0 * fabs(s[k]) * 0.3);
    ck_assert_double_le(fabs(rssd - sqrt(e)), 1e-14);
}
END_TEST

START_TEST(test_vectors_bad_input)
{
    rot_vec3 a[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    rot_vec3 b[3] = {{0, 1, 0}, {-1, 0, 0}, {0, 0, 1}};
    double w[3] = {1, 1, 1};
    const rot_quat qs = {7, 7, 7, 7};
    const double ds = 42.0;
    rot_mat3 ms;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            ms.m[i][j] = 9.0;
    rot_quat q = qs;
    double r = ds;
    rot_mat3 m = ms;
#define CHECK_UNTOUCHED()                                                                  \
    do {                                                                                   \
        ck_assert_mem_eq(&q, &qs, sizeof q);                                               \
        ck_assert_mem_eq(&r, &ds, sizeof r);                                               \
        ck_assert_mem_eq(&m, &ms, sizeof m);                                               \
    } while (0)
    ck_assert_int_eq(rot_align_vectors(NULL, b, w, 3, &q, &r, &m), ROT_EINVAL);
    ck_assert_int_eq(rot_align_vectors(a, NULL, w, 3, &q, &r, &m), ROT_EINVAL);
    ck_assert_int_eq(rot_align_vectors(a, b, w, 3, NULL, &r, &m), ROT_EINVAL);
    ck_assert_int_eq(rot_align_vectors(a, b, w, 0, &q, &r, &m), ROT_EINVAL);
    ck_assert_int_eq(rot_align_vectors(a, b, w, SIZE_MAX / 8, &q, &r, &m), ROT_EINVAL);
    CHECK_UNTOUCHED();
    rot_vec3 a2[3], b2[3];
    double w2[3];
    const double bad[3] = {ROT_NAN, (double)INFINITY, -(double)INFINITY};
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) {
            memcpy(a2, a, sizeof a2);
            memcpy(b2, b, sizeof b2);
            a2[k].y = bad[i];
            ck_assert_int_eq(rot_align_vectors(a2, b, w, 3, &q, &r, &m), ROT_EDOM);
            b2[k].z = bad[i];
            ck_assert_int_eq(rot_align_vectors(a, b2, w, 3, &q, &r, &m), ROT_EDOM);
            memcpy(w2, w, sizeof w2);
            w2[k] = bad[i];
            ck_assert_int_eq(rot_align_vectors(a, b, w2, 3, &q, &r, &m), ROT_EDOM);
            w2[k] = -1e-300;
            ck_assert_int_eq(rot_align_vectors(a, b, w2, 3, &q, &r, &m), ROT_EDOM);
        }
    double wz[3] = {0, 0, 0};
    ck_assert_int_eq(rot_align_vectors(a, b, wz, 3, &q, &r, &m), ROT_EDOM);
    CHECK_UNTOUCHED();
    /* all vectors zero: nothing to align */
    rot_vec3 z[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    ck_assert_int_eq(rot_align_vectors(z, b, w, 3, &q, &r, &m), ROT_EDEGENERATE);
    ck_assert_int_eq(rot_align_vectors(a, z, w, 3, &q, &r, &m), ROT_EDEGENERATE);
    /* the improper tie: a = diag(-1, 1, 1) b for b = e1, e2, e3 */
    rot_vec3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    rot_vec3 me[3] = {{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    ck_assert_int_eq(rot_align_vectors(me, e, NULL, 3, &q, &r, &m), ROT_EDEGENERATE);
    /* overflow of w a b^T */
    rot_vec3 big[3] = {{1e200, 0, 0}, {0, 1e200, 0}, {0, 0, 1e200}};
    ck_assert_int_eq(rot_align_vectors(big, big, NULL, 3, &q, &r, &m), ROT_ERANGE);
    CHECK_UNTOUCHED();
    /* caller data untouched */
    rot_vec3 ac[3], bc[3];
    memcpy(ac, a, sizeof ac);
    memcpy(bc, b, sizeof bc);
    ck_assert_int_eq(rot_align_vectors(a, b, w, 3, &q, &r, &m), ROT_OK);
    ck_assert_mem_eq(ac, a, sizeof ac);
    ck_assert_mem_eq(bc, b, sizeof bc);
    /* a = Rz(-90 deg) b exactly (Rz(-90) e2 = e1, Rz(-90) (-e1) = e2) */
    const double h = sqrt(0.5);
    rot_quat zm90 = {0, 0, -h, h};
    ck_assert_double_le(qangle(q, zm90), 1e-15);
    ck_assert_double_le(r, 1e-15);
#undef CHECK_UNTOUCHED
}
END_TEST

/* ---- Umeyama ---------------------------------------------------------------- */

START_TEST(test_umeyama_match_reference)
{
    size_t rin = 0, rout = 0;
    double *in = t_read_table(ROT_TEST_DATA "/align_ume_in.txt", 8, &rin);
    double *ref = t_read_table(ROT_TEST_DATA "/align_ume_out.txt", 12, &rout);
    ck_assert_ptr_nonnull(in);
    ck_assert_ptr_nonnull(ref);
    ck_assert_uint_ge(rout, 20);
    rot_vec3 *x = malloc(rin * sizeof *x), *y = malloc(rin * sizeof *y);
    double *w = malloc(rin * sizeof *w);
    ck_assert(x && y && w);
    size_t row = 0;
    for (size_t c = 0; c < rout; c++) {
        const double *r = ref + 12 * c;
        size_t n = 0;
        while (row < rin && in[8 * row] == r[0]) {
            const double *v = in + 8 * row;
            w[n] = v[1];
            x[n] = v3(v[2], v[3], v[4]);
            y[n] = v3(v[5], v[6], v[7]);
            n++;
            row++;
        }
        ck_assert_uint_ge(n, 3);
        rot_pose p;
        double s, rmsd;
        int ws = (int)r[1];
        ck_assert_int_eq(rot_align_umeyama(x, y, w, n, ws, &p, &s, &rmsd), ROT_OK);
        rot_quat qr = rot_i_quat(r[2], r[3], r[4], r[5]);
        ck_assert_double_le(qangle(p.q, qr), 1e-11);
        rot_vec3 tr = v3(r[6], r[7], r[8]);
        ck_assert_double_le(t_vec_diff(&p.t, &tr), 1e-10 * (1 + rot_i_norm3(tr)));
        ck_assert_double_le(fabs(s - r[9]), 1e-12 * r[9]);
        ck_assert_double_le(fabs(rmsd - r[10]), 1e-9 * r[10] + 1e-12);
    }
    ck_assert_uint_eq(row, rin);
    free(x);
    free(y);
    free(w);
    free(in);
    free(ref);
}
END_TEST

START_TEST(test_umeyama_exact_recovery)
{
    for (int trial = 0; trial < 200; trial++) {
        rot_quat r = rand_quat();
        double c = 0.2 + 5 * urand();
        rot_vec3 t = rand_vec(10.0);
        size_t n = 3 + (size_t)(urand() * 30);
        rot_vec3 x[40], y[40], y1[40];
        for (size_t k = 0; k < n; k++) {
            x[k] = rot_i_add(rand_vec(2.0), v3(3, -1, 2));
            y[k] = rot_i_add(rot_i_scale(qrot(r, x[k]), c), t);
            y1[k] = rot_i_add(qrot(r, x[k]), t);
        }
        rot_pose p;
        double s, rmsd;
        ck_assert_int_eq(rot_align_umeyama(x, y, NULL, n, 1, &p, &s, &rmsd), ROT_OK);
        ck_assert_double_le(qangle(p.q, r), 1e-12);
        ck_assert_double_le(fabs(s - c), 1e-13 * c);
        ck_assert_double_le(t_vec_diff(&p.t, &t), 1e-12 * (1 + c) * 10);
        ck_assert_double_le(rmsd, 1e-12 * (1 + c) * 10);
        /* rigid: c = 1 */
        ck_assert_int_eq(rot_align_umeyama(x, y1, NULL, n, 0, &p, &s, &rmsd), ROT_OK);
        ck_assert_double_le(qangle(p.q, r), 1e-12);
        ck_assert(s == 1.0);
        ck_assert_double_le(t_vec_diff(&p.t, &t), 1e-12 * 10);
        /* points of weight 0 change nothing */
        rot_vec3 xz[41], yz[41];
        double wz[41];
        memcpy(xz, x, n * sizeof *x);
        memcpy(yz, y1, n * sizeof *y1);
        for (size_t k = 0; k < n; k++)
            wz[k] = 1.0;
        xz[n] = v3(100, 200, -300);
        yz[n] = v3(-5, 0, 1e3);
        wz[n] = 0.0;
        rot_pose pz;
        ck_assert_int_eq(rot_align_umeyama(xz, yz, wz, n + 1, 0, &pz, NULL, NULL), ROT_OK);
        ck_assert_double_le(qangle(pz.q, p.q), 1e-14);
        ck_assert_double_le(t_vec_diff(&pz.t, &p.t), 1e-13 * 10);
    }
}
END_TEST

START_TEST(test_umeyama_reflection_corrected)
{
    /* planar x (z = 0) and y its mirror image in the x-z plane: on the plane
     * the reflection diag(1, -1, 1) equals the rotation by pi about x, which
     * is the exact answer (rmsd 0, det +1). */
    rot_vec3 x[6], y[6];
    for (int k = 0; k < 6; k++) {
        x[k] = v3(2 * urand() - 1, 2 * urand() - 1, 0.0);
        y[k] = v3(x[k].x + 1.0, -x[k].y - 2.0, 3.0);
    }
    rot_pose p;
    double s, rmsd;
    ck_assert_int_eq(rot_align_umeyama(x, y, NULL, 6, 1, &p, &s, &rmsd), ROT_OK);
    rot_quat xpi = {1, 0, 0, 0};
    ck_assert_double_le(qangle(p.q, xpi), 1e-14);
    ck_assert_double_le(fabs(s - 1.0), 1e-14);
    rot_vec3 t = {1, -2, 3};
    ck_assert_double_le(t_vec_diff(&p.t, &t), 1e-14);
    ck_assert_double_le(rmsd, 1e-14);
}
END_TEST

START_TEST(test_umeyama_degenerate_and_bad_input)
{
    rot_vec3 x[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    rot_vec3 y[4] = {{1, 1, 1}, {2, 1, 1}, {1, 2, 1}, {1, 1, 2}};
    double w[4] = {1, 1, 1, 1};
    rot_pose ps;
    memset(&ps, 0x5a, sizeof ps);
    const double ds = 42.0;
    rot_pose p = ps;
    double s = ds, r = ds;
#define CHECK_UNTOUCHED()                                                                  \
    do {                                                                                   \
        ck_assert_mem_eq(&p, &ps, sizeof p);                                               \
        ck_assert_mem_eq(&s, &ds, sizeof s);                                               \
        ck_assert_mem_eq(&r, &ds, sizeof r);                                               \
    } while (0)
    ck_assert_int_eq(rot_align_umeyama(NULL, y, w, 4, 1, &p, &s, &r), ROT_EINVAL);
    ck_assert_int_eq(rot_align_umeyama(x, NULL, w, 4, 1, &p, &s, &r), ROT_EINVAL);
    ck_assert_int_eq(rot_align_umeyama(x, y, w, 4, 1, NULL, &s, &r), ROT_EINVAL);
    ck_assert_int_eq(rot_align_umeyama(x, y, w, 0, 1, &p, &s, &r), ROT_EINVAL);
    ck_assert_int_eq(rot_align_umeyama(x, y, w, SIZE_MAX / 8, 1, &p, &s, &r), ROT_EINVAL);
    ck_assert_int_eq(rot_align_umeyama(x, y, w, 4, 2, &p, &s, &r), ROT_EINVAL);
    ck_assert_int_eq(rot_align_umeyama(x, y, w, 4, -1, &p, &s, &r), ROT_EINVAL);
    CHECK_UNTOUCHED();
    rot_vec3 xb[4];
    double wb[4];
    memcpy(xb, x, sizeof xb);
    xb[2].z = ROT_NAN;
    ck_assert_int_eq(rot_align_umeyama(xb, y, w, 4, 1, &p, &s, &r), ROT_EDOM);
    ck_assert_int_eq(rot_align_umeyama(x, xb, w, 4, 0, &p, &s, &r), ROT_EDOM);
    memcpy(wb, w, sizeof wb);
    wb[1] = -1.0;
    ck_assert_int_eq(rot_align_umeyama(x, y, wb, 4, 1, &p, &s, &r), ROT_EDOM);
    wb[1] = (double)INFINITY;
    ck_assert_int_eq(rot_align_umeyama(x, y, wb, 4, 1, &p, &s, &r), ROT_EDOM);
    double wz[4] = {0, 0, 0, 0};
    ck_assert_int_eq(rot_align_umeyama(x, y, wz, 4, 1, &p, &s, &r), ROT_EDOM);
    CHECK_UNTOUCHED();
    /* one point, two points, collinear points, all x equal: not unique */
    ck_assert_int_eq(rot_align_umeyama(x, y, w, 1, 1, &p, &s, &r), ROT_EDEGENERATE);
    ck_assert_int_eq(rot_align_umeyama(x, y, w, 2, 0, &p, &s, &r), ROT_EDEGENERATE);
    rot_vec3 xl[4] = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {-3, -3, -3}};
    rot_vec3 yl[4] = {{0, 0, 1}, {0, 0, 2}, {0, 0, 3}, {0, 0, -2}};
    ck_assert_int_eq(rot_align_umeyama(xl, yl, NULL, 4, 1, &p, &s, &r), ROT_EDEGENERATE);
    rot_vec3 xe[4] = {{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}};
    ck_assert_int_eq(rot_align_umeyama(xe, y, NULL, 4, 1, &p, &s, &r), ROT_EDEGENERATE);
    /* three points with weight, the fourth weight 0: still unique */
    double w3[4] = {1, 1, 1, 0};
    ck_assert_int_eq(rot_align_umeyama(x, y, w3, 4, 1, NULL, &s, &r), ROT_EINVAL);
    /* two with weight: degenerate */
    double w2[4] = {0, 1, 0, 1};
    ck_assert_int_eq(rot_align_umeyama(x, y, w2, 4, 1, &p, &s, &r), ROT_EDEGENERATE);
    /* the improper tie: y = diag(-1, 1, 1) x for the symmetric tetrahedron
     * corner set centred: s2 = s3 and det < 0 */
    rot_vec3 xt[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    rot_vec3 xs[6], ys[6];
    for (int k = 0; k < 3; k++) {
        xs[k] = xt[k];
        xs[k + 3] = rot_i_scale(xt[k], -1.0);
    }
    for (int k = 0; k < 6; k++)
        ys[k] = v3(-xs[k].x, xs[k].y, xs[k].z);
    ck_assert_int_eq(rot_align_umeyama(xs, ys, NULL, 6, 0, &p, &s, &r), ROT_EDEGENERATE);
    /* overflow */
    rot_vec3 big[4] = {{1e300, 0, 0}, {-1e300, 0, 0}, {0, 1e300, 0}, {0, 0, -1e300}};
    ck_assert_int_eq(rot_align_umeyama(big, big, NULL, 4, 1, &p, &s, &r), ROT_ERANGE);
    CHECK_UNTOUCHED();
    /* the unit-cube corner set: y = x + (1, 1, 1) */
    ck_assert_int_eq(rot_align_umeyama(x, y, w, 4, 1, &p, &s, &r), ROT_OK);
    rot_quat id = ROT_QUAT_IDENTITY;
    ck_assert_double_le(qangle(p.q, id), 1e-15);
    ck_assert_double_le(fabs(s - 1.0), 1e-15);
    rot_vec3 one = {1, 1, 1};
    ck_assert_double_le(t_vec_diff(&p.t, &one), 1e-15);
    ck_assert_double_le(r, 1e-15);
#undef CHECK_UNTOUCHED
}
END_TEST

static Suite *align_suite(void)
{
    Suite *s = suite_create("align");
    ADD_CASE(s, test_vectors_match_scipy);
    ADD_CASE(s, test_vectors_exact_recovery);
    ADD_CASE(s, test_vectors_optimal_and_reflection);
    ADD_CASE(s, test_vectors_one_pair_shortest);
    ADD_CASE(s, test_vectors_collinear);
    ADD_CASE(s, test_vectors_bad_input);
    ADD_CASE(s, test_umeyama_match_reference);
    ADD_CASE(s, test_umeyama_exact_recovery);
    ADD_CASE(s, test_umeyama_reflection_corrected);
    ADD_CASE(s, test_umeyama_degenerate_and_bad_input);
    return s;
}

int main(void)
{
    return t_run_suite(align_suite());
}
