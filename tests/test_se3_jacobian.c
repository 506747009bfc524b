/* test_se3_jacobian.c -- rot_se3_adjoint and the left/right Jacobians of
 * SE(3) and their inverses.
 *
 * References, all independent of src/se3_jacobian.c:
 *   - the adjoint: (Adj(T) xi)^ = T xi^ T^-1 with the 4x4 products written
 *     out here, and log(T exp(xi) T^-1) = Adj(T) xi (rot_se3_exp/log are
 *     checked against mpmath in test_se3.c);
 *   - the Jacobians: the defining series J_l(xi) = sum_n ad(xi)^n/(n+1)!,
 *     J_r(xi) = sum_n (-ad(xi))^n/(n+1)! (Barfoot 2017, eq. 7.82), summed
 *     in long double with ad(xi) = [[[phi]x, [rho]x], [0, [phi]x]]
 *     transcribed here; their inverses by Gauss-Jordan elimination of that
 *     reference (long double); and central finite differences of
 *     rot_se3_exp: exp(xi + d) = exp(xi) exp(J_r d) = exp(J_l d) exp(xi);
 *   - closed forms at phi = 0: [[I, +-[rho]x/2], [0, I]].
 */
#include "testutil.h"

#include "testutil_case.h"

typedef long double ld;

static rot_vec3 v3(double x, double y, double z)
{
    rot_vec3 v = {x, y, z};
    return v;
}

static rot_twist tw(rot_vec3 rho, rot_vec3 phi)
{
    rot_twist x = {rho, phi};
    return x;
}

static rot_vec3 axis_angle(double ax, double ay, double az, double angle)
{
    double n = sqrt(ax * ax + ay * ay + az * az);
    return v3(ax / n * angle, ay / n * angle, az / n * angle);
}

/* The hard cases: phi = 0, tiny, moderate, near pi, pi. */
#define N_CASES 12
static rot_twist case_xi(int k)
{
    switch (k) {
    case 0: return tw(v3(1.0, -2.0, 0.5), v3(0.0, 0.0, 0.0));
    case 1: return tw(v3(1.0, -2.0, 0.5), axis_angle(1, 2, 3, 1e-12));
    case 2: return tw(v3(0.3, 0.1, -0.7), axis_angle(0, 0, 1, 1e-9));
    case 3: return tw(v3(2.0, 1.0, -1.0), axis_angle(-1, 0.5, 2, 1e-6));
    case 4: return tw(v3(2.0, 1.0, -1.0), axis_angle(3, -1, 2, 1e-3));
    case 5: return tw(v3(-1.0, 4.0, 2.0), axis_angle(1, 2, 3, 1.0));
    case 6: return tw(v3(3.0, -1.0, 0.25), axis_angle(0.2, -0.9, 0.4, 2.0));
    case 7: return tw(v3(1.5, -0.5, 2.0), axis_angle(-2, 1, 1, 2.9));
    case 8: return tw(v3(1.0, -2.0, 0.5), axis_angle(1, 2, 3, T_PI - 1e-6));
    case 9: return tw(v3(0.7, 0.2, -1.1), axis_angle(0, 1, 0, 3.141592653589793));
    case 10: return tw(v3(0.0, 0.0, 0.0), axis_angle(1, -1, 0.5, 2.5));
    default: return tw(v3(1e-3, 2e-3, -5e-4), axis_angle(5, -3, 1, 3.0));
    }
}

static double rho_norm(const rot_twist *x)
{
    return t_vnorm(&x->rho);
}

/* ---- long-double references -------------------------------------------- */

static void ld_hat(rot_vec3 v, ld h[3][3])
{
    h[0][0] = 0; h[0][1] = -(ld)v.z; h[0][2] = (ld)v.y;
    h[1][0] = (ld)v.z; h[1][1] = 0; h[1][2] = -(ld)v.x;
    h[2][0] = -(ld)v.y; h[2][1] = (ld)v.x; h[2][2] = 0;
}

static void ld_ad(const rot_twist *x, ld sign, ld a[6][6])
{
    ld f[3][3], p[3][3];
    ld_hat(x->phi, f);
    ld_hat(x->rho, p);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            a[i][j] = sign * f[i][j];
            a[i][j + 3] = sign * p[i][j];
            a[i + 3][j] = 0;
            a[i + 3][j + 3] = sign * f[i][j];
        }
}

