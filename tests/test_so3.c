/*
 * test_so3.c -- SO(3) exp/log, the coefficient functions and the four
 * Jacobians (src/so3.c) against mpmath references (tests/gen_core_refs.py:
 * core_exp.txt, core_coef.txt; tests/gen_coef_refs.py: coef_family.txt for
 * the internal family of src/so3_coefs.h), and property tests over a fixed list of
 * hard rotations: exp(log) and log(exp) round trips, matrix <-> quaternion,
 * J_l = R J_r, J J^-1 = I, and central finite differences of every
 * Jacobian with an O(h^2) check.
 */
#include "testutil.h"
#include "testutil_case.h"
#include "internal.h"
#include "so3_coefs.h"

#include <float.h>

#define EPS DBL_EPSILON
#define TINY 0x1p-1074
#define SENT 12345.678


static inline double *load(const char *name, int cols, size_t *rows)
{
    double *d = t_read_table(name, cols, rows);
    ck_assert_msg(d != NULL && *rows > 0, "cannot read %s", name);
    return d;
}

static inline rot_vec3 vrow(const double *p)
{
    rot_vec3 v = {p[0], p[1], p[2]};
    return v;
}

static inline rot_mat3 mrow(const double *p)
{
    rot_mat3 m;
    memcpy(m.m, p, sizeof m.m);
    return m;
}

static inline double vmax(rot_vec3 v)
{
    return fmax(fabs(v.x), fmax(fabs(v.y), fabs(v.z)));
}

static inline double mmax(const rot_mat3 *m)
{
    double d = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            d = fmax(d, fabs(m->m[i][j]));
    return d;
}

/* Normwise relative error of a vector in units of eps (exact zero -> 0). */
static inline double vrel(rot_vec3 c, rot_vec3 r)
{
    double den = fmax(EPS * vmax(r), TINY);
    return t_vec_diff(&c, &r) / den;
}

static inline double mrel(const rot_mat3 *c, const rot_mat3 *r)
{
    return t_mat_diff(c, r) / fmax(EPS * mmax(r), TINY);
}

static inline rot_mat3 mtrans(const rot_mat3 *a)
{
    rot_mat3 t;
    rot_mat3_transpose(a, &t);
    return t;
}

static inline rot_mat3 msub_identity(const rot_mat3 *a)
{
    rot_mat3 t = *a;
    for (int i = 0; i < 3; i++)
        t.m[i][i] -= 1.0;
    return t;
}

static inline double safe_norm(rot_vec3 v)
{
    double m = vmax(v);
    if (m == 0.0)
        return 0.0;
    double a = v.x / m, b = v.y / m, c = v.z / m;
    return m * sqrt(a * a + b * b + c * c);
}

static inline void report(const char *what, double err, const char *unit)
{
    printf("  max error %-40s %8.3f %s\n", what, err, unit);
}

/* ---- References: coefficient functions -------------------------------- */

START_TEST(test_coef_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_coef.txt", 5, &n);
    double (*const f[4])(double) = {rot_so3_coef_a, rot_so3_coef_b, rot_so3_coef_c,
                                    rot_so3_coef_d};
    static const char *name[4] = {"rot_so3_coef_a", "rot_so3_coef_b", "rot_so3_coef_c",
                                  "rot_so3_coef_d"};
    double worst[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        const double *r = d + 5 * i;
        double t = r[0];
        for (int k = 0; k < 4; k++) {
            /* D is only meaningful (and documented) for |t| < 2 pi; past it,
             * test it where the closed form does not cancel */
            double v = f[k](t), vm = f[k](-t);
            double e = t_ulps(v, r[1 + k]);
            ck_assert_msg(e <= 4.0, "%s(%.17g) = %.17g, ref %.17g (%.0f ulps)", name[k], t, v,
                          r[1 + k], e);
            ck_assert_msg(v == vm, "%s is not even at %.17g", name[k], t);
            worst[k] = fmax(worst[k], e);
        }
    }
    for (int k = 0; k < 4; k++)
        report(name[k], worst[k], "ulps");
    free(d);
}
END_TEST

/* ---- The coefficient family (src/so3_coefs.h) -------------------------
 * Against tests/data/coef_family.txt (tests/gen_coef_refs.py: mpmath at 40
 * digits, each value as a double-double so the error is measured against
 * the exact value), at 0, 1e-300, 1e-8, both sides of every threshold (a
 * few ulps each way), pi, 2 pi - 1e-3, a grid and huge t. Both regimes
 * (the half-angle pair from libm, and from numerics.h's table), and the
 * public rot_so3_coef_b..d, which must be the family bit for bit. */

