/*
 * test_rotation_tools.c -- ROT_PI, ROT_QUAT_IDENTITY, rot_quat_from_two_vectors,
 * rot_quat_pow, rot_quat_swing_twist, rot_nlerp, rot_quat_random,
 * rot_quat_integrate and rot_quat_integrate2 (src/rotation_tools.c).
 *
 * References, independent of src/: closed forms (elementary rotations,
 * half-angle identities |f + g| = 2 cos(theta/2), |f - g| = 2 sin(theta/2)),
 * double-double transcriptions (tests/testutil_ext.h) for residuals, the
 * Shoemake formula and a Hamilton product written here, an RK4 integration
 * of dq/dt = q (omega, 0)/2 written here, the closed-form body rate of
 * q(t) = Exp(a t z) Exp(b t x), and values of the nlerp error bound computed
 * with mpmath (40 digits). Bad input: status codes and sentinel outputs.
 */
#include <float.h>

#include "contract_util.h"
#include "testutil.h"
#include "testutil_case.h"
#include "testutil_ext.h"

#define EPS DBL_EPSILON

/* ---- helpers written here (not from src/) ---------------------------------- */

static rot_quat h_mul(rot_quat a, rot_quat b)
{
    return Q(a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
             a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
             a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
             a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z);
}

static rot_quat h_conj(rot_quat q)
{
    return Q(-q.x, -q.y, -q.z, q.w);
}

/* rotation by angle about the unit axis n */
static rot_quat h_axang(rot_vec3 n, double angle)
{
    double s = sin(0.5 * angle);
    return Q(s * n.x, s * n.y, s * n.z, cos(0.5 * angle));
}

static rot_quat h_exp(rot_vec3 v)
{
    double th = t_vnorm(&v);
    if (th == 0.0)
        return Q(0.0, 0.0, 0.0, 1.0);
    return h_axang(V(v.x / th, v.y / th, v.z / th), th);
}

static double h_qnorm(rot_quat q)
{
    return sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
}

/* max component difference, NOT up to sign */
static double h_qdiff_signed(rot_quat a, rot_quat b)
{
    return fmax(fmax(fabs(a.x - b.x), fabs(a.y - b.y)), fmax(fabs(a.z - b.z), fabs(a.w - b.w)));
}

/* angle between rotations a and b (any norm), 2 atan2(|vec|, |w|) of a^* b */
static double h_dist(rot_quat a, rot_quat b)
{
    rot_quat d = h_mul(h_conj(a), b);
    return 2.0 * atan2(sqrt(d.x * d.x + d.y * d.y + d.z * d.z), fabs(d.w));
}

static rot_vec3 h_unit(rot_vec3 v)
{
    double n = t_vnorm(&v);
    return V(v.x / n, v.y / n, v.z / n);
}

