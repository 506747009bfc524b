/* test_se3.c -- the rot_pose type, 4x4 matrices, SE(3) exp/log and screw
 * interpolation.
 *
 * References: tests/data/se3_exp_refs.txt (mpmath matrix exponential of the
 * 4x4 twist at 60 digits, tests/gen_se3_refs.py), closed forms (pure
 * translation, helical motion about a fixed axis), and the 4x4 matrix
 * product written out here. */
#include "testutil.h"

#include "internal.h"

#include "testutil_case.h"

#define EPS 2.220446049250313e-16

static rot_pose mkpose(rot_quat q, rot_vec3 t)
{
    rot_pose p = {q, t};
    return p;
}

static rot_vec3 v3(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    return v;
}

static rot_quat quat_aa(rot_vec3 axis, double angle)
{
    rot_quat q;
    ck_assert_int_eq(rot_quat_from_axis_angle(&axis, angle, &q), ROT_OK);
    return q;
}

static rot_vec3 rand_vec(t_rng *r, double scale)
{
    return v3(scale * (2 * t_rng_uniform(r) - 1), scale * (2 * t_rng_uniform(r) - 1),
              scale * (2 * t_rng_uniform(r) - 1));
}

static rot_vec3 rand_axis(t_rng *r)
{
    rot_vec3 a;
    do {
        a = v3(t_rng_normal(r), t_rng_normal(r), t_rng_normal(r));
    } while (t_vnorm(&a) < 1e-3);
    double n = t_vnorm(&a);
    return v3(a.x / n, a.y / n, a.z / n);
}

/* Pose difference: rotation angle and translation distance. */
static double pose_rot_err(const rot_pose *a, const rot_pose *b)
{
    return rot_quat_distance(&a->q, &b->q);
}

static double pose_trans_err(const rot_pose *a, const rot_pose *b)
{
    return t_vec_diff(&a->t, &b->t);
}

static void mat4_mul(const rot_mat4 *a, const rot_mat4 *b, rot_mat4 *out)
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0;
            for (int k = 0; k < 4; k++)
                s += a->m[i][k] * b->m[k][j];
            out->m[i][j] = s;
        }
}

static double mat4_diff(const rot_mat4 *a, const rot_mat4 *b)
{
    double d = 0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            d = fmax(d, fabs(a->m[i][j] - b->m[i][j]));
    return d;
}

/* ---- reference table ---------------------------------------------------- */

typedef struct se3_ref {
    rot_twist xi;
    rot_quat q;
    rot_mat3 r;
    rot_vec3 t;
} se3_ref;

static se3_ref *load_refs(size_t *n)
{
    size_t rows = 0;
    double *d = t_read_table(ROT_TEST_DATA "/se3_exp_refs.txt", 22, &rows);
    ck_assert_ptr_nonnull(d);
    ck_assert_uint_ge(rows, 15);
    se3_ref *r = calloc(rows, sizeof *r);
    ck_assert_ptr_nonnull(r);
    for (size_t i = 0; i < rows; i++) {
        const double *x = d + 22 * i;
        r[i].xi.rho = v3(x[0], x[1], x[2]);
        r[i].xi.phi = v3(x[3], x[4], x[5]);
        r[i].q = rot_i_quat(x[6], x[7], x[8], x[9]);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                r[i].r.m[a][b] = x[10 + 3 * a + b];
        r[i].t = v3(x[19], x[20], x[21]);
    }
    free(d);
    *n = rows;
    return r;
}

START_TEST(test_exp_matches_mpmath)
{
    size_t n;
    se3_ref *ref = load_refs(&n);
    for (size_t i = 0; i < n; i++) {
        rot_pose p;
        ck_assert_int_eq(rot_se3_exp(&ref[i].xi, &p), ROT_OK);
        double dq = t_quat_diff(&p.q, &ref[i].q);
        ck_assert_msg(dq <= 4 * EPS, "case %zu: quaternion off by %g", i, dq);
        rot_mat3 r;
        rot_quat_to_mat3(&p.q, &r);
        double dr = t_mat_diff(&r, &ref[i].r);
        ck_assert_msg(dr <= 8 * EPS, "case %zu: matrix off by %g", i, dr);
        double scale = fmax(1.0, t_vnorm(&ref[i].xi.rho));
        double dt = t_vec_diff(&p.t, &ref[i].t);
        ck_assert_msg(dt <= 8 * EPS * scale, "case %zu: translation off by %g (scale %g)", i,
                      dt, scale);
    }
    free(ref);
}
END_TEST

