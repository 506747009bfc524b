/*
 * align.c -- alignment of vector sets and point sets: Wahba's problem
 * (rot_align_vectors, with the semantics of scipy's
 * Rotation.align_vectors) and Umeyama's similarity (rot_align_umeyama).
 * The contracts are in rotkit.h, section "alignment"; the comments here say
 * how the code meets them.
 *
 * Both reduce to the orthogonal Procrustes problem max tr(R^T M) over
 * rotations R, solved once in the library by rot_i_procrustes (svd3.c):
 * R = U diag(1, 1, d) V^T from the SVD M = U S V^T, d = det(U V^T)
 * (Kabsch 1976; Markley 1988; Umeyama 1991, eq. (39)-(40)).
 */
#include "internal.h"

/* Relative tolerance on the singular values below which the rotation is
 * taken as not determined: s2 + d s3 <= ROT_ALIGN_TOL s1. At 1e-12 the
 * rotation about the badly determined axis would move by about
 * (rounding of M) / (s2 + d s3) ~ 1e-16 / 1e-12 = 1e-4 rad under a
 * perturbation of M at the rounding level: not an answer worth giving.
 * (The same tolerance as rot_mat3_nearest_rotation.) */
#define ROT_ALIGN_TOL 1e-12

/* The weights as used: NULL means all 1. Checks every weight is finite
 * and >= 0, and that one is > 0; returns the power-of-two exponent e with
 * the largest weight in [2^(e-1), 2^e), so that w 2^-e is in [0, 1)
 * (exact scaling: the rotation does not depend on a common factor). */
static rot_status weights_check(const double *w, size_t n, int *e)
{
    if (!w) {
        *e = 1; /* 1 = 0.5 * 2^1 */
        return ROT_OK;
    }
    double wmax = 0.0;
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(w[k]) || w[k] < 0.0)
            return ROT_EDOM;
        if (w[k] > wmax)
            wmax = w[k];
    }
    if (!(wmax > 0.0))
        return ROT_EDOM;
    (void)frexp(wmax, e);
    return ROT_OK;
}

static double weight_at(const double *w, size_t k, int e)
{
    return w ? ldexp(w[k], -e) : 0.5; /* 1 * 2^-1 */
}

/* sqrt(s 2^e) without forming s 2^e (which could overflow or underflow
 * when the true value does not). */
static double sqrt_scaled(double s, int e)
{
    if (e % 2 == 0)
        return ldexp(sqrt(s), e / 2);
    return ldexp(sqrt(2.0 * s), (e - 1) / 2);
}

/* Every component of v[0 .. n-1] finite. */
static int vecs_finite(const rot_vec3 *v, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (!rot_i_isfinite_vec3(&v[k]))
            return 0;
    return 1;
}

static int mat3_finite(const rot_mat3 *m)
{
    return rot_i_isfinite_mat3(m);
}

/* ---- Wahba's problem ------------------------------------------------------ */

