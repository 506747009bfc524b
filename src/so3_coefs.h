/*
 * so3_coefs.h -- the one family of SO(3) coefficient functions (internal,
 * static inline; used by so3.c and the spline curve kinds).
 *
 * With t = |phi| (the sign of t is ignored):
 *   beta(t)   = (1 - cos t)/t^2            (rot_so3_coef_b, 1/2 at 0)
 *   gamma(t)  = (t - sin t)/t^3            (rot_so3_coef_c, 1/6 at 0)
 *   d(t)      = (1 - (t/2) cot(t/2))/t^2   (rot_so3_coef_d, 1/12 at 0)
 *   dbeta(t)  = beta'(t)/t  = (sinc t - 2 beta)/t^2   (-1/12 at 0)
 *   dgamma(t) = gamma'(t)/t = (beta - 3 gamma)/t^2    (-1/60 at 0)
 * (sin(t)/t, rot_so3_coef_a, is numerics.h's rot_i_sinc.) J_r = I -
 * beta [phi]x + gamma [phi]x^2, J_r^-1 = I + [phi]x/2 + d [phi]x^2
 * (Barfoot 2017, eqs. 7.77-7.87); dbeta and dgamma are what the
 * derivative of J_r needs (Park and Ravani 1997, the acceleration).
 *
 * Every closed form is written in the half-angle pair sh = sinc(t/2),
 * ch = cos(t/2), so a caller that already has them (the curves' Exp) pays
 * no libm call:
 *   sinc t = sh ch,   beta = sh^2 / 2,   (t/2) cot(t/2) = ch / sh.
 * rot_i_so3_coefs_half is the one implementation; rot_i_so3_coefs_at /
 * _vec and the single-coefficient functions below are it with the pair
 * from libm or from numerics.h's table (the two regimes, see there), so
 * every caller sees the same tables and the same thresholds.
 *
 * Thresholds (one per coefficient; errors measured against mpmath, see
 * tests/gen_coef_refs.py and test_so3.c's test_coef_family):
 *   beta: none. sh^2/2 has no cancellation at any t (<= 4 ulps from the
 *     libm pair).
 *   gamma, dbeta, dgamma: series below ROT_I_SO3_SERIES_TH = 3, closed
 *     form at and above (see the comment at the constant).
 *   d: series below ROT_I_SO3_D_TH = 2.5, closed form at and above.
 */
#ifndef ROTKIT_SO3_COEFS_H
#define ROTKIT_SO3_COEFS_H

#include "internal.h"

/* gamma, dbeta and dgamma switch from their Taylor series to the closed
 * forms at t = 3. Why 3:
 * - above it the closed forms' cancellation is small: the numerators
 *   1 - sinc t, sinc t - 2 beta and beta - 3 gamma are at least 0.95, 0.39
 *   and 0.30 times their largest term for t >= 3, so the ~1 ulp errors of
 *   sh and ch grow to at most about 2, 2 and 7 ulps of the result (at
 *   t = 1 the same forms lose 6, 15 and 180 ulps; at 2: 2, 7 and 32 --
 *   dgamma's numerator cancels at every t below 3, which is what sets the
 *   threshold);
 * - below it the 14-term series (tables below) leave truncation errors
 *   under 3e-19, 6e-20 and 7e-21 relative at t = 3 (first omitted term
 *   over the value), i.e. under 1/300 ulp, and their alternating terms
 *   sum to at most ~3.3 times the value, so Estrin's evaluation costs a
 *   few roundings.
 * Bounds (ulps; measured max over tests/data/coef_family.txt in brackets,
 * libm pair / table pair): gamma 3 [1.9 / 1.9], dbeta 4 [2.4 / 2.7],
 * dgamma 8 [4.6 / 7.7]; test_so3.c's test_coef_family checks them.
 * The curves' segments have |r| mostly below pi, so their evaluation is
 * series (no division) almost always. */
#define ROT_I_SO3_SERIES_TH 3.0

