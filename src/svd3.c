/*
 * svd3.c -- singular value decomposition of 3x3 matrices by one-sided
 * (Hestenes) Jacobi rotations, and the nearest rotation (orthogonal
 * Procrustes) built on it.
 *
 * One-sided Jacobi orthogonalises the columns of A by plane rotations
 * applied on the right, A V = U diag(s); it computes every singular value to
 * high relative accuracy (Demmel and Veselic 1992), which matters for the
 * rank tests of rot_mat3_nearest_rotation.
 */
#include "internal.h"

#define SVD_MAX_SWEEPS 30

/* Columns shorter than this (after scaling the largest entry to [0.5, 1))
 * count as zero: their squares would underflow and the rotation angle
 * overflow. Such a column changes A by under 1e-150 relative, far below
 * rounding, so singular values below 1e-150 s1 are only absolutely
 * accurate (and reported as they are). */
#define SVD_TINY 1e-150

/* Column c of m as a vector. */
static rot_vec3 column(const rot_mat3 *m, int c)
{
    return rot_i_vec3(m->m[0][c], m->m[1][c], m->m[2][c]);
}

static void set_column(rot_mat3 *m, int c, rot_vec3 v)
{
    m->m[0][c] = v.x;
    m->m[1][c] = v.y;
    m->m[2][c] = v.z;
}

/* A unit vector orthogonal to the unit vector u. */
static rot_vec3 orthogonal_to(rot_vec3 u)
{
    rot_vec3 e = fabs(u.x) <= fabs(u.y) && fabs(u.x) <= fabs(u.z)
                     ? rot_i_vec3(1, 0, 0)
                     : (fabs(u.y) <= fabs(u.z) ? rot_i_vec3(0, 1, 0) : rot_i_vec3(0, 0, 1));
    rot_vec3 w = rot_i_cross(u, e);
    return rot_i_scale(w, 1.0 / rot_i_norm3(w));
}

rot_status rot_mat3_svd(const rot_mat3 *a, rot_mat3 *u, rot_vec3 *s, rot_mat3 *v)
{
    if (!a)
        return ROT_EINVAL;
    if (!rot_i_isfinite_mat3(a))
        return ROT_EDOM;

    /* Scale by a power of two so the largest entry is near 1: the squared
     * column norms below can then neither overflow nor underflow. */
    double amax = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            amax = fmax(amax, fabs(a->m[i][j]));
    int e = 0;
    if (amax > 0.0)
        (void)frexp(amax, &e);

    rot_vec3 col[3], vc[3];
    for (int c = 0; c < 3; c++) {
        rot_vec3 x = column(a, c);
        col[c] = rot_i_vec3(ldexp(x.x, -e), ldexp(x.y, -e), ldexp(x.z, -e));
        vc[c] = rot_i_vec3(c == 0, c == 1, c == 2);
    }

    int converged = 0;
    for (int sweep = 0; sweep < SVD_MAX_SWEEPS && !converged; sweep++) {
        converged = 1;
        for (int p = 0; p < 2; p++) {
            for (int q = p + 1; q < 3; q++) {
                double na = rot_i_norm3(col[p]), nb = rot_i_norm3(col[q]);
                if (na < SVD_TINY || nb < SVD_TINY)
                    continue;
                double gamma = rot_i_dot3(col[p], col[q]);
                /* The rounding error of a 3-term dot product is up to about
                 * 1.5 eps na nb, so a test against eps na nb can stay
                 * unmet forever (e.g. for [[-1,-1,1],[-2,0,1],[0,1,-2]]
                 * the rotations turn into no-ops or 2-cycles): 2 eps. */
                if (fabs(gamma) <= 2.0 * DBL_EPSILON * na * nb)
                    continue;
                converged = 0;
                /* Rotation that zeroes the (p, q) entry of A^T A
                 * (Golub and Van Loan, Algorithm 8.5.1); |zeta| is at most
                 * about 1/(eps SVD_TINY), so it cannot overflow. */
                double zeta = (nb - na) * (nb + na) / (2.0 * gamma);
                double t = copysign(1.0, zeta) / (fabs(zeta) + hypot(1.0, zeta));
                double c = 1.0 / hypot(1.0, t), sn = c * t;
                rot_vec3 ap = col[p], aq = col[q], vp = vc[p], vq = vc[q];
                col[p] = rot_i_sub(rot_i_scale(ap, c), rot_i_scale(aq, sn));
                col[q] = rot_i_add(rot_i_scale(ap, sn), rot_i_scale(aq, c));
                vc[p] = rot_i_sub(rot_i_scale(vp, c), rot_i_scale(vq, sn));
                vc[q] = rot_i_add(rot_i_scale(vp, sn), rot_i_scale(vq, c));
            }
        }
    }
    if (!converged)
        return ROT_ENOCONV;

    double sig[3];
    int idx[3] = {0, 1, 2};
    for (int c = 0; c < 3; c++)
        sig[c] = rot_i_norm3(col[c]);
    /* Sort descending (three elements: a small sorting network). */
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2 - i; j++)
            if (sig[idx[j]] < sig[idx[j + 1]]) {
                int tmp = idx[j];
                idx[j] = idx[j + 1];
                idx[j + 1] = tmp;
            }

    rot_vec3 uc[3];
    int rank = 0;
    for (int k = 0; k < 3; k++) {
        double sk = sig[idx[k]];
        if (sk >= SVD_TINY) {
            uc[k] = rot_i_scale(col[idx[k]], 1.0 / sk);
            rank++;
        } else {
            break;
        }
    }
    if (rank == 0)
        uc[0] = rot_i_vec3(1, 0, 0);
    if (rank <= 1)
        uc[1] = orthogonal_to(uc[0]);
    if (rank <= 2)
        uc[2] = rot_i_cross(uc[0], uc[1]);

    if (u)
        for (int k = 0; k < 3; k++)
            set_column(u, k, uc[k]);
    if (v)
        for (int k = 0; k < 3; k++)
            set_column(v, k, vc[idx[k]]);
    if (s)
        *s = rot_i_vec3(ldexp(sig[idx[0]], e), ldexp(sig[idx[1]], e),
                        ldexp(sig[idx[2]], e));
    return ROT_OK;
}

rot_status rot_i_procrustes(const rot_mat3 *m, double tol, rot_mat3 *out)
{
    rot_mat3 u, v;
    rot_vec3 s;
    rot_status st = rot_mat3_svd(m, &u, &s, &v);
    if (st != ROT_OK)
        return st;
    double d = rot_i_mat3_det(&u) * rot_i_mat3_det(&v) < 0.0 ? -1.0 : 1.0;
    /* The maximiser of tr(R^T M) is unique iff s2 + d s3 > 0. */
    if (!(s.x > 0.0) || !(s.y + d * s.z > tol * s.x))
        return ROT_EDEGENERATE;
    /* out = U diag(1, 1, d) V^T */
    rot_mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = u.m[i][0] * v.m[j][0] + u.m[i][1] * v.m[j][1] +
                        d * u.m[i][2] * v.m[j][2];
    *out = r;
    return ROT_OK;
}

rot_status rot_mat3_nearest_rotation(const rot_mat3 *m, rot_mat3 *out)
{
    if (!m || !out)
        return ROT_EINVAL;
    int zero = 1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            zero &= m->m[i][j] == 0.0;
    if (zero)
        return ROT_EDOM;
    return rot_i_procrustes(m, 1e-12, out);
}