/* sum_{n < 80} (sign ad)^n / (n+1)!. */
static void ref_jacobian(const rot_twist *x, ld sign, ld out[6][6])
{
    ld a[6][6], term[6][6], tmp[6][6];
    ld_ad(x, sign, a);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            term[i][j] = i == j ? 1 : 0;
            out[i][j] = term[i][j];
        }
    for (int n = 1; n < 80; n++) {
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                ld s = 0;
                for (int k = 0; k < 6; k++)
                    s += term[i][k] * a[k][j];
                tmp[i][j] = s / (ld)(n + 1);
            }
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                term[i][j] = tmp[i][j];
                out[i][j] += term[i][j];
            }
    }
}

/* Gauss-Jordan with partial pivoting. */
static void ld_inverse(ld m[6][6], ld inv[6][6])
{
    ld a[6][12];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            a[i][j] = m[i][j];
            a[i][j + 6] = i == j ? 1 : 0;
        }
    for (int c = 0; c < 6; c++) {
        int piv = c;
        for (int r = c + 1; r < 6; r++)
            if (fabsl(a[r][c]) > fabsl(a[piv][c]))
                piv = r;
        for (int j = 0; j < 12; j++) {
            ld t = a[c][j];
            a[c][j] = a[piv][j];
            a[piv][j] = t;
        }
        ld d = a[c][c];
        for (int j = 0; j < 12; j++)
            a[c][j] /= d;
        for (int r = 0; r < 6; r++)
            if (r != c) {
                ld f = a[r][c];
                for (int j = 0; j < 12; j++)
                    a[r][j] -= f * a[c][j];
            }
    }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            inv[i][j] = a[i][j + 6];
}

static double diff_ld(double a[6][6], ld b[6][6])
{
    double d = 0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            d = fmax(d, fabs((double)((ld)a[i][j] - b[i][j])));
    return d;
}

static double diff66(double a[6][6], double b[6][6])
{
    double d = 0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            d = fmax(d, fabs(a[i][j] - b[i][j]));
    return d;
}

static void apply6(double m[6][6], const rot_twist *x, rot_twist *out)
{
    double v[6] = {x->rho.x, x->rho.y, x->rho.z, x->phi.x, x->phi.y, x->phi.z}, r[6];
    for (int i = 0; i < 6; i++) {
        r[i] = 0;
        for (int j = 0; j < 6; j++)
            r[i] += m[i][j] * v[j];
    }
    out->rho = v3(r[0], r[1], r[2]);
    out->phi = v3(r[3], r[4], r[5]);
}

static double tw_get(const rot_twist *x, int k)
{
    const double v[6] = {x->rho.x, x->rho.y, x->rho.z, x->phi.x, x->phi.y, x->phi.z};
    return v[k];
}

static void tw_set(rot_twist *x, int k, double val)
{
    double *p[6] = {&x->rho.x, &x->rho.y, &x->rho.z, &x->phi.x, &x->phi.y, &x->phi.z};
    *p[k] = val;
}

/* ---- tests --------------------------------------------------------------- */

START_TEST(test_jacobians_vs_series)
{
    for (int c = 0; c < N_CASES; c++) {
        rot_twist x = case_xi(c);
        double tol = 1e-14 * (1.0 + rho_norm(&x)) * (1.0 + rho_norm(&x));
        double jl[6][6], jr[6][6], jli[6][6], jri[6][6];
        ld rl[6][6], rr[6][6], rli[6][6], rri[6][6];
        rot_se3_jacobian_left(&x, jl);
        rot_se3_jacobian_right(&x, jr);
        rot_se3_jacobian_left_inverse(&x, jli);
        rot_se3_jacobian_right_inverse(&x, jri);
        ref_jacobian(&x, 1, rl);
        ref_jacobian(&x, -1, rr);
        ld_inverse(rl, rli);
        ld_inverse(rr, rri);
        ck_assert_msg(diff_ld(jl, rl) < tol, "J_l case %d: %g", c, diff_ld(jl, rl));
        ck_assert_msg(diff_ld(jr, rr) < tol, "J_r case %d: %g", c, diff_ld(jr, rr));
        ck_assert_msg(diff_ld(jli, rli) < tol, "J_l^-1 case %d: %g", c, diff_ld(jli, rli));
        ck_assert_msg(diff_ld(jri, rri) < tol, "J_r^-1 case %d: %g", c, diff_ld(jri, rri));
        /* J J^-1 = I */
        double pl[6][6], pr[6][6], id[6][6];
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                pl[i][j] = pr[i][j] = 0;
                id[i][j] = i == j;
                for (int k = 0; k < 6; k++) {
                    pl[i][j] += jl[i][k] * jli[k][j];
                    pr[i][j] += jr[i][k] * jri[k][j];
                }
            }
        ck_assert_msg(diff66(pl, id) < tol, "J_l J_l^-1 case %d: %g", c, diff66(pl, id));
        ck_assert_msg(diff66(pr, id) < tol, "J_r J_r^-1 case %d: %g", c, diff66(pr, id));
    }
}
END_TEST

