/*
 * curve_step.c -- the STEP curve kind: piecewise constant, the last key at
 * or before t (the glTF 2.0 STEP sampler, Appendix C "Step
 * Interpolation": v_t = v_k on t_k <= t < t_{k+1}). omega = alpha = 0.
 * No segment data: the keys are the curve's (sign-aligned, unit, as for
 * every kind; q and -q are the same rotation).
 *
 * Segment seg holds key seg on [t_seg, t_{seg+1}); the last segment holds
 * the last key from tau = 1 (t_{n-1}) on. Under EXTEND the end keys are
 * held (a step curve continued is constant beyond its ends: key 0 before
 * t_0, key n-1 after t_{n-1}), so EXTEND and CLAMP agree for this kind.
 * Interior segments return key seg for every tau: the segment search has
 * already put t below t_{seg+1}, and (t - t_seg)/h can round up to 1 there.
 * On the last segment the switch is tau >= 1 (rot_i_knots_at's tau): a
 * time within one rounding of t_{n-1} where (t - t_{n-2}) rounds to the
 * spacing itself already gives the last key.
 */
#include "curve_kind.h"

static rot_status step_build(rot_curve *c, const rot_curve_options *o, const rot_vec3 *phi,
                             double *work, const void *key_data)
{
    (void)c;
    (void)o;
    (void)phi;
    (void)work;
    (void)key_data;
    return ROT_OK;
}

static void step_eval(const rot_curve *c, size_t seg, double tau, double h, rot_quat *q,
                      rot_vec3 *omega, rot_vec3 *alpha)
{
    (void)h;
    size_t key = (seg + 2 == c->k.n && tau >= 1.0) ? seg + 1 : seg;
    *q = c->q[key];
    if (omega)
        *omega = rot_i_vec3(0.0, 0.0, 0.0);
    if (alpha)
        *alpha = rot_i_vec3(0.0, 0.0, 0.0);
}

const rot_i_curve_kind rot_i_curve_step = {
    ROT_CURVE_STEP, "step",
    0, /* seg_doubles */
    0, /* key_doubles */
    0, /* work_doubles */
    0, /* uses_end */
    2, /* keys_per_segment */
    ROT_I_POSE_TRANSLATION_STEP, /* pose_translation: the position steps too */
    step_build, step_eval, NULL,
};
