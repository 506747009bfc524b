/*
 * se3_jacobian.c -- the adjoint of SE(3), the left and right Jacobians of
 * SE(3) and their inverses.
 *
 * References: Barfoot, "State Estimation for Robotics" (2017), sec. 7.1.5
 * and 7.1.6: eqs. 7.85-7.86 (J_l = [[J, Q], [0, J]] and the Q block),
 * 7.95 (the inverse), the adjoint [[C, r^ C], [0, C]] (eq. 7.30); Sola,
 * Deray, Atchuthan (2018, arXiv:1812.01537), appendix D (the same blocks,
 * right Jacobian J_r(xi) = J_l(-xi)).
 *
 * The SO(3) blocks are so3.c's (rot_i_jacobian, rot_so3_jacobian_*_inverse)
 * and the coefficients of Q come from so3_coefs.h: with t = |phi|,
 *   c1 = (t - sin t)/t^3                 = gamma
 *   c2 = (t^2 + 2 cos t - 2)/(2 t^4)     = (1 - 2 beta)/(2 t^2)
 *                                        = (gamma + dbeta)/2
 *     (1 - 2 beta = (1 - sinc t) + (sinc t - 2 beta) = t^2 (gamma + dbeta))
 *   c3 = (2 t - 3 sin t + t cos t)/(2 t^5) = -dgamma/2
 *     (dgamma = (beta - 3 gamma)/t^2 = -(2 t - 3 sin t + t cos t)/t^5)
 * so the series near 0 and their thresholds are the SO(3) ones (no second
 * copy): c2 = 1/24 and c3 = 1/120 at 0. In c2 the sum gamma + dbeta loses
 * at most a factor 2 (gamma in [1/pi^2, 1/6], dbeta in [-1/12, 0] on
 * [0, pi]).
 */
#include "se3_jacobian.h"

#include "so3_coefs.h"

static rot_mat3 m3_hat(rot_vec3 v)
{
    rot_mat3 h = {{{0.0, -v.z, v.y}, {v.z, 0.0, -v.x}, {-v.y, v.x, 0.0}}};
    return h;
}

static rot_mat3 m3_add(const rot_mat3 *a, const rot_mat3 *b)
{
    rot_mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = a->m[i][j] + b->m[i][j];
    return r;
}

/* Q(rho, phi) of Barfoot eq. 7.86. */
static rot_mat3 se3_q(rot_vec3 rho, rot_vec3 phi)
{
    rot_i_so3_coefs k = rot_i_so3_coefs_at(rot_i_norm3(phi), ROT_I_SO3_DERIV);
    double c1 = k.gamma, c2 = 0.5 * (k.gamma + k.dbeta), c3 = -0.5 * k.dgamma;
    rot_mat3 p = m3_hat(rho), f = m3_hat(phi);
    rot_mat3 fp = rot_i_mat3_mul(&f, &p), pf = rot_i_mat3_mul(&p, &f);
    rot_mat3 fpf = rot_i_mat3_mul(&fp, &f);
    rot_mat3 ffp = rot_i_mat3_mul(&f, &fp), pff = rot_i_mat3_mul(&pf, &f);
    rot_mat3 fpff = rot_i_mat3_mul(&fpf, &f), ffpf = rot_i_mat3_mul(&f, &fpf);
    rot_mat3 a2 = m3_add(&fp, &pf);
    a2 = m3_add(&a2, &fpf);
    rot_mat3 a3 = m3_add(&ffp, &pff);
    rot_mat3 a4 = m3_add(&fpff, &ffpf);
    rot_mat3 q;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            q.m[i][j] = 0.5 * p.m[i][j] + c1 * a2.m[i][j] +
                        c2 * (a3.m[i][j] - 3.0 * fpf.m[i][j]) + c3 * a4.m[i][j];
    return q;
}

static void mat6_blocks(const rot_mat3 *a, const rot_mat3 *b, const rot_mat3 *d,
                        rot_i_mat6 *out)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            out->m[i][j] = a->m[i][j];
            out->m[i][j + 3] = b->m[i][j];
            out->m[i + 3][j] = 0.0;
            out->m[i + 3][j + 3] = d->m[i][j];
        }
}

rot_i_mat6 rot_i_se3_jacobian_left(rot_vec3 rho, rot_vec3 phi, int inverse)
{
    rot_i_mat6 out;
    rot_mat3 q = se3_q(rho, phi);
    if (!inverse) {
        rot_mat3 j = rot_i_jacobian(phi, 1.0);
        mat6_blocks(&j, &q, &j, &out);
        return out;
    }
    rot_mat3 ji;
    rot_so3_jacobian_left_inverse(&phi, &ji);
    rot_mat3 jq = rot_i_mat3_mul(&ji, &q);
    rot_mat3 b = rot_i_mat3_mul(&jq, &ji);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            b.m[i][j] = -b.m[i][j];
    mat6_blocks(&ji, &b, &ji, &out);
    return out;
}