START_TEST(test_log_matches_mpmath)
{
    size_t n;
    se3_ref *ref = load_refs(&n);
    int checked = 0;
    for (size_t i = 0; i < n; i++) {
        /* angles past pi (the reference w < 0; one case exceeds pi by 1e-16
         * only): the log is the other twist */
        if (ref[i].q.w < 0.0)
            continue;
        rot_pose p = mkpose(ref[i].q, ref[i].t);
        rot_twist xi;
        ck_assert_int_eq(rot_se3_log(&p, &xi), ROT_OK);
        double scale = fmax(1.0, t_vnorm(&ref[i].xi.rho));
        double dphi = t_vec_diff(&xi.phi, &ref[i].xi.phi);
        double drho = t_vec_diff(&xi.rho, &ref[i].xi.rho);
        ck_assert_msg(dphi <= 8 * EPS, "case %zu: phi off by %g", i, dphi);
        ck_assert_msg(drho <= 16 * EPS * scale, "case %zu: rho off by %g", i, drho);
        checked++;
    }
    ck_assert_int_ge(checked, 15);
    free(ref);
}
END_TEST

/* exp(log T) = T at rotation angles 0, 1e-9, pi - 1e-9 and exactly pi
 * (quaternion with w = 0), over random axes and translations. */
START_TEST(test_exp_log_roundtrip_hard_angles)
{
    t_rng rng = {11};
    const double angles[] = {0.0, 1e-9, T_PI - 1e-9, T_PI};
    for (size_t a = 0; a < 4; a++)
        for (int k = 0; k < 50; k++) {
            rot_vec3 axis = rand_axis(&rng);
            rot_quat q;
            if (a == 3) /* exactly pi: w = 0 exactly */
                q = rot_i_quat(axis.x, axis.y, axis.z, 0.0);
            else
                q = quat_aa(axis, angles[a]);
            if (k % 2)
                q = rot_i_qneg(q);
            rot_pose p = mkpose(q, rand_vec(&rng, 5.0));
            rot_twist xi;
            ck_assert_int_eq(rot_se3_log(&p, &xi), ROT_OK);
            double th = t_vnorm(&xi.phi);
            ck_assert_msg(fabs(th - angles[a]) <= 4 * EPS * fmax(1.0, angles[a]),
                          "angle %g: |phi| = %.17g", angles[a], th);
            rot_pose back;
            ck_assert_int_eq(rot_se3_exp(&xi, &back), ROT_OK);
            double dq = t_quat_diff(&back.q, &p.q);
            double dt = pose_trans_err(&back, &p);
            ck_assert_msg(dq <= 4 * EPS, "angle %g: q off by %g", angles[a], dq);
            ck_assert_msg(dt <= 32 * EPS, "angle %g: t off by %g", angles[a], dt);
        }
}
END_TEST

START_TEST(test_log_exp_roundtrip_random)
{
    t_rng rng = {12};
    for (int k = 0; k < 500; k++) {
        rot_vec3 axis = rand_axis(&rng);
        double th = T_PI * t_rng_uniform(&rng) * 0.999;
        rot_twist xi = {rand_vec(&rng, 3.0), rot_i_scale(axis, th)};
        rot_pose p;
        ck_assert_int_eq(rot_se3_exp(&xi, &p), ROT_OK);
        rot_twist back;
        ck_assert_int_eq(rot_se3_log(&p, &back), ROT_OK);
        ck_assert_double_le(t_vec_diff(&back.phi, &xi.phi), 1e-14);
        /* V^-1 amplifies by at most pi/2 near pi. */
        ck_assert_double_le(t_vec_diff(&back.rho, &xi.rho), 3e-14);
    }
}
END_TEST