/* Error of got against hi + lo in ulps of hi (exact zero: any non-zero got
 * counts in units of the smallest subnormal). */
static double dd_ulps(double got, double hi, double lo)
{
    double u = nextafter(fabs(hi), (double)INFINITY) - fabs(hi);
    return fabs((got - hi) - lo) / u;
}

START_TEST(test_coef_family)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/coef_family.txt", 11, &n);
    static const char *name[5] = {"beta", "gamma", "d", "dbeta", "dgamma"};
    /* bounds in ulps: accurate regime (the public bounds for beta, gamma,
     * d: rotkit.h "Accuracy."), fast regime (beta from the polynomial
     * pair; the others do not depend on it below the thresholds) */
    static const double bound[2][5] = {{4.0, 3.0, 3.0, 4.0, 8.0}, {6.0, 3.0, 3.0, 4.0, 8.0}};
    double worst[2][5] = {{0}};
    unsigned all = ROT_I_SO3_GAMMA | ROT_I_SO3_DERIV | ROT_I_SO3_D;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + 11 * i;
        double t = r[0];
        for (int regime = 0; regime < 2; regime++) {
            rot_i_so3_coefs c = regime == 0 ? rot_i_so3_coefs_at(t, all)
                                            : rot_i_so3_coefs_vec(rot_i_vec3(t, 0.0, 0.0), all);
            rot_i_so3_coefs cm = regime == 0
                                     ? rot_i_so3_coefs_at(-t, all)
                                     : rot_i_so3_coefs_vec(rot_i_vec3(0.0, -t, 0.0), all);
            double v[5] = {c.beta, c.gamma, c.d, c.dbeta, c.dgamma};
            double vm[5] = {cm.beta, cm.gamma, cm.d, cm.dbeta, cm.dgamma};
            for (int k = 0; k < 5; k++) {
                double hi = r[1 + 2 * k], lo = r[2 + 2 * k];
                if (isnan(hi)) /* d past 2 pi: outside its domain */
                    continue;
                double e = dd_ulps(v[k], hi, lo);
                ck_assert_msg(e <= bound[regime][k],
                              "%s (regime %d) at t = %.17g: %.17g, ref %.17g (%.2f ulps)",
                              name[k], regime, t, v[k], hi, e);
                ck_assert_msg(v[k] == vm[k], "%s (regime %d) not even at %.17g", name[k], regime,
                              t);
                worst[regime][k] = fmax(worst[regime][k], e);
            }
        }
        /* the single-coefficient functions and the public ones are the
         * accurate regime, bit for bit */
        rot_i_so3_coefs c = rot_i_so3_coefs_at(t, all);
        ck_assert(rot_i_so3_beta(t) == c.beta && rot_so3_coef_b(t) == c.beta);
        ck_assert(rot_i_so3_gamma(t) == c.gamma && rot_so3_coef_c(t) == c.gamma);
        ck_assert(rot_i_so3_dbeta(t) == c.dbeta && rot_i_so3_dgamma(t) == c.dgamma);
        if (!isnan(r[5]))
            ck_assert(rot_i_so3_d(t) == c.d && rot_so3_coef_d(t) == c.d);
    }
    char label[64];
    for (int regime = 0; regime < 2; regime++)
        for (int k = 0; k < 5; k++) {
            snprintf(label, sizeof label, "family %s (%s)", name[k],
                     regime == 0 ? "libm pair" : "table pair");
            report(label, worst[regime][k], "ulps");
        }
    free(d);
}
END_TEST

/* Non-finite t gives NaN in every coefficient, in both regimes. */
START_TEST(test_coef_family_nonfinite)
{
    const double bad[3] = {(double)NAN, (double)INFINITY, -(double)INFINITY};
    unsigned all = ROT_I_SO3_GAMMA | ROT_I_SO3_DERIV | ROT_I_SO3_D;
    for (int i = 0; i < 3; i++) {
        rot_i_so3_coefs a = rot_i_so3_coefs_at(bad[i], all);
        rot_i_so3_coefs b = rot_i_so3_coefs_vec(rot_i_vec3(bad[i], 0.0, 0.0), all);
        ck_assert(isnan(a.beta) && isnan(a.gamma) && isnan(a.d) && isnan(a.dbeta) &&
                  isnan(a.dgamma));
        ck_assert(isnan(b.beta) && isnan(b.gamma) && isnan(b.d) && isnan(b.dbeta) &&
                  isnan(b.dgamma));
    }
}
END_TEST