rot_i_mat6 rot_i_se3_adjoint_mat(const rot_mat3 *r, rot_vec3 t)
{
    rot_mat3 th = m3_hat(t);
    rot_mat3 tr = rot_i_mat3_mul(&th, r);
    rot_i_mat6 out;
    mat6_blocks(r, &tr, r, &out);
    return out;
}

rot_i_mat6 rot_i_se3_ad(rot_vec3 rho, rot_vec3 phi)
{
    rot_mat3 f = m3_hat(phi), p = m3_hat(rho);
    rot_i_mat6 out;
    mat6_blocks(&f, &p, &f, &out);
    return out;
}

void rot_i_mat6_mul(const rot_i_mat6 *a, const rot_i_mat6 *b, rot_i_mat6 *c)
{
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (int k = 0; k < 6; k++)
                s += a->m[i][k] * b->m[k][j];
            c->m[i][j] = s;
        }
}

static void nan6(double out[6][6])
{
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            out[i][j] = ROT_NAN;
}

static void copy6(const rot_i_mat6 *m, double out[6][6])
{
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            out[i][j] = m->m[i][j];
}

void rot_se3_adjoint(const rot_pose *p, double out[6][6])
{
    if (!p || !out)
        return;
    rot_quat u;
    if (!rot_i_isfinite_quat(&p->q) || !rot_i_isfinite_vec3(&p->t) ||
        !rot_i_quat_normalize(p->q, &u)) {
        nan6(out);
        return;
    }
    rot_mat3 r = rot_i_mat3_from_quat_unit(u);
    rot_i_mat6 a = rot_i_se3_adjoint_mat(&r, p->t);
    copy6(&a, out);
}

/* sign = +1: J_l(xi); -1: J_r(xi) = J_l(-xi). */
static void se3_jac(const rot_twist *xi, double sign, int inverse, double out[6][6])
{
    if (!xi || !out)
        return;
    if (!rot_i_isfinite_vec3(&xi->rho) || !rot_i_isfinite_vec3(&xi->phi)) {
        nan6(out);
        return;
    }
    rot_i_mat6 j = rot_i_se3_jacobian_left(rot_i_scale(xi->rho, sign),
                                           rot_i_scale(xi->phi, sign), inverse);
    copy6(&j, out);
}

void rot_se3_jacobian_left(const rot_twist *xi, double out[6][6])
{
    se3_jac(xi, 1.0, 0, out);
}

void rot_se3_jacobian_right(const rot_twist *xi, double out[6][6])
{
    se3_jac(xi, -1.0, 0, out);
}

void rot_se3_jacobian_left_inverse(const rot_twist *xi, double out[6][6])
{
    se3_jac(xi, 1.0, 1, out);
}

void rot_se3_jacobian_right_inverse(const rot_twist *xi, double out[6][6])
{
    se3_jac(xi, -1.0, 1, out);
}

rot_status rot_se3_adjoint_n(const rot_pose *p, size_t n, double (*out)[6][6])
{
    if (n == 0)
        return ROT_OK;
    if (!p || !out || !rot_i_size_ok(n, sizeof *out) || !rot_i_size_ok(n, sizeof *p))
        return ROT_EINVAL;
    for (size_t i = 0; i < n; i++)
        rot_se3_adjoint(&p[i], out[i]);
    return ROT_OK;
}

rot_status rot_se3_jacobian_n(rot_se3_jacobian_kind kind, const rot_twist *xi, size_t n,
                              double (*out)[6][6])
{
    double sign = 1.0;
    int inverse = 0;
    if ((unsigned)kind > (unsigned)ROT_SE3_JACOBIAN_RIGHT_INVERSE)
        return ROT_EINVAL; /* not a rot_se3_jacobian_kind */
    switch (kind) {
    case ROT_SE3_JACOBIAN_LEFT: sign = 1.0; inverse = 0; break;
    case ROT_SE3_JACOBIAN_RIGHT: sign = -1.0; inverse = 0; break;
    case ROT_SE3_JACOBIAN_LEFT_INVERSE: sign = 1.0; inverse = 1; break;
    case ROT_SE3_JACOBIAN_RIGHT_INVERSE: sign = -1.0; inverse = 1; break;
    }
    if (n == 0)
        return ROT_OK;
    if (!xi || !out || !rot_i_size_ok(n, sizeof *out) || !rot_i_size_ok(n, sizeof *xi))
        return ROT_EINVAL;
    for (size_t i = 0; i < n; i++)
        se3_jac(&xi[i], sign, inverse, out[i]);
    return ROT_OK;
}
