/*
 * quat.c -- quaternion core: products, norms, exp/log, axis-angle,
 * conversions to and from matrices, geodesic distance; version and status
 * strings.
 */
#include "internal.h"

int rot_version(void)
{
    return ROT_VERSION_NUMBER;
}

#define ROT_STR2(x) #x
#define ROT_STR(x) ROT_STR2(x)

const char *rot_version_string(void)
{
    return ROT_STR(ROT_VERSION_MAJOR) "." ROT_STR(ROT_VERSION_MINOR) "." ROT_STR(
        ROT_VERSION_PATCH);
}

const char *rot_strerror(rot_status status)
{
    switch (status) {
    case ROT_OK: return "success";
    case ROT_EINVAL: return "bad argument (NULL pointer, bad count, size or option)";
    case ROT_EDOM: return "bad value (NaN/Inf, zero quaternion, not a rotation, unsorted times or negative weights)";
    case ROT_ENOMEM: return "out of memory";
    case ROT_ENOCONV: return "iteration did not converge";
    case ROT_EDEGENERATE: return "degenerate input: the answer is not unique";
    case ROT_ERANGE: return "result grew past a documented bound";
    case ROT_ENOTINIT: return "options not initialised (call rot_X_options_init or use ROT_X_OPTIONS_INIT)";
    }
    return "unknown status";
}

void rot_quat_identity(rot_quat *out)
{
    if (!out)
        return;
    *out = rot_i_quat(0.0, 0.0, 0.0, 1.0);
}

void rot_quat_mul(const rot_quat *a, const rot_quat *b, rot_quat *out)
{
    if (!a || !b || !out)
        return;
    *out = rot_i_qmul(*a, *b);
}

void rot_quat_conj(const rot_quat *q, rot_quat *out)
{
    if (!q || !out)
        return;
    *out = rot_i_qconj(*q);
}

rot_status rot_quat_inverse(const rot_quat *q, rot_quat *out)
{
    if (!q || !out)
        return ROT_EINVAL;
    if (!rot_i_isfinite_quat(q))
        return ROT_EDOM;
    double s = rot_i_qdot(*q, *q);
    if (rot_i_sq_safe(s)) {
        *out = rot_i_quat(-q->x / s, -q->y / s, -q->z / s, q->w / s);
        return ROT_OK;
    }
    /* Outside the safe range: q^-1 = (q/m)^* / (m |q/m|^2) with m = 2^e. */
    rot_quat p = *q;
    double m = fmax(fmax(fabs(p.x), fabs(p.y)), fmax(fabs(p.z), fabs(p.w)));
    if (!(m > 0.0))
        return ROT_EDOM;
    int e;
    (void)frexp(m, &e);
    p = rot_i_quat(ldexp(p.x, -e), ldexp(p.y, -e), ldexp(p.z, -e), ldexp(p.w, -e));
    s = rot_i_qdot(p, p);
    rot_quat r = rot_i_quat(ldexp(-p.x / s, -e), ldexp(-p.y / s, -e),
                            ldexp(-p.z / s, -e), ldexp(p.w / s, -e));
    if (!rot_i_isfinite_quat(&r))
        return ROT_ERANGE; /* |q| < 1/DBL_MAX: q^-1 is not representable */
    *out = r;
    return ROT_OK;
}

double rot_quat_dot(const rot_quat *a, const rot_quat *b)
{
    if (!a || !b)
        return ROT_NAN;
    return rot_i_qdot(*a, *b);
}

double rot_quat_norm(const rot_quat *q)
{
    if (!q)
        return ROT_NAN;
    double s = rot_i_qdot(*q, *q);
    if (rot_i_sq_safe(s))
        return sqrt(s);
    rot_quat p = *q;
    double m = fmax(fmax(fabs(p.x), fabs(p.y)), fmax(fabs(p.z), fabs(p.w)));
    if (!rot_i_isfinite_quat(&p))
        return isnan(p.x + p.y + p.z + p.w) ? ROT_NAN : (double)INFINITY;
    if (m == 0.0)
        return 0.0;
    int e;
    (void)frexp(m, &e);
    p = rot_i_quat(ldexp(p.x, -e), ldexp(p.y, -e), ldexp(p.z, -e), ldexp(p.w, -e));
    return ldexp(sqrt(rot_i_qdot(p, p)), e);
}

rot_status rot_quat_normalize(const rot_quat *q, rot_quat *out)
{
    if (!q || !out)
        return ROT_EINVAL;
    rot_quat r;
    if (!rot_i_quat_normalize(*q, &r))
        return ROT_EDOM;
    *out = r;
    return ROT_OK;
}

void rot_quat_rotate(const rot_quat *q, const rot_vec3 *v, rot_vec3 *out)
{
    if (!q || !v || !out)
        return;
    *out = rot_i_rotate(*q, *v);
}

void rot_quat_from_rotvec(const rot_vec3 *v, rot_quat *out)
{
    if (!v || !out)
        return;
    *out = rot_i_quat_exp(*v);
}

void rot_quat_to_rotvec(const rot_quat *q, rot_vec3 *out)
{
    if (!q || !out)
        return;
    *out = rot_i_quat_log(*q);
}