START_TEST(test_coef_exact_zero)
{
    ck_assert(rot_so3_coef_a(0.0) == 1.0);
    ck_assert(rot_so3_coef_b(0.0) == 0.5);
    ck_assert(rot_so3_coef_c(0.0) == 1.0 / 6.0);
    ck_assert(rot_so3_coef_d(0.0) == 1.0 / 12.0);
    ck_assert(rot_so3_coef_a(-0.0) == 1.0);
    /* monotone through every threshold: no jump at a branch switch */
    static const double th[] = {1e-4, 2e-4, 2.5, 3.0};
    double (*const f[4])(double) = {rot_so3_coef_a, rot_so3_coef_b, rot_so3_coef_c,
                                    rot_so3_coef_d};
    for (int k = 0; k < 4; k++) {
        for (size_t j = 0; j < sizeof th / sizeof th[0]; j++) {
            double x = th[j], lo = nextafter(x, 0.0), hi = nextafter(x, 10.0);
            double a = f[k](lo), b = f[k](x), c = f[k](hi);
            /* a, b are decreasing for k < 3 and increasing for D */
            if (k < 3)
                ck_assert_msg(a >= b - 2 * EPS * b && b >= c - 2 * EPS * b, "coef %d at %g", k, x);
            else
                ck_assert_msg(a <= b + 2 * EPS * b && b <= c + 2 * EPS * b, "coef d at %g", x);
        }
    }
}
END_TEST

/* ---- References: exp, log, Jacobians ---------------------------------- */

/* core_exp.txt: phi(3) | q(4) | R(9) | J_r(9) | J_r^-1(9) */
#define ECOLS 34

START_TEST(test_exp_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_exp.txt", ECOLS, &n);
    double worst = 0.0, worst_skew = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + ECOLS * i;
        rot_vec3 phi = vrow(r);
        rot_mat3 ref = mrow(r + 7), m;
        rot_so3_exp(&phi, &m);
        double e = mrel(&m, &ref);
        ck_assert_msg(e <= 4.0, "row %zu: exp %.2f eps", i, e);
        worst = fmax(worst, e);
        /* the skew part sin(t) n to relative accuracy where it is not a
         * cancellation of O(1) entries (t <= 2: sin t >= 0.9 |R|) */
        if (safe_norm(phi) <= 2.0) {
            rot_vec3 a, ar;
            rot_so3_vee(&m, &a);
            rot_so3_vee(&ref, &ar);
            double es = vrel(a, ar);
            ck_assert_msg(es <= 4.0, "row %zu: skew part of exp %.2f eps", i, es);
            worst_skew = fmax(worst_skew, es);
        }
    }
    report("rot_so3_exp (normwise)", worst, "eps");
    report("rot_so3_exp skew part (relative)", worst_skew, "eps");
    free(d);
}
END_TEST

START_TEST(test_log_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_exp.txt", ECOLS, &n);
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *r = d + ECOLS * i;
        rot_vec3 phi = vrow(r), out = {SENT, SENT, SENT};
        rot_mat3 R = mrow(r + 7);
        ck_assert_int_eq(rot_so3_log(&R, &out), ROT_OK);
        /* R is exp(phi) rounded: the log is well conditioned (a few eps
         * relative to |phi|, also near 0 where the skew entries carry it);
         * at |phi| = pi (to rounding) phi and -phi are both right */
        double e = vrel(out, phi);
        if (safe_norm(phi) > T_PI - 1e-15) {
            rot_vec3 mphi = rot_i_scale(phi, -1.0);
            e = fmin(e, vrel(out, mphi));
        }
        ck_assert_msg(e <= 4.0, "row %zu: log %.2f eps (%.17g %.17g %.17g)", i, e, out.x, out.y,
                      out.z);
        /* |phi| <= pi up to the rounding of its components */
        ck_assert(safe_norm(out) <= T_PI * (1.0 + 2 * EPS));
        worst = fmax(worst, e);
    }
    report("rot_so3_log (normwise rel. |phi|)", worst, "eps");
    free(d);
}
END_TEST