static rot_vec3 h_cross(rot_vec3 a, rot_vec3 b)
{
    return V(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

static double h_dot(rot_vec3 a, rot_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

/* a unit vector perpendicular to unit v */
static rot_vec3 h_perp(rot_vec3 v)
{
    rot_vec3 e = fabs(v.x) < 0.5 ? V(1, 0, 0) : V(0, 1, 0);
    return h_unit(h_cross(v, e));
}

static rot_vec3 rand_unit(t_rng *r)
{
    for (;;) {
        rot_vec3 v = V(t_rng_normal(r), t_rng_normal(r), t_rng_normal(r));
        if (t_vnorm(&v) > 1e-3)
            return h_unit(v);
    }
}

/* double-double helpers for the residual of from_two_vectors */
static void dd_unit3(rot_vec3 v, dd u[3])
{
    double m = fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
    int e;
    (void)frexp(m, &e);
    dd c[3] = {dd_d(ldexp(v.x, -e)), dd_d(ldexp(v.y, -e)), dd_d(ldexp(v.z, -e))};
    dd n = dd_sqrt(dd_add(dd_add(dd_sqr(c[0]), dd_sqr(c[1])), dd_sqr(c[2])));
    for (int i = 0; i < 3; i++)
        u[i] = dd_div(c[i], n);
}

/* R(q) f in dd for the double q (normalised in dd): the matrix
 * (w^2 - |v|^2) f + 2 (v.f) v + 2 w (v x f) over |q|^2 */
static void dd_rotate(rot_quat q, const dd f[3], dd out[3])
{
    dd v[3] = {dd_d(q.x), dd_d(q.y), dd_d(q.z)}, w = dd_d(q.w);
    dd vv = dd_add(dd_add(dd_sqr(v[0]), dd_sqr(v[1])), dd_sqr(v[2]));
    dd n2 = dd_add(vv, dd_sqr(w));
    dd vf = dd_add(dd_add(dd_mul(v[0], f[0]), dd_mul(v[1], f[1])), dd_mul(v[2], f[2]));
    dd c[3] = {dd_sub(dd_mul(v[1], f[2]), dd_mul(v[2], f[1])),
               dd_sub(dd_mul(v[2], f[0]), dd_mul(v[0], f[2])),
               dd_sub(dd_mul(v[0], f[1]), dd_mul(v[1], f[0]))};
    dd a = dd_sub(dd_sqr(w), vv);
    for (int i = 0; i < 3; i++) {
        dd r = dd_add(dd_add(dd_mul(a, f[i]), dd_muld(dd_mul(vf, v[i]), 2.0)),
                      dd_muld(dd_mul(w, c[i]), 2.0));
        out[i] = dd_div(r, n2);
    }
}

/* ---- constants ------------------------------------------------------------ */

START_TEST(test_constants)
{
    ck_assert(ROT_PI == 4.0 * atan(1.0));
    ck_assert(ROT_PI == acos(-1.0));
    rot_quat id = ROT_QUAT_IDENTITY, ref;
    rot_quat_identity(&ref);
    ck_assert(memcmp(&id, &ref, sizeof id) == 0);
    ck_assert(id.x == 0.0 && id.y == 0.0 && id.z == 0.0 && id.w == 1.0);
    /* the scalar-first habit: {1, 0, 0, 0} is Rx(pi), not the identity */
    rot_quat rxpi = {1.0, 0.0, 0.0, 0.0};
    rot_mat3 m;
    rot_quat_to_mat3(&rxpi, &m);
    ck_assert(m.m[0][0] == 1.0 && m.m[1][1] == -1.0 && m.m[2][2] == -1.0);
    rot_vec3 y = V(0, 1, 0), o;
    rot_quat_rotate(&rxpi, &y, &o);
    ck_assert(fabs(o.y + 1.0) <= EPS && fabs(o.x) <= EPS && fabs(o.z) <= EPS);
}
END_TEST

/* ---- rot_quat_from_two_vectors -------------------------------------------- */

START_TEST(test_two_vectors_closed_forms)
{
    rot_quat q;
    rot_vec3 a, b;
    /* x to y: 90 degrees about z */
    a = V(1, 0, 0), b = V(0, 1, 0);
    ck_assert_int_eq(rot_quat_from_two_vectors(&a, &b, &q), ROT_OK);
    ck_assert(h_qdiff_signed(q, Q(0, 0, sqrt(0.5), sqrt(0.5))) <= 2 * EPS);
    /* parallel, any lengths: exactly the identity */
    a = V(1, 2, 3), b = V(ldexp(1, -990), ldexp(2, -990), ldexp(3, -990));
    ck_assert_int_eq(rot_quat_from_two_vectors(&a, &b, &q), ROT_OK);
    ck_assert(q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 1.0);
    /* antiparallel: pi about f x e_k, e_k the axis of the smallest |f_i| */
    struct { rot_vec3 a, b; rot_quat want; } ap[] = {
        {{1, 0, 0}, {-1, 0, 0}, {0, 0, 1, 0}},      /* ties y, z: y; x cross y = z */
        {{0, 0, 5}, {0, 0, -2}, {0, 1, 0, 0}},      /* ties x, y: x; z cross x = y */
        {{0, 3, 0}, {0, -1e300, 0}, {0, 0, -1, 0}}, /* x; y cross x = -z */
        {{0, 0, 1e-310}, {0, 0, -7}, {0, 1, 0, 0}}, /* subnormal length */
    };
    for (size_t k = 0; k < sizeof ap / sizeof ap[0]; k++) {
        ck_assert_int_eq(rot_quat_from_two_vectors(&ap[k].a, &ap[k].b, &q), ROT_OK);
        ck_assert_msg(memcmp(&q, &ap[k].want, sizeof q) == 0, "antiparallel case %zu", k);
    }
    /* a general antiparallel pair (exact in double: scaled by a power of 2) */
    a = V(1, 2, 3), b = V(-2, -4, -6);
    ck_assert_int_eq(rot_quat_from_two_vectors(&a, &b, &q), ROT_OK);
    rot_vec3 n = h_unit(V(0, 3, -2)); /* f x e_x with f along (1, 2, 3) */
    ck_assert(q.w == 0.0);
    ck_assert(t_vec_diff(&(rot_vec3){q.x, q.y, q.z}, &n) <= 2 * EPS);
    /* tiny angles, exact inputs: relative accuracy */
    a = V(1, 0, 0), b = V(1, 1e-200, 0);
    ck_assert_int_eq(rot_quat_from_two_vectors(&a, &b, &q), ROT_OK);
    ck_assert(q.x == 0.0 && q.y == 0.0 && q.w == 1.0);
    ck_assert(t_relerr(q.z, 5e-201, 0.0) <= 2 * EPS);
    b = V(1, 1e-12, 0); /* theta = atan(1e-12), q.z = sin(theta/2) */
    ck_assert_int_eq(rot_quat_from_two_vectors(&a, &b, &q), ROT_OK);
    ck_assert(t_relerr(q.z, sin(0.5 * atan(1e-12)), 0.0) <= 4 * EPS);
    /* within a hair of pi: (0, 0, cos(d/2), sin(d/2)) for theta = pi - d;
     * |f + g|^2 underflows here, |f + g| does not */
    a = V(1, 0, 0), b = V(-1, 1e-200, 0);
    ck_assert_int_eq(rot_quat_from_two_vectors(&a, &b, &q), ROT_OK);
    ck_assert(q.x == 0.0 && q.y == 0.0 && q.z == 1.0);
    ck_assert(t_relerr(q.w, 5e-201, 0.0) <= 4 * EPS);
    b = V(-1, 1e-6, 0); /* theta = pi - atan(1e-6) */
    ck_assert_int_eq(rot_quat_from_two_vectors(&a, &b, &q), ROT_OK);
    double d = atan(1e-6);
    ck_assert(t_relerr(q.w, sin(0.5 * d), 0.0) <= 8 * EPS);
    ck_assert(fabs(q.z - cos(0.5 * d)) <= 2 * EPS);
    /* huge and subnormal lengths: 45 degrees about z */
    a = V(DBL_MAX, DBL_MAX, 0), b = V(0, 1e-310, 0);
    ck_assert_int_eq(rot_quat_from_two_vectors(&a, &b, &q), ROT_OK);
    ck_assert(h_qdiff_signed(q, Q(0, 0, sin(ROT_PI / 8), cos(ROT_PI / 8))) <= 2 * EPS);
}
END_TEST

START_TEST(test_two_vectors_sweep)
{
    t_rng r = {0x2F0u};
    double worst_res = 0.0, worst_half = 0.0, worst_axis = 0.0;
    for (int k = 0; k < 20000; k++) {
        rot_vec3 f = rand_unit(&r), p = h_perp(f);
        /* a second direction perpendicular to f, random about it */
        rot_vec3 p2 = h_cross(f, p);
        double ph = 2.0 * ROT_PI * t_rng_uniform(&r);
        rot_vec3 e = V(cos(ph) * p.x + sin(ph) * p2.x, cos(ph) * p.y + sin(ph) * p2.y,
                       cos(ph) * p.z + sin(ph) * p2.z);
        double u = t_rng_uniform(&r), th;
        switch (k % 3) {
        case 0: th = pow(10.0, -15.0 * u); break;           /* near 0 */
        case 1: th = ROT_PI - pow(10.0, -15.0 * u); break;  /* near pi */
        default: th = ROT_PI * u; break;
        }
        rot_vec3 g = V(cos(th) * f.x + sin(th) * e.x, cos(th) * f.y + sin(th) * e.y,
                       cos(th) * f.z + sin(th) * e.z);
        double sf = ldexp(1.0, (int)(t_rng_next(&r) % 1800) - 900) * (1.0 + t_rng_uniform(&r));
        double sg = ldexp(1.0, (int)(t_rng_next(&r) % 1800) - 900) * (1.0 + t_rng_uniform(&r));
        rot_vec3 fs = V(f.x * sf, f.y * sf, f.z * sf), gs = V(g.x * sg, g.y * sg, g.z * sg);
        rot_quat q;
        ck_assert_int_eq(rot_quat_from_two_vectors(&fs, &gs, &q), ROT_OK);
        ck_assert(q.w >= 0.0);
        ck_assert(fabs(h_qnorm(q) - 1.0) <= 4 * EPS);
        /* residual R(q) f - g, and the half-angle identities, in dd */
        dd fd[3], gd[3], rf[3];
        dd_unit3(fs, fd);
        dd_unit3(gs, gd);
        dd_rotate(q, fd, rf);
        dd sum2 = dd_d(0.0), dif2 = dd_d(0.0);
        for (int i = 0; i < 3; i++) {
            worst_res = fmax(worst_res, fabs(dd_to_d(dd_sub(rf[i], gd[i]))));
            sum2 = dd_add(sum2, dd_sqr(dd_add(fd[i], gd[i])));
            dif2 = dd_add(dif2, dd_sqr(dd_sub(gd[i], fd[i])));
        }
        double ch = 0.5 * dd_to_d(dd_sqrt(sum2)), sh = 0.5 * dd_to_d(dd_sqrt(dif2));
        double vn = sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
        worst_half = fmax(worst_half, fmax(fabs(q.w - ch), fabs(vn - sh)));
        /* the axis is along f x g (ill-conditioned as 1/sin theta) */
        rot_vec3 c = h_cross(h_unit(fs), h_unit(gs));
        double cn = t_vnorm(&c), st = sin(th);
        if (cn > 1e-3 && vn > 0.0) {
            rot_vec3 v = V(q.x / vn, q.y / vn, q.z / vn);
            rot_vec3 x = h_cross(v, V(c.x / cn, c.y / cn, c.z / cn));
            worst_axis = fmax(worst_axis, t_vnorm(&x) * st);
            ck_assert(h_dot(v, c) > 0.0);
        }
    }
    fprintf(stderr, "two_vectors: residual %.2f eps, half angles %.2f eps, axis*sin %.2f eps\n",
            worst_res / EPS, worst_half / EPS, worst_axis / EPS);
    ck_assert(worst_res <= 6 * EPS);
    ck_assert(worst_half <= 4 * EPS);
    ck_assert(worst_axis <= 8 * EPS);
}
END_TEST

START_TEST(test_two_vectors_errors)
{
    rot_vec3 good = V(1, 2, 3), zero = V(0, 0, 0);
    rot_quat q;
    ck_assert_int_eq(rot_quat_from_two_vectors(NULL, &good, &q), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_two_vectors(&good, NULL, &q), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_from_two_vectors(&good, &good, NULL), ROT_EINVAL);
    for (int side = 0; side < 2; side++) {
        sent(&q, sizeof q);
        ck_assert_int_eq(side ? rot_quat_from_two_vectors(&good, &zero, &q)
                              : rot_quat_from_two_vectors(&zero, &good, &q),
                         ROT_EDOM);
        ck_assert(SENT_OK(q));
        for (int i = 0; i < 3; i++)
            for (int b = 0; b < 3; b++) {
                rot_vec3 bad = good;
                *vc(&bad, i) = BAD[b];
                sent(&q, sizeof q);
                ck_assert_int_eq(side ? rot_quat_from_two_vectors(&good, &bad, &q)
                                      : rot_quat_from_two_vectors(&bad, &good, &q),
                                 ROT_EDOM);
                ck_assert(SENT_OK(q));
            }
    }
}
END_TEST

/* ---- rot_quat_pow ---------------------------------------------------------- */

START_TEST(test_pow_closed_forms)
{
    const double th[] = {0.0, 1e-300, 1e-8, 0.5, 3.0, ROT_PI - 1e-9};
    const double ts[] = {-2.5, -1.0, 0.3, 0.5, 1.0, 2.0, 7.0};
    rot_vec3 n = h_unit(V(1, -2, 0.5));
    for (size_t i = 0; i < sizeof th / sizeof th[0]; i++)
        for (size_t j = 0; j < sizeof ts / sizeof ts[0]; j++) {
            rot_quat q = h_axang(n, th[i]), o, want = h_axang(n, ts[j] * th[i]);
            /* the rounding of q's angle, times |t| */
            double tol = 4 * EPS * fmax(1.0, fabs(ts[j]));
            rot_quat_pow(&q, ts[j], &o);
            ck_assert_msg(h_qdiff_signed(o, want) <= tol, "theta %g t %g", th[i], ts[j]);
            /* -q is the same rotation: the same power */
            rot_quat mq = Q(-q.x, -q.y, -q.z, -q.w), o2;
            rot_quat_pow(&mq, ts[j], &o2);
            ck_assert(h_qdiff_signed(o2, want) <= tol);
            /* any scale */
            rot_quat big = Q(q.x * 1e300, q.y * 1e300, q.z * 1e300, q.w * 1e300);
            rot_quat_pow(&big, ts[j], &o2);
            ck_assert(h_qdiff_signed(o2, want) <= tol);
        }
    /* tiny angle: relative accuracy of the vector part */
    rot_quat q = h_axang(V(0, 0, 1), 1e-300), o;
    rot_quat_pow(&q, 0.25, &o);
    ck_assert(t_relerr(o.z, 1.25e-301, 0.0) <= 2 * EPS);
    /* the long way round (angle 5 > pi as stored) becomes the short one:
     * q^t = rotation by t (5 - 2 pi) about n */
    q = h_axang(n, 5.0);
    rot_quat_pow(&q, 0.5, &o);
    ck_assert(h_qdiff_signed(o, h_axang(n, 0.5 * (5.0 - 2.0 * ROT_PI))) <= 4 * EPS);
    /* t = 0: exactly the identity */
    rot_quat_pow(&q, 0.0, &o);
    ck_assert(o.x == 0.0 && o.y == 0.0 && o.z == 0.0 && o.w == 1.0);
    /* exactly pi: no flip, turns about +vec(q) */
    rot_quat hz = Q(0, 0, 1, 0), mhz = Q(0, 0, -1, 0);
    rot_quat_pow(&hz, 0.5, &o);
    ck_assert(h_qdiff_signed(o, Q(0, 0, sqrt(0.5), sqrt(0.5))) <= 2 * EPS);
    rot_quat_pow(&mhz, 0.5, &o);
    ck_assert(h_qdiff_signed(o, Q(0, 0, -sqrt(0.5), sqrt(0.5))) <= 2 * EPS);
    /* aliasing */
    o = q;
    rot_quat_pow(&o, 0.5, &o);
    ck_assert(h_qdiff_signed(o, h_axang(n, 0.5 * (5.0 - 2.0 * ROT_PI))) <= 4 * EPS);
}
END_TEST

START_TEST(test_pow_is_slerp_from_identity)
{
    t_rng r = {77};
    rot_quat id = ROT_QUAT_IDENTITY;
    for (int k = 0; k < 5000; k++) {
        rot_quat q = t_rng_quat(&r), o, s;
        if (k % 10 == 0)
            q.w = 0.0; /* exactly pi (renormalised below) */
        rot_quat_normalize(&q, &q);
        double t = 3.0 * t_rng_uniform(&r) - 1.0;
        rot_quat_pow(&q, t, &o);
        rot_slerp(&id, &q, t, &s);
        ck_assert_msg(h_qdiff_signed(o, s) <= 8 * EPS, "k %d", k);
        /* q^s q^t = q^(s + t) */
        double u = t_rng_uniform(&r);
        rot_quat a, b, c;
        rot_quat_pow(&q, u, &a);
        rot_quat_pow(&q, t, &b);
        rot_quat_pow(&q, u + t, &c);
        rot_quat ab = h_mul(a, b);
        ck_assert(t_quat_diff(&ab, &c) <= 16 * EPS);
    }
}
END_TEST

START_TEST(test_pow_bad_input)
{
    rot_quat good = h_axang(V(0, 1, 0), 1.0), o;
    rot_quat zero = Q(0, 0, 0, 0);
    rot_quat_pow(&zero, 0.5, &o);
    ck_assert(all_nan_q(o));
    rot_quat_pow(&zero, 0.0, &o);
    ck_assert(all_nan_q(o));
    for (int i = 0; i < 4; i++)
        for (int b = 0; b < 3; b++) {
            rot_quat bad = good;
            *qc(&bad, i) = BAD[b];
            rot_quat_pow(&bad, 0.5, &o);
            ck_assert(all_nan_q(o));
        }
    for (int b = 0; b < 3; b++) {
        rot_quat_pow(&good, BAD[b], &o);
        ck_assert(all_nan_q(o));
    }
    sent(&o, sizeof o);
    rot_quat_pow(NULL, 0.5, &o);
    ck_assert(SENT_OK(o));
    rot_quat_pow(&good, 0.5, NULL); /* no crash */
}
END_TEST

/* ---- rot_quat_swing_twist --------------------------------------------------- */

START_TEST(test_swing_twist_reconstructs)
{
    t_rng r = {31337};
    for (int k = 0; k < 5000; k++) {
        rot_vec3 u = rand_unit(&r), s = h_perp(u);
        double ph = 2.0 * ROT_PI * t_rng_uniform(&r);
        rot_vec3 s2 = h_cross(u, s);
        s = V(cos(ph) * s.x + sin(ph) * s2.x, cos(ph) * s.y + sin(ph) * s2.y,
              cos(ph) * s.z + sin(ph) * s2.z);
        double sigma = (ROT_PI - 1e-3) * t_rng_uniform(&r);         /* swing in [0, pi) */
        double tau = 4.0 * ROT_PI * t_rng_uniform(&r) - 2.0 * ROT_PI; /* any twist */
        rot_quat sw0 = h_axang(s, sigma), tw0 = h_axang(u, tau);
        rot_quat q = h_mul(sw0, tw0);
        double scale = ldexp(1.0, (int)(t_rng_next(&r) % 1000) - 500);
        rot_vec3 axis = V(u.x * scale, u.y * scale, u.z * scale);
        rot_quat qs = Q(q.x * 3.0, q.y * 3.0, q.z * 3.0, q.w * 3.0), sw, tw;
        ck_assert_int_eq(rot_quat_swing_twist(&qs, &axis, &sw, &tw), ROT_OK);
        /* the unique decomposition (swing angle < pi): the generating pair */
        /* the condition number of the split is 1/|(v.u, w)| = 1/cos(sigma/2):
         * the twist is ill-conditioned near a half-turn swing */
        double tol = 8 * EPS / cos(0.5 * sigma);
        ck_assert_msg(h_qdiff_signed(sw, sw0) <= tol, "k %d sigma %g", k, sigma);
        ck_assert_msg(h_qdiff_signed(tw, tw0) <= tol, "k %d sigma %g", k, sigma);
        /* properties */
        rot_quat p = h_mul(sw, tw);
        ck_assert(h_qdiff_signed(p, q) <= 4 * EPS); /* q itself, not -q */
        ck_assert(sw.w >= 0.0);
        ck_assert(fabs(h_dot(V(sw.x, sw.y, sw.z), u)) <= 4 * EPS);
        rot_vec3 tv = V(tw.x, tw.y, tw.z), x = h_cross(tv, u);
        ck_assert(t_vnorm(&x) <= 4 * EPS);
        ck_assert(fabs(h_qnorm(sw) - 1.0) <= 4 * EPS && fabs(h_qnorm(tw) - 1.0) <= 4 * EPS);
    }
}
END_TEST

START_TEST(test_swing_twist_edges)
{
    rot_vec3 z = V(0, 0, 2.5);
    rot_quat sw, tw;
    /* undefined twist: pi about an axis perpendicular to z */
    rot_quat q = Q(0.6, 0.8, 0.0, 0.0);
    ck_assert_int_eq(rot_quat_swing_twist(&q, &z, &sw, &tw), ROT_OK);
    ck_assert(tw.x == 0.0 && tw.y == 0.0 && tw.z == 0.0 && tw.w == 1.0);
    ck_assert(h_qdiff_signed(sw, q) <= EPS);
    /* pure twist: swing is the identity */
    q = h_axang(V(0, 0, 1), 2.0);
    ck_assert_int_eq(rot_quat_swing_twist(&q, &z, &sw, &tw), ROT_OK);
    ck_assert(h_qdiff_signed(sw, Q(0, 0, 0, 1)) <= EPS);
    ck_assert(h_qdiff_signed(tw, q) <= EPS);
    /* pure swing */
    q = h_axang(V(1, 0, 0), 1.0);
    ck_assert_int_eq(rot_quat_swing_twist(&q, &z, &sw, &tw), ROT_OK);
    ck_assert(h_qdiff_signed(sw, q) <= EPS);
    ck_assert(h_qdiff_signed(tw, Q(0, 0, 0, 1)) <= EPS);
    /* a twist of exactly pi with a swing: q = Rx(1) Rz(pi) */
    rot_quat sw0 = h_axang(V(1, 0, 0), 1.0);
    q = h_mul(sw0, Q(0, 0, 1, 0));
    ck_assert_int_eq(rot_quat_swing_twist(&q, &z, &sw, &tw), ROT_OK);
    ck_assert(h_qdiff_signed(sw, sw0) <= 2 * EPS);
    ck_assert(h_qdiff_signed(tw, Q(0, 0, 1, 0)) <= 2 * EPS);
    /* the sign of q is kept: -q gives the same swing and -twist */
    rot_quat mq = Q(-q.x, -q.y, -q.z, -q.w), sw2, tw2;
    ck_assert_int_eq(rot_quat_swing_twist(&mq, &z, &sw2, &tw2), ROT_OK);
    ck_assert(h_qdiff_signed(sw2, sw) <= 2 * EPS);
    ck_assert(h_qdiff_signed(tw2, Q(-tw.x, -tw.y, -tw.z, -tw.w)) <= 2 * EPS);
    /* one output NULL; aliasing with q */
    q = h_mul(h_axang(h_unit(V(1, 1, 0)), 0.7), h_axang(V(0, 0, 1), -1.3));
    ck_assert_int_eq(rot_quat_swing_twist(&q, &z, &sw, &tw), ROT_OK);
    rot_quat a;
    sent(&a, sizeof a);
    ck_assert_int_eq(rot_quat_swing_twist(&q, &z, &a, NULL), ROT_OK);
    ck_assert(memcmp(&a, &sw, sizeof a) == 0);
    ck_assert_int_eq(rot_quat_swing_twist(&q, &z, NULL, &a), ROT_OK);
    ck_assert(memcmp(&a, &tw, sizeof a) == 0);
    a = q;
    rot_quat b = q;
    ck_assert_int_eq(rot_quat_swing_twist(&a, &z, &a, NULL), ROT_OK);
    ck_assert(memcmp(&a, &sw, sizeof a) == 0);
    ck_assert_int_eq(rot_quat_swing_twist(&b, &z, NULL, &b), ROT_OK);
    ck_assert(memcmp(&b, &tw, sizeof b) == 0);
}
END_TEST

START_TEST(test_swing_twist_errors)
{
    rot_quat q = h_axang(V(0, 1, 0), 1.0), sw, tw;
    rot_vec3 axis = V(0, 0, 1);
    ck_assert_int_eq(rot_quat_swing_twist(NULL, &axis, &sw, &tw), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_swing_twist(&q, NULL, &sw, &tw), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_swing_twist(&q, &axis, NULL, NULL), ROT_EINVAL);
    rot_quat zq = Q(0, 0, 0, 0);
    rot_vec3 za = V(0, 0, 0);
    sent(&sw, sizeof sw);
    sent(&tw, sizeof tw);
    ck_assert_int_eq(rot_quat_swing_twist(&zq, &axis, &sw, &tw), ROT_EDOM);
    ck_assert_int_eq(rot_quat_swing_twist(&q, &za, &sw, &tw), ROT_EDOM);
    for (int b = 0; b < 3; b++) {
        for (int i = 0; i < 4; i++) {
            rot_quat bq = q;
            *qc(&bq, i) = BAD[b];
            ck_assert_int_eq(rot_quat_swing_twist(&bq, &axis, &sw, &tw), ROT_EDOM);
        }
        for (int i = 0; i < 3; i++) {
            rot_vec3 ba = axis;
            *vc(&ba, i) = BAD[b];
            ck_assert_int_eq(rot_quat_swing_twist(&q, &ba, &sw, &tw), ROT_EDOM);
        }
    }
    ck_assert(SENT_OK(sw) && SENT_OK(tw));
}
END_TEST

/* ---- rot_nlerp ------------------------------------------------------------------ */

/* The header's closed-form bound, transcribed. */
static double nlerp_bound(double theta, double *tstar)
{
    double W = 0.5 * theta;
    double k = (1.0 - sin(W) / W) / (2.0 * (1.0 - cos(W)));
    double ts = 0.5 - sqrt(0.25 - k);
    *tstar = ts;
    return 2.0 * fabs(ts * W - atan2(ts * sin(W), 1.0 - ts * (1.0 - cos(W))));
}

START_TEST(test_nlerp_error_bound)
{
    double ts;
    /* the transcription against mpmath (40 digits) values */
    ck_assert(fabs(nlerp_bound(ROT_PI / 2, &ts) - 0.016036348) <= 1e-9);
    ck_assert(fabs(nlerp_bound(ROT_PI, &ts) - 0.14222928) <= 1e-8);
    ck_assert(fabs(ts - 0.2386384) <= 1e-7);
    ck_assert(fabs(nlerp_bound(10.0 * ROT_PI / 180, &ts) - 2.1324281e-5) <= 1e-12);
    /* and its small-angle form sqrt(3) theta^3 / 432 */
    ck_assert(t_relerr(nlerp_bound(0.01, &ts), sqrt(3.0) * 1e-6 / 432.0, 0.0) <= 1e-4);

    const double th[] = {0.05, 0.3, 1.0, 2.0, 3.0, ROT_PI - 1e-6};
    t_rng r = {99};
    for (size_t i = 0; i < sizeof th / sizeof th[0]; i++) {
        rot_quat a = t_rng_quat(&r);
        rot_quat b = h_mul(a, h_axang(rand_unit(&r), th[i])), o, s;
        double e = nlerp_bound(th[i], &ts), worst = 0.0, worst_t = 0.0;
        for (int j = 0; j <= 4000; j++) {
            double t = j / 4000.0;
            rot_nlerp(&a, &b, t, &o);
            rot_slerp(&a, &b, t, &s);
            double dv = h_dist(o, s);
            if (dv > worst) {
                worst = dv;
                worst_t = t;
            }
        }
        /* never above the bound; reached (to the grid's resolution) */
        ck_assert_msg(worst <= e * (1.0 + 1e-9) + 8 * EPS, "theta %g: %g > %g", th[i], worst, e);
        ck_assert_msg(worst >= e * (1.0 - 1e-5), "theta %g: %g << %g", th[i], worst, e);
        ck_assert(fabs(fmin(worst_t, 1.0 - worst_t) - ts) <= 2e-3);
        /* at t* itself */
        rot_nlerp(&a, &b, ts, &o);
        rot_slerp(&a, &b, ts, &s);
        ck_assert(fabs(h_dist(o, s) - e) <= 1e-9 * e + 16 * EPS);
        /* t = 1/2: on the slerp point */
        rot_nlerp(&a, &b, 0.5, &o);
        rot_slerp(&a, &b, 0.5, &s);
        ck_assert(h_dist(o, s) <= 8 * EPS);
    }
}
END_TEST

START_TEST(test_nlerp_rules)
{
    t_rng r = {5};
    for (int k = 0; k < 2000; k++) {
        rot_quat a = t_rng_quat(&r), b = t_rng_quat(&r), o, o2;
        rot_quat_normalize(&a, &a);
        rot_quat_normalize(&b, &b);
        double sa = fabs(rot_quat_dot(&a, &a) - 1.0), sb = fabs(rot_quat_dot(&b, &b) - 1.0);
        rot_quat bp = rot_quat_dot(&a, &b) < 0.0 ? Q(-b.x, -b.y, -b.z, -b.w) : b;
        if (sa <= 8 * EPS && sb <= 8 * EPS) {
            rot_nlerp(&a, &b, 0.0, &o);
            ck_assert(memcmp(&o, &a, sizeof o) == 0);
            rot_nlerp(&a, &b, 1.0, &o);
            ck_assert(memcmp(&o, &bp, sizeof o) == 0);
        }
        double t = t_rng_uniform(&r);
        rot_nlerp(&a, &b, t, &o);
        /* an independent transcription of the formula */
        double wa = 1.0 - t, wb = t;
        rot_quat l = Q(wa * a.x + wb * bp.x, wa * a.y + wb * bp.y, wa * a.z + wb * bp.z,
                       wa * a.w + wb * bp.w);
        double ln = h_qnorm(l);
        ck_assert(h_qdiff_signed(o, Q(l.x / ln, l.y / ln, l.z / ln, l.w / ln)) <= 4 * EPS);
        /* shortest path: b and -b give the same result */
        rot_quat mb = Q(-b.x, -b.y, -b.z, -b.w);
        rot_nlerp(&a, &mb, t, &o2);
        ck_assert(memcmp(&o, &o2, sizeof o) == 0 || rot_quat_dot(&a, &b) == 0.0);
        /* non-unit inputs */
        rot_quat as = Q(a.x * 1e-200, a.y * 1e-200, a.z * 1e-200, a.w * 1e-200);
        rot_nlerp(&as, &b, t, &o2);
        ck_assert(h_qdiff_signed(o, o2) <= 4 * EPS);
    }
    /* tie at a.b == 0 keeps b */
    rot_quat a = Q(0, 0, 0, 1), b = Q(1, 0, 0, 0), o;
    rot_nlerp(&a, &b, 0.5, &o);
    ck_assert(h_qdiff_signed(o, Q(sqrt(0.5), 0, 0, sqrt(0.5))) <= EPS);
    /* huge t: finite, unit, on the great circle (direction of b - a) */
    rot_nlerp(&a, &b, 1e300, &o);
    ck_assert(h_qdiff_signed(o, Q(sqrt(0.5), 0, 0, -sqrt(0.5))) <= EPS);
    rot_nlerp(&a, &b, -1e300, &o);
    ck_assert(h_qdiff_signed(o, Q(-sqrt(0.5), 0, 0, sqrt(0.5))) <= EPS);
    /* aliasing */
    rot_quat c = a;
    rot_nlerp(&c, &b, 0.25, &c);
    rot_nlerp(&a, &b, 0.25, &o);
    ck_assert(memcmp(&c, &o, sizeof o) == 0);
    /* bad input: all NaN */
    rot_quat z = Q(0, 0, 0, 0);
    rot_nlerp(&z, &b, 0.5, &o);
    ck_assert(all_nan_q(o));
    rot_nlerp(&a, &z, 0.0, &o);
    ck_assert(all_nan_q(o));
    for (int bd = 0; bd < 3; bd++) {
        rot_nlerp(&a, &b, BAD[bd], &o);
        ck_assert(all_nan_q(o));
        for (int i = 0; i < 4; i++) {
            rot_quat x = a;
            *qc(&x, i) = BAD[bd];
            rot_nlerp(&x, &b, 0.5, &o);
            ck_assert(all_nan_q(o));
            rot_nlerp(&b, &x, 0.5, &o);
            ck_assert(all_nan_q(o));
        }
    }
    sent(&o, sizeof o);
    rot_nlerp(NULL, &b, 0.5, &o);
    rot_nlerp(&a, NULL, 0.5, &o);
    ck_assert(SENT_OK(o));
    rot_nlerp(&a, &b, 0.5, NULL);
}
END_TEST

/* ---- rot_quat_random --------------------------------------------------------- */

static double angle_cdf(double th)
{
    return (th - sin(th)) / ROT_PI;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Kolmogorov-Smirnov statistic sqrt(N) D of sorted x against cdf */
static double ks_stat(double *x, size_t n, double (*cdf)(double))
{
    qsort(x, n, sizeof *x, cmp_double);
    double d = 0.0;
    for (size_t i = 0; i < n; i++) {
        double f = cdf(x[i]);
        d = fmax(d, fmax(fabs(f - (double)i / (double)n), fabs((double)(i + 1) / (double)n - f)));
    }
    return d * sqrt((double)n);
}

static double uniform_pm1_cdf(double z)
{
    return 0.5 * (z + 1.0);
}

static double rot_angle(rot_quat q)
{
    return 2.0 * atan2(sqrt(q.x * q.x + q.y * q.y + q.z * q.z), fabs(q.w));
}

START_TEST(test_random_formula)
{
    t_rng r = {2024};
    for (int k = 0; k < 10000; k++) {
        double u1 = t_rng_uniform(&r), u2 = t_rng_uniform(&r), u3 = t_rng_uniform(&r);
        rot_quat q;
        ck_assert_int_eq(rot_quat_random(u1, u2, u3, &q), ROT_OK);
        double a = sqrt(1.0 - u1), b = sqrt(u1);
        rot_quat want = Q(a * sin(2 * T_PI * u2), a * cos(2 * T_PI * u2), b * sin(2 * T_PI * u3),
                          b * cos(2 * T_PI * u3));
        ck_assert(h_qdiff_signed(q, want) <= 4 * EPS);
        ck_assert(fabs(h_qnorm(q) - 1.0) <= 4 * EPS);
    }
    rot_quat q;
    ck_assert_int_eq(rot_quat_random(0.0, 0.0, 0.0, &q), ROT_OK);
    ck_assert(q.x == 0.0 && q.y == 1.0 && q.z == 0.0 && q.w == 0.0);
    ck_assert_int_eq(rot_quat_random(1.0, 0.0, 0.0, &q), ROT_OK);
    ck_assert(q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 1.0);
    ck_assert_int_eq(rot_quat_random(1.0, 1.0, 1.0, &q), ROT_OK);
    ck_assert(q.x == 0.0 && q.y == 0.0 && q.z == 0.0 && q.w == 1.0);
    ck_assert_int_eq(rot_quat_random(0.5, 0.25, 0.75, &q), ROT_OK);
    ck_assert(h_qdiff_signed(q, Q(sqrt(0.5), 0, -sqrt(0.5), 0)) <= 2 * EPS);
}
END_TEST

START_TEST(test_random_uniformity)
{
    enum { N = 20000 };
    static double ang[N], axz[N];
    t_rng r = {4242};
    for (int k = 0; k < N; k++) {
        rot_quat q;
        ck_assert_int_eq(rot_quat_random(t_rng_uniform(&r), t_rng_uniform(&r), t_rng_uniform(&r), &q),
                         ROT_OK);
        ang[k] = rot_angle(q);
        double vn = sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
        axz[k] = q.z / vn * (q.w < 0.0 ? -1.0 : 1.0);
    }
    double ks_a = ks_stat(ang, N, angle_cdf), ks_z = ks_stat(axz, N, uniform_pm1_cdf);
    fprintf(stderr, "random: KS sqrt(N) D angle %.3f axis z %.3f (1%% critical 1.628)\n", ks_a,
            ks_z);
    ck_assert(ks_a < 1.628);
    ck_assert(ks_z < 1.628);
}
END_TEST

START_TEST(test_random_grid)
{
    /* the image of a grid of cell midpoints covers SO(3) evenly (the angle
     * depends on u1 and u3 only: those get the finer grid) */
    enum { G1 = 256, G2 = 4, NB = 16 };
    double m2[4][4] = {{0}}, mr[3][3] = {{0}};
    double hist[NB] = {0};
    for (int i = 0; i < G1; i++)
        for (int j = 0; j < G2; j++)
            for (int k = 0; k < G1; k++) {
                rot_quat q;
                ck_assert_int_eq(
                    rot_quat_random((i + 0.5) / G1, (j + 0.5) / G2, (k + 0.5) / G1, &q), ROT_OK);
                double c[4] = {q.x, q.y, q.z, q.w};
                for (int a = 0; a < 4; a++)
                    for (int b = 0; b < 4; b++)
                        m2[a][b] += c[a] * c[b];
                rot_mat3 m;
                rot_quat_to_mat3(&q, &m);
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++)
                        mr[a][b] += m.m[a][b];
                int bin = (int)(angle_cdf(rot_angle(q)) * NB);
                hist[bin < NB ? bin : NB - 1] += 1.0;
            }
    double n = (double)G1 * G2 * G1, worst = 0.0;
    /* Haar measure: E[q q^T] = I/4, E[R] = 0, angle cdf (th - sin th)/pi:
     * equal-probability bins hold n/NB each */
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++)
            ck_assert_msg(fabs(m2[a][b] / n - (a == b ? 0.25 : 0.0)) <= 1e-3, "m2 %d %d", a, b);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            ck_assert(fabs(mr[a][b] / n) <= 1e-3);
    for (int b = 0; b < NB; b++)
        worst = fmax(worst, fabs(hist[b] / (n / NB) - 1.0));
    fprintf(stderr, "random grid: angle bins within %.2e of equal\n", worst);
    ck_assert(worst <= 1e-2); /* 4.9e-3 measured: the midpoint rule near sqrt(u1) = 0 */
    /* constant volume element: sqrt(det(J^T J)) = 2 pi^2 (the area of S^3)
     * everywhere, by central differences */
    for (int i = 1; i < 8; i++)
        for (int j = 0; j < 8; j++)
            for (int k = 0; k < 8; k++) {
                double u[3] = {i / 8.0, j / 8.0 + 0.03, k / 8.0 + 0.05}, h = 1e-6, J[3][4];
                for (int c = 0; c < 3; c++) {
                    double up[3] = {u[0], u[1], u[2]}, um[3] = {u[0], u[1], u[2]};
                    up[c] += h;
                    um[c] -= h;
                    rot_quat qp, qm;
                    rot_quat_random(up[0], up[1], up[2], &qp);
                    rot_quat_random(um[0], um[1], um[2], &qm);
                    J[c][0] = (qp.x - qm.x) / (2 * h);
                    J[c][1] = (qp.y - qm.y) / (2 * h);
                    J[c][2] = (qp.z - qm.z) / (2 * h);
                    J[c][3] = (qp.w - qm.w) / (2 * h);
                }
                double g[3][3];
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++)
                        g[a][b] = J[a][0] * J[b][0] + J[a][1] * J[b][1] + J[a][2] * J[b][2] +
                                  J[a][3] * J[b][3];
                double det = g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1]) -
                             g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0]) +
                             g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0]);
                ck_assert_msg(t_relerr(sqrt(det), 2.0 * ROT_PI * ROT_PI, 0.0) <= 1e-6,
                              "u %g %g %g", u[0], u[1], u[2]);
            }
}
END_TEST

