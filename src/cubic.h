/*
 * cubic.h -- piecewise cubic curves in R^3 (positions), the one Euclidean
 * cubic module of rotkit; not installed.
 *
 * A curve through points p_0 .. p_{n-1} at strictly increasing times
 * t_0 < ... < t_{n-1} (n >= 2) is stored per knot as a record
 * { p_i, c[3] }: on segment i (the segment-index convention of knots.h:
 * segment i joins knots i and i + 1) with u = t - t_i,
 *     p(u) = p_i + u (c_0 + u (c_1 + u c_2))          (power form).
 * The last record holds p_{n-1} and zero coefficients.
 *
 * Rules for the knot slopes m_k = dp/dt (h_k = t_{k+1} - t_k,
 * s_k = (p_{k+1} - p_k) / h_k the chord slopes):
 *   LINEAR   c_0 = s_i, c_1 = c_2 = 0 (C0; no end conditions).
 *   STEP     c_0 = c_1 = c_2 = 0: p_i on [t_i, t_{i+1}); the evaluator
 *            (pose_curve.c) holds p_{i+1} from t_{i+1} on (the last key at
 *            t_{n-1} and beyond it), velocity zero. The position rule of
 *            pose curves of kind ROT_CURVE_STEP.
 *   HERMITE  C1 cubic Hermite segments with non-uniform Catmull-Rom slopes
 *            m_k = (h_k s_{k-1} + h_{k-1} s_k) / (h_{k-1} + h_k), or
 *            Shoemake's uniform rule (p_{k+1} - p_{k-1})/2 per unit of the
 *            segment parameter (a slope of that over h on each side); ends
 *            natural (m_0 = (3 s_0 - m_1)/2: p'' = 0 at the end), clamped
 *            (m_0, m_{n-1} given) or periodic (the slopes wrap around).
 *   SPLINE   the C2 cubic spline (de Boor, "A Practical Guide to Splines",
 *            2001, ch. IV): the tridiagonal system
 *              h_k m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_{k-1} m_{k+1}
 *                  = 3 (h_k s_{k-1} + h_{k-1} s_k),
 *            natural (2 m_0 + m_1 = 3 s_0), clamped, or periodic (cyclic,
 *            by Sherman-Morrison: Press et al., Numerical Recipes, 2.7).
 * Segment coefficients from the chord and the end slopes d0, d1 of the
 * segment (de Boor ch. IV, eq. (5)): c_0 = d0, c_1 = (3 s - 2 d0 - d1)/h,
 * c_2 = (d0 + d1 - 2 s)/h^2.
 */
#ifndef ROTKIT_CUBIC_H
#define ROTKIT_CUBIC_H

#include "rotkit.h"

#include <stddef.h>

/* One knot of a piecewise cubic (see above). */
typedef struct rot_i_cubic_knot {
    rot_vec3 p;
    rot_vec3 c[3];
} rot_i_cubic_knot;

typedef enum rot_i_cubic_rule {
    ROT_I_CUBIC_STEP,
    ROT_I_CUBIC_LINEAR,
    ROT_I_CUBIC_HERMITE,
    ROT_I_CUBIC_SPLINE
} rot_i_cubic_rule;

/* Scratch of rot_i_cubic_build for n knots, in doubles (15 n). The caller
 * checks that the byte count fits in size_t. */
size_t rot_i_cubic_scratch_doubles(size_t n);

/* Chords of n >= 2 knots: h[k] = t[k+1] - t[k], s[k] = (p[k+1] - p[k])/h[k]
 * for k < n - 1. */
void rot_i_cubic_chords(const double *t, const rot_i_cubic_knot *knot, size_t n, double *h,
                        rot_vec3 *s);

/* Knot slopes m[0..n-1] of the C2 spline (SPLINE above) from the chords;
 * m0, m1 are the clamped end slopes (read only for CLAMPED). n >= 2
 * (n >= 3 for PERIODIC, which sets m[n-1] = m[0]). work: 5 n doubles. */