/* A pure translation: phi = 0 and rho = t bit for bit, whatever the sign
 * or scale of the identity quaternion; and exp of (t, 0) gives t back
 * bit for bit. */
START_TEST(test_pure_translation_exact)
{
    t_rng rng = {13};
    const rot_quat ids[] = {{0, 0, 0, 1}, {0, 0, 0, -1}, {0, 0, 0, 2.5}, {-0.0, 0, 0, 1}};
    for (size_t i = 0; i < 4; i++)
        for (int k = 0; k < 20; k++) {
            rot_vec3 t = rand_vec(&rng, 1e3);
            if (k == 0)
                t = v3(1e-300, -3e200, 0.1);
            rot_pose p = mkpose(ids[i], t);
            rot_twist xi;
            ck_assert_int_eq(rot_se3_log(&p, &xi), ROT_OK);
            ck_assert(xi.phi.x == 0.0 && xi.phi.y == 0.0 && xi.phi.z == 0.0);
            ck_assert(xi.rho.x == t.x && xi.rho.y == t.y && xi.rho.z == t.z);
            rot_pose e;
            ck_assert_int_eq(rot_se3_exp(&xi, &e), ROT_OK);
            ck_assert(e.t.x == t.x && e.t.y == t.y && e.t.z == t.z);
            ck_assert(e.q.x == 0.0 && e.q.y == 0.0 && e.q.z == 0.0 && e.q.w == 1.0);
        }
}
END_TEST

