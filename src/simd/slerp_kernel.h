/*
 * simd/slerp_kernel.h -- the batch slerp loop of simd/slerp_lanes.h for
 * one vector target (not installed; a template by include, once per
 * kernel file). Define first:
 *   KV            the lane vector type (GCC/Clang vector_size of doubles)
 *   KM            the integer vector type of its comparison masks
 *   KW            the number of lanes
 *   K_LOAD4(p, x, y, z, w)   KW quaternions at p, transposed into lanes
 *   K_STORE4(p, x, y, z, w)  the inverse
 *   K_LOADT(p)    KW doubles at p
 *   K_ALL(m)      1 when every lane of mask m is set
 *   K_NAME        the function to define
 */
#include "simd/trig_lanes.h"

#define ROT_I_LANE KV
#define ROT_I_LANE_FLIP(d, x) k_flip((d) < 0.0, (x))
#define ROT_I_LANE_SEL(d, x, y) k_pick((d) < 0.0, (x), (y))
#define ROT_I_LANE_PICK(u, a, r) k_pick((u) == 0.0, (a), (r))
#define ROT_I_LANE_SINC(z) k_sinc_z(z)
#define ROT_I_SLERP_CORE k_slerp_core

static inline KV k_splat(double x)
{
    KV r;
    for (int i = 0; i < KW; i++)
        r[i] = x;
    return r;
}

/* m ? a : b, lane by lane (m all ones or all zeros per lane) */
static inline KV k_pick(KM m, KV a, KV b)
{
    return (KV)((m & (KM)a) | (~m & (KM)b));
}

/* x with its sign bit flipped where m is set (-x exactly) */
static inline KV k_flip(KM m, KV x)
{
    return (KV)((KM)x ^ (m & (KM)k_splat(-0.0)));
}

/* numerics.h's rot_i_sinc_z and rot_i_cos_z, lane by lane, in the same
 * order (the one lane form, simd/trig_lanes.h) */
ROT_I_TRIG_LANES_DEFINE(KV, k_sinc_z, k_cos_z)

#include "simd/slerp_core.h"

void K_NAME(const rot_quat *a, const rot_quat *b, const double *t, size_t n, rot_quat *out)
{
    const double tol = 8.0 * DBL_EPSILON;
    size_t i = 0;
    for (; i + KW <= n; i += KW) {
        KV ax, ay, az, aw, bx, by, bz, bw;
        K_LOAD4(&a[i].x, ax, ay, az, aw);
        K_LOAD4(&b[i].x, bx, by, bz, bw);
        KV tv = K_LOADT(&t[i]);
        /* rot_slerp's rule for using an input as given, and t in (0, 1):
         * the lanes take the group only when every element passes */
        KV ea = (ax * ax + ay * ay + az * az + aw * aw) - 1.0;
        KV eb = (bx * bx + by * by + bz * bz + bw * bw) - 1.0;
        KM ok = (ea <= tol) & (ea >= -tol) & (eb <= tol) & (eb >= -tol) & (tv > 0.0) &
                (tv < 1.0);
        if (K_ALL(ok)) {
            KV ox, oy, oz, ow;
            k_slerp_core(ax, ay, az, aw, bx, by, bz, bw, tv, &ox, &oy, &oz, &ow);
            K_STORE4(&out[i].x, ox, oy, oz, ow);
        } else {
            for (size_t j = i; j < i + KW; j++)
                rot_i_slerp_one(&a[j], &b[j], t[j], &out[j]);
        }
    }
    for (; i < n; i++)
        rot_i_slerp_one(&a[i], &b[i], t[i], &out[i]);
}

#undef ROT_I_LANE
#undef ROT_I_LANE_FLIP
#undef ROT_I_LANE_SEL
#undef ROT_I_LANE_PICK
#undef ROT_I_LANE_SINC