/* d switches at t = 2.5. Above, 1 - ch/sh >= 0.58 times its terms (for
 * t in [2.5, 2 pi)), so the closed form loses at most ~2 ulps (at t = 2
 * it would lose 3, at t = 1 12); below, the series (Bernoulli numbers,
 * radius of convergence 2 pi: its terms shrink only by (t/2pi)^2 = 0.16
 * per step at 2.5) needs 23 terms for a truncation error under 2e-18
 * relative at 2.5. Its terms are all positive: no cancellation.
 * Bound 3 ulps (measured 1.6 over coef_family.txt, 2.5 over test_accuracy's
 * double-double sweep). */
#define ROT_I_SO3_D_TH 2.5

/* Past this t, t^2 could overflow (1.34e154): divide by t twice. */
#define ROT_I_SO3_T2_MAX 1e150

/* Taylor coefficients in x = t^2, lowest power first (mpmath, 40 digits;
 * regenerated and checked by tests/gen_coef_refs.py). */
/* gamma = sum_k (-1)^k x^k / (2k+3)! */
static const double rot_i_so3_gamma_ser[14] = {
    1.66666666666666657e-01,  -8.33333333333333322e-03, 1.98412698412698413e-04,
    -2.75573192239858925e-06, 2.50521083854417202e-08,  -1.60590438368216133e-10,
    7.64716373181981641e-13,  -2.81145725434552060e-15, 8.22063524662432950e-18,
    -1.95729410633912626e-20, 3.86817017063068413e-23,  -6.44695028438447359e-26,
    9.18368986379554601e-29,  -1.13099628864477159e-31,
};
/* dbeta = sum_j (-1)^(j+1) 2(j+1) x^j / (2j+4)! */
static const double rot_i_so3_dbeta_ser[14] = {
    -8.3333333333333333333e-02, 5.5555555555555555556e-03, -1.4880952380952380952e-04,
    2.2045855379188712522e-06,  -2.0876756987868098979e-08, 1.3764894717275669657e-10,
    -6.6912682653423394164e-13, 2.4990731149737962340e-15, -7.3985717219618967453e-18,
    1.7793582784901146573e-20,  -3.5458226564114603679e-23, 5.9510310317395139042e-26,
    -8.5277120163815785664e-29, 1.0555965360684535803e-31,
};
/* dgamma = sum_j (-1)^(j+1) 2(j+1) x^j / (2j+5)! */
static const double rot_i_so3_dgamma_ser[14] = {
    -1.6666666666666666667e-02, 7.9365079365079365079e-04, -1.6534391534391534392e-05,
    2.0041686708353375020e-07,  -1.6059043836821614599e-09, 9.1765964781837797711e-12,
    -3.9360401560837290685e-14, 1.3153016394598927547e-16, -3.5231293914104270216e-19,
    7.7363403412613680754e-22,  -1.4183290625645841472e-24, 2.2040855673109310756e-27,
    -2.9405903504764064022e-30, 3.4051501163498502590e-33,
};
/* d = sum_k |B_(2k+2)| x^k / (2k+2)! (Bernoulli numbers) */
static const double rot_i_so3_d_ser[23] = {
    8.33333333333333287e-02, 1.38888888888888894e-03, 3.30687830687830710e-05,
    8.26719576719576754e-07, 2.08767569878681002e-08, 5.28419013868749322e-10,
    1.33825365306846789e-11, 3.38968029632258272e-13, 8.58606205627784517e-15,
    2.17486869855806192e-16, 5.50900282836022953e-18, 1.39544646858125223e-19,
    3.53470703962946728e-21, 8.95351742703754628e-23, 2.26795245233768293e-24,
    5.74479066887220246e-26, 1.45517247561486496e-27, 3.68599494066531029e-29,
    9.33673425709504507e-31, 2.36502241570062995e-32, 5.99067176248213414e-34,
    1.51745488446829032e-35, 3.84375812545418860e-37,
};

/* sum_{k<14} c[k] x^k by Estrin's scheme (dependency depth 5, not 14),
 * given x2 = x^2, x4 = x^4, x8 = x^8. */
static inline double rot_i_so3_poly14(const double *c, double x, double x2, double x4,
                                      double x8)
{
    double p0 = c[0] + c[1] * x, p1 = c[2] + c[3] * x, p2 = c[4] + c[5] * x,
           p3 = c[6] + c[7] * x, p4 = c[8] + c[9] * x, p5 = c[10] + c[11] * x,
           p6 = c[12] + c[13] * x;
    return ((p0 + p1 * x2) + (p2 + p3 * x2) * x4) + ((p4 + p5 * x2) + p6 * x4) * x8;
}