START_TEST(test_random_bad_input)
{
    const double bad[] = {D_NAN, -D_INF, D_INF, -D_SUB, -1e-300, 1.0 + DBL_EPSILON, 2.0};
    rot_quat q;
    for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++)
        for (int pos = 0; pos < 3; pos++) {
            double u[3] = {0.25, 0.5, 0.75};
            u[pos] = bad[b];
            sent(&q, sizeof q);
            ck_assert_int_eq(rot_quat_random(u[0], u[1], u[2], &q), ROT_EDOM);
            ck_assert(SENT_OK(q));
        }
    ck_assert_int_eq(rot_quat_random(0.1, 0.2, 0.3, NULL), ROT_EINVAL);
}
END_TEST

/* ---- integration ---------------------------------------------------------------- */

/* dq/dt = q (omega(t), 0)/2 by classical RK4 with m steps over [0, T]
 * (written here; renormalised at the end only). */
typedef rot_vec3 (*rate_fn)(double t, const void *ctx);

static rot_quat qdot(rot_quat q, rot_vec3 w)
{
    rot_quat d = h_mul(q, Q(w.x, w.y, w.z, 0.0));
    return Q(0.5 * d.x, 0.5 * d.y, 0.5 * d.z, 0.5 * d.w);
}

static rot_quat qaxpy(rot_quat q, double h, rot_quat k)
{
    return Q(q.x + h * k.x, q.y + h * k.y, q.z + h * k.z, q.w + h * k.w);
}

