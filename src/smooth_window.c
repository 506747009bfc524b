/*
 * smooth_window.c -- the SVD and KARCHER windows of the smoothers (the
 * window kernels of their rows; see mean_kernels.h). QUAT's is in
 * src/smooth_quat.c.
 */
#include "mean_kernels.h"
#include "simd/quat4.h"

/* SVD window. The nearest rotation U diag(1, 1, det U det V) V^T to
 * S = sum w_j R(q_j) is the unit quaternion e maximising tr(R(e)^T S) =
 * e^T (4 M - W I) e with M = sum w_j q_j q_j^T (tr(R(a)^T R(b)) =
 * 4 (a.b)^2 - 1), i.e. the top eigenvector of M (Davenport's q-method, the
 * same rotation as the SVD solution of Wahba's problem; Markley 1988).
 *
 * It is found by power iteration with A^4, A = M / W (W = p->wsum; Golub
 * and Van Loan, Sec. 8.2.1: A^4 shrinks tan of the angle to e by
 * (l2/l1)^4), from the window's centre sample x0, with a stopping rule
 * proven from x0's Rayleigh quotient mu = x0^T A x0 alone (no step is
 * spent confirming). The eigenvalues l1 >= l2 >= l3 >= l4 >= 0 of A sum
 * to tr = tr A and mu <= l1, so with g = tr - mu (plus a rounding margin
 * for M, 1/W and mu, and for eigenvalues of the rounded M a few eps below
 * 0):
 *   l2 <= tr - l1 <= g, hence rho = l2/l1 <= g / (tr - g);
 *   mu <= l1 cos^2 t + l2 sin^2 t (t the angle from x0 to e), hence
 *   sin^2 t <= (l1 - mu)/(l1 - l2) <= g / (tr - 2 g).
 * Each step x <- A^4 x / |A^4 x| (four products, one normalisation)
 * multiplies the bound on tan^2 t by rho^8; the iteration stops when
 * tan t <= 2^-56, below the rounding of the unit result. A window with
 * rho > 1/4 (a wide spread: l2 near l1) takes the SVD path of rot_mean
 * (rot_i_mean_svd_kernel), with its degeneracy rule. A window of the
 * bench (spread ~0.02 rad: g ~ 1e-4) takes one step. The rows of A are
 * accumulated as lanes (simd/quat4.h: the same bits on every target). */
#define SVD_RHO_MAX 0.25
#define SVD_TAN2_STOP 0x1p-112
#define SVD_G_MARGIN 0x1p-48
#define SVD_MAX_STEPS 8

/* y = A x for the symmetric A with rows (= columns) r[0..3] */
static inline rot_i_q4 sym4_apply(const rot_i_q4 r[4], rot_quat x)
{
    rot_i_q4 y = rot_i_q4_scale(r[0], x.x);
    y = rot_i_q4_madd(y, x.y, r[1]);
    y = rot_i_q4_madd(y, x.z, r[2]);
    return rot_i_q4_madd(y, x.w, r[3]);
}

rot_status rot_i_window_svd(const rot_quat *win, const double *w, size_t m,
                            const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info)
{
    (void)info;
    /* A = sum (w_j / W) u_j u_j^T, row i = sum (w_j / W) u_j[i] u_j */
    double iw = 1.0 / p->wsum;
    rot_i_q4 r[4] = {rot_i_q4_zero(), rot_i_q4_zero(), rot_i_q4_zero(), rot_i_q4_zero()};
    for (size_t j = 0; j < m; j++) {
        const rot_quat *a = &win[j];
        double wj = (w ? w[j] : 1.0) * iw;
        rot_i_q4 wa = rot_i_q4_scale(rot_i_q4_load(a), wj);
        r[0] = rot_i_q4_madd(r[0], a->x, wa);
        r[1] = rot_i_q4_madd(r[1], a->y, wa);
        r[2] = rot_i_q4_madd(r[2], a->z, wa);
        r[3] = rot_i_q4_madd(r[3], a->w, wa);
    }
    rot_quat a0 = rot_i_q4_quat(r[0]), a1 = rot_i_q4_quat(r[1]);
    rot_quat a2 = rot_i_q4_quat(r[2]), a3 = rot_i_q4_quat(r[3]);
    double tr = a0.x + a1.y + a2.z + a3.w;
    rot_quat x = win[p->centre], r_out;
    rot_quat y = rot_i_q4_quat(sym4_apply(r, x));
    double mu = rot_i_qdot(x, y);
    double g = (tr - mu) + SVD_G_MARGIN * tr;
    int ok = 0;
    /* rho <= g / (tr - g) <= 1/4; NaN (a bad W) fails too */
    if (g < SVD_RHO_MAX / (1.0 + SVD_RHO_MAX) * tr && isfinite(tr)) {
        double rho = g / (tr - g);
        double rho2 = rho * rho, rho4 = rho2 * rho2, rho8 = rho4 * rho4;
        double s2 = g / (tr - 2.0 * g); /* >= sin^2 t, < 1/3 */
        double tan2 = s2 / (1.0 - s2);  /* >= tan^2 t, < 1/2 */
        for (int k = 0; k < SVD_MAX_STEPS; k++) {
            /* y = A x is known (the first from mu) */
            y = rot_i_q4_quat(sym4_apply(r, y));
            y = rot_i_q4_quat(sym4_apply(r, y));
            y = rot_i_q4_quat(sym4_apply(r, y));
            if (!rot_i_quat_normalize(y, &x))
                break;
            tan2 *= rho8;
            if (tan2 <= SVD_TAN2_STOP) {
                ok = 1;
                break;
            }
            y = rot_i_q4_quat(sym4_apply(r, x));
        }
    }
    if (ok) {
        r_out = rot_i_quat_canonical(x);
    } else {
        rot_status st = rot_i_mean_svd_kernel(win, w, m, p, &r_out, NULL);
        if (st != ROT_OK)
            return st;
    }
    if (!rot_i_window_rule(win, w, m, r_out))
        return ROT_EDEGENERATE;
    *out = r_out;
    return ROT_OK;
}
