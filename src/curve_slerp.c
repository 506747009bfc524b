/*
 * curve_slerp.c -- the SLERP curve kind: piecewise slerp (Shoemake 1985),
 * R(t) = R_i exp(tau [phi]x) on segment i, omega = phi/h, alpha = 0.
 * Segment data: phi (3 doubles).
 */
#include "curve_kind.h"

static rot_status slerp_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                              double *work, const void *key_data)
{
    (void)o;
    (void)work;
    (void)key_data;
    size_t n = c->k.n;
    for (size_t i = 1; i < n; i++) {
        double *p = rot_i_curve_seg_w(c, i - 1);
        p[0] = phi[i].x;
        p[1] = phi[i].y;
        p[2] = phi[i].z;
    }
    return ROT_OK;
}

static void slerp_eval(const rot_curve *c, size_t seg, double tau, double h, rot_quat *q,
                       rot_vec3 *omega, rot_vec3 *alpha)
{
    const double *p = rot_i_curve_seg(c, seg);
    rot_vec3 phi = rot_i_vec3(p[0], p[1], p[2]);
    *q = rot_i_qmul(c->q[seg], rot_i_quat_exp(rot_i_scale(phi, tau)));
    if (omega)
        *omega = rot_i_scale(phi, 1.0 / h);
    if (alpha)
        *alpha = rot_i_vec3(0.0, 0.0, 0.0);
}

/* ======================================================================
 * Runs of sorted samples inside one segment (rot_curve_eval_n)
 *
 * q(tau) = q0 exp(tau phi) = cos(x) q0 + sin(x) q0 (n, 0) with
 * x = tau theta/2, n = phi/theta. Along a run of samples whose times
 * advance by a constant step dt, (cos x, sin x) turns by the same angle
 * d = dt theta/(2h) from one sample to the next, so it is carried by the
 * angle-addition recurrence in its modified form
 *   c' = c - (A c + S s),  s' = s + (S c - A s),  A = 1 - cos d, S = sin d
 * (A and S from the polynomials, so small steps keep full relative
 * accuracy; the increments are O(d), so each step rounds by about half an
 * ulp of c and s, not more). Real sample times are rarely an exact
 * arithmetic progression (t_k = k/100 rounds each one): the phase of
 * sample r + p is corrected to first order by e = ((t - t_r) - p dt)
 * theta/(2h), while |e| <= RUN_JITTER (the neglected e^2/2 <= 2^-55 is
 * under a quarter of an ulp); a larger e (times not uniform) restarts from
 * an exact evaluation, and so does every RUN_RESTART-th sample, which
 * bounds the accumulated rounding. Each emitted q gets one Newton step
 * towards unit norm, g = (3 - |q|^2)/2 (off the recurrence's chain), so
 * |q| - 1 stays at the rounding of that scaling. Measured against
 * rot_curve_eval sample by sample (test_eval_n_uniform_fast_path): at most
 * 3 eps per component with RUN_RESTART = 16 (2.75 with 4, 4 with 16 and no
 * Newton step, whose norm error then reached 5 eps). omega = phi/h and
 * alpha = 0 are exact.
 * ==================================================================== */

#define RUN_RESTART 16
#define RUN_JITTER 0x1p-27

/* One Newton step towards unit norm, q (3 - |q|^2)/2, for |q| within a few
 * eps of 1: the remaining | |q| - 1 | is the rounding of the scaling, about
 * one eps (the combination of the two rounded unit quaternions q0 and
 * q0 (n, 0) alone reached 2.9 eps on uneven knots without it). */
static inline rot_quat unit_step(rot_quat q)
{
    double g = 1.5 - 0.5 * (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    return rot_i_quat(g * q.x, g * q.y, g * q.z, g * q.w);
}

static size_t run_values(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                         rot_quat *q)
{
    const double *p = rot_i_curve_seg(c, seg);
    rot_vec3 phi = rot_i_vec3(p[0], p[1], p[2]);
    double t0 = c->k.t[seg], h = c->k.t[seg + 1] - t0;
    rot_quat q0 = c->q[seg];
    double th = rot_i_norm3(phi), hth = 0.5 * th, rate = hth / h;
    /* phi/th component-wise: 1/th overflows for a subnormal step */
    rot_vec3 nv = th > 0.0 ? rot_i_vec3(phi.x / th, phi.y / th, phi.z / th)
                           : rot_i_vec3(0.0, 0.0, 0.0);
    rot_quat qn = rot_i_qmul(q0, rot_i_quat(nv.x, nv.y, nv.z, 0.0));
    size_t j = 0;
    for (;;) {
        /* exact evaluation at t[j] (in the segment) */
        double tr = t[j];
        double x = (tr - t0) / h * hth, z = x * x;
        double cs = rot_i_cos_z(z), sn = x * rot_i_sinc_z(z);
        q[j] = rot_i_curve_comb(cs, q0, sn, qn);
        if (th > 0.0) /* a constant segment returns its key bit for bit */
            q[j] = unit_step(q[j]);
        size_t end = m - j > RUN_RESTART ? j + RUN_RESTART : m, k = j + 1;
        if (k >= m || !(t[k] >= t0 && t[k] < lim))
            return k;
        if (k >= end) { /* RUN_RESTART == 1 */
            j = k;
            continue;
        }
        double dt = t[k] - tr, d = dt * rate, dz = d * d;
        double A = rot_i_omc_z(dz), S = d * rot_i_sinc_z(dz), pk = 0.0;
        for (; k < end; k++) {
            double tk = t[k];
            if (!(tk >= t0 && tk < lim))
                return k; /* left the segment */
            pk += 1.0;
            double e = ((tk - tr) - pk * dt) * rate;
            if (!(fabs(e) <= RUN_JITTER))
                break; /* not uniform: restart here */
            double c1 = cs - (A * cs + S * sn), s1 = sn + (S * cs - A * sn);
            cs = c1;
            sn = s1;
            /* the phase correction; the drift of |(c, s)| (a few eps at
             * most) and the rounding of q0, qn and the combination are
             * taken out by unit_step on the result */
            double ce = cs - e * sn, se = sn + e * cs;
            q[k] = rot_i_curve_comb(ce, q0, se, qn);
            if (th > 0.0)
                q[k] = unit_step(q[k]);
        }
        if (k >= m || !(t[k] >= t0 && t[k] < lim))
            return k;
        j = k;
    }
}

static size_t slerp_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                        rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    size_t e = run_values(c, seg, lim, t, m, q);
    if (omega || alpha) { /* constant on the segment: exact */
        const double *p = rot_i_curve_seg(c, seg);
        double h = c->k.t[seg + 1] - c->k.t[seg];
        rot_vec3 w = rot_i_scale(rot_i_vec3(p[0], p[1], p[2]), 1.0 / h);
        for (size_t j = 0; j < e; j++) {
            if (omega)
                omega[j] = w;
            if (alpha)
                alpha[j] = rot_i_vec3(0.0, 0.0, 0.0);
        }
    }
    return e;
}

const rot_i_curve_kind rot_i_curve_slerp = {
    ROT_CURVE_SLERP, "slerp",
    3, /* seg_doubles: phi */
    0, /* key_doubles */
    0, /* work_doubles */
    0, /* uses_end */
    2, /* keys_per_segment */
    ROT_POSE_TRANSLATION_LINEAR, /* pose_translation */
    slerp_build, slerp_eval, slerp_run,
};