static rot_quat rk4(rot_quat q, rate_fn w, const void *ctx, double T, int m)
{
    double h = T / m;
    for (int i = 0; i < m; i++) {
        double t = i * h;
        rot_quat k1 = qdot(q, w(t, ctx));
        rot_quat k2 = qdot(qaxpy(q, 0.5 * h, k1), w(t + 0.5 * h, ctx));
        rot_quat k3 = qdot(qaxpy(q, 0.5 * h, k2), w(t + 0.5 * h, ctx));
        rot_quat k4 = qdot(qaxpy(q, h, k3), w(t + h, ctx));
        q = Q(q.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
              q.y + h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
              q.z + h / 6 * (k1.z + 2 * k2.z + 2 * k3.z + k4.z),
              q.w + h / 6 * (k1.w + 2 * k2.w + 2 * k3.w + k4.w));
    }
    double n = h_qnorm(q);
    return Q(q.x / n, q.y / n, q.z / n, q.w / n);
}

typedef struct { rot_vec3 w0, w1; double T; } linear_rate;

static rot_vec3 rate_linear(double t, const void *ctx)
{
    const linear_rate *l = ctx;
    double s = t / l->T;
    return V(l->w0.x + s * (l->w1.x - l->w0.x), l->w0.y + s * (l->w1.y - l->w0.y),
             l->w0.z + s * (l->w1.z - l->w0.z));
}