rot_status rot_align_vectors(const rot_vec3 *a, const rot_vec3 *b, const double *weights,
                             size_t n, rot_quat *out, double *rssd, rot_mat3 *sensitivity)
{
    if (!a || !b || !out || n == 0 || !rot_i_size_ok(n, sizeof(rot_vec3)))
        return ROT_EINVAL;
    int e;
    rot_status st = weights_check(weights, n, &e);
    if (st != ROT_OK)
        return st;
    if (!vecs_finite(a, n) || !vecs_finite(b, n))
        return ROT_EDOM;

    /* B = sum_i w_i a_i b_i^T (scaled by 2^-e): the attitude profile
     * matrix; L(R) = 1/2 sum w (|a|^2 + |b|^2) - tr(R^T B). */
    rot_mat3 bm = {{{0.0}}};
    double wsum = 0.0;
    for (size_t k = 0; k < n; k++) {
        double wk = weight_at(weights, k, e);
        wsum += wk;
        double wa[3] = {wk * a[k].x, wk * a[k].y, wk * a[k].z};
        double bb[3] = {b[k].x, b[k].y, b[k].z};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                bm.m[i][j] += wa[i] * bb[j];
    }
    if (!mat3_finite(&bm))
        return ROT_ERANGE;
    int zero = 1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            zero &= bm.m[i][j] == 0.0;
    if (zero)
        return ROT_EDEGENERATE;

    rot_mat3 r;
    int unique = 1;
    st = rot_i_procrustes(&bm, ROT_ALIGN_TOL, &r);
    if (st == ROT_EDEGENERATE) {
        /* Not unique. Rank one (s2 <= tol s1: one pair, or all a_i on one
         * line and all b_i on one line): every R with R v1 = u1 is a
         * minimiser; give the shortest one, as scipy (>= 1.11) does for a
         * single pair. Otherwise (a reflection tie s2 = s3, d = -1): no
         * documented choice, refuse. */
        rot_vec3 s;
        st = rot_mat3_svd(&bm, NULL, &s, NULL);
        if (st != ROT_OK)
            return st;
        if (!(s.y <= ROT_ALIGN_TOL * s.x))
            return ROT_EDEGENERATE;
        /* B = s1 u1 v1^T to rounding: u1 along its largest column (one
         * rounding from w a b^T, more accurate than the SVD's vectors),
         * v1 = B^T u1 (with the sign that makes s1 > 0). */
        int jmax = 0;
        double cmax = -1.0;
        for (int j = 0; j < 3; j++) {
            double c = fabs(bm.m[0][j]) + fabs(bm.m[1][j]) + fabs(bm.m[2][j]);
            if (c > cmax) {
                cmax = c;
                jmax = j;
            }
        }
        rot_vec3 u1 = rot_i_vec3(bm.m[0][jmax], bm.m[1][jmax], bm.m[2][jmax]);
        rot_vec3 v1 = rot_i_mat3_apply_t(&bm, u1);
        rot_quat q1;
        st = rot_quat_from_two_vectors(&v1, &u1, &q1);
        if (st != ROT_OK)
            return st;
        r = rot_i_mat3_from_quat_unit(q1);
        unique = 0;
    } else if (st != ROT_OK) {
        return st;
    }

    /* The residual, summed directly (no cancellation, unlike scipy's
     * sum w (|a|^2 + |b|^2) - 2 tr(S) which loses the small residuals of
     * a near-exact fit). */
    double res = 0.0;
    if (rssd) {
        for (size_t k = 0; k < n; k++) {
            rot_vec3 d = rot_i_sub(a[k], rot_i_mat3_apply(&r, b[k]));
            res += weight_at(weights, k, e) * rot_i_dot3(d, d);
        }
        if (!isfinite(res))
            return ROT_ERANGE;
    }

    rot_mat3 sens;
    if (sensitivity) {
        if (unique) {
            /* scipy's sensitivity matrix (Markley 1993):
             * mean(w) / zeta (kappa I + B B^T), with the d-corrected
             * singular values s of B, zeta = (s1+s2)(s2+s3)(s3+s1),
             * kappa = s1 s2 + s2 s3 + s3 s1. It does not change when all
             * weights are multiplied by one factor (w B^2 / s^3), so the
             * weights scaled by 2^-e give it as it is. */
            rot_vec3 s;
            st = rot_mat3_svd(&bm, NULL, &s, NULL);
            if (st != ROT_OK)
                return st;
            double s3 = rot_i_mat3_det(&bm) < 0.0 ? -s.z : s.z;
            double zeta = (s.x + s.y) * (s.y + s3) * (s3 + s.x);
            double kappa = s.x * s.y + s.y * s3 + s3 * s.x;
            double f = wsum / (double)n / zeta;
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) {
                    double bbt = bm.m[i][0] * bm.m[j][0] + bm.m[i][1] * bm.m[j][1] +
                                 bm.m[i][2] * bm.m[j][2];
                    sens.m[i][j] = f * ((i == j ? kappa : 0.0) + bbt);
                }
            if (!mat3_finite(&sens))
                return ROT_ERANGE;
        } else {
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    sens.m[i][j] = (double)INFINITY;
        }
    }

    *out = rot_i_quat_canonical(rot_i_quat_from_rotation(&r));
    if (rssd)
        *rssd = sqrt_scaled(res, e);
    if (sensitivity)
        *sensitivity = sens;
    return ROT_OK;
}

/* ---- Umeyama's similarity -------------------------------------------------- */

