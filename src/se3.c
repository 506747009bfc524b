/*
 * se3.c -- rigid motions: the rot_pose type, its group operations, 4x4
 * matrices, and the SE(3) exponential and logarithm.
 *
 * References: Barfoot, "State Estimation for Robotics" (2017), ch. 7 (the
 * SE(3) exponential with V = J_l, the left Jacobian of SO(3), and its
 * closed-form inverse); Sola, Deray, Atchuthan, "A micro Lie theory for
 * state estimation in robotics" (2018, arXiv:1812.01537), SE(3) appendix
 * (the same V).
 */
#include "internal.h"

void rot_pose_identity(rot_pose *out)
{
    if (!out)
        return;
    out->q = rot_i_quat(0.0, 0.0, 0.0, 1.0);
    out->t = rot_i_vec3(0.0, 0.0, 0.0);
}

void rot_pose_compose(const rot_pose *a, const rot_pose *b, rot_pose *out)
{
    if (!a || !b || !out)
        return;
    rot_pose r;
    r.q = rot_i_qmul(a->q, b->q);
    r.t = rot_i_add(rot_i_rotate(a->q, b->t), a->t);
    *out = r;
}

void rot_pose_inverse(const rot_pose *p, rot_pose *out)
{
    if (!p || !out)
        return;
    rot_pose r;
    r.q = rot_i_qconj(p->q);
    r.t = rot_i_scale(rot_i_rotate(r.q, p->t), -1.0);
    *out = r;
}

void rot_pose_apply(const rot_pose *p, const rot_vec3 *x, rot_vec3 *out)
{
    if (!p || !x || !out)
        return;
    *out = rot_i_add(rot_i_rotate(p->q, *x), p->t);
}

void rot_pose_to_mat4(const rot_pose *p, rot_mat4 *out)
{
    if (!p || !out)
        return;
    rot_mat3 r;
    rot_quat_to_mat3(&p->q, &r);
    double t[3] = {p->t.x, p->t.y, p->t.z};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            out->m[i][j] = r.m[i][j];
        out->m[i][3] = t[i];
        out->m[3][i] = 0.0;
    }
    out->m[3][3] = 1.0;
}

rot_status rot_pose_from_mat4(const rot_mat4 *m, rot_pose *out)
{
    if (!m || !out)
        return ROT_EINVAL;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            if (!isfinite(m->m[i][j]))
                return ROT_EDOM;
    if (m->m[3][0] != 0.0 || m->m[3][1] != 0.0 || m->m[3][2] != 0.0 || m->m[3][3] != 1.0)
        return ROT_EDOM;
    rot_mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = m->m[i][j];
    rot_quat q;
    rot_status st = rot_quat_from_mat3(&r, &q);
    if (st != ROT_OK)
        return st;
    out->q = q;
    out->t = rot_i_vec3(m->m[0][3], m->m[1][3], m->m[2][3]);
    return ROT_OK;
}

/* V(phi) = J_l(phi) (Barfoot ch. 7), with the coefficient functions of
 * so3.c: series below their thresholds, so exact at 0 and accurate for tiny
 * angles; at phi = 0 the matrix is I exactly and V rho = rho bit for bit. */
rot_status rot_se3_exp(const rot_twist *xi, rot_pose *out)
{
    if (!xi || !out)
        return ROT_EINVAL;
    if (!rot_i_isfinite_vec3(&xi->rho) || !rot_i_isfinite_vec3(&xi->phi))
        return ROT_EDOM;
    rot_mat3 v = rot_i_jacobian(xi->phi, 1.0);
    out->t = rot_i_mat3_apply(&v, xi->rho);
    out->q = rot_i_quat_exp(xi->phi);
    return ROT_OK;
}

/* rho = J_l^-1(phi) t. For |phi| <= pi the coefficient
 * (1 - (t/2)cot(t/2))/t^2 lies in [1/12, 1/pi^2], computed by
 * rot_so3_coef_d without cancellation; the matrix is I exactly at phi = 0,
 * so a pure translation gives rho = t bit for bit. */
rot_status rot_se3_log(const rot_pose *p, rot_twist *out)
{
    if (!p || !out)
        return ROT_EINVAL;
    if (!rot_i_isfinite_quat(&p->q) || !rot_i_isfinite_vec3(&p->t))
        return ROT_EDOM;
    rot_quat u;
    if (!rot_i_quat_normalize(p->q, &u))
        return ROT_EDOM;
    rot_vec3 phi = rot_i_quat_log(u);
    rot_mat3 vinv;
    rot_so3_jacobian_left_inverse(&phi, &vinv);
    out->rho = rot_i_mat3_apply(&vinv, p->t);
    out->phi = phi;
    return ROT_OK;
}

rot_status rot_pose_interpolate_screw(const rot_pose *a, const rot_pose *b, double s,
                                      rot_pose *out)
{
    if (!a || !b || !out)
        return ROT_EINVAL;
    if (!isfinite(s) || !rot_i_isfinite_quat(&a->q) || !rot_i_isfinite_vec3(&a->t) ||
        !rot_i_isfinite_quat(&b->q) || !rot_i_isfinite_vec3(&b->t))
        return ROT_EDOM;
    rot_quat ua, ub;
    if (!rot_i_quat_normalize(a->q, &ua) || !rot_i_quat_normalize(b->q, &ub))
        return ROT_EDOM;
    if (s == 0.0) {
        *out = *a;
        return ROT_OK;
    }
    if (s == 1.0) {
        rot_pose r = *b;
        if (rot_i_qdot(a->q, b->q) < 0.0)
            r.q = rot_i_qneg(r.q);
        *out = r;
        return ROT_OK;
    }
    /* Relative motion D = a^-1 b = (ua^* ub, R(ua)^T (t_b - t_a)). */
    rot_pose d;
    d.q = rot_i_qmul(rot_i_qconj(ua), ub);
    d.t = rot_i_rotate(rot_i_qconj(ua), rot_i_sub(b->t, a->t));
    rot_twist xi;
    rot_status st = rot_se3_log(&d, &xi);
    if (st != ROT_OK)
        return st;
    xi.rho = rot_i_scale(xi.rho, s);
    xi.phi = rot_i_scale(xi.phi, s);
    rot_pose e;
    st = rot_se3_exp(&xi, &e);
    if (st != ROT_OK)
        return st;
    rot_pose r;
    r.q = rot_i_qmul(ua, e.q);
    r.t = rot_i_add(rot_i_rotate(ua, e.t), a->t);
    *out = r;
    return ROT_OK;
}