typedef struct { double a, b; } cone_rate;

/* body rate of q(t) = Exp(a t z) Exp(b t x): (b, a sin bt, a cos bt) */
static rot_vec3 rate_cone(double t, const void *ctx)
{
    const cone_rate *c = ctx;
    return V(c->b, c->a * sin(c->b * t), c->a * cos(c->b * t));
}

static rot_quat cone_exact(const cone_rate *c, rot_quat q0, double t)
{
    return h_mul(q0, h_mul(h_axang(V(0, 0, 1), c->a * t), h_axang(V(1, 0, 0), c->b * t)));
}

/* N steps of integrate2 (sign = +1) or of the same rule transcribed with
 * the commutator term's sign flipped (-1) or dropped (0). */
static rot_quat run_steps(rot_quat q, rate_fn w, const void *ctx, double T, int N, int sign)
{
    double h = T / N;
    for (int i = 0; i < N; i++) {
        rot_vec3 a = w(i * h, ctx), b = w((i + 1) * h, ctx);
        if (sign == 1) {
            ck_assert_int_eq(rot_quat_integrate2(&q, &a, &b, h, &q), ROT_OK);
        } else {
            rot_vec3 c = h_cross(a, b);
            rot_vec3 phi = V(0.5 * h * (a.x + b.x) + sign * h * h / 12 * c.x,
                             0.5 * h * (a.y + b.y) + sign * h * h / 12 * c.y,
                             0.5 * h * (a.z + b.z) + sign * h * h / 12 * c.z);
            q = h_mul(q, h_exp(phi));
        }
    }
    return q;
}

