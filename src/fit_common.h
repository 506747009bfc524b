/*
 * fit_common.h -- pieces shared by the B-spline fits (bspline_fit.c,
 * pose_bspline_fit.c): the robust losses of rotkit.h (rot_robust_loss) and
 * their IRLS weights, the 3-point Gauss-Legendre rule on [0, 1], the
 * power-of-two weight scale, and overflow-checked carving of one work
 * block. Internal, not installed; every name is rot_i_ / ROT_I_ prefixed.
 */
#ifndef ROTKIT_FIT_COMMON_H
#define ROTKIT_FIT_COMMON_H

#include "internal.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* rho(r) of the header (r >= 0, c the loss scale):
 *   SQUARED  r^2
 *   HUBER    r^2 for r <= c, 2 c r - c^2 beyond (Huber 1964)
 *   CAUCHY   c^2 log(1 + (r/c)^2). */
static inline double rot_i_fit_rho(rot_robust_loss loss, double c, double r)
{
    switch (loss) {
    case ROT_LOSS_SQUARED:
        return r * r;
    case ROT_LOSS_HUBER:
        return r <= c ? r * r : 2.0 * c * r - c * c;
    case ROT_LOSS_CAUCHY: {
        double x = r / c;
        return c * c * log1p(x * x);
    }
    }
    return r * r;
}

/* The IRLS weight rho'(r) / (2 r) (Holland and Welsch 1977), 1 at r = 0 for
 * every loss: SQUARED 1; HUBER 1 for r <= c, c / r beyond; CAUCHY
 * 1 / (1 + (r/c)^2). */
static inline double rot_i_fit_irls_weight(rot_robust_loss loss, double c, double r)
{
    switch (loss) {
    case ROT_LOSS_SQUARED:
        return 1.0;
    case ROT_LOSS_HUBER:
        return r <= c ? 1.0 : c / r;
    case ROT_LOSS_CAUCHY: {
        double x = r / c;
        return 1.0 / (1.0 + x * x);
    }
    }
    return 1.0;
}

/* 3-point Gauss-Legendre on [0, 1] (Abramowitz and Stegun 25.4.29, mapped
 * from [-1, 1]): nodes 1/2 -+ sqrt(3/5)/2 and 1/2, weights 5/18, 8/18,
 * 5/18; exact for polynomials of degree <= 5. */
#define ROT_I_FIT_GL_POINTS 3
static const double rot_i_fit_gl_u[ROT_I_FIT_GL_POINTS] = {0.11270166537925831, 0.5,
                                                           0.88729833462074169};
static const double rot_i_fit_gl_w[ROT_I_FIT_GL_POINTS] = {5.0 / 18.0, 8.0 / 18.0,
                                                           5.0 / 18.0};

/* The factor the fits multiply the weights (and lambda) by: 1 inside
 * rot_i_weights_need_scaling's range, else 2^-e with wmax = f 2^e,
 * f in [1/2, 1) (frexp), so the largest weight lands in [1/2, 1). A power
 * of 2: only exponents change, and only ratios matter. */
static inline double rot_i_fit_weight_scale(double wmax)
{
    double wscale = 1.0;
    if (rot_i_weights_need_scaling(wmax)) {
        int e;
        (void)frexp(wmax, &e);
        wscale = ldexp(1.0, -e);
    }
    return wscale;
}

/* Carves count objects of size bytes, rounded up to 16 bytes, from the
 * end of a block of *bytes bytes: returns the offset of the piece and
 * grows *bytes. On overflow of count * size, of the rounding or of the sum,
 * clears *ok and leaves *bytes as it was (the caller then fails). */
static inline size_t rot_i_fit_carve(size_t *bytes, int *ok, size_t count, size_t size)
{
    size_t off = *bytes;
    if (!rot_i_size_ok(count, size) || count * size > SIZE_MAX - 15) {
        *ok = 0;
        return off;
    }
    size_t piece = (count * size + 15) / 16 * 16;
    if (piece > SIZE_MAX - off) {
        *ok = 0;
        return off;
    }
    *bytes = off + piece;
    return off;
}

#endif
