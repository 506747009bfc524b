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

/* ---- decoupled smoothing and mean --------------------------------------- */

/* World position of the body point c of a pose with unit quaternion u. */
static rot_vec3 se3_body_point(rot_quat u, rot_vec3 t, const rot_vec3 *c)
{
    return c ? rot_i_add(t, rot_i_rotate(u, *c)) : t;
}

rot_status rot_pose_smooth(rot_smooth_method method, const rot_pose *in, size_t n,
                           const double *weights, size_t width, const rot_vec3 *body_point,
                           const rot_smooth_options *opt, rot_pose *out,
                           rot_smooth_info *info)
{
    if (!in || !out || n == 0 || width == 0 || width % 2 == 0)
        return ROT_EINVAL;
    if (!rot_i_size_ok(width, sizeof(double))) /* before weights[] is read */
        return ROT_EINVAL;
    if ((unsigned)method >= (unsigned)ROT_SMOOTH_METHOD_COUNT)
        return ROT_EINVAL;
    /* the working copy (2 quaternions and a position per pose) bounds n
     * more tightly than the input array does */
    if (!rot_i_size_ok(n, sizeof(rot_quat) * 2 + sizeof(rot_vec3)))
        return ROT_EINVAL;
    if (body_point && !rot_i_isfinite_vec3(body_point))
        return ROT_EDOM;
    for (size_t k = 0; k < n; k++)
        if (!rot_i_isfinite_vec3(&in[k].t))
            return ROT_EDOM;
    unsigned char *buf = malloc(n * (2 * sizeof(rot_quat) + sizeof(rot_vec3)));
    if (!buf)
        return ROT_ENOMEM;
    rot_quat *qin = (rot_quat *)(void *)buf, *qout = qin + n;
    rot_vec3 *p = (rot_vec3 *)(void *)(qout + n);
    for (size_t k = 0; k < n; k++)
        qin[k] = in[k].q;
    rot_status st = rot_smooth_ex(method, qin, n, weights, width, opt, qout, info);
    if (st != ROT_OK) {
        free(buf);
        return st;
    }
    /* Every quaternion is non-zero and finite now (rot_smooth_ex checked). */
    for (size_t k = 0; k < n; k++) {
        rot_quat u;
        if (!rot_i_quat_normalize(qin[k], &u)) {
            free(buf);
            return ROT_EDOM;
        }
        p[k] = se3_body_point(u, in[k].t, body_point);
        if (!rot_i_isfinite_vec3(&p[k])) {
            free(buf);
            return ROT_EDOM;
        }
    }
    /* The convolution of the positions, the window truncated at the ends
     * and its weights renormalised as rot_smooth does for the rotations.
     * The smoothed translations go to qin's slots (no longer needed; a
     * rot_quat slot holds a rot_vec3), and out is written only at the end,
     * so out may alias in. */
    size_t h = width / 2;
    rot_vec3 *tout = (rot_vec3 *)(void *)qin;
    for (size_t k = 0; k < n; k++) {
        size_t j0 = k < h ? h - k : 0;
        size_t j1 = (n - 1 - k < h) ? h + (n - 1 - k) : 2 * h;
        double ws = 0.0;
        rot_vec3 s = rot_i_vec3(0.0, 0.0, 0.0);
        for (size_t j = j0; j <= j1; j++) {
            double w = weights ? weights[j] : 1.0;
            ws += w;
            s = rot_i_add(s, rot_i_scale(p[k + j - h], w));
        }
        /* ws > 0: rot_smooth_ex refuses windows of zero weight. */
        s = rot_i_scale(s, 1.0 / ws);
        rot_quat u = qout[k];
        tout[k] = body_point ? rot_i_sub(s, rot_i_rotate(u, *body_point)) : s;
    }
    for (size_t k = 0; k < n; k++) {
        out[k].q = qout[k];
        out[k].t = tout[k];
    }
    free(buf);
    return ROT_OK;
}

rot_status rot_pose_mean(rot_mean_method method, const rot_pose *poses, const double *weights,
                         size_t n, const rot_vec3 *body_point, const rot_mean_options *opt,
                         rot_pose *out, rot_mean_info *info)
{
    if (!poses || !out || n == 0)
        return ROT_EINVAL;
    if ((unsigned)method > (unsigned)ROT_MEAN_MEDIAN)
        return ROT_EINVAL;
    /* before any array is read: the poses (and the copy of n quaternions) */
    if (!rot_i_size_ok(n, sizeof(rot_pose)))
        return ROT_EINVAL;
    if (body_point && !rot_i_isfinite_vec3(body_point))
        return ROT_EDOM;
    for (size_t k = 0; k < n; k++)
        if (!rot_i_isfinite_vec3(&poses[k].t))
            return ROT_EDOM;
    rot_quat *q = malloc(n * sizeof *q);
    if (!q)
        return ROT_ENOMEM;
    for (size_t k = 0; k < n; k++)
        q[k] = poses[k].q;
    rot_quat m;
    rot_status st = rot_mean_ex(method, q, weights, n, opt, &m, info);
    if (st != ROT_OK && st != ROT_ENOCONV) {
        free(q);
        return st;
    }
    /* Weights were validated by rot_mean_ex (finite, >= 0, sum > 0). */
    double ws = 0.0;
    rot_vec3 s = rot_i_vec3(0.0, 0.0, 0.0);
    for (size_t k = 0; k < n; k++) {
        double w = weights ? weights[k] : 1.0;
        if (w == 0.0)
            continue;
        rot_quat u = rot_i_quat(0.0, 0.0, 0.0, 1.0);
        (void)rot_i_quat_normalize(q[k], &u); /* checked by rot_mean_ex */
        s = rot_i_add(s, rot_i_scale(se3_body_point(u, poses[k].t, body_point), w));
        ws += w;
    }
    free(q);
    s = rot_i_scale(s, 1.0 / ws);
    if (!rot_i_isfinite_vec3(&s))
        return ROT_EDOM;
    rot_quat u = rot_i_quat(0.0, 0.0, 0.0, 1.0);
    (void)rot_i_quat_normalize(m, &u); /* unit already */
    out->q = m;
    out->t = body_point ? rot_i_sub(s, rot_i_rotate(u, *body_point)) : s;
    return st;
}
