/*
 * mean_kernels.h -- the averaging kernels behind rot_mean_ex and the
 * sliding-window smoothers (not installed).
 *
 * Every method is one row of rot_i_mean_methods[], indexed by its value in
 * rot_mean_method (rot_smooth_method has the same values). A row has two
 * kernels of one signature:
 *   mean    rot_mean_ex's: raw samples (each one checked by rot_mean_ex
 *           first, unless ROT_I_MEAN_OWN_CHECK), weights (NULL = all 1)
 *           finite, >= 0, scaled into range, at least two samples of
 *           non-zero weight;
 *   window  the smoothers': the normalised samples of one window (stored
 *           sign-chained with ROT_I_MEAN_SIGN_CHAIN), the truncated
 *           kernel's weights with sum p->wsum > 0, the centre p->centre;
 *           applies the window rule. NULL: not a smoothing method.
 * rot_smooth_ex and the streaming smoother run one generic loop (src/smooth.c)
 * that gathers each window and calls the row's window kernel; `batch` is an
 * optional faster rot_smooth_ex loop of a row that must give the same bits.
 * A new method: its kernels (own file), one row in src/mean_table.c, its
 * enum value(s) and documentation in include/rotkit.h.
 */
#ifndef ROTKIT_MEAN_KERNELS_H
#define ROTKIT_MEAN_KERNELS_H

#include "internal.h"

#include <stdint.h>

/* Deferred renormalisations of rot_smooth_ex (see rot_i_defer_push). */
#define ROT_I_DEFER_CAP 16

typedef struct rot_i_defer {
    rot_quat sum[ROT_I_DEFER_CAP];
    rot_quat *dst[ROT_I_DEFER_CAP];
    size_t n;
} rot_i_defer;

typedef struct rot_i_mean_params {
    double wsum;           /* sum of the weights (n for NULL weights); 0 in
                              a chained window, which does not need it */
    double tol;            /* KARCHER / MEDIAN: step tolerance */
    int max_iter;          /* KARCHER / MEDIAN: iteration cap */
    const rot_quat *start; /* KARCHER / MEDIAN: normalised start, or NULL
                              for the method's default */
    /* windows only */
    size_t centre;         /* index of the window's centre sample */
    uint64_t centre_sign;  /* its chain sign bit (sign-chained rings), else 0 */
    int chained;           /* a full window whose links all pass the chain
                              test (sign-chained rings only) */
    rot_i_defer *defer;    /* NULL, or where a kernel may leave a sum whose
                              canonical renormalisation is all that is left
                              (rot_smooth_ex and rot_smooth_timed) */
} rot_i_mean_params;

/* On ROT_OK (and ROT_ENOCONV) *out is written; info (never NULL for the
 * window kernels, may be NULL for the mean kernels) gets the iterations. */
typedef rot_status (*rot_i_mean_kernel)(const rot_quat *q, const double *w, size_t n,
                                        const rot_i_mean_params *p, rot_quat *out,
                                        rot_mean_info *info);

/* rot_smooth_ex for the whole sequence (samples checked, kernel scaled):
 * *index gets the failing output sample, or n. An iterative row
 * (ROT_I_MEAN_ITERATIVE) reads the options' tolerance and iteration cap
 * and raises *max_seen to the most iterations of a window (the failing
 * one's included); the others ignore the three. */
typedef rot_status (*rot_i_smooth_batch)(const rot_quat *in, size_t n, const double *w,
                                         size_t width, double tol, int max_iter, rot_quat *out,
                                         size_t *index, int *max_seen);

/* flags of a row */
#define ROT_I_MEAN_ITERATIVE 1u  /* reads tol, max_iter, opt->initial */
#define ROT_I_MEAN_OWN_CHECK 2u  /* the mean kernel refuses bad samples itself */
#define ROT_I_MEAN_SCALE_W 4u    /* weights far from 1 need the scaled copy */
#define ROT_I_MEAN_SIGN_CHAIN 8u /* windows: ring stores v_i = s_i u_i, s_i chained */

typedef struct rot_i_mean_method {
    const char *name;
    rot_i_mean_kernel mean;
    rot_i_mean_kernel window;
    unsigned int flags;
    size_t ring_extra;           /* work: bytes per ring slot besides the sample */
    rot_i_smooth_batch batch;    /* NULL, or for widths <= batch_max_width */
    size_t batch_max_width;
} rot_i_mean_method;

extern const rot_i_mean_method rot_i_mean_methods[ROT_MEAN_METHOD_COUNT];

/* ---- shared pieces ------------------------------------------------------ */