START_TEST(test_jacobians_at_zero_exact)
{
    rot_twist x = tw(v3(0.75, -2.5, 1.25), v3(0.0, 0.0, 0.0));
    double jl[6][6], jr[6][6], jli[6][6], jri[6][6];
    rot_se3_jacobian_left(&x, jl);
    rot_se3_jacobian_right(&x, jr);
    rot_se3_jacobian_left_inverse(&x, jli);
    rot_se3_jacobian_right_inverse(&x, jri);
    /* [rho]x / 2 */
    double h[3][3] = {{0, -0.625, -1.25}, {0.625, 0, -0.375}, {1.25, 0.375, 0}};
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double e = i == j ? 1.0 : 0.0, q = 0.0;
            if (i < 3 && j >= 3)
                q = h[i][j - 3];
            ck_assert(jl[i][j] == e + q);
            ck_assert(jr[i][j] == e - q);
            ck_assert(jli[i][j] == e - q);
            ck_assert(jri[i][j] == e + q);
        }
}
END_TEST

/* Column k of J_r by central differences of exp: log(exp(xi)^-1 exp(xi +-
 * h e_k)) / 2h; J_l likewise with log(exp(xi +- h e_k) exp(xi)^-1). */
START_TEST(test_jacobians_vs_finite_differences)
{
    const double h = 1e-6;
    for (int c = 0; c < N_CASES; c++) {
        rot_twist x = case_xi(c);
        if (t_vnorm(&x.phi) > 3.1)
            continue; /* xi + h e_k would cross pi: log is discontinuous there */
        double jl[6][6], jr[6][6];
        rot_se3_jacobian_left(&x, jl);
        rot_se3_jacobian_right(&x, jr);
        rot_pose e, ei;
        ck_assert_int_eq(rot_se3_exp(&x, &e), ROT_OK);
        rot_pose_inverse(&e, &ei);
        for (int k = 0; k < 6; k++) {
            rot_twist xp = x, xm = x;
            tw_set(&xp, k, tw_get(&x, k) + h);
            tw_set(&xm, k, tw_get(&x, k) - h);
            rot_pose ep, em, d;
            rot_twist lp, lm, gp, gm;
            ck_assert_int_eq(rot_se3_exp(&xp, &ep), ROT_OK);
            ck_assert_int_eq(rot_se3_exp(&xm, &em), ROT_OK);
            rot_pose_compose(&ei, &ep, &d);
            ck_assert_int_eq(rot_se3_log(&d, &lp), ROT_OK);
            rot_pose_compose(&ei, &em, &d);
            ck_assert_int_eq(rot_se3_log(&d, &lm), ROT_OK);
            rot_pose_compose(&ep, &ei, &d);
            ck_assert_int_eq(rot_se3_log(&d, &gp), ROT_OK);
            rot_pose_compose(&em, &ei, &d);
            ck_assert_int_eq(rot_se3_log(&d, &gm), ROT_OK);
            double tol = 2e-8 * (1.0 + rho_norm(&x));
            for (int i = 0; i < 6; i++) {
                double fr = (tw_get(&lp, i) - tw_get(&lm, i)) / (2 * h);
                double fl = (tw_get(&gp, i) - tw_get(&gm, i)) / (2 * h);
                ck_assert_msg(fabs(fr - jr[i][k]) < tol, "J_r fd case %d (%d,%d): %g vs %g", c,
                              i, k, fr, jr[i][k]);
                ck_assert_msg(fabs(fl - jl[i][k]) < tol, "J_l fd case %d (%d,%d): %g vs %g", c,
                              i, k, fl, jl[i][k]);
            }
        }
    }
}
END_TEST