START_TEST(test_exp_log_bad_input)
{
    rot_twist xi = {{1, 2, 3}, {0.1, 0.2, 0.3}};
    rot_pose sentinel = {{9, 9, 9, 9}, {9, 9, 9}}, p = sentinel;
    ck_assert_int_eq(rot_se3_exp(NULL, &p), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_exp(&xi, NULL), ROT_EINVAL);
    double bad[] = {ROT_NAN, (double)INFINITY, -(double)INFINITY};
    for (int b = 0; b < 3; b++)
        for (int c = 0; c < 6; c++) {
            rot_twist x = xi;
            double *f = c < 3 ? &x.rho.x : &x.phi.x;
            f[c % 3] = bad[b];
            ck_assert_int_eq(rot_se3_exp(&x, &p), ROT_EDOM);
            ck_assert_mem_eq(&p, &sentinel, sizeof p);
        }
    rot_twist tsent = {{7, 7, 7}, {7, 7, 7}}, out = tsent;
    rot_pose good = {{0, 0, 0, 1}, {1, 2, 3}};
    ck_assert_int_eq(rot_se3_log(NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_log(&good, NULL), ROT_EINVAL);
    rot_pose zero = {{0, 0, 0, 0}, {1, 2, 3}};
    ck_assert_int_eq(rot_se3_log(&zero, &out), ROT_EDOM);
    for (int b = 0; b < 3; b++)
        for (int c = 0; c < 7; c++) {
            rot_pose x = good;
            if (c < 4)
                (&x.q.x)[c] = bad[b];
            else
                (&x.t.x)[c - 4] = bad[b];
            ck_assert_int_eq(rot_se3_log(&x, &out), ROT_EDOM);
        }
    ck_assert_mem_eq(&out, &tsent, sizeof out);
}
END_TEST

/* ---- group operations against 4x4 matrix products ---------------------- */

START_TEST(test_compose_inverse_apply)
{
    t_rng rng = {21};
    for (int k = 0; k < 200; k++) {
        rot_pose a = mkpose(t_rng_quat(&rng), rand_vec(&rng, 4.0));
        rot_pose b = mkpose(t_rng_quat(&rng), rand_vec(&rng, 4.0));
        rot_mat4 ma, mb, mab, mc;
        rot_pose_to_mat4(&a, &ma);
        rot_pose_to_mat4(&b, &mb);
        mat4_mul(&ma, &mb, &mab);
        rot_pose c;
        rot_pose_compose(&a, &b, &c);
        rot_pose_to_mat4(&c, &mc);
        ck_assert_double_le(mat4_diff(&mc, &mab), 1e-14);
        /* aliasing */
        rot_pose a2 = a;
        rot_pose_compose(&a2, &b, &a2);
        ck_assert_mem_eq(&a2, &c, sizeof c);

        rot_pose ai, id;
        rot_pose_inverse(&a, &ai);
        rot_pose_compose(&ai, &a, &id);
        ck_assert_double_le(fabs(fabs(id.q.w) - 1.0), 4 * EPS);
        ck_assert_double_le(t_vnorm(&id.t), 1e-14);
        rot_pose_compose(&a, &ai, &id);
        ck_assert_double_le(t_vnorm(&id.t), 1e-14);

        rot_vec3 x = rand_vec(&rng, 3.0), y, ym;
        rot_pose_apply(&a, &x, &y);
        double hx[4] = {x.x, x.y, x.z, 1.0};
        double *yy = &ym.x;
        for (int i = 0; i < 3; i++)
            yy[i] = ma.m[i][0] * hx[0] + ma.m[i][1] * hx[1] + ma.m[i][2] * hx[2] + ma.m[i][3];
        ck_assert_double_le(t_vec_diff(&y, &ym), 1e-14);
        rot_pose_apply(&a, &x, &x);
        ck_assert_mem_eq(&x, &y, sizeof x);
    }
    /* NULL pointers: the void functions do nothing */
    rot_pose a = {{0, 0, 0, 1}, {1, 2, 3}};
    rot_vec3 x = {1, 1, 1};
    rot_mat4 m4;
    rot_pose_identity(NULL);
    rot_pose_compose(NULL, &a, &a);
    rot_pose_compose(&a, NULL, &a);
    rot_pose_compose(&a, &a, NULL);
    rot_pose_inverse(NULL, &a);
    rot_pose_inverse(&a, NULL);
    rot_pose_apply(NULL, &x, &x);
    rot_pose_apply(&a, NULL, &x);
    rot_pose_apply(&a, &x, NULL);
    rot_pose_to_mat4(NULL, &m4);
    rot_pose_to_mat4(&a, NULL);
    ck_assert(a.t.x == 1 && a.t.y == 2 && a.t.z == 3 && a.q.w == 1 && x.x == 1);
    rot_pose i;
    rot_pose_identity(&i);
    ck_assert(i.q.x == 0 && i.q.y == 0 && i.q.z == 0 && i.q.w == 1 && i.t.x == 0 &&
              i.t.y == 0 && i.t.z == 0);
}
END_TEST

START_TEST(test_mat4_roundtrip)
{
    t_rng rng = {22};
    for (int k = 0; k < 200; k++) {
        rot_pose a = mkpose(t_rng_quat(&rng), rand_vec(&rng, 10.0));
        if (k == 0)
            a.q = rot_i_quat(1, 0, 0, 0); /* pi about x */
        rot_mat4 m;
        rot_pose_to_mat4(&a, &m);
        ck_assert(m.m[3][0] == 0 && m.m[3][1] == 0 && m.m[3][2] == 0 && m.m[3][3] == 1);
        rot_pose b;
        ck_assert_int_eq(rot_pose_from_mat4(&m, &b), ROT_OK);
        ck_assert_double_le(t_quat_diff(&a.q, &b.q), 4 * EPS);
        ck_assert(b.q.w >= 0.0);
        ck_assert_mem_eq(&b.t, &a.t, sizeof b.t);
    }
}
END_TEST

START_TEST(test_mat4_refused)
{
    rot_pose a = mkpose(quat_aa(v3(1, 2, 3), 0.7), v3(1, -2, 3));
    rot_mat4 good;
    rot_pose_to_mat4(&a, &good);
    rot_pose sentinel = {{5, 5, 5, 5}, {5, 5, 5}}, out = sentinel;
    ck_assert_int_eq(rot_pose_from_mat4(NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_from_mat4(&good, NULL), ROT_EINVAL);
    rot_mat4 m;
    /* last row not 0 0 0 1 */
    for (int j = 0; j < 4; j++) {
        m = good;
        m.m[3][j] += (j == 3) ? 1.0 : 1e-12;
        ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_EDOM);
    }
    /* uniform scale, non-uniform scale, shear, reflection, NaN, Inf */
    m = good;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m.m[i][j] *= 1.01;
    ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_EDOM);
    m = good;
    for (int i = 0; i < 3; i++)
        m.m[i][0] *= 2.0;
    ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_EDOM);
    m = good;
    m.m[0][1] += 0.1;
    ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_EDOM);
    m = good;
    for (int j = 0; j < 3; j++)
        m.m[2][j] = -m.m[2][j];
    ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_EDOM);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            m = good;
            m.m[i][j] = (i + j) % 2 ? ROT_NAN : (double)INFINITY;
            ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_EDOM);
        }
    memset(&m, 0, sizeof m);
    m.m[3][3] = 1.0;
    ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_EDOM);
    ck_assert_mem_eq(&out, &sentinel, sizeof out);
    /* the tolerance: a drift of 1e-9 is accepted */
    m = good;
    m.m[0][0] += 1e-9;
    ck_assert_int_eq(rot_pose_from_mat4(&m, &out), ROT_OK);
}
END_TEST