START_TEST(test_integrate_constant_rate)
{
    t_rng r = {8};
    for (int k = 0; k < 2000; k++) {
        rot_quat q = t_rng_quat(&r), o;
        rot_vec3 w = rand_unit(&r);
        double mag = pow(10.0, 6.0 * t_rng_uniform(&r) - 4.0), dt = 2.0 * t_rng_uniform(&r) - 1.0;
        w = V(w.x * mag, w.y * mag, w.z * mag);
        ck_assert_int_eq(rot_quat_integrate(&q, &w, dt, &o), ROT_OK);
        rot_quat want = h_mul(q, h_exp(V(w.x * dt, w.y * dt, w.z * dt)));
        ck_assert_msg(t_quat_diff(&o, &want) <= 8 * EPS, "k %d", k);
        /* integrate2 with equal end rates is integrate, bit for bit */
        rot_quat o2;
        ck_assert_int_eq(rot_quat_integrate2(&q, &w, &w, dt, &o2), ROT_OK);
        ck_assert(memcmp(&o, &o2, sizeof o) == 0);
        /* back again */
        ck_assert_int_eq(rot_quat_integrate(&o, &w, -dt, &o2), ROT_OK);
        ck_assert(t_quat_diff(&o2, &q) <= 16 * EPS);
    }
    /* body frame: dR/dt = R [omega]x (not [omega]x R), by a difference */
    rot_quat q = h_axang(h_unit(V(1, 2, 3)), 1.1), o;
    rot_vec3 w = V(0.3, -0.7, 0.2);
    double h = 1e-6;
    ck_assert_int_eq(rot_quat_integrate(&q, &w, h, &o), ROT_OK);
    rot_mat3 r0, r1, wx, rw;
    rot_quat_to_mat3(&q, &r0);
    rot_quat_to_mat3(&o, &r1);
    rot_so3_hat(&w, &wx);
    rot_mat3_mul(&r0, &wx, &rw);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            ck_assert(fabs((r1.m[i][j] - r0.m[i][j]) / h - rw.m[i][j]) <= 1e-6);
    /* non-unit q is normalised; out may alias q */
    rot_quat qs = Q(q.x * 1e-100, q.y * 1e-100, q.z * 1e-100, q.w * 1e-100);
    ck_assert_int_eq(rot_quat_integrate(&qs, &w, 0.5, &qs), ROT_OK);
    ck_assert_int_eq(rot_quat_integrate(&q, &w, 0.5, &o), ROT_OK);
    ck_assert(h_qdiff_signed(qs, o) <= 4 * EPS);
}
END_TEST

