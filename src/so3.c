/*
 * so3.c -- SO(3) matrices: products, hat/vee, exp/log, the coefficient
 * functions of the Rodrigues series and the left/right Jacobians.
 *
 * References: Barfoot, "State Estimation for Robotics" (2017), sec. 7.1
 * (Jacobians, eqs. 7.77-7.87); Sola, Deray, Atchuthan, "A micro Lie theory
 * for state estimation in robotics" (2018), eqs. 143-146.
 */
#include "internal.h"
#include "so3_coefs.h"

void rot_mat3_identity(rot_mat3 *out)
{
    if (!out)
        return;
    memset(out, 0, sizeof *out);
    out->m[0][0] = out->m[1][1] = out->m[2][2] = 1.0;
}

void rot_mat3_mul(const rot_mat3 *a, const rot_mat3 *b, rot_mat3 *out)
{
    if (!a || !b || !out)
        return;
    *out = rot_i_mat3_mul(a, b);
}

void rot_mat3_transpose(const rot_mat3 *a, rot_mat3 *out)
{
    if (!a || !out)
        return;
    *out = rot_i_mat3_transpose(a);
}

void rot_mat3_apply(const rot_mat3 *a, const rot_vec3 *v, rot_vec3 *out)
{
    if (!a || !v || !out)
        return;
    *out = rot_i_mat3_apply(a, *v);
}

double rot_mat3_det(const rot_mat3 *a)
{
    if (!a)
        return ROT_NAN;
    return rot_i_mat3_det(a);
}

void rot_so3_hat(const rot_vec3 *v, rot_mat3 *out)
{
    if (!v || !out)
        return;
    rot_vec3 w = *v;
    out->m[0][0] = 0.0;  out->m[0][1] = -w.z; out->m[0][2] = w.y;
    out->m[1][0] = w.z;  out->m[1][1] = 0.0;  out->m[1][2] = -w.x;
    out->m[2][0] = -w.y; out->m[2][1] = w.x;  out->m[2][2] = 0.0;
}

void rot_so3_vee(const rot_mat3 *m, rot_vec3 *out)
{
    if (!m || !out)
        return;
    *out = rot_i_vec3(0.5 * (m->m[2][1] - m->m[1][2]), 0.5 * (m->m[0][2] - m->m[2][0]),
                      0.5 * (m->m[1][0] - m->m[0][1]));
}

void rot_so3_exp(const rot_vec3 *phi, rot_mat3 *out)
{
    if (!phi || !out)
        return;
    *out = rot_i_mat3_from_quat_unit(rot_i_quat_exp(*phi));
}

rot_status rot_so3_log(const rot_mat3 *r, rot_vec3 *out)
{
    if (!r || !out)
        return ROT_EINVAL;
    if (!rot_i_mat3_is_rotation(r))
        return ROT_EDOM;
    *out = rot_i_quat_log(rot_i_quat_from_rotation(r));
    return ROT_OK;
}

/* ---- Coefficient functions ------------------------------------------
 * The family in so3_coefs.h (thresholds and their error budgets there). */

double rot_so3_coef_a(double t)
{
    return rot_i_sinc(t);
}

double rot_so3_coef_b(double t)
{
    return rot_i_so3_beta(t);
}

double rot_so3_coef_c(double t)
{
    return rot_i_so3_gamma(t);
}

double rot_so3_coef_d(double t)
{
    return rot_i_so3_d(t);
}

/* ---- Jacobians --------------------------------------------------------- */

/* I + b [phi]x + c [phi]x^2, with [phi]x^2 = phi phi^T - |phi|^2 I. */
static rot_mat3 so3_series(rot_vec3 p, double b, double c)
{
    double xx = p.x * p.x, yy = p.y * p.y, zz = p.z * p.z;
    rot_mat3 j;
    j.m[0][0] = 1.0 - c * (yy + zz);
    j.m[1][1] = 1.0 - c * (xx + zz);
    j.m[2][2] = 1.0 - c * (xx + yy);
    j.m[0][1] = c * p.x * p.y - b * p.z;
    j.m[1][0] = c * p.x * p.y + b * p.z;
    j.m[0][2] = c * p.x * p.z + b * p.y;
    j.m[2][0] = c * p.x * p.z - b * p.y;
    j.m[1][2] = c * p.y * p.z - b * p.x;
    j.m[2][1] = c * p.y * p.z + b * p.x;
    return j;
}

rot_mat3 rot_i_jacobian(rot_vec3 phi, double sign_b)
{
    rot_i_so3_coefs k = rot_i_so3_coefs_at(rot_i_norm3(phi), ROT_I_SO3_GAMMA);
    return so3_series(phi, sign_b * k.beta, k.gamma);
}

void rot_so3_jacobian_right(const rot_vec3 *phi, rot_mat3 *out)
{
    if (!phi || !out)
        return;
    *out = rot_i_jacobian(*phi, -1.0);
}

void rot_so3_jacobian_left(const rot_vec3 *phi, rot_mat3 *out)
{
    if (!phi || !out)
        return;
    *out = rot_i_jacobian(*phi, 1.0);
}

void rot_so3_jacobian_right_inverse(const rot_vec3 *phi, rot_mat3 *out)
{
    if (!phi || !out)
        return;
    *out = so3_series(*phi, 0.5, rot_i_so3_d(rot_i_norm3(*phi)));
}

void rot_so3_jacobian_left_inverse(const rot_vec3 *phi, rot_mat3 *out)
{
    if (!phi || !out)
        return;
    *out = so3_series(*phi, -0.5, rot_i_so3_d(rot_i_norm3(*phi)));
}
