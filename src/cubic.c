/*
 * cubic.c -- piecewise cubic curves in R^3 (see cubic.h): the knot slopes
 * of the linear, C1 Hermite and C2 spline rules and the power-form
 * segments.
 *
 * References: de Boor, "A Practical Guide to Splines" (1978/2001), ch. IV
 * (cubic interpolation through the knot slopes, the C2 spline system);
 * Press, Teukolsky, Vetterling, Flannery, "Numerical Recipes", sec. 2.4
 * (the tridiagonal solve) and 2.7 (cyclic systems by Sherman-Morrison).
 */
#include "cubic.h"

#include "internal.h"

size_t rot_i_cubic_scratch_doubles(size_t n)
{
    return n * (1 + 3 + 6 + 5); /* h, s, dl + dr, work */
}

void rot_i_cubic_chords(const double *t, const rot_i_cubic_knot *knot, size_t n, double *h,
                        rot_vec3 *s)
{
    for (size_t k = 0; k + 1 < n; k++) {
        h[k] = t[k + 1] - t[k];
        s[k] = rot_i_scale(rot_i_sub(knot[k + 1].p, knot[k].p), 1.0 / h[k]);
    }
}

/* Solve the tridiagonal system a_i x_{i-1} + b_i x_i + c_i x_{i+1} = d_i
 * (i < m; a_0 and c_{m-1} unused) in place by the Thomas algorithm: the
 * systems here are strictly diagonally dominant (|b_i| >= |a_i| + |c_i| with
 * a margin), so no pivoting is needed. c is overwritten; the solution
 * replaces d. */
static void cubic_thomas(const double *a, const double *b, double *c, rot_vec3 *d, size_t m)
{
    double beta = b[0];
    d[0] = rot_i_scale(d[0], 1.0 / beta);
    for (size_t i = 1; i < m; i++) {
        double g = c[i - 1] / beta;
        c[i - 1] = g;
        beta = b[i] - a[i] * g;
        d[i] = rot_i_scale(rot_i_sub(d[i], rot_i_scale(d[i - 1], a[i])), 1.0 / beta);
    }
    for (size_t i = m - 1; i-- > 0;)
        d[i] = rot_i_sub(d[i], rot_i_scale(d[i + 1], c[i]));
}

/* Scalar right-hand side version for the Sherman-Morrison correction. */
static void cubic_thomas_scalar(const double *a, const double *b, double *c, double *d, size_t m)
{
    double beta = b[0];
    d[0] /= beta;
    for (size_t i = 1; i < m; i++) {
        double g = c[i - 1] / beta;
        c[i - 1] = g;
        beta = b[i] - a[i] * g;
        d[i] = (d[i] - a[i] * d[i - 1]) / beta;
    }
    for (size_t i = m - 1; i-- > 0;)
        d[i] -= c[i] * d[i + 1];
}

/* Knot slopes m_k (dp/dt) of the C2 cubic spline through (t_k, p_k):
 * h_k m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_{k-1} m_{k+1}
 *     = 3 (h_k s_{k-1} + h_{k-1} s_k),
 * h_k = t_{k+1} - t_k, s_k = (p_{k+1} - p_k)/h_k (de Boor 2001, ch. IV), with
 * natural ends (2 m_0 + m_1 = 3 s_0: p'' = 0), clamped ends (m_0, m_{n-1}
 * given) or periodic (m_0 = m_{n-1}, the equations wrap around; cyclic
 * system solved by Sherman-Morrison). h[k], s[k] for k < n - 1 given.
 * n >= 2 (n >= 3 for periodic). work: 5 n doubles. */