static void mat4_mul(const rot_mat4 *a, const rot_mat4 *b, rot_mat4 *c)
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0;
            for (int k = 0; k < 4; k++)
                s += a->m[i][k] * b->m[k][j];
            c->m[i][j] = s;
        }
}

static void twist_hat4(const rot_twist *x, rot_mat4 *m)
{
    memset(m, 0, sizeof *m);
    m->m[0][1] = -x->phi.z; m->m[0][2] = x->phi.y;
    m->m[1][0] = x->phi.z; m->m[1][2] = -x->phi.x;
    m->m[2][0] = -x->phi.y; m->m[2][1] = x->phi.x;
    m->m[0][3] = x->rho.x; m->m[1][3] = x->rho.y; m->m[2][3] = x->rho.z;
}

START_TEST(test_adjoint)
{
    t_rng rng = {12345};
    for (int c = 0; c < 200; c++) {
        rot_pose p;
        p.q = t_rng_quat(&rng);
        p.t = v3(4 * t_rng_normal(&rng), 4 * t_rng_normal(&rng), 4 * t_rng_normal(&rng));
        rot_twist x = tw(v3(t_rng_normal(&rng), t_rng_normal(&rng), t_rng_normal(&rng)),
                         v3(t_rng_normal(&rng), t_rng_normal(&rng), t_rng_normal(&rng)));
        double a[6][6];
        rot_se3_adjoint(&p, a);
        rot_twist ax;
        apply6(a, &x, &ax);
        /* (Adj xi)^ = T xi^ T^-1 */
        rot_mat4 t4, ti4, h4, m1, m2, ha;
        rot_pose pi;
        rot_pose_inverse(&p, &pi);
        rot_pose_to_mat4(&p, &t4);
        rot_pose_to_mat4(&pi, &ti4);
        twist_hat4(&x, &h4);
        mat4_mul(&t4, &h4, &m1);
        mat4_mul(&m1, &ti4, &m2);
        twist_hat4(&ax, &ha);
        double scale = 1.0 + t_vnorm(&p.t);
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++)
                ck_assert_msg(fabs(m2.m[i][j] - ha.m[i][j]) < 1e-14 * 8 * scale * scale,
                              "adjoint case %d", c);
        /* log(T exp(xi) T^-1) = Adj(T) xi, |phi| < pi */
        rot_twist xs = tw(x.rho, x.phi);
        double n = t_vnorm(&x.phi);
        if (n > 3.0) {
            xs.phi = v3(x.phi.x / n * 3.0, x.phi.y / n * 3.0, x.phi.z / n * 3.0);
            apply6(a, &xs, &ax);
        }
        rot_pose e, d1, d2;
        rot_twist l;
        ck_assert_int_eq(rot_se3_exp(&xs, &e), ROT_OK);
        rot_pose_compose(&p, &e, &d1);
        rot_pose_compose(&d1, &pi, &d2);
        ck_assert_int_eq(rot_se3_log(&d2, &l), ROT_OK);
        for (int k = 0; k < 6; k++)
            ck_assert_msg(fabs(tw_get(&l, k) - tw_get(&ax, k)) < 1e-12 * scale * scale,
                          "log(T exp T^-1) case %d comp %d: %g vs %g", c, k, tw_get(&l, k),
                          tw_get(&ax, k));
    }
}
END_TEST

/* Sophus/manif identities: J_l(xi) = Adj(exp(xi)) J_r(xi); Adj(AB) =
 * Adj(A) Adj(B); Adj(T^-1) = Adj(T)^-1. */