START_TEST(test_jacobian_ref)
{
    size_t n;
    double *d = load(ROT_TEST_DATA "/core_exp.txt", ECOLS, &n);
    double worst[4] = {0, 0, 0, 0}, worst_skew = 0.0;
    static const char *name[4] = {"rot_so3_jacobian_right", "rot_so3_jacobian_left",
                                  "rot_so3_jacobian_right_inverse",
                                  "rot_so3_jacobian_left_inverse"};
    for (size_t i = 0; i < n; i++) {
        const double *r = d + ECOLS * i;
        rot_vec3 phi = vrow(r);
        rot_mat3 jr = mrow(r + 16), jri = mrow(r + 25);
        rot_mat3 ref[4] = {jr, mtrans(&jr), jri, mtrans(&jri)}, m[4];
        rot_so3_jacobian_right(&phi, &m[0]);
        rot_so3_jacobian_left(&phi, &m[1]);
        rot_so3_jacobian_right_inverse(&phi, &m[2]);
        rot_so3_jacobian_left_inverse(&phi, &m[3]);
        for (int k = 0; k < 4; k++) {
            double e = mrel(&m[k], &ref[k]);
            ck_assert_msg(e <= 4.0, "row %zu: %s %.2f eps", i, name[k], e);
            worst[k] = fmax(worst[k], e);
            /* J - I to relative accuracy in its skew part (-B phi for J_r,
             * +phi/2 for J_r^-1), which is what small-angle users see */
            rot_mat3 a = msub_identity(&m[k]), b = msub_identity(&ref[k]);
            rot_vec3 va, vb;
            rot_so3_vee(&a, &va);
            rot_so3_vee(&b, &vb);
            double es = vrel(va, vb);
            ck_assert_msg(es <= 4.0, "row %zu: %s skew part %.2f eps", i, name[k], es);
            worst_skew = fmax(worst_skew, es);
        }
    }
    for (int k = 0; k < 4; k++)
        report(name[k], worst[k], "eps");
    report("Jacobians, skew part (relative)", worst_skew, "eps");
    free(d);
}
END_TEST

START_TEST(test_log_errors)
{
    rot_vec3 out = {SENT, SENT, SENT};
    rot_vec3 phi = {0.3, -0.2, 1.0};
    rot_mat3 R, m;
    rot_so3_exp(&phi, &R);
    ck_assert_int_eq(rot_so3_log(NULL, &out), ROT_EINVAL);
    ck_assert_int_eq(rot_so3_log(&R, NULL), ROT_EINVAL);
    m = R;
    m.m[0][0] += 3.0 * ROT_MAT3_TOLERANCE;
    ck_assert_int_eq(rot_so3_log(&m, &out), ROT_EDOM);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            m.m[i][j] = -R.m[i][j];
    ck_assert_int_eq(rot_so3_log(&m, &out), ROT_EDOM);
    m = R;
    m.m[2][1] = ROT_NAN;
    ck_assert_int_eq(rot_so3_log(&m, &out), ROT_EDOM);
    m.m[2][1] = (double)INFINITY;
    ck_assert_int_eq(rot_so3_log(&m, &out), ROT_EDOM);
    ck_assert(out.x == SENT && out.y == SENT && out.z == SENT);
}
END_TEST

/* ---- hat, vee, matrix helpers ----------------------------------------- */