/* ---- screw interpolation ------------------------------------------------ */

/* The helical motion H(s): rotation by s*theta about the line through c
 * with direction u, plus translation s*d along u:
 * x -> c + R(s theta u)(x - c) + s d u (a closed form). */
static rot_pose helix(rot_vec3 u, rot_vec3 c, double theta, double d, double s)
{
    rot_quat q = quat_aa(u, s * theta);
    rot_vec3 rc;
    rot_quat_rotate(&q, &c, &rc);
    rot_vec3 t = rot_i_add(rot_i_sub(c, rc), rot_i_scale(u, s * d));
    return mkpose(q, t);
}

START_TEST(test_screw_closed_form_helix)
{
    t_rng rng = {31};
    for (int k = 0; k < 100; k++) {
        rot_vec3 u = rand_axis(&rng), c = rand_vec(&rng, 3.0);
        double theta = (k == 0 ? 3.1 : 3.0 * t_rng_uniform(&rng));
        double d = 2.0 * t_rng_uniform(&rng) - 1.0;
        rot_pose a0 = mkpose(t_rng_quat(&rng), rand_vec(&rng, 2.0));
        rot_pose h1 = helix(u, c, theta, d, 1.0), b;
        rot_pose_compose(&h1, &a0, &b);
        const double ss[] = {0.0, 0.1, 0.25, 0.5, 0.9, 1.0, -0.5, 1.5};
        for (size_t i = 0; i < 8; i++) {
            rot_pose hs = helix(u, c, theta, d, ss[i]), want, got;
            rot_pose_compose(&hs, &a0, &want);
            ck_assert_int_eq(rot_pose_interpolate_screw(&a0, &b, ss[i], &got), ROT_OK);
            ck_assert_double_le(pose_rot_err(&got, &want), 1e-14);
            ck_assert_double_le(pose_trans_err(&got, &want), 1e-13);
        }
    }
}
END_TEST

