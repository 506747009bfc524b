/*
 * smooth_window.c -- the SVD and KARCHER windows of the smoothers (the
 * window kernels of their rows; see mean_kernels.h). QUAT's is in
 * src/smooth_quat.c.
 */
#include "mean_kernels.h"

/* SVD window. The nearest rotation U diag(1, 1, det U det V) V^T to
 * S = sum w_j R(q_j) is the unit quaternion e maximising tr(R(e)^T S) =
 * e^T (4 M - W I) e with M = sum w_j q_j q_j^T (tr(R(a)^T R(b)) =
 * 4 (a.b)^2 - 1), i.e. the top eigenvector of M (Davenport's q-method, the
 * same rotation as the SVD solution of Wahba's problem; Markley 1988). It
 * is found by power iteration on M from the window's aligned sum, which is
 * within O(spread^3) of it; the ratio l2/l1 of the window's eigenvalues is
 * about spread^2/4, so each step gains several digits. Accepted when the
 * step is below 1e-15 with an observed contraction below 0.1 (so the
 * remaining error is ~1e-16 and the eigenvalue gap far above the
 * degeneracy tolerance); otherwise, and for wide windows, the SVD path of
 * rot_mean (rot_i_mean_svd_kernel) decides, with its degeneracy rule. */
rot_status rot_i_window_svd(const rot_quat *win, const double *w, size_t m,
                            const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info)
{
    (void)info;
    rot_quat c = win[p->centre];
    double cs = rot_i_canon_sign(c);
    double sx = 0, sy = 0, sz = 0, sw = 0;
    double mk[10] = {0};
    for (size_t j = 0; j < m; j++) {
        rot_quat a = win[j];
        double wj = w ? w[j] : 1.0;
        double d = a.x * c.x + a.y * c.y + a.z * c.z + a.w * c.w;
        double f = copysign(wj, d);
        if (d == 0.0)
            f = wj * rot_i_canon_sign(a) * cs;
        sx += f * a.x;
        sy += f * a.y;
        sz += f * a.z;
        sw += f * a.w;
        rot_i_markley_add(mk, a, wj);
    }
    const double m00 = mk[0], m01 = mk[1], m02 = mk[2], m03 = mk[3], m11 = mk[4], m12 = mk[5],
                 m13 = mk[6], m22 = mk[7], m23 = mk[8], m33 = mk[9];
    rot_quat x;
    int ok = 0;
    if (rot_i_quat_normalize(rot_i_quat(sx, sy, sz, sw), &x)) {
        double prev = (double)INFINITY;
        for (int it = 0; it < 12; it++) {
            rot_quat y = rot_i_quat(m00 * x.x + m01 * x.y + m02 * x.z + m03 * x.w,
                                    m01 * x.x + m11 * x.y + m12 * x.z + m13 * x.w,
                                    m02 * x.x + m12 * x.y + m22 * x.z + m23 * x.w,
                                    m03 * x.x + m13 * x.y + m23 * x.z + m33 * x.w);
            double mu = rot_i_qdot(x, y); /* Rayleigh quotient x^T M x */
            if (!rot_i_quat_normalize(y, &y))
                break;
            double dx = y.x - x.x, dy = y.y - x.y, dz = y.z - x.z, dw = y.w - x.w;
            double step = sqrt(dx * dx + dy * dy + dz * dz + dw * dw);
            x = y;
            /* Accepted only after an observed contraction, and only with a
             * Rayleigh quotient above half the trace W of M: an eigenvalue
             * above W/2 can only be the largest (the eigenvalues are >= 0
             * and sum to W), so a start that happened to be another
             * eigenvector is never taken. */
            if (step <= 1e-15 && step <= 0.1 * prev && isfinite(prev) &&
                mu > 0.5 * (m00 + m11 + m22 + m33)) {
                ok = 1;
                break;
            }
            if (it >= 2 && step > 0.1 * prev)
                break; /* slow: l2/l1 not small */
            prev = step;
        }
    }
    rot_quat r;
    if (ok) {
        r = rot_i_quat_canonical(x);
    } else {
        rot_status st = rot_i_mean_svd_kernel(win, w, m, p, &r, NULL);
        if (st != ROT_OK)
            return st;
    }
    if (!rot_i_window_rule(win, w, m, r))
        return ROT_EDEGENERATE;
    *out = r;
    return ROT_OK;
}

/* KARCHER window: the geodesic L2 mean of the window, started from the
 * window's QUAT mean (the centre-aligned sum, with its window rule);
 * rot_mean's KARCHER kernel applies the same rule (ball of pi/2 - tol). */
rot_status rot_i_window_karcher(const rot_quat *win, const double *w, size_t m,
                                const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info)
{
    rot_i_mean_params pq = *p;
    pq.chained = 0;
    pq.defer = NULL;
    rot_quat start;
    rot_status st = rot_i_window_quat(win, w, m, &pq, &start, info);
    if (st != ROT_OK)
        return st;
    pq.start = &start;
    rot_quat r;
    st = rot_i_mean_karcher_kernel(win, w, m, &pq, &r, info);
    if (st != ROT_OK)
        return st;
    *out = r;
    return ROT_OK;
}