START_TEST(test_hat_vee_matrix)
{
    rot_vec3 v = {1.5, -2.0, 0.25}, w = {0.5, 3.0, -1.0}, x, c;
    rot_mat3 h;
    rot_so3_hat(&v, &h);
    rot_mat3_apply(&h, &w, &x);
    c = rot_i_cross(v, w);
    ck_assert(x.x == c.x && x.y == c.y && x.z == c.z);
    ck_assert(h.m[0][0] == 0 && h.m[1][1] == 0 && h.m[2][2] == 0);
    rot_vec3 back;
    rot_so3_vee(&h, &back);
    ck_assert(back.x == v.x && back.y == v.y && back.z == v.z);
    /* vee of any matrix: axial vector of its skew part */
    rot_mat3 a = {{{1, 2, 3}, {4, 5, 6}, {7, 8, 10}}};
    rot_so3_vee(&a, &back);
    ck_assert(back.x == (8 - 6) / 2.0 && back.y == (3 - 7) / 2.0 && back.z == (4 - 2) / 2.0);
    ck_assert(rot_mat3_det(&a) == -3.0);
    rot_mat3 t, p, id;
    rot_mat3_transpose(&a, &t);
    ck_assert(t.m[0][1] == 4 && t.m[1][0] == 2 && t.m[2][0] == 3);
    rot_mat3 al = a;
    rot_mat3_transpose(&al, &al);
    ck_assert(memcmp(&al, &t, sizeof al) == 0);
    rot_mat3_mul(&a, &t, &p);
    ck_assert(p.m[0][0] == 14 && p.m[0][1] == 32 && p.m[2][2] == 213 && p.m[1][2] == 128);
    al = a;
    rot_mat3_mul(&al, &t, &al);
    ck_assert(memcmp(&al, &p, sizeof al) == 0);
    al = t;
    rot_mat3_mul(&a, &al, &al);
    ck_assert(memcmp(&al, &p, sizeof al) == 0);
    rot_mat3_identity(&id);
    rot_mat3_mul(&a, &id, &p);
    ck_assert(memcmp(&p, &a, sizeof p) == 0);
    rot_vec3 e = {1, 1, 1};
    rot_mat3_apply(&a, &e, &x);
    ck_assert(x.x == 6 && x.y == 15 && x.z == 25);
}
END_TEST

/* ---- Property tests over hard rotations -------------------------------- */

static rot_vec3 hard_phi(int k)
{
    const double s = 1.0 / sqrt(14.0); /* skew axis (1, 2, 3)/sqrt(14) */
    const rot_vec3 sk = {s, 2 * s, 3 * s};
    switch (k) {
    case 0: return rot_i_vec3(0, 0, 0);
    case 1: return rot_i_vec3(TINY, 0, 0);
    case 2: return rot_i_vec3(0, 1e-300, 0);
    case 3: return rot_i_scale(sk, 1e-10);
    case 4: return rot_i_scale(sk, 1e-8);
    case 5: return rot_i_vec3(0, 0, 2e-8);
    case 6: return rot_i_scale(sk, 1e-4);
    case 7: return rot_i_scale(sk, 1.0);
    case 8: return rot_i_vec3(T_PI, 0, 0);
    case 9: return rot_i_vec3(0, T_PI, 0);
    case 10: return rot_i_vec3(0, 0, T_PI);
    case 11: return rot_i_scale(sk, T_PI);
    case 12: return rot_i_scale(sk, T_PI - 1e-12);
    case 13: return rot_i_vec3(0, T_PI - 1e-6, 0);
    case 14: return rot_i_vec3(-2.5, 0.5, 0.1);
    case 15: return rot_i_scale(sk, -3.0);
    default: return rot_i_vec3(0.7, -0.2, 1.1);
    }
}
#define NHARD 17

static rot_quat hard_quat(int k)
{
    const double s = 1.0 / sqrt(14.0);
    rot_quat q;
    int neg = k >= 10;
    switch (k % 10) {
    case 0: q = rot_i_quat(0, 0, 0, 1); break;
    case 1: q = rot_i_quat(1e-10 * s, 2e-10 * s, 3e-10 * s, 1); break;
    case 2: q = rot_i_quat(0x1p-1074, 0, 0, 1); break;
    case 3: q = rot_i_quat(1, 0, 0, 0); break;
    case 4: q = rot_i_quat(0, 1, 0, 0); break;
    case 5: q = rot_i_quat(0, 0, 1, 0); break;
    case 6: q = rot_i_quat(s, 2 * s, 3 * s, 0); break;
    case 7: { /* pi - 1e-12 about the skew axis */
        rot_vec3 p = {(T_PI - 1e-12) * s, (T_PI - 1e-12) * 2 * s, (T_PI - 1e-12) * 3 * s};
        rot_quat_from_rotvec(&p, &q);
        break;
    }
    case 8: q = rot_i_quat(0.3, -0.1, 0.5, 0.8); break;
    default: q = rot_i_quat(-0.5, 0.5, 0.5, -0.5); break;
    }
    return neg ? rot_i_qneg(q) : q;
}
#define NHARDQ 20

/* Relative error with a floor of a few subnormal ulps (at subnormal angles
 * the relative accuracy of the components is lost to underflow). */