void rot_i_cubic_spline_slopes(const double *h, const rot_vec3 *s, size_t n,
                               rot_curve_end end, rot_vec3 m0, rot_vec3 m1, double *work,
                               rot_vec3 *m)
{
    double *a = work, *b = work + n, *c = work + 2 * n, *z = work + 3 * n;
    if (end == ROT_CURVE_END_PERIODIC) {
        size_t q = n - 1; /* unknowns m_0 .. m_{n-2}; m_{n-1} = m_0 */
        for (size_t k = 0; k < q; k++) {
            size_t km = (k + q - 1) % q;
            double hm = h[km], hk = h[k];
            a[k] = hk;
            b[k] = 2.0 * (hm + hk);
            c[k] = hm;
            m[k] = rot_i_scale(rot_i_add(rot_i_scale(s[km], hk), rot_i_scale(s[k], hm)), 3.0);
        }
        if (q == 2) {
            /* x_{-1} = x_{+1} = the other unknown: a 2x2 system. */
            double a00 = b[0], a01 = a[0] + c[0], a10 = a[1] + c[1], a11 = b[1];
            double det = a00 * a11 - a01 * a10;
            rot_vec3 r0 = m[0], r1 = m[1];
            m[0] = rot_i_scale(rot_i_sub(rot_i_scale(r0, a11), rot_i_scale(r1, a01)), 1.0 / det);
            m[1] = rot_i_scale(rot_i_sub(rot_i_scale(r1, a00), rot_i_scale(r0, a10)), 1.0 / det);
        } else {
            /* A = T + u v^T with the corners a_0 (row 0, col q-1) and
             * c_{q-1} (row q-1, col 0): u = (g, 0.., c_{q-1}),
             * v = (1, 0.., a_0/g), g = -b_0 (Press et al., Numerical
             * Recipes, sec. 2.7). */
            double g = -b[0];
            double alpha = c[q - 1], beta = a[0];
            b[0] -= g;
            b[q - 1] -= alpha * beta / g;
            for (size_t k = 0; k < q; k++)
                z[k] = 0.0;
            z[0] = g;
            z[q - 1] = alpha;
            /* cubic_thomas overwrites c: the second solve gets a copy. */
            double *c2 = work + 4 * n;
            for (size_t k = 0; k < q; k++)
                c2[k] = c[k];
            cubic_thomas(a, b, c, m, q);
            cubic_thomas_scalar(a, b, c2, z, q);
            double den = 1.0 + z[0] + beta * z[q - 1] / g;
            rot_vec3 num = rot_i_add(m[0], rot_i_scale(m[q - 1], beta / g));
            rot_vec3 f = rot_i_scale(num, 1.0 / den);
            for (size_t k = 0; k < q; k++)
                m[k] = rot_i_sub(m[k], rot_i_scale(f, z[k]));
        }
        m[n - 1] = m[0];
        return;
    }
    for (size_t k = 1; k + 1 < n; k++) {
        double hm = h[k - 1], hk = h[k];
        a[k] = hk;
        b[k] = 2.0 * (hm + hk);
        c[k] = hm;
        m[k] = rot_i_scale(rot_i_add(rot_i_scale(s[k - 1], hk), rot_i_scale(s[k], hm)), 3.0);
    }
    if (end == ROT_CURVE_END_CLAMPED) {
        a[0] = 0.0;
        b[0] = 1.0;
        c[0] = 0.0;
        m[0] = m0;
        a[n - 1] = 0.0;
        b[n - 1] = 1.0;
        c[n - 1] = 0.0;
        m[n - 1] = m1;
    } else {
        a[0] = 0.0;
        b[0] = 2.0;
        c[0] = 1.0;
        m[0] = rot_i_scale(s[0], 3.0);
        a[n - 1] = 1.0;
        b[n - 1] = 2.0;
        c[n - 1] = 0.0;
        m[n - 1] = rot_i_scale(s[n - 2], 3.0);
    }
    cubic_thomas(a, b, c, m, n);
}

/* Power-form coefficients of the cubic Hermite segment with chord slope s
 * = (p1 - p0)/h and end slopes d0, d1, in u = t - t_i:
 * p(u) = p0 + u (c1 + u (c2 + u c3)), c1 = d0,
 * c2 = (3 s - 2 d0 - d1)/h, c3 = (d0 + d1 - 2 s)/h^2. */
void rot_i_cubic_hermite_coef(rot_vec3 s, rot_vec3 d0, rot_vec3 d1, double h, rot_vec3 *coef)
{
    coef[0] = d0;
    coef[1] = rot_i_scale(rot_i_sub(rot_i_sub(rot_i_scale(s, 3.0), rot_i_scale(d0, 2.0)), d1),
                          1.0 / h);
    coef[2] = rot_i_scale(rot_i_sub(rot_i_add(d0, d1), rot_i_scale(s, 2.0)), 1.0 / (h * h));
}

