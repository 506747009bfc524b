/*
 * simd/slerp_seg_core.h -- one sample of a SLERP curve segment (see
 * simd/slerp_lanes.h, rot_i_slerp_seg), written once for every lane width
 * (not installed; a template by include, no include guard). Define
 *   ROT_I_LANE            double, or a GCC/Clang vector of doubles
 *   ROT_I_LANE_SINC(z)    numerics.h's rot_i_sinc_z lane by lane
 *   ROT_I_LANE_COS(z)     numerics.h's rot_i_cos_z lane by lane
 *   ROT_I_SLERP_SEG_CORE  the name of the function to define
 * Every operation is one IEEE operation in the order written (contraction
 * off), so each lane has the bits of the double instantiation.
 *
 * q0 exp(tau phi) (Shoemake 1985: the slerp from q0 at the segment's fixed
 * angle |phi|) = cos(x) q0 + sin(x)/|phi| q0 (phi, 0), x = tau |phi|/2,
 * and sin(x)/|phi| = (tau/2) sinc(x): with z = x^2 = tau^2 Z the weights
 * are cos_z(z) and (tau/2) sinc_z(z), z <= (pi/2)^2 for tau in [0, 1].
 */
#if !defined(ROT_I_LANE) || !defined(ROT_I_LANE_SINC) || !defined(ROT_I_LANE_COS) || \
    !defined(ROT_I_SLERP_SEG_CORE)
#error "define ROT_I_LANE, ROT_I_LANE_SINC, ROT_I_LANE_COS and ROT_I_SLERP_SEG_CORE first"
#endif

static inline void ROT_I_SLERP_SEG_CORE(const rot_i_slerp_seg *s, ROT_I_LANE t, ROT_I_LANE *ox,
                                        ROT_I_LANE *oy, ROT_I_LANE *oz, ROT_I_LANE *ow)
{
    ROT_I_LANE tau = (t - s->t0) * s->inv_h;
    ROT_I_LANE z = (tau * tau) * s->Z;
    ROT_I_LANE c = ROT_I_LANE_COS(z), k = (0.5 * tau) * ROT_I_LANE_SINC(z);
    ROT_I_LANE rx = c * s->q0[0] + k * s->qp[0], ry = c * s->q0[1] + k * s->qp[1],
               rz = c * s->q0[2] + k * s->qp[2], rw = c * s->q0[3] + k * s->qp[3];
    ROT_I_LANE g = 1.5 - 0.5 * (((rx * rx + ry * ry) + rz * rz) + rw * rw);
    *ox = g * rx;
    *oy = g * ry;
    *oz = g * rz;
    *ow = g * rw;
}

#undef ROT_I_SLERP_SEG_CORE
