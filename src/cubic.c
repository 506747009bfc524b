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

#include "curve_kind.h"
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

void rot_i_cubic_hermite_slopes(const double *t, const rot_i_cubic_knot *knot, size_t n,
                                const rot_curve_options *o, rot_vec3 m0, rot_vec3 m1,
                                rot_vec3 *disp, rot_vec3 *dl, rot_vec3 *dr)
{
    /* the rotation curves' tangent rules (one copy: curve_bezier.c) on the
     * position displacements */
    disp[0] = rot_i_vec3(0.0, 0.0, 0.0);
    for (size_t k = 1; k < n; k++)
        disp[k] = rot_i_sub(knot[k].p, knot[k - 1].p);
    rot_i_tangent_rates(t, disp, n, o, m0, m1, dl, dr);
}

void rot_i_cubic_build(rot_i_cubic_rule rule, const double *t, rot_i_cubic_knot *knot, size_t n,
                       const rot_curve_options *o, rot_vec3 m0, rot_vec3 m1, double *scratch)
{
    rot_curve_end end = o->end;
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
        rot_i_cubic_hermite_slopes(t, knot, n, o, m0, m1, (rot_vec3 *)(void *)work, dl, dr);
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