START_TEST(test_integrate2_order_linear_rate)
{
    /* omega linear in t, not parallel to its change: fourth order */
    linear_rate l = {{1.5, -0.5, 2.0}, {-1.0, 2.5, 0.5}, 1.0};
    rot_quat q0 = h_axang(h_unit(V(0.2, 1, -0.4)), 0.8);
    rot_quat ref = rk4(q0, rate_linear, &l, l.T, 1 << 14);
    double e[5], ew[5], e0[5];
    for (int i = 0; i < 5; i++) {
        int N = 4 << i;
        e[i] = h_dist(run_steps(q0, rate_linear, &l, l.T, N, 1), ref);
        ew[i] = h_dist(run_steps(q0, rate_linear, &l, l.T, N, -1), ref);
        e0[i] = h_dist(run_steps(q0, rate_linear, &l, l.T, N, 0), ref);
    }
    for (int i = 0; i + 1 < 5; i++) {
        fprintf(stderr, "linear rate N=%d: err %.3e (ratio %.2f); flipped sign %.3e (%.2f); "
                        "no commutator %.3e (%.2f)\n",
                4 << i, e[i], e[i] / e[i + 1], ew[i], ew[i] / ew[i + 1], e0[i],
                e0[i] / e0[i + 1]);
    }
    for (int i = 0; i + 1 < 4; i++) { /* the last level nears rounding */
        double ratio = e[i] / e[i + 1];
        ck_assert_msg(ratio > 13.0 && ratio < 19.0, "ratio %g at N = %d", ratio, 4 << i);
        /* the wrong sign and no commutator term are second order */
        ck_assert(ew[i] / ew[i + 1] < 5.0 && e0[i] / e0[i + 1] < 5.0);
    }
    ck_assert(e[3] < 1e-3 * ew[3]);
}
END_TEST

