/*
 * banded.h -- symmetric positive definite banded systems (not installed):
 * the normal equations of the B-spline fits (src/bspline_fit.c), whose
 * unknowns are the 3 (or 6) local coordinates of each control point and in
 * which a control couples only with the three on either side (a cubic
 * segment has four controls), so the half-bandwidth is 3 * 4 - 1 = 11
 * scalars (or 6 * 4 - 1 = 23).
 *
 * Storage: the upper band by rows, a[i * (p + 1) + d] = A[i][i + d] for
 * d = 0..p (entries past the last row are unused and must be finite).
 * Cholesky factorisation A = U^T U in place (Golub and Van Loan, Matrix
 * Computations, 4th ed., Alg. 4.3.5, banded Cholesky, written by rows),
 * O(N p^2) time and no memory beyond the band: O(N) for a fixed p.
 */
#ifndef ROTKIT_BANDED_H
#define ROTKIT_BANDED_H

#include <math.h>
#include <stddef.h>

/* Entry (i, i + d) of the band. */
#define ROT_I_BAND(a, p, i, d) ((a)[(i) * ((p) + 1) + (d)])

/* Factor the N x N band a (half-bandwidth p) in place into U. Returns 0 if
 * a pivot is not positive or not finite (the matrix is not numerically
 * positive definite; a is then partly overwritten), 1 on success. A pivot
 * counts as zero when it is below rel_floor times the original diagonal
 * entry of its row (cancellation has eaten it: pass e.g. 1e-13). */
static inline int rot_i_band_cholesky(double *a, size_t n, size_t p, double rel_floor)
{
    for (size_t i = 0; i < n; i++) {
        double d = ROT_I_BAND(a, p, i, 0);
        /* the original diagonal is not kept; the updated pivot is compared
         * with the part the updates removed: d_orig = d + sum_k U_ki^2 */
        double removed = 0.0;
        size_t k0 = i > p ? i - p : 0;
        for (size_t k = k0; k < i; k++) {
            double u = ROT_I_BAND(a, p, k, i - k);
            removed += u * u;
        }
        if (!(d > rel_floor * (d + removed)) || !isfinite(d))
            return 0;
        double uii = sqrt(d), inv = 1.0 / uii;
        ROT_I_BAND(a, p, i, 0) = uii;
        size_t dmax = n - 1 - i < p ? n - 1 - i : p;
        for (size_t j = 1; j <= dmax; j++)
            ROT_I_BAND(a, p, i, j) *= inv;
        /* rank-1 update of the trailing band rows i+1 .. i+dmax */
        for (size_t j = 1; j <= dmax; j++) {
            double uij = ROT_I_BAND(a, p, i, j);
            if (uij == 0.0)
                continue;
            double *row = &ROT_I_BAND(a, p, i + j, 0);
            for (size_t l = j; l <= dmax; l++)
                row[l - j] -= uij * ROT_I_BAND(a, p, i, l);
        }
    }
    return 1;
}

/* Solve U^T U x = b with the factor of rot_i_band_cholesky; b is
 * overwritten by x. */
static inline void rot_i_band_solve(const double *u, size_t n, size_t p, double *b)
{
    /* forward: U^T y = b, by columns of U^T (rows of U) */
    for (size_t i = 0; i < n; i++) {
        double y = b[i] / ROT_I_BAND(u, p, i, 0);
        b[i] = y;
        size_t dmax = n - 1 - i < p ? n - 1 - i : p;
        for (size_t j = 1; j <= dmax; j++)
            b[i + j] -= ROT_I_BAND(u, p, i, j) * y;
    }
    /* back: U x = y */
    for (size_t i = n; i-- > 0;) {
        double s = b[i];
        size_t dmax = n - 1 - i < p ? n - 1 - i : p;
        for (size_t j = 1; j <= dmax; j++)
            s -= ROT_I_BAND(u, p, i, j) * b[i + j];
        b[i] = s / ROT_I_BAND(u, p, i, 0);
    }
}

/* a += s * B^T B restricted to rows/columns first .. first + m - 1, where
 * B is r x m (row-major, leading dimension m) and m - 1 <= p. */
static inline void rot_i_band_add_btb(double *a, size_t p, size_t first, const double *bm,
                                      size_t r, size_t m, double s)
{
    for (size_t i = 0; i < m; i++) {
        double *row = &ROT_I_BAND(a, p, first + i, 0);
        for (size_t j = i; j < m; j++) {
            double acc = 0.0;
            for (size_t k = 0; k < r; k++)
                acc += bm[k * m + i] * bm[k * m + j];
            row[j - i] += s * acc;
        }
    }
}

/* g[first + i] += s * (B^T v)_i, B r x m, v of length r. */
static inline void rot_i_band_add_btv(double *g, size_t first, const double *bm, size_t r,
                                      size_t m, const double *v, double s)
{
    for (size_t i = 0; i < m; i++) {
        double acc = 0.0;
        for (size_t k = 0; k < r; k++)
            acc += bm[k * m + i] * v[k];
        g[first + i] += s * acc;
    }
}

#endif /* ROTKIT_BANDED_H */