START_TEST(test_identities)
{
    for (int c = 0; c < N_CASES; c++) {
        rot_twist x = case_xi(c);
        rot_pose e;
        ck_assert_int_eq(rot_se3_exp(&x, &e), ROT_OK);
        double a[6][6], jl[6][6], jr[6][6], prod[6][6];
        rot_se3_adjoint(&e, a);
        rot_se3_jacobian_left(&x, jl);
        rot_se3_jacobian_right(&x, jr);
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                prod[i][j] = 0;
                for (int k = 0; k < 6; k++)
                    prod[i][j] += a[i][k] * jr[k][j];
            }
        double tol = 1e-13 * (1 + rho_norm(&x)) * (1 + rho_norm(&x));
        ck_assert_msg(diff66(prod, jl) < tol, "J_l = Adj J_r case %d: %g", c,
                      diff66(prod, jl));
    }
    t_rng rng = {99};
    for (int c = 0; c < 50; c++) {
        rot_pose p1 = {t_rng_quat(&rng), v3(t_rng_normal(&rng), t_rng_normal(&rng), 1.0)};
        rot_pose p2 = {t_rng_quat(&rng), v3(-1.0, t_rng_normal(&rng), t_rng_normal(&rng))};
        rot_pose p12, p1i;
        rot_pose_compose(&p1, &p2, &p12);
        rot_pose_inverse(&p1, &p1i);
        double a1[6][6], a2[6][6], a12[6][6], a1i[6][6], pr[6][6], pi[6][6], id[6][6];
        rot_se3_adjoint(&p1, a1);
        rot_se3_adjoint(&p2, a2);
        rot_se3_adjoint(&p12, a12);
        rot_se3_adjoint(&p1i, a1i);
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) {
                pr[i][j] = pi[i][j] = 0;
                id[i][j] = i == j;
                for (int k = 0; k < 6; k++) {
                    pr[i][j] += a1[i][k] * a2[k][j];
                    pi[i][j] += a1[i][k] * a1i[k][j];
                }
            }
        ck_assert(diff66(pr, a12) < 1e-13);
        ck_assert(diff66(pi, id) < 1e-13);
    }
}
END_TEST

/* The adjoint normalises q; q and -q give the same matrix. */
START_TEST(test_adjoint_scale_sign)
{
    rot_pose p = {{0.2, -0.4, 0.1, 0.8}, {1.0, 2.0, 3.0}};
    rot_pose m = {{-2.0, 4.0, -1.0, -8.0}, {1.0, 2.0, 3.0}};
    double a[6][6], b[6][6];
    rot_se3_adjoint(&p, a);
    rot_se3_adjoint(&m, b);
    ck_assert(diff66(a, b) < 1e-15);
    /* orthogonal rotation block */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int k = 0; k < 3; k++)
                s += a[k][i] * a[k][j];
            ck_assert(fabs(s - (i == j)) < 1e-15);
            ck_assert(a[i + 3][j] == 0.0);
            ck_assert(a[i + 3][j + 3] == a[i][j]);
        }
}
END_TEST

START_TEST(test_bad_input)
{
    double out[6][6];
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            out[i][j] = 42.0;
    rot_se3_adjoint(NULL, out);
    rot_se3_jacobian_left(NULL, out);
    rot_se3_jacobian_right(NULL, out);
    rot_se3_jacobian_left_inverse(NULL, out);
    rot_se3_jacobian_right_inverse(NULL, out);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            ck_assert(out[i][j] == 42.0);
    rot_pose p = {{0, 0, 0, 1}, {0, 0, 0}};
    rot_twist x = tw(v3(1, 2, 3), v3(0.1, 0.2, 0.3));
    rot_se3_adjoint(&p, NULL);
    rot_se3_jacobian_left(&x, NULL);
    rot_se3_jacobian_right_inverse(&x, NULL);
    /* non-finite / zero input: all NaN */
    rot_pose bad[3] = {{{0, 0, 0, 0}, {0, 0, 0}},
                       {{0, 0, (double)NAN, 1}, {0, 0, 0}},
                       {{0, 0, 0, 1}, {0, (double)INFINITY, 0}}};
    for (int b = 0; b < 3; b++) {
        rot_se3_adjoint(&bad[b], out);
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                ck_assert(isnan(out[i][j]));
    }
    rot_twist bx[2] = {tw(v3((double)NAN, 0, 0), v3(0, 0, 0)), tw(v3(0, 0, 0), v3(0, (double)INFINITY, 0))};
    void (*fns[4])(const rot_twist *, double[6][6]) = {
        rot_se3_jacobian_left, rot_se3_jacobian_right, rot_se3_jacobian_left_inverse,
        rot_se3_jacobian_right_inverse};
    for (int b = 0; b < 2; b++)
        for (int f = 0; f < 4; f++) {
            fns[f](&bx[b], out);
            for (int i = 0; i < 6; i++)
                for (int j = 0; j < 6; j++)
                    ck_assert(isnan(out[i][j]));
        }
}
END_TEST