static inline double rel_or_abs(rot_vec3 c, rot_vec3 r)
{
    return t_vec_diff(&c, &r) / fmax(EPS * vmax(r), 4 * TINY);
}

START_TEST(test_exp_log_round_trips)
{
    for (int k = 0; k < NHARDQ; k++) {
        rot_quat q = hard_quat(k), q2, nq = rot_i_qneg(q);
        rot_vec3 phi, phin;
        rot_quat_to_rotvec(&q, &phi);
        rot_quat_to_rotvec(&nq, &phin);
        if (q.w != 0.0)
            ck_assert_msg(memcmp(&phi, &phin, sizeof phi) == 0, "q and -q, case %d", k);
        else
            ck_assert(phi.x == -phin.x && phi.y == -phin.y && phi.z == -phin.z);
        rot_quat_from_rotvec(&phi, &q2);
        double u = rot_quat_norm(&q);
        rot_quat qu = rot_i_quat(q.x / u, q.y / u, q.z / u, q.w / u);
        ck_assert_msg(t_quat_diff(&q2, &qu) <= 4 * EPS, "exp(log q) case %d", k);
        /* matrix route */
        rot_mat3 R, R2;
        rot_quat_to_mat3(&q, &R);
        rot_vec3 phim;
        ck_assert_int_eq(rot_so3_log(&R, &phim), ROT_OK);
        rot_so3_exp(&phim, &R2);
        ck_assert_msg(t_mat_diff(&R, &R2) <= 4 * EPS, "exp(log R) case %d", k);
        /* matrix <-> quaternion */
        rot_quat q3;
        ck_assert_int_eq(rot_quat_from_mat3(&R, &q3), ROT_OK);
        ck_assert_msg(t_quat_diff(&q3, &qu) <= 4 * EPS, "from_mat3(to_mat3 q) case %d", k);
        rot_mat3 Rn;
        rot_quat_to_mat3(&nq, &Rn);
        ck_assert(t_mat_diff(&R, &Rn) == 0.0);
    }
    for (int k = 0; k < NHARD; k++) {
        rot_vec3 phi = hard_phi(k), back, backm;
        double t = safe_norm(phi);
        rot_quat q;
        rot_quat_from_rotvec(&phi, &q);
        rot_quat_to_rotvec(&q, &back);
        rot_mat3 R, Rq;
        rot_so3_exp(&phi, &R);
        rot_quat_to_mat3(&q, &Rq);
        ck_assert(t_mat_diff(&R, &Rq) == 0.0); /* exp is the matrix of Exp */
        ck_assert_int_eq(rot_so3_log(&R, &backm), ROT_OK);
        if (t < T_PI - 1e-15) {
            ck_assert_msg(rel_or_abs(back, phi) <= 4.0, "log(exp phi) case %d: %.2f", k,
                          rel_or_abs(back, phi));
            ck_assert_msg(rel_or_abs(backm, phi) <= 4.0, "so3 log(exp phi) case %d: %.2f", k,
                          rel_or_abs(backm, phi));
        } else {
            /* at pi: phi or -phi; beyond pi: the same rotation */
            rot_quat q2;
            rot_quat_from_rotvec(&back, &q2);
            ck_assert(t_quat_diff(&q, &q2) <= 4 * EPS);
            rot_mat3 R2;
            rot_so3_exp(&backm, &R2);
            ck_assert(t_mat_diff(&R, &R2) <= 4 * EPS);
            ck_assert(safe_norm(back) <= T_PI * (1 + 2 * EPS));
            ck_assert(safe_norm(backm) <= T_PI * (1 + 2 * EPS));
        }
        /* matrix <-> quaternion */
        rot_quat qm;
        rot_mat3 Rb;
        ck_assert_int_eq(rot_quat_from_mat3(&R, &qm), ROT_OK);
        rot_quat_to_mat3(&qm, &Rb);
        ck_assert_msg(t_mat_diff(&R, &Rb) <= 4 * EPS, "to_mat3(from_mat3 R) case %d", k);
        ck_assert(t_quat_diff(&qm, &q) <= 4 * EPS);
    }
}
END_TEST