rot_status rot_align_umeyama(const rot_vec3 *x, const rot_vec3 *y, const double *weights,
                             size_t n, int with_scale, rot_pose *out, double *scale,
                             double *rmsd)
{
    if (!x || !y || !out || n == 0 || !rot_i_size_ok(n, sizeof(rot_vec3)) ||
        (with_scale != 0 && with_scale != 1))
        return ROT_EINVAL;
    int e;
    rot_status st = weights_check(weights, n, &e);
    if (st != ROT_OK)
        return st;
    if (!vecs_finite(x, n) || !vecs_finite(y, n))
        return ROT_EDOM;

    /* Weighted centroids mu_x, mu_y (Umeyama 1991, eq. (34)-(35)), the
     * weights normalised by their sum. */
    double wsum = 0.0;
    rot_vec3 mx = {0.0, 0.0, 0.0}, my = {0.0, 0.0, 0.0};
    for (size_t k = 0; k < n; k++) {
        double wk = weight_at(weights, k, e);
        wsum += wk;
        mx = rot_i_add(mx, rot_i_scale(x[k], wk));
        my = rot_i_add(my, rot_i_scale(y[k], wk));
    }
    mx = rot_i_scale(mx, 1.0 / wsum);
    my = rot_i_scale(my, 1.0 / wsum);
    if (!rot_i_isfinite_vec3(&mx) || !rot_i_isfinite_vec3(&my))
        return ROT_ERANGE;

    /* sigma_x^2 = sum w |x - mu_x|^2 / W (eq. (36)) and the covariance
     * Sigma_xy = sum w (y - mu_y)(x - mu_x)^T / W (eq. (38)); the factor
     * 1/W is left out of both (it cancels in c, and R does not see it). */
    double sx2 = 0.0;
    rot_mat3 sxy = {{{0.0}}};
    for (size_t k = 0; k < n; k++) {
        double wk = weight_at(weights, k, e);
        rot_vec3 dx = rot_i_sub(x[k], mx), dy = rot_i_sub(y[k], my);
        sx2 += wk * rot_i_dot3(dx, dx);
        double wy[3] = {wk * dy.x, wk * dy.y, wk * dy.z};
        double xx[3] = {dx.x, dx.y, dx.z};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                sxy.m[i][j] += wy[i] * xx[j];
    }
    if (!isfinite(sx2) || !mat3_finite(&sxy))
        return ROT_ERANGE;
    int zero = 1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            zero &= sxy.m[i][j] == 0.0;
    if (zero || !(sx2 > 0.0))
        return ROT_EDEGENERATE;

    /* R = U diag(1, 1, d) V^T (eq. (39)-(40), with the reflection
     * correction d = det(U) det(V)); unique iff s2 + d s3 > 0: fails for
     * collinear (or fewer than three distinct) points and for the
     * reflection tie. */
    rot_mat3 r;
    st = rot_i_procrustes(&sxy, ROT_ALIGN_TOL, &r);
    if (st != ROT_OK)
        return st;

    /* c = tr(D S) / sigma_x^2 (eq. (42)); tr(D S) = tr(R^T Sigma_xy). */
    double c = 1.0;
    if (with_scale) {
        double tr = 0.0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                tr += r.m[i][j] * sxy.m[i][j];
        c = tr / sx2;
        if (!(c > 0.0) || !isfinite(c))
            return ROT_EDEGENERATE;
    }
    /* t = mu_y - c R mu_x (eq. (41)). */
    rot_vec3 t = rot_i_sub(my, rot_i_scale(rot_i_mat3_apply(&r, mx), c));
    if (!rot_i_isfinite_vec3(&t))
        return ROT_ERANGE;

    double res = 0.0;
    if (rmsd) {
        for (size_t k = 0; k < n; k++) {
            rot_vec3 p = rot_i_add(rot_i_scale(rot_i_mat3_apply(&r, x[k]), c), t);
            rot_vec3 d = rot_i_sub(y[k], p);
            res += weight_at(weights, k, e) * rot_i_dot3(d, d);
        }
        res /= wsum;
        if (!isfinite(res))
            return ROT_ERANGE;
    }

    out->q = rot_i_quat_canonical(rot_i_quat_from_rotation(&r));
    out->t = t;
    if (scale)
        *scale = c;
    if (rmsd)
        *rmsd = sqrt(res);
    return ROT_OK;
}