/* sum_{k<23} c[k] x^k, the same way (depth 6), x16 = x^16. */
static inline double rot_i_so3_poly23(const double *c, double x, double x2, double x4,
                                      double x8, double x16)
{
    double p6 = c[12] + c[13] * x, p7 = c[14] + c[15] * x, p8 = c[16] + c[17] * x,
           p9 = c[18] + c[19] * x, p10 = c[20] + c[21] * x;
    double p0 = c[0] + c[1] * x, p1 = c[2] + c[3] * x, p2 = c[4] + c[5] * x,
           p3 = c[6] + c[7] * x, p4 = c[8] + c[9] * x, p5 = c[10] + c[11] * x;
    double a = (p0 + p1 * x2) + (p2 + p3 * x2) * x4;       /* terms 0..7 */
    double b = (p4 + p5 * x2) + (p6 + p7 * x2) * x4;       /* terms 8..15 */
    double e = (p8 + p9 * x2) + (p10 + c[22] * x2) * x4;   /* terms 16..22 */
    return (a + b * x8) + e * x16;
}

/* Which coefficients rot_i_so3_coefs_half computes (beta always). */
#define ROT_I_SO3_GAMMA 1u  /* gamma */
#define ROT_I_SO3_DERIV 2u  /* dbeta and dgamma (and gamma, which dgamma needs) */
#define ROT_I_SO3_D 4u      /* d */

typedef struct rot_i_so3_coefs {
    double beta, gamma, dbeta, dgamma, d;
} rot_i_so3_coefs;

/* (num / t^2) without overflowing t^2. */
static inline double rot_i_so3_over_t2(double num, double t, double t2)
{
    return t < ROT_I_SO3_T2_MAX ? num / t2 : num / t / t;
}

/* The coefficients in `want` (fields not asked for are 0) at t >= 0 (or
 * NaN), given sh = sinc(t/2) and ch = cos(t/2) to within about an ulp
 * (from any source). One pass: the series share the powers of t^2; the
 * closed forms share sinc t = sh ch. A NaN t or pair gives NaN. */
static inline rot_i_so3_coefs rot_i_so3_coefs_half(double t, double sh, double ch,
                                                    unsigned want)
{
    rot_i_so3_coefs c = {0.5 * sh * sh, 0.0, 0.0, 0.0, 0.0};
    double x = t * t, x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
    if (want & (ROT_I_SO3_GAMMA | ROT_I_SO3_DERIV)) {
        if (t < ROT_I_SO3_SERIES_TH) {
            c.gamma = rot_i_so3_poly14(rot_i_so3_gamma_ser, x, x2, x4, x8);
            if (want & ROT_I_SO3_DERIV) {
                c.dbeta = rot_i_so3_poly14(rot_i_so3_dbeta_ser, x, x2, x4, x8);
                c.dgamma = rot_i_so3_poly14(rot_i_so3_dgamma_ser, x, x2, x4, x8);
            }
        } else {
            double sinc_t = sh * ch;
            c.gamma = rot_i_so3_over_t2(1.0 - sinc_t, t, x);
            if (want & ROT_I_SO3_DERIV) {
                c.dbeta = rot_i_so3_over_t2(sinc_t - 2.0 * c.beta, t, x);
                c.dgamma = rot_i_so3_over_t2(c.beta - 3.0 * c.gamma, t, x);
            }
        }
    }
    if (want & ROT_I_SO3_D) {
        if (t < ROT_I_SO3_D_TH)
            c.d = rot_i_so3_poly23(rot_i_so3_d_ser, x, x2, x4, x8, x8 * x8);
        else
            c.d = rot_i_so3_over_t2(1.0 - ch / sh, t, x);
    }
    return c;
}