/* The array forms: bit for bit the per-element functions, in place of an
 * independent reference (they promise exactly that); bad arguments write
 * nothing. */
START_TEST(test_batch_forms)
{
    enum { N = 9 };
    rot_pose p[N];
    rot_twist x[N];
    for (int i = 0; i < N; i++) {
        double a = 0.37 * i - 1.1;
        p[i] = (rot_pose){{sin(a), 0.3 * cos(a), 0.2, 1.0 + 0.1 * i}, {i - 4.0, 2.0 * a, 0.5}};
        x[i] = tw(v3(a, 1.0 - a, 0.25 * i), v3(0.4 * a, -0.3 * i, (i == 3) ? 0.0 : 3.1 - 0.1 * i));
    }
    x[4] = tw(v3(1, 2, 3), v3(0, 0, 0));                    /* phi = 0 */
    x[5] = tw(v3(0, 0, (double)NAN), v3(0, 0, 1));          /* NaN: all NaN */
    p[6].q = (rot_quat){0, 0, 0, 0};                        /* zero q: all NaN */
    static double out[N][6][6], ref[6][6];
    ck_assert_int_eq(rot_se3_adjoint_n(p, N, out), ROT_OK);
    for (int i = 0; i < N; i++) {
        rot_se3_adjoint(&p[i], ref);
        ck_assert(memcmp(out[i], ref, sizeof ref) == 0);
    }
    void (*fns[4])(const rot_twist *, double[6][6]) = {
        rot_se3_jacobian_left, rot_se3_jacobian_right, rot_se3_jacobian_left_inverse,
        rot_se3_jacobian_right_inverse};
    rot_se3_jacobian_kind kinds[4] = {ROT_SE3_JACOBIAN_LEFT, ROT_SE3_JACOBIAN_RIGHT,
                                      ROT_SE3_JACOBIAN_LEFT_INVERSE, ROT_SE3_JACOBIAN_RIGHT_INVERSE};
    for (int f = 0; f < 4; f++) {
        ck_assert_int_eq(rot_se3_jacobian_n(kinds[f], x, N, out), ROT_OK);
        for (int i = 0; i < N; i++) {
            fns[f](&x[i], ref);
            ck_assert(memcmp(out[i], ref, sizeof ref) == 0);
        }
    }
    /* bad arguments: nothing written */
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            out[0][i][j] = 42.0;
    ck_assert_int_eq(rot_se3_jacobian_n((rot_se3_jacobian_kind)4, x, N, out), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_jacobian_n((rot_se3_jacobian_kind)-1, x, N, out), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_jacobian_n(ROT_SE3_JACOBIAN_LEFT, NULL, N, out), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_jacobian_n(ROT_SE3_JACOBIAN_LEFT, x, N, NULL), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_adjoint_n(NULL, N, out), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_adjoint_n(p, (size_t)-1 / 100, out), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_jacobian_n(ROT_SE3_JACOBIAN_RIGHT, x, (size_t)-1 / 100, out), ROT_EINVAL);
    ck_assert_int_eq(rot_se3_adjoint_n(NULL, 0, NULL), ROT_OK);
    ck_assert_int_eq(rot_se3_jacobian_n(ROT_SE3_JACOBIAN_LEFT, NULL, 0, NULL), ROT_OK);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            ck_assert(out[0][i][j] == 42.0);
}
END_TEST

static Suite *suite(void)
{
    Suite *s = suite_create("se3_jacobian");
    ADD_CASE(s, test_jacobians_vs_series);
    ADD_CASE(s, test_jacobians_at_zero_exact);
    ADD_CASE(s, test_jacobians_vs_finite_differences);
    ADD_CASE(s, test_adjoint);
    ADD_CASE(s, test_identities);
    ADD_CASE(s, test_adjoint_scale_sign);
    ADD_CASE(s, test_bad_input);
    ADD_CASE(s, test_batch_forms);
    return s;
}

int main(void)
{
    return t_run_suite(suite());
}