rot_status rot_quat_from_axis_angle(const rot_vec3 *axis, double angle, rot_quat *out)
{
    if (!axis || !out)
        return ROT_EINVAL;
    if (!rot_i_isfinite_vec3(axis) || !isfinite(angle))
        return ROT_EDOM;
    double n = rot_i_norm3(*axis);
    if (!(n > 0.0))
        return ROT_EDOM;
    double s = sin(0.5 * angle) / n;
    /* Divide component-wise first when n is huge or tiny, so s*axis cannot
     * overflow or lose everything to underflow. */
    rot_vec3 u = (n > ROT_SAFE_NORM_MIN && n < ROT_SAFE_NORM_MAX)
                     ? rot_i_scale(*axis, s)
                     : rot_i_scale(rot_i_vec3(axis->x / n, axis->y / n, axis->z / n),
                                   sin(0.5 * angle)); /* 1/n overflows for subnormal n */
    *out = rot_i_quat(u.x, u.y, u.z, cos(0.5 * angle));
    return ROT_OK;
}

rot_status rot_quat_to_axis_angle(const rot_quat *q, rot_vec3 *axis, double *angle)
{
    if (!q || !axis || !angle)
        return ROT_EINVAL;
    rot_quat u;
    if (!rot_i_quat_normalize(*q, &u))
        return ROT_EDOM;
    if (u.w < 0.0)
        u = rot_i_qneg(u);
    rot_vec3 v = rot_i_qvec(u);
    double vn = rot_i_norm3(v);
    if (vn == 0.0) {
        *axis = rot_i_vec3(1.0, 0.0, 0.0);
        *angle = 0.0;
        return ROT_OK;
    }
    *axis = rot_i_vec3(v.x / vn, v.y / vn, v.z / vn); /* 1/vn overflows for subnormal vn */
    *angle = 2.0 * atan2(vn, u.w);
    return ROT_OK;
}

void rot_quat_to_mat3(const rot_quat *q, rot_mat3 *out)
{
    if (!q || !out)
        return;
    rot_quat u = *q;
    double s = rot_i_qdot(u, u);
    if (!rot_i_sq_safe(s) && !rot_i_quat_rescale(&u)) {
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                out->m[i][j] = ROT_NAN;
        return;
    }
    *out = rot_i_mat3_from_quat_unit(u);
}

int rot_i_mat3_is_rotation(const rot_mat3 *m)
{
    if (!rot_i_isfinite_mat3(m))
        return 0;
    for (int i = 0; i < 3; i++) {
        for (int j = i; j < 3; j++) {
            double s = m->m[0][i] * m->m[0][j] + m->m[1][i] * m->m[1][j] +
                       m->m[2][i] * m->m[2][j];
            if (fabs(s - (i == j ? 1.0 : 0.0)) > ROT_MAT3_TOLERANCE)
                return 0;
        }
    }
    return rot_i_mat3_det(m) > 0.0;
}

rot_quat rot_i_quat_from_rotation(const rot_mat3 *m)
{
    const double(*a)[3] = m->m;
    double tr = a[0][0] + a[1][1] + a[2][2];
    rot_quat q;
    /* The four candidates 4w^2 = 1 + tr, 4x^2 = 1 + 2 m00 - tr, ...; the
     * largest is picked by comparing tr, m00, m11, m22. */
    if (tr >= a[0][0] && tr >= a[1][1] && tr >= a[2][2]) {
        double r = sqrt(1.0 + tr), s = 0.5 / r;
        q = rot_i_quat((a[2][1] - a[1][2]) * s, (a[0][2] - a[2][0]) * s,
                       (a[1][0] - a[0][1]) * s, 0.5 * r);
    } else if (a[0][0] >= a[1][1] && a[0][0] >= a[2][2]) {
        double r = sqrt(1.0 + a[0][0] - a[1][1] - a[2][2]), s = 0.5 / r;
        q = rot_i_quat(0.5 * r, (a[0][1] + a[1][0]) * s, (a[0][2] + a[2][0]) * s,
                       (a[2][1] - a[1][2]) * s);
    } else if (a[1][1] >= a[2][2]) {
        double r = sqrt(1.0 - a[0][0] + a[1][1] - a[2][2]), s = 0.5 / r;
        q = rot_i_quat((a[0][1] + a[1][0]) * s, 0.5 * r, (a[1][2] + a[2][1]) * s,
                       (a[0][2] - a[2][0]) * s);
    } else {
        double r = sqrt(1.0 - a[0][0] - a[1][1] + a[2][2]), s = 0.5 / r;
        q = rot_i_quat((a[0][2] + a[2][0]) * s, (a[1][2] + a[2][1]) * s, 0.5 * r,
                       (a[1][0] - a[0][1]) * s);
    }
    if (q.w < 0.0)
        q = rot_i_qneg(q);
    rot_quat u = q;
    (void)rot_i_quat_normalize(q, &u); /* removes the tolerance's slack */
    return u;
}

rot_status rot_quat_from_mat3(const rot_mat3 *m, rot_quat *out)
{
    if (!m || !out)
        return ROT_EINVAL;
    if (!rot_i_mat3_is_rotation(m))
        return ROT_EDOM;
    *out = rot_i_quat_from_rotation(m);
    return ROT_OK;
}

double rot_quat_distance(const rot_quat *a, const rot_quat *b)
{
    if (!a || !b)
        return ROT_NAN;
    rot_quat ua, ub;
    if (!rot_i_quat_normalize(*a, &ua) || !rot_i_quat_normalize(*b, &ub))
        return ROT_NAN;
    rot_quat d = rot_i_qmul(rot_i_qconj(ua), ub);
    return 2.0 * atan2(rot_i_norm3(rot_i_qvec(d)), fabs(d.w));
}