START_TEST(test_integrate2_coning)
{
    /* precessing rate with a closed-form attitude; the RK4 reference is
     * checked against it first */
    cone_rate c = {2.0, 3.0};
    rot_quat q0 = h_axang(V(0, 1, 0), 0.3);
    double T = 1.0;
    rot_quat exact = cone_exact(&c, q0, T);
    ck_assert(h_dist(rk4(q0, rate_cone, &c, T, 1 << 12), exact) <= 1e-12);
    double e[5], e0[5];
    for (int i = 0; i < 5; i++) {
        int N = 8 << i;
        e[i] = h_dist(run_steps(q0, rate_cone, &c, T, N, 1), exact);
        e0[i] = h_dist(run_steps(q0, rate_cone, &c, T, N, 0), exact);
    }
    for (int i = 0; i + 1 < 5; i++) {
        double ratio = e[i] / e[i + 1];
        fprintf(stderr, "coning N=%d: err %.3e (ratio %.2f), no commutator %.3e\n", 8 << i, e[i],
                ratio, e0[i]);
        /* second order, as documented for a general omega(t) */
        ck_assert_msg(ratio > 3.5 && ratio < 4.5, "ratio %g", ratio);
        /* the commutator (coning) term helps */
        ck_assert(e[i] < e0[i]);
    }
}
END_TEST

START_TEST(test_integrate_bad_input)
{
    rot_quat q = h_axang(V(0, 1, 0), 1.0), o;
    rot_vec3 w = V(0.1, 0.2, 0.3);
    ck_assert_int_eq(rot_quat_integrate(NULL, &w, 0.1, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_integrate(&q, NULL, 0.1, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_integrate(&q, &w, 0.1, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_integrate2(NULL, &w, &w, 0.1, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_integrate2(&q, NULL, &w, 0.1, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_integrate2(&q, &w, NULL, 0.1, &o), ROT_EINVAL);
    ck_assert_int_eq(rot_quat_integrate2(&q, &w, &w, 0.1, NULL), ROT_EINVAL);
    sent(&o, sizeof o);
    rot_quat z = Q(0, 0, 0, 0);
    ck_assert_int_eq(rot_quat_integrate(&z, &w, 0.1, &o), ROT_EDOM);
    ck_assert_int_eq(rot_quat_integrate2(&z, &w, &w, 0.1, &o), ROT_EDOM);
    for (int b = 0; b < 3; b++) {
        ck_assert_int_eq(rot_quat_integrate(&q, &w, BAD[b], &o), ROT_EDOM);
        ck_assert_int_eq(rot_quat_integrate2(&q, &w, &w, BAD[b], &o), ROT_EDOM);
        for (int i = 0; i < 4; i++) {
            rot_quat bq = q;
            *qc(&bq, i) = BAD[b];
            ck_assert_int_eq(rot_quat_integrate(&bq, &w, 0.1, &o), ROT_EDOM);
            ck_assert_int_eq(rot_quat_integrate2(&bq, &w, &w, 0.1, &o), ROT_EDOM);
        }
        for (int i = 0; i < 3; i++) {
            rot_vec3 bw = w;
            *vc(&bw, i) = BAD[b];
            ck_assert_int_eq(rot_quat_integrate(&q, &bw, 0.1, &o), ROT_EDOM);
            ck_assert_int_eq(rot_quat_integrate2(&q, &bw, &w, 0.1, &o), ROT_EDOM);
            ck_assert_int_eq(rot_quat_integrate2(&q, &w, &bw, 0.1, &o), ROT_EDOM);
        }
    }
    /* omega dt overflows */
    rot_vec3 big = V(1e300, 0, 0), big2 = V(0, 1e300, 0);
    ck_assert_int_eq(rot_quat_integrate(&q, &big, 1e10, &o), ROT_ERANGE);
    ck_assert_int_eq(rot_quat_integrate2(&q, &big, &big2, 1e10, &o), ROT_ERANGE);
    ck_assert_int_eq(rot_quat_integrate2(&q, &big, &big2, 1e-3, &o), ROT_ERANGE); /* cross */
    ck_assert(SENT_OK(o));
}
END_TEST

/* Huge finite t (the reviewer's find): t |log q| overflowed to inf and
 * pow / slerp returned NaN, nlerp of a = b returned the zero quaternion.
 * Every finite t gives a unit quaternion; below 2^50 rad of phase the
 * result is unchanged (checked against the plain formula at t = 1e14). */
START_TEST(test_huge_t_unit)
{
    const rot_quat id = {0, 0, 0, 1};
    rot_quat b = {0, 0, 0.99, 0.1};
    (void)rot_quat_normalize(&b, &b);
    const double ts[6] = {1e14, 1e17, 1e300, 1e308, -1e308, -DBL_MAX};
    for (int i = 0; i < 6; i++) {
        rot_quat p, s, l;
        rot_quat_pow(&b, ts[i], &p);
        rot_slerp(&id, &b, ts[i], &s);
        rot_nlerp(&b, &b, ts[i], &l);
        const rot_quat *r[3] = {&p, &s, &l};
        for (int j = 0; j < 3; j++) {
            double n2 = r[j]->x * r[j]->x + r[j]->y * r[j]->y + r[j]->z * r[j]->z +
                        r[j]->w * r[j]->w;
            ck_assert_msg(isfinite(n2) && fabs(n2 - 1.0) < 1e-14, "t %g output %d: |q|^2 %g",
                          ts[i], j, n2);
        }
        ck_assert(memcmp(&l, &b, sizeof b) == 0); /* nlerp(b, b, t) = b */
    }
    /* below the reduction threshold: q^t = Exp(t log q) as written */
    double th = 2.0 * atan2(sqrt(b.x * b.x + b.y * b.y + b.z * b.z), b.w);
    double a = 0.5 * th * 1e14; /* the half angle of q^t */
    rot_quat p;
    rot_quat_pow(&b, 1e14, &p);
    ck_assert(fabs(fabs(p.w) - fabs(cos(a))) < 1e-2 || fabs(a) > 0x1p50); /* phase to t's rounding */
}
END_TEST

static Suite *tools_suite(void)
{
    Suite *s = suite_create("rotation_tools");
    ADD_CASE(s, test_constants);
    ADD_CASE(s, test_two_vectors_closed_forms);
    ADD_CASE_T(s, test_two_vectors_sweep, 60);
    ADD_CASE(s, test_two_vectors_errors);
    ADD_CASE(s, test_pow_closed_forms);
    ADD_CASE(s, test_pow_is_slerp_from_identity);
    ADD_CASE(s, test_pow_bad_input);
    ADD_CASE(s, test_swing_twist_reconstructs);
    ADD_CASE(s, test_swing_twist_edges);
    ADD_CASE(s, test_swing_twist_errors);
    ADD_CASE(s, test_nlerp_error_bound);
    ADD_CASE(s, test_nlerp_rules);
    ADD_CASE(s, test_random_formula);
    ADD_CASE(s, test_random_uniformity);
    ADD_CASE_T(s, test_random_grid, 60);
    ADD_CASE(s, test_random_bad_input);
    ADD_CASE(s, test_integrate_constant_rate);
    ADD_CASE_T(s, test_integrate2_order_linear_rate, 60);
    ADD_CASE_T(s, test_integrate2_coning, 60);
    ADD_CASE(s, test_integrate_bad_input);
    ADD_CASE(s, test_huge_t_unit);
    return s;
}

int main(void)
{
    return t_run_suite(tools_suite());
}
