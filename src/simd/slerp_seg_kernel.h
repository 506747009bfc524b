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

/* The samples at times tv (KW of them) into q[0 .. KW-1] */
static inline void k_seg_group(const rot_i_slerp_seg *s, KV tv, rot_quat *q)
{
    KV ox, oy, oz, ow;
    k_seg_core(s, tv, &ox, &oy, &oz, &ow);
    K_STORE4(&q->x, ox, oy, oz, ow);
}

/* The lanes of times tv in [t0, lim), as bits */
static inline int k_seg_in(KV tv, double t0, double lim)
{
    return K_BITS((tv >= t0) & (tv < lim));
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
    /* whole groups, each computed and stored unless its first time is
     * already past the segment (about one segment in KW: the run ends
     * exactly at a group), the run's end the one data-dependent exit; a
     * group with some samples past the segment is stored whole (the
     * caller overwrites those later) */
    const int all = (1 << KW) - 1;
    size_t i = 0;
    for (; i + KW <= m; i += KW) {
        KV tv = K_LOADT(t + i);
        int in = k_seg_in(tv, t0, lim);
        if (in != all) {
            if (in & 1)
                k_seg_group(s, tv, q + i);
            return i + (size_t)__builtin_ctz((unsigned)~in);
        }
        k_seg_group(s, tv, q + i);
    }
    if (i < m) { /* the last KW samples: overlaps the done ones, same bits */
        KV tv = K_LOADT(t + (m - KW));
        int in = k_seg_in(tv, t0, lim);
        k_seg_group(s, tv, q + (m - KW));
        if (in != all)
            return m - KW + (size_t)__builtin_ctz((unsigned)~in);
    }
    return m;
}