START_TEST(test_jacobian_identities)
{
    double worst_lr = 0.0, worst_inv = 0.0;
    for (int k = 0; k < NHARD; k++) {
        rot_vec3 phi = hard_phi(k), mphi = rot_i_scale(phi, -1.0);
        rot_mat3 jr, jl, jri, jli, R, t, a, b;
        rot_so3_jacobian_right(&phi, &jr);
        rot_so3_jacobian_left(&phi, &jl);
        rot_so3_jacobian_right_inverse(&phi, &jri);
        rot_so3_jacobian_left_inverse(&phi, &jli);
        rot_so3_exp(&phi, &R);
        /* J_l = R J_r */
        rot_mat3_mul(&R, &jr, &t);
        double e = t_mat_diff(&t, &jl) / EPS;
        ck_assert_msg(e <= 6.0, "J_l = R J_r case %d: %.2f eps", k, e);
        worst_lr = fmax(worst_lr, e);
        /* J_l(phi) = J_r(-phi) = J_r(phi)^T, the same for the inverses */
        rot_so3_jacobian_right(&mphi, &a);
        ck_assert(memcmp(&a, &jl, sizeof a) == 0);
        b = mtrans(&jr);
        ck_assert(memcmp(&b, &jl, sizeof b) == 0);
        rot_so3_jacobian_right_inverse(&mphi, &a);
        ck_assert(memcmp(&a, &jli, sizeof a) == 0);
        b = mtrans(&jri);
        ck_assert(memcmp(&b, &jli, sizeof b) == 0);
        /* J J^-1 = J^-1 J = I */
        rot_mat3 pairs[4][2] = {{jr, jri}, {jri, jr}, {jl, jli}, {jli, jl}};
        for (int p = 0; p < 4; p++) {
            rot_mat3_mul(&pairs[p][0], &pairs[p][1], &t);
            rot_mat3 d = msub_identity(&t);
            double ei = mmax(&d) / EPS;
            ck_assert_msg(ei <= 8.0, "J J^-1 = I case %d pair %d: %.2f eps", k, p, ei);
            worst_inv = fmax(worst_inv, ei);
        }
    }
    report("J_l - R J_r", worst_lr, "eps");
    report("J J^-1 - I", worst_inv, "eps");
}
END_TEST

/* Central difference of the Jacobians, column k, step h:
 *   which 0: J_r e = d/dh Log(Exp(phi)^-1 Exp(phi + h e))
 *   which 1: J_l e = d/dh Log(Exp(phi + h e) Exp(phi)^-1)
 *   which 2: J_r^-1 e = d/dh Log(Exp(phi) Exp(h e))
 *   which 3: J_l^-1 e = d/dh Log(Exp(h e) Exp(phi))
 * Returns the max abs error over the three columns. */
static double fd_error(rot_vec3 phi, int which, double h)
{
    rot_mat3 J;
    switch (which) {
    case 0: rot_so3_jacobian_right(&phi, &J); break;
    case 1: rot_so3_jacobian_left(&phi, &J); break;
    case 2: rot_so3_jacobian_right_inverse(&phi, &J); break;
    default: rot_so3_jacobian_left_inverse(&phi, &J); break;
    }
    rot_quat q, qi;
    rot_quat_from_rotvec(&phi, &q);
    rot_quat_conj(&q, &qi);
    double err = 0.0;
    for (int k = 0; k < 3; k++) {
        rot_vec3 g[2];
        for (int s = 0; s < 2; s++) {
            double hs = s == 0 ? h : -h;
            rot_vec3 e = {k == 0 ? hs : 0.0, k == 1 ? hs : 0.0, k == 2 ? hs : 0.0};
            rot_vec3 pe = rot_i_add(phi, e);
            rot_quat qpe, qe, p;
            rot_quat_from_rotvec(&pe, &qpe);
            rot_quat_from_rotvec(&e, &qe);
            switch (which) {
            case 0: rot_quat_mul(&qi, &qpe, &p); break;
            case 1: rot_quat_mul(&qpe, &qi, &p); break;
            case 2: rot_quat_mul(&q, &qe, &p); break;
            default: rot_quat_mul(&qe, &q, &p); break;
            }
            rot_quat_to_rotvec(&p, &g[s]);
        }
        rot_vec3 dfd = rot_i_scale(rot_i_sub(g[0], g[1]), 0.5 / h);
        rot_vec3 col = {J.m[0][k], J.m[1][k], J.m[2][k]};
        err = fmax(err, t_vec_diff(&dfd, &col));
    }
    return err;
}