/* Sums over many samples are taken in blocks: the partial sum of a block is
 * added to the total, so the rounding error grows like (BLOCK + n/BLOCK)
 * eps instead of n eps, at no cost. */
#define ROT_I_MEAN_BLOCK 256


static inline double rot_i_weight_at(const double *w, size_t k)
{
    return w ? w[k] : 1.0;
}

/* The sum of a (truncated) window's kernel weights w[0..m-1] into *wsum;
 * ROT_EDOM when it is not > 0 (a window that sees no weight). */
static inline rot_status rot_i_window_wsum(const double *w, size_t m, double *wsum)
{
    double s = 0.0;
    for (size_t j = 0; j < m; j++)
        s += w[j];
    if (!(s > 0.0))
        return ROT_EDOM;
    *wsum = s;
    return ROT_OK;
}

/* Markley's matrix M = sum w_k u_k u_k^T (Markley, Cheng, Crassidis, Oshman
 * 2007, eq. 13), its upper triangle m[0..9] = M00 M01 M02 M03 M11 M12 M13
 * M22 M23 M33: add w u u^T. The one copy, used by the QUAT/MEDIAN
 * eigenvector and the SVD window. */
static inline void rot_i_markley_add(double m[10], rot_quat u, double w)
{
    double x = w * u.x, y = w * u.y, z = w * u.z, ww = w * u.w;
    m[0] += x * u.x;
    m[1] += x * u.y;
    m[2] += x * u.z;
    m[3] += x * u.w;
    m[4] += y * u.y;
    m[5] += y * u.z;
    m[6] += y * u.w;
    m[7] += z * u.z;
    m[8] += z * u.w;
    m[9] += ww * u.w;
}

/* src/mean_quat.c */
void rot_i_jacobi_sym(int n, double a[4][4], double v[4][4]);
rot_status rot_i_markley_eigenvector(const rot_quat *q, const double *w, size_t n, rot_quat *e);
rot_status rot_i_mean_quat_kernel(const rot_quat *q, const double *w, size_t n,
                                  const rot_i_mean_params *p, rot_quat *out,
                                  rot_mean_info *info);
rot_status rot_i_mean_svd_kernel(const rot_quat *q, const double *w, size_t n,
                                 const rot_i_mean_params *p, rot_quat *out,
                                 rot_mean_info *info);
/* src/mean_iter.c */
rot_status rot_i_mean_karcher_kernel(const rot_quat *q, const double *w, size_t n,
                                     const rot_i_mean_params *p, rot_quat *out,
                                     rot_mean_info *info);
rot_status rot_i_mean_median_kernel(const rot_quat *q, const double *w, size_t n,
                                    const rot_i_mean_params *p, rot_quat *out,
                                    rot_mean_info *info);
/* src/smooth_quat.c */
int rot_i_window_rule(const rot_quat *win, const double *w, size_t m, rot_quat r);
void rot_i_defer_flush(rot_i_defer *d);
rot_status rot_i_window_quat(const rot_quat *q, const double *w, size_t n,
                             const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info);
double rot_i_chain_threshold(size_t h);
rot_status rot_i_smooth_quat_chain(const rot_quat *in, size_t n, const double *w, size_t width,
                                   double tol, int max_iter, rot_quat *out, size_t *index,
                                   int *max_seen);
/* rot_smooth_ex takes rot_i_smooth_quat_chain up to width 2 ROT_I_CHAIN_H + 1. */
#define ROT_I_CHAIN_H 15
/* src/smooth.c: the row of a smoothing method (NULL for a bad value); no
 * sample zero or non-finite (the samples rot_i_quat_normalize refuses) */
const rot_i_mean_method *rot_i_smooth_row(rot_smooth_method method);
int rot_i_samples_ok(const rot_quat *in, size_t n);
/* src/smooth_window.c */
rot_status rot_i_window_svd(const rot_quat *q, const double *w, size_t n,
                            const rot_i_mean_params *p, rot_quat *out, rot_mean_info *info);
/* rot_smooth_ex takes rot_i_smooth_svd_batch up to width 2 ROT_I_SVD_BATCH_H + 1. */
#define ROT_I_SVD_BATCH_H 15
rot_status rot_i_smooth_svd_batch(const rot_quat *in, size_t n, const double *w, size_t width,
                                  double tol, int max_iter, rot_quat *out, size_t *index,
                                  int *max_seen);
/* src/smooth_karcher.c (its batch loop: src/smooth_karcher.h) */
rot_status rot_i_window_karcher(const rot_quat *q, const double *w, size_t n,
                                const rot_i_mean_params *p, rot_quat *out,
                                rot_mean_info *info);

#endif /* ROTKIT_MEAN_KERNELS_H */
