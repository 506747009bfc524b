/*
 * curve_slerp.c -- the SLERP curve kind: piecewise slerp (Shoemake 1985),
 * R(t) = R_i exp(tau [phi]x) on segment i, omega = phi/h, alpha = 0.
 * Segment data: phi (3 doubles).
 */
#include "curve_kind.h"
#include "simd/slerp_lanes.h"
#include "simd/slerp_seg_setup.h"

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
 * Runs of samples inside one segment (rot_curve_eval_n)
 *
 * Per segment the fixed arc is set up once (simd/slerp_lanes.h,
 * rot_i_slerp_seg: Z = |phi|^2/4 and qp = q0 (phi, 0), no square root, no
 * division), then every sample is evaluated on its own, 1, 2 or 4 at a
 * time through the dispatch (the kernel also finds the run's end, so the
 * loop exits once per segment):
 *   q = r (3 - |r|^2)/2,  r = cos_z(tau^2 Z) q0 + (tau/2) sinc_z(tau^2 Z) qp,
 * tau = (t - t0) (1/h) (rot_curve_eval divides by h). No recurrence
 * along the run: each
 * sample's bits depend on its time and segment alone (so on no block or
 * run boundary, and on no target: the lanes run the scalar order). The
 * Newton step g = (3 - |r|^2)/2 keeps | |q| - 1 | at the rounding of that
 * scaling (the combination of the two rounded quaternions q0 and qp alone
 * reached 2.9 eps on uneven knots). Against rot_curve_eval (which forms
 * q0 exp(tau phi) as a product, with its own small-angle series): within
 * the contract's 4 eps per component, measured by
 * test_eval_n_uniform_fast_path. A constant segment (phi = 0) returns its
 * key bit for bit. omega = phi/h and alpha = 0 are exact.
 * ==================================================================== */

/* The lanes' data of segment seg (simd/slerp_lanes.h) and its rate:
 * simd/slerp_seg_setup.h. */
int rot_i_slerp_seg_setup(const rot_curve *c, size_t seg, double lim, rot_i_slerp_seg *s,
                          rot_vec3 *omega)
{
    const double *p = rot_i_curve_seg(c, seg);
    double t0 = c->k.t[seg], h = c->k.t[seg + 1] - t0;
    double inv_h = 1.0 / h;
    if (omega)
        *omega = rot_i_scale(rot_i_vec3(p[0], p[1], p[2]), inv_h);
    if (p[0] == 0.0 && p[1] == 0.0 && p[2] == 0.0)
        return 0; /* constant: the key itself (slerp_run) */
    if (!(inv_h <= DBL_MAX))
        return -1; /* h subnormal: declined, rot_curve_eval's division per sample */
    rot_quat q0 = c->q[seg];
    rot_quat qp = rot_i_qmul(q0, rot_i_quat(p[0], p[1], p[2], 0.0));
    *s = (rot_i_slerp_seg){t0, inv_h, lim, 0.25 * ((p[0] * p[0] + p[1] * p[1]) + p[2] * p[2]),
                           {q0.x, q0.y, q0.z, q0.w}, {qp.x, qp.y, qp.z, qp.w}};
    return 1;
}

static size_t slerp_run(const rot_curve *c, size_t seg, double lim, const double *t, size_t m,
                        rot_quat *q, rot_vec3 *omega, rot_vec3 *alpha)
{
    double t0 = c->k.t[seg];
    rot_quat q0 = c->q[seg];
    rot_i_slerp_seg s;
    rot_vec3 w;
    size_t e;
    int lanes = rot_i_slerp_seg_setup(c, seg, lim, &s, omega || alpha ? &w : NULL);
    if (lanes < 0)
        return 0;
    if (lanes == 0) {
        q[0] = q0; /* t[0] is in the segment (the caller checked) */
        for (e = 1; e < m && t[e] >= t0 && t[e] < lim; e++)
            q[e] = q0;
    } else {
        e = rot_i_slerp_seg_dispatch(&s, t, m, q);
    }
    if (omega || alpha) { /* constant on the segment: exact */
        for (size_t j = 0; j < e; j++) {
            if (omega)
                omega[j] = w;
            if (alpha)
                alpha[j] = rot_i_vec3(0.0, 0.0, 0.0);
        }
    }
    return e;
}

/* The reference kernel (scalar target): the double instantiation of
 * simd/slerp_seg_core.h, sample by sample. */
#define ROT_I_LANE double
#define ROT_I_LANE_SINC(z) rot_i_sinc_z(z)
#define ROT_I_LANE_COS(z) rot_i_cos_z(z)
#define ROT_I_SLERP_SEG_CORE slerp_seg_core
#include "simd/slerp_seg_core.h"
#undef ROT_I_LANE
#undef ROT_I_LANE_SINC
#undef ROT_I_LANE_COS

size_t rot_i_slerp_seg_scalar(const rot_i_slerp_seg *s, const double *t, size_t m, rot_quat *q)
{
    double t0 = s->t0, lim = s->lim;
    slerp_seg_core(s, t[0], &q[0].x, &q[0].y, &q[0].z, &q[0].w);
    size_t i = 1;
    for (; i < m && t[i] >= t0 && t[i] < lim; i++)
        slerp_seg_core(s, t[i], &q[i].x, &q[i].y, &q[i].z, &q[i].w);
    return i;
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