/* The two regimes, which differ only in where the half-angle pair comes
 * from (the thresholds and tables are the same):
 * - accurate (rot_i_so3_coefs_at, the public rot_so3_coef_* and the
 *   Jacobians): sh = sin(t/2)/(t/2), ch = cos(t/2) from libm, within an
 *   ulp each, so beta = sh^2/2 is within 4 ulps (measured 3.2 over the
 *   double-double sweep; from the polynomial pair it is 5.6, over the
 *   public bound of 4);
 * - fast (rot_i_so3_coefs_vec, the spline builds; the curve evaluation
 *   passes the pair of its own Exp to rot_i_so3_coefs_half): the pair from
 *   numerics.h's polynomial table (no libm call for |phi| <= pi), beta
 *   within ~6 ulps; gamma, dbeta, dgamma and d are series there (t below
 *   the thresholds) and do not depend on the pair, and the closed forms
 *   above the thresholds are as accurate with either pair. */
static inline rot_i_so3_coefs rot_i_so3_coefs_at(double t, unsigned want)
{
    t = fabs(t);
    double h = 0.5 * t;
    return rot_i_so3_coefs_half(t, rot_i_sinc(h), cos(h), want);
}

static inline rot_i_so3_coefs rot_i_so3_coefs_vec(rot_vec3 phi, unsigned want)
{
    double sh, ch;
    rot_i_half_sinc_cos(phi, &sh, &ch);
    return rot_i_so3_coefs_half(rot_i_norm3(phi), sh, ch, want);
}

static inline double rot_i_so3_beta(double t)
{
    return rot_i_so3_coefs_at(t, 0u).beta;
}

static inline double rot_i_so3_gamma(double t)
{
    return rot_i_so3_coefs_at(t, ROT_I_SO3_GAMMA).gamma;
}

static inline double rot_i_so3_d(double t)
{
    return rot_i_so3_coefs_at(t, ROT_I_SO3_D).d;
}

static inline double rot_i_so3_dbeta(double t)
{
    return rot_i_so3_coefs_at(t, ROT_I_SO3_DERIV).dbeta;
}

static inline double rot_i_so3_dgamma(double t)
{
    return rot_i_so3_coefs_at(t, ROT_I_SO3_DERIV).dgamma;
}

/* ---- The right Jacobian applied (Park-Ravani; the curves' rates) --------
 * For a segment R_0 Exp(r(tau)) the body rate is J_r(r) r' and the
 * acceleration J_r(r) r'' + Q_r(r') (Park and Ravani 1997). Used by the
 * spline kinds and squad (curve_spline.c, curve_bezier.c). */

/* J_r(phi) x = x - beta phi x x + gamma phi x (phi x x). */
static inline rot_vec3 rot_i_so3_jr_apply(rot_vec3 phi, const rot_i_so3_coefs *c, rot_vec3 x)
{
    rot_vec3 px = rot_i_cross(phi, x);
    rot_vec3 ppx = rot_i_cross(phi, px);
    return rot_i_vec3(x.x - c->beta * px.x + c->gamma * ppx.x,
                      x.y - c->beta * px.y + c->gamma * ppx.y,
                      x.z - c->beta * px.z + c->gamma * ppx.z);
}

/* Q_phi(v) = (d/ds J_r(phi + s v))|_{s=0} v, the quadratic term of the
 * acceleration: with dJ_r[x] = -dbeta (phi.x)[phi]x - beta [x]x +
 * dgamma (phi.x)[phi]x^2 + gamma ([x]x[phi]x + [phi]x[x]x),
 *   Q(v) = (phi.v) (-dbeta phi x v + dgamma phi x (phi x v))
 *          + gamma v x (phi x v). */
static inline rot_vec3 rot_i_so3_jr_dir_quad(rot_vec3 phi, const rot_i_so3_coefs *c, rot_vec3 v)
{
    rot_vec3 pv = rot_i_cross(phi, v);
    rot_vec3 ppv = rot_i_cross(phi, pv);
    rot_vec3 vpv = rot_i_cross(v, pv);
    double d = rot_i_dot3(phi, v);
    return rot_i_vec3(d * (-c->dbeta * pv.x + c->dgamma * ppv.x) + c->gamma * vpv.x,
                      d * (-c->dbeta * pv.y + c->dgamma * ppv.y) + c->gamma * vpv.y,
                      d * (-c->dbeta * pv.z + c->dgamma * ppv.z) + c->gamma * vpv.z);
}

#endif /* ROTKIT_SO3_COEFS_H */
