/*
 * simd/slerp_seg_kernel.h -- the SLERP curve segment kernel of
 * simd/slerp_lanes.h (rot_i_slerp_seg) for one vector target (not
 * installed; a template by include, after simd/slerp_kernel.h in the
 * target's file, whose KV, KW, K_STORE4, K_LOADT it uses). Define
 * K_SEG_NAME, the function to define.
 */
/* k_sinc_z, k_cos_z: simd/slerp_kernel.h's (simd/trig_lanes.h) */
#define ROT_I_LANE KV
#define ROT_I_LANE_SINC(z) k_sinc_z(z)
#define ROT_I_LANE_COS(z) k_cos_z(z)
#define ROT_I_SLERP_SEG_CORE k_seg_core
#include "simd/slerp_seg_core.h"
#undef ROT_I_LANE
#undef ROT_I_LANE_SINC
#undef ROT_I_LANE_COS

/* the double instantiation, for runs shorter than KW */
#define ROT_I_LANE double
#define ROT_I_LANE_SINC(z) rot_i_sinc_z(z)
#define ROT_I_LANE_COS(z) rot_i_cos_z(z)
#define ROT_I_SLERP_SEG_CORE k_seg_core1
#include "simd/slerp_seg_core.h"
#undef ROT_I_LANE
#undef ROT_I_LANE_SINC
#undef ROT_I_LANE_COS

static inline void k_seg_group(const rot_i_slerp_seg *s, const double *t, rot_quat *q)
{
    KV ox, oy, oz, ow;
    k_seg_core(s, K_LOADT(t), &ox, &oy, &oz, &ow);
    K_STORE4(&q->x, ox, oy, oz, ow);
}

void K_SEG_NAME(const rot_i_slerp_seg *s, const double *t, size_t m, rot_quat *q)
{
    if (m < KW) {
        for (size_t i = 0; i < m; i++)
            k_seg_core1(s, t[i], &q[i].x, &q[i].y, &q[i].z, &q[i].w);
        return;
    }
    for (size_t i = 0; i + KW < m; i += KW)
        k_seg_group(s, t + i, q + i);
    k_seg_group(s, t + (m - KW), q + (m - KW)); /* the last KW: overlaps, same bits */
}
