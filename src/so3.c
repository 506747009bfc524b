/*
 * so3.c -- SO(3) matrices: products, hat/vee, exp/log, the coefficient
 * functions of the Rodrigues series and the left/right Jacobians.
 *
 * References: Barfoot, "State Estimation for Robotics" (2017), sec. 7.1
 * (Jacobians, eqs. 7.77-7.87); Sola, Deray, Atchuthan, "A micro Lie theory
 * for state estimation in robotics" (2018), eqs. 143-146.
 */
#include "internal.h"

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

/* ---- Coefficient functions ------------------------------------------- */

double rot_so3_coef_a(double t)
{
    return rot_i_sinc(t);
}

/* (1 - cos t)/t^2 = 2 sin^2(t/2)/t^2 = sinc(t/2)^2 / 2: no cancellation at
 * any t, so no series is needed beyond the one inside sinc. */
double rot_so3_coef_b(double t)
{
    double s = rot_i_sinc(0.5 * t);
    return 0.5 * s * s;
}

/* (t - sin t)/t^3. The closed form cancels: its relative error is about
 * 6 eps / t^2 for small t. Below |t| = 3 we sum the Taylor series
 * sum_k (-1)^k t^(2k) / (2k+3)!, whose 14 terms leave a truncation error
 * under 3e-19 relative at t = 3; at and above 3 the closed form loses at
 * most about one ulp (t - sin t >= 2.86 there). */
static const double coef_c_series[14] = {
    1.66666666666666657e-01,  -8.33333333333333322e-03, 1.98412698412698413e-04,
    -2.75573192239858925e-06, 2.50521083854417202e-08,  -1.60590438368216133e-10,
    7.64716373181981641e-13,  -2.81145725434552060e-15, 8.22063524662432950e-18,
    -1.95729410633912626e-20, 3.86817017063068413e-23,  -6.44695028438447359e-26,
    9.18368986379554601e-29,  -1.13099628864477159e-31,
};

double rot_so3_coef_c(double t)
{
    t = fabs(t);
    if (t < 3.0) {
        double t2 = t * t, s = 0.0;
        for (int k = 13; k >= 0; k--)
            s = s * t2 + coef_c_series[k];
        return s;
    }
    if (t < 1e100)
        return (t - sin(t)) / (t * t * t);
    return (1.0 - sin(t) / t) / t / t; /* t^3 would overflow past 5.6e102 */
}

/* (1 - (t/2) cot(t/2))/t^2 = sum_{k>=1} |B_2k| t^(2k-2) / (2k)! (Bernoulli
 * numbers; radius of convergence 2 pi). The closed form cancels like
 * 12 eps / t^2; below |t| = 2.5 the 23-term series is used (truncation
 * under 2e-18 relative at 2.5); above, the cancellation costs at most a
 * factor 1.7. */
static const double coef_d_series[23] = {
    8.33333333333333287e-02, 1.38888888888888894e-03, 3.30687830687830710e-05,
    8.26719576719576754e-07, 2.08767569878681002e-08, 5.28419013868749322e-10,
    1.33825365306846789e-11, 3.38968029632258272e-13, 8.58606205627784517e-15,
    2.17486869855806192e-16, 5.50900282836022953e-18, 1.39544646858125223e-19,
    3.53470703962946728e-21, 8.95351742703754628e-23, 2.26795245233768293e-24,
    5.74479066887220246e-26, 1.45517247561486496e-27, 3.68599494066531029e-29,
    9.33673425709504507e-31, 2.36502241570062995e-32, 5.99067176248213414e-34,
    1.51745488446829032e-35, 3.84375812545418860e-37,
};

double rot_so3_coef_d(double t)
{
    t = fabs(t);
    if (t < 2.5) {
        double t2 = t * t, s = 0.0;
        for (int k = 22; k >= 0; k--)
            s = s * t2 + coef_d_series[k];
        return s;
    }
    double h = 0.5 * t;
    if (t < 1e150)
        return (1.0 - h * cos(h) / sin(h)) / (t * t);
    return (1.0 - h * cos(h) / sin(h)) / t / t; /* t^2 would overflow */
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
    double t = rot_i_norm3(phi);
    return so3_series(phi, sign_b * rot_so3_coef_b(t), rot_so3_coef_c(t));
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
    *out = so3_series(*phi, 0.5, rot_so3_coef_d(rot_i_norm3(*phi)));
}

void rot_so3_jacobian_left_inverse(const rot_vec3 *phi, rot_mat3 *out)
{
    if (!phi || !out)
        return;
    *out = so3_series(*phi, -0.5, rot_so3_coef_d(rot_i_norm3(*phi)));
}
