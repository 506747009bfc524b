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

/* The samples of t[0 .. KW-1] in [t0, lim), as lane bits */
static inline KV k_seg_group(const rot_i_slerp_seg *s, const double *t, rot_quat *q)
{
    KV ox, oy, oz, ow, tv = K_LOADT(t);
    k_seg_core(s, tv, &ox, &oy, &oz, &ow);
    K_STORE4(&q->x, ox, oy, oz, ow);
    return tv;
}

size_t K_SEG_NAME(const rot_i_slerp_seg *s, const double *t, size_t m, rot_quat *q)
{
    double t0 = s->t0, lim = s->lim;
    if (m < KW) {
        for (size_t i = 0; i < m; i++) {
            if (i > 0 && !(t[i] >= t0 && t[i] < lim))
                return i;
            k_seg_core1(s, t[i], &q[i].x, &q[i].y, &q[i].z, &q[i].w);
        }
        return m;
    }
    /* whole groups, each stored before its times are checked (a sample
     * past the segment is overwritten by the caller later): the run's
     * end is the one data-dependent exit */
    size_t i = 0;
    for (; i + KW <= m; i += KW) {
        KV tv = k_seg_group(s, t + i, q + i);
        int in = K_BITS((tv >= t0) & (tv < lim));
        if (in != (1 << KW) - 1)
            return i + (size_t)__builtin_ctz((unsigned)~in);
    }
    if (i < m) { /* the last KW samples: overlaps the done ones, same bits */
        KV tv = k_seg_group(s, t + (m - KW), q + (m - KW));
        int in = K_BITS((tv >= t0) & (tv < lim));
        if (in != (1 << KW) - 1)
            return m - KW + (size_t)__builtin_ctz((unsigned)~in);
    }
    return m;
}