START_TEST(test_jacobian_finite_differences)
{
    static const char *name[4] = {"J_r", "J_l", "J_r^-1", "J_l^-1"};
    int ratio_checks = 0;
    double worst_c = 0.0;
    for (int k = 0; k < NHARD; k++) {
        rot_vec3 phi = hard_phi(k);
        for (int w = 0; w < 4; w++) {
            /* Log(Exp(phi) Exp(h e)) jumps at |.| = pi: the inverse
             * Jacobians are checked only away from it */
            if (w >= 2 && safe_norm(phi) > T_PI - 1e-2)
                continue;
            const double h = 1e-3;
            double e1 = fd_error(phi, w, h), e2 = fd_error(phi, w, h / 2);
            /* truncation c h^2 with c of order one, plus rounding eps/h */
            double c = e1 / (h * h);
            worst_c = fmax(worst_c, c);
            ck_assert_msg(e1 <= h * h + 1e-12, "%s case %d: FD error %.3g", name[w], k, e1);
            if (e1 > 1e-9) { /* well above rounding: the error must be O(h^2) */
                double ratio = e1 / e2;
                ck_assert_msg(ratio > 3.5 && ratio < 4.5, "%s case %d: FD error ratio %.3f",
                              name[w], k, ratio);
                ratio_checks++;
            }
        }
    }
    ck_assert(ratio_checks >= 10); /* the O(h^2) check did run */
    printf("  FD: max error / h^2 = %.3f over the hard list, %d O(h^2) ratio checks\n", worst_c,
           ratio_checks);
}
END_TEST

/* First order, stated as in the header: Exp(phi + d) = Exp(phi) Exp(J_r d)
 * and = Exp(J_l d) Exp(phi), with an error O(|d|^2). */
START_TEST(test_jacobian_first_order)
{
    t_rng g = {5};
    for (int k = 0; k < NHARD; k++) {
        rot_vec3 phi = hard_phi(k);
        rot_mat3 jr, jl;
        rot_so3_jacobian_right(&phi, &jr);
        rot_so3_jacobian_left(&phi, &jl);
        rot_vec3 dir = {t_rng_normal(&g), t_rng_normal(&g), t_rng_normal(&g)};
        dir = rot_i_scale(dir, 1.0 / t_vnorm(&dir));
        double err[2][2];
        for (int s = 0; s < 2; s++) {
            double h = s == 0 ? 1e-4 : 5e-5;
            rot_vec3 dd = rot_i_scale(dir, h), pd = rot_i_add(phi, dd), a, b;
            rot_quat q, qpd, qa, qb, r1, r2;
            rot_quat_from_rotvec(&phi, &q);
            rot_quat_from_rotvec(&pd, &qpd);
            rot_mat3_apply(&jr, &dd, &a);
            rot_mat3_apply(&jl, &dd, &b);
            rot_quat_from_rotvec(&a, &qa);
            rot_quat_from_rotvec(&b, &qb);
            rot_quat_mul(&q, &qa, &r1);
            rot_quat_mul(&qb, &q, &r2);
            err[s][0] = rot_quat_distance(&qpd, &r1);
            err[s][1] = rot_quat_distance(&qpd, &r2);
        }
        for (int w = 0; w < 2; w++) {
            ck_assert_msg(err[0][w] <= 1e-8, "first order case %d: %.3g", k, err[0][w]);
            if (err[0][w] > 1e-11)
                ck_assert_msg(err[0][w] / err[1][w] > 3.0 && err[0][w] / err[1][w] < 5.0,
                              "first order case %d: ratio %.3f", k, err[0][w] / err[1][w]);
        }
    }
}
END_TEST

static Suite *so3_suite(void)
{
    Suite *s = suite_create("so3");
    ADD_CASE(s, test_coef_ref);
    ADD_CASE(s, test_coef_exact_zero);
    ADD_CASE(s, test_coef_family);
    ADD_CASE(s, test_coef_family_nonfinite);
    ADD_CASE(s, test_exp_ref);
    ADD_CASE(s, test_log_ref);
    ADD_CASE(s, test_jacobian_ref);
    ADD_CASE(s, test_log_errors);
    ADD_CASE(s, test_hat_vee_matrix);
    ADD_CASE(s, test_exp_log_round_trips);
    ADD_CASE(s, test_jacobian_identities);
    ADD_CASE(s, test_jacobian_finite_differences);
    ADD_CASE(s, test_jacobian_first_order);
    return s;
}

int main(void)
{
    return t_run_suite(so3_suite());
}