START_TEST(test_screw_endpoints_and_invariance)
{
    t_rng rng = {32};
    for (int k = 0; k < 100; k++) {
        rot_pose a = mkpose(t_rng_quat(&rng), rand_vec(&rng, 2.0));
        rot_pose b = mkpose(t_rng_quat(&rng), rand_vec(&rng, 2.0));
        rot_pose out;
        ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, 0.0, &out), ROT_OK);
        ck_assert_mem_eq(&out, &a, sizeof a);
        ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, 1.0, &out), ROT_OK);
        ck_assert_mem_eq(&out.t, &b.t, sizeof b.t);
        double sg = rot_quat_dot(&a.q, &b.q) < 0 ? -1.0 : 1.0;
        ck_assert(out.q.x == sg * b.q.x && out.q.y == sg * b.q.y && out.q.z == sg * b.q.z &&
                  out.q.w == sg * b.q.w);
        /* continuity at s -> 1 (same sign as the value at 1) */
        rot_pose near1;
        ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, 1.0 - 1e-12, &near1), ROT_OK);
        ck_assert_double_le(t_quat_diff(&near1.q, &out.q), 1e-11);
        ck_assert_double_le(fabs(near1.q.w - out.q.w), 1e-11);
        /* frame invariance: G a K and G b K interpolate to G T(s) K */
        rot_pose g = mkpose(t_rng_quat(&rng), rand_vec(&rng, 5.0));
        rot_pose kk = mkpose(t_rng_quat(&rng), rand_vec(&rng, 5.0));
        rot_pose ga, gb, tmp;
        rot_pose_compose(&g, &a, &tmp);
        rot_pose_compose(&tmp, &kk, &ga);
        rot_pose_compose(&g, &b, &tmp);
        rot_pose_compose(&tmp, &kk, &gb);
        double s = t_rng_uniform(&rng);
        rot_pose ts, gts, want;
        ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, s, &ts), ROT_OK);
        rot_pose_compose(&g, &ts, &tmp);
        rot_pose_compose(&tmp, &kk, &want);
        ck_assert_int_eq(rot_pose_interpolate_screw(&ga, &gb, s, &gts), ROT_OK);
        ck_assert_double_le(pose_rot_err(&gts, &want), 1e-13);
        ck_assert_double_le(pose_trans_err(&gts, &want), 1e-12);
    }
}
END_TEST

START_TEST(test_screw_bad_input)
{
    rot_pose a = {{0, 0, 0, 1}, {0, 0, 0}}, b = {{0, 0, 1, 0}, {1, 0, 0}};
    rot_pose sentinel = {{3, 3, 3, 3}, {3, 3, 3}}, out = sentinel;
    ck_assert_int_eq(rot_pose_interpolate_screw(NULL, &b, 0.5, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, NULL, 0.5, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, 0.5, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, ROT_NAN, &out), ROT_EDOM);
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, (double)INFINITY, &out), ROT_EDOM);
    rot_pose z = {{0, 0, 0, 0}, {1, 0, 0}};
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &z, 0.5, &out), ROT_EDOM);
    ck_assert_int_eq(rot_pose_interpolate_screw(&z, &b, 0.0, &out), ROT_EDOM);
    rot_pose nt = b;
    nt.t.y = ROT_NAN;
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &nt, 0.5, &out), ROT_EDOM);
    ck_assert_mem_eq(&out, &sentinel, sizeof out);
    /* exactly pi apart: a finite answer on the documented tie-break */
    ck_assert_int_eq(rot_pose_interpolate_screw(&a, &b, 0.5, &out), ROT_OK);
    ck_assert(rot_i_isfinite_quat(&out.q) && rot_i_isfinite_vec3(&out.t));
    ck_assert_double_le(fabs(rot_quat_distance(&out.q, &a.q) - T_PI / 2), 1e-15);
}
END_TEST

static Suite *se3_suite(void)
{
    Suite *s = suite_create("se3");
    ADD_CASE(s, test_exp_matches_mpmath);
    ADD_CASE(s, test_log_matches_mpmath);
    ADD_CASE(s, test_exp_log_roundtrip_hard_angles);
    ADD_CASE(s, test_log_exp_roundtrip_random);
    ADD_CASE(s, test_pure_translation_exact);
    ADD_CASE(s, test_exp_log_bad_input);
    ADD_CASE(s, test_compose_inverse_apply);
    ADD_CASE(s, test_mat4_roundtrip);
    ADD_CASE(s, test_mat4_refused);
    ADD_CASE(s, test_screw_closed_form_helix);
    ADD_CASE(s, test_screw_endpoints_and_invariance);
    ADD_CASE(s, test_screw_bad_input);
    return s;
}

int main(void)
{
    return t_run_suite(se3_suite());
}