void rot_i_cubic_hermite_slopes(const double *h, const rot_vec3 *s, const rot_i_cubic_knot *knot,
                                size_t n, rot_curve_end end, rot_curve_tangent tangent,
                                rot_vec3 m0, rot_vec3 m1, rot_vec3 *dl, rot_vec3 *dr)
{
    if (n == 2) {
        /* the natural-end rule on one segment gives the chord */
        dl[0] = dr[0] = dl[1] = dr[1] = s[0];
        if (end == ROT_CURVE_END_CLAMPED) {
            dl[0] = dr[0] = m0;
            dl[1] = dr[1] = m1;
        }
        return;
    }
    if (tangent == ROT_CURVE_TANGENT_SHOEMAKE) {
        /* Shoemake's rule ignores the times: in the segment parameter tau
         * the tangent at key k is (p_{k+1} - p_{k-1})/2 on both sides, i.e.
         * a slope of that over h of each segment. */
        for (size_t k = 1; k + 1 < n; k++) {
            rot_vec3 d = rot_i_scale(rot_i_sub(knot[k + 1].p, knot[k - 1].p), 0.5);
            dl[k] = rot_i_scale(d, 1.0 / h[k - 1]);
            dr[k] = rot_i_scale(d, 1.0 / h[k]);
        }
        if (end == ROT_CURVE_END_PERIODIC) {
            rot_vec3 d = rot_i_scale(rot_i_sub(knot[1].p, knot[n - 2].p), 0.5);
            dr[0] = rot_i_scale(d, 1.0 / h[0]);
            dl[n - 1] = rot_i_scale(d, 1.0 / h[n - 2]);
        }
    } else {
        /* Non-uniform Catmull-Rom: m_k = (h_k s_{k-1} + h_{k-1} s_k) /
         * (h_{k-1} + h_k), the same rule as the rotation's omega_k. */
        for (size_t k = 1; k + 1 < n; k++) {
            double hm = h[k - 1], hk = h[k];
            dl[k] = rot_i_scale(rot_i_add(rot_i_scale(s[k - 1], hk), rot_i_scale(s[k], hm)),
                                1.0 / (hm + hk));
            dr[k] = dl[k];
        }
        if (end == ROT_CURVE_END_PERIODIC) {
            double hm = h[n - 2], hk = h[0];
            dr[0] = rot_i_scale(rot_i_add(rot_i_scale(s[n - 2], hk), rot_i_scale(s[0], hm)),
                                1.0 / (hm + hk));
            dl[n - 1] = dr[0];
        }
    }
    if (end == ROT_CURVE_END_CLAMPED) {
        dr[0] = m0;
        dl[n - 1] = m1;
    } else if (end == ROT_CURVE_END_NATURAL) {
        /* natural end: m_0 = (3 s_0 - m_1)/2 (p'' = 0 at the end) */
        dr[0] = rot_i_scale(rot_i_sub(rot_i_scale(s[0], 3.0), dl[1]), 0.5);
        dl[n - 1] = rot_i_scale(rot_i_sub(rot_i_scale(s[n - 2], 3.0), dr[n - 2]), 0.5);
    }
    dl[0] = dr[0];
    dr[n - 1] = dl[n - 1];
}

void rot_i_cubic_build(rot_i_cubic_rule rule, const double *t, rot_i_cubic_knot *knot, size_t n,
                       rot_curve_end end, rot_curve_tangent tangent, rot_vec3 m0, rot_vec3 m1,
                       double *scratch)
{
    rot_vec3 zero = {0.0, 0.0, 0.0};
    knot[n - 1].c[0] = knot[n - 1].c[1] = knot[n - 1].c[2] = zero;
    if (n < 2)
        return;
    double *h = scratch;
    rot_vec3 *s = (rot_vec3 *)(void *)(scratch + n);
    rot_vec3 *dl = s + n, *dr = dl + n;
    double *work = scratch + 10 * n;
    switch (rule) {
    case ROT_I_CUBIC_LINEAR:
        /* p(u) = p_i + u s_i */
        for (size_t k = 0; k + 1 < n; k++) {
            rot_vec3 *co = knot[k].c;
            co[0] = rot_i_scale(rot_i_sub(knot[k + 1].p, knot[k].p), 1.0 / (t[k + 1] - t[k]));
            co[1] = co[2] = zero;
        }
        return;
    case ROT_I_CUBIC_STEP:
        /* p(u) = p_i: zero coefficients (the evaluator holds p_{i+1} from
         * t_{i+1} on) */
        for (size_t k = 0; k + 1 < n; k++)
            knot[k].c[0] = knot[k].c[1] = knot[k].c[2] = zero;
        return;
    case ROT_I_CUBIC_HERMITE:
        rot_i_cubic_chords(t, knot, n, h, s);
        rot_i_cubic_hermite_slopes(h, s, knot, n, end, tangent, m0, m1, dl, dr);
        break;
    case ROT_I_CUBIC_SPLINE:
        rot_i_cubic_chords(t, knot, n, h, s);
        rot_i_cubic_spline_slopes(h, s, n, end, m0, m1, work, dl);
        for (size_t k = 0; k < n; k++)
            dr[k] = dl[k];
        break;
    }
    for (size_t k = 0; k + 1 < n; k++)
        rot_i_cubic_hermite_coef(s[k], dr[k], dl[k + 1], h[k], knot[k].c);
}