void rot_i_cubic_spline_slopes(const double *h, const rot_vec3 *s, size_t n,
                               rot_curve_end end, rot_vec3 m0, rot_vec3 m1, double *work,
                               rot_vec3 *m);

/* Knot slopes of the C1 Hermite rule (HERMITE above), per knot and side:
 * dl[k] arriving at knot k, dr[k] leaving it (equal except for Shoemake's
 * rule on non-uniform knots and TCB with continuity != 0): the rotation
 * curves' tangent rule of o (rot_i_tangent_rates, curve_kind.h) applied to
 * the displacements p_k - p_{k-1} (disp: n vectors of scratch), o->end at
 * the ends with the clamped slopes m0, m1. n >= 2 (n >= 3 for PERIODIC). */
void rot_i_cubic_hermite_slopes(const double *t, const rot_i_cubic_knot *knot, size_t n,
                                const rot_curve_options *o, rot_vec3 m0, rot_vec3 m1,
                                rot_vec3 *disp, rot_vec3 *dl, rot_vec3 *dr);

/* Power-form coefficients of one Hermite segment (see above). */
void rot_i_cubic_hermite_coef(rot_vec3 s, rot_vec3 d0, rot_vec3 d1, double h, rot_vec3 *coef);

/* Fill the coefficients of knot[0..n-1] (their p already set; n >= 1) by
 * `rule` with o's end condition and (HERMITE) tangent rule, TCB values
 * included, and the clamped end slopes m0, m1 (CLAMPED); o validated.
 * scratch: rot_i_cubic_scratch_doubles(n). */
void rot_i_cubic_build(rot_i_cubic_rule rule, const double *t, rot_i_cubic_knot *knot, size_t n,
                       const rot_curve_options *o, rot_vec3 m0, rot_vec3 m1, double *scratch);

/* Value, velocity and acceleration on a segment at u = t - t_i (Horner;
 * u outside [0, h_i] continues the segment's polynomial). */
static inline rot_vec3 rot_i_cubic_value(const rot_i_cubic_knot *k, double u)
{
    const rot_vec3 *c = k->c;
    rot_vec3 r = {k->p.x + u * (c[0].x + u * (c[1].x + u * c[2].x)),
                  k->p.y + u * (c[0].y + u * (c[1].y + u * c[2].y)),
                  k->p.z + u * (c[0].z + u * (c[1].z + u * c[2].z))};
    return r;
}

/* The value of a LINEAR segment (c_1 = c_2 = 0): p_i + u c_0. */
static inline rot_vec3 rot_i_cubic_value_linear(const rot_i_cubic_knot *k, double u)
{
    rot_vec3 r = {k->p.x + u * k->c[0].x, k->p.y + u * k->c[0].y, k->p.z + u * k->c[0].z};
    return r;
}

/* dp/du and d2p/du2. The constant factors multiply the coefficient, not u:
 * 3 u can overflow where u c_2 does not (u near DBL_MAX with c_2 = 0 gave
 * inf * 0 = NaN). */
static inline rot_vec3 rot_i_cubic_velocity(const rot_i_cubic_knot *k, double u)
{
    const rot_vec3 *c = k->c;
    rot_vec3 r = {c[0].x + u * (2.0 * c[1].x + u * (3.0 * c[2].x)),
                  c[0].y + u * (2.0 * c[1].y + u * (3.0 * c[2].y)),
                  c[0].z + u * (2.0 * c[1].z + u * (3.0 * c[2].z))};
    return r;
}

static inline rot_vec3 rot_i_cubic_acceleration(const rot_i_cubic_knot *k, double u)
{
    const rot_vec3 *c = k->c;
    rot_vec3 r = {2.0 * c[1].x + u * (6.0 * c[2].x), 2.0 * c[1].y + u * (6.0 * c[2].y),
                  2.0 * c[1].z + u * (6.0 * c[2].z)};
    return r;
}

#endif /* ROTKIT_CUBIC_H */
