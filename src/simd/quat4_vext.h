/*
 * simd/quat4_vext.h -- the lane API of simd/quat4.h with GCC/Clang vector
 * extensions (2-double vectors: NEON, SSE2 or whatever the target has; the
 * compiler picks the instructions). Include simd/quat4.h, not this. Lane by
 * lane the same IEEE operations as quat4_scalar.h.
 */
#ifndef ROTKIT_SIMD_QUAT4_VEXT_H
#define ROTKIT_SIMD_QUAT4_VEXT_H

#define ROT_I_Q4_IMPL "vext"

typedef double rot_i_v2d_ __attribute__((vector_size(16)));
typedef long long rot_i_v2i_ __attribute__((vector_size(16)));

/* ---- a quaternion in lanes: (x, y) and (z, w) ------------------------- */

typedef struct rot_i_q4 {
    rot_i_v2d_ xy, zw;
} rot_i_q4;

static inline rot_i_q4 rot_i_q4_load(const rot_quat *q)
{
    rot_i_q4 r = {{q->x, q->y}, {q->z, q->w}};
    return r;
}

static inline void rot_i_q4_store(rot_quat *q, rot_i_q4 a)
{
    memcpy(&q->x, &a.xy, sizeof a.xy);
    memcpy(&q->z, &a.zw, sizeof a.zw);
}

static inline rot_quat rot_i_q4_quat(rot_i_q4 a)
{
    rot_quat q = {a.xy[0], a.xy[1], a.zw[0], a.zw[1]};
    return q;
}

static inline rot_i_q4 rot_i_q4_zero(void)
{
    rot_i_q4 r = {{0.0, 0.0}, {0.0, 0.0}};
    return r;
}

static inline rot_i_q4 rot_i_q4_add(rot_i_q4 a, rot_i_q4 b)
{
    rot_i_q4 r = {a.xy + b.xy, a.zw + b.zw};
    return r;
}

static inline rot_i_q4 rot_i_q4_scale(rot_i_q4 a, double s)
{
    rot_i_q4 r = {s * a.xy, s * a.zw};
    return r;
}

static inline rot_i_q4 rot_i_q4_madd(rot_i_q4 acc, double s, rot_i_q4 a)
{
    rot_i_q4 r = {acc.xy + s * a.xy, acc.zw + s * a.zw};
    return r;
}

static inline rot_i_q4 rot_i_q4_flip(rot_i_q4 a, uint64_t s)
{
    rot_i_v2i_ m = {(long long)s, (long long)s};
    rot_i_q4 r = {(rot_i_v2d_)((rot_i_v2i_)a.xy ^ m), (rot_i_v2d_)((rot_i_v2i_)a.zw ^ m)};
    return r;
}

static inline rot_i_q4 rot_i_q4_unflip(rot_i_q4 a, uint64_t s)
{
    rot_i_q4 r = rot_i_q4_flip(a, s);
    r.xy += 0.0;
    r.zw += 0.0;
    return r;
}

static inline double rot_i_q4_dot(rot_i_q4 a, rot_i_q4 b)
{
    rot_i_v2d_ p = a.xy * b.xy + a.zw * b.zw;
    return p[0] + p[1];
}

/* ---- a pair of doubles, one lane per sample ------------------------------ */

typedef rot_i_v2d_ rot_i_d2;
typedef rot_i_v2i_ rot_i_m2; /* -1 / 0 per lane */

static inline rot_i_d2 rot_i_d2_set(double a, double b)
{
    rot_i_d2 r = {a, b};
    return r;
}

static inline rot_i_d2 rot_i_d2_splat(double a)
{
    rot_i_d2 r = {a, a};
    return r;
}

static inline double rot_i_d2_lane0(rot_i_d2 a)
{
    return a[0];
}

static inline double rot_i_d2_lane1(rot_i_d2 a)
{
    return a[1];
}

static inline rot_i_d2 rot_i_d2_add(rot_i_d2 a, rot_i_d2 b)
{
    return a + b;
}

static inline rot_i_d2 rot_i_d2_sub(rot_i_d2 a, rot_i_d2 b)
{
    return a - b;
}

static inline rot_i_d2 rot_i_d2_mul(rot_i_d2 a, rot_i_d2 b)
{
    return a * b;
}

static inline rot_i_d2 rot_i_d2_div(rot_i_d2 a, rot_i_d2 b)
{
    return a / b;
}

static inline rot_i_d2 rot_i_d2_sqrt(rot_i_d2 a)
{
    rot_i_d2 r = {sqrt(a[0]), sqrt(a[1])};
    return r;
}

static inline rot_i_d2 rot_i_d2_abs(rot_i_d2 a)
{
    const rot_i_v2i_ sign = {(long long)ROT_I_SIGN_BIT, (long long)ROT_I_SIGN_BIT};
    return (rot_i_d2)((rot_i_v2i_)a & ~sign);
}

static inline rot_i_d2 rot_i_d2_xorsign(rot_i_d2 a, rot_i_d2 b)
{
    const rot_i_v2i_ sign = {(long long)ROT_I_SIGN_BIT, (long long)ROT_I_SIGN_BIT};
    return (rot_i_d2)((rot_i_v2i_)a ^ ((rot_i_v2i_)b & sign));
}

static inline rot_i_m2 rot_i_d2_gt(rot_i_d2 a, rot_i_d2 b)
{
    return a > b;
}

static inline rot_i_m2 rot_i_d2_lt(rot_i_d2 a, rot_i_d2 b)
{
    return a < b;
}

static inline rot_i_m2 rot_i_d2_le(rot_i_d2 a, rot_i_d2 b)
{
    return a <= b;
}

static inline rot_i_m2 rot_i_m2_and(rot_i_m2 a, rot_i_m2 b)
{
    return a & b;
}

static inline rot_i_m2 rot_i_m2_true(void)
{
    rot_i_m2 r = {-1, -1};
    return r;
}

static inline int rot_i_m2_all(rot_i_m2 a)
{
    return (a[0] & a[1]) != 0;
}

static inline rot_i_d2 rot_i_d2_select(rot_i_m2 m, rot_i_d2 a, rot_i_d2 b)
{
    return (rot_i_d2)(((rot_i_v2i_)a & m) | ((rot_i_v2i_)b & ~m));
}

static inline void rot_i_q4_transpose2(rot_i_q4 a, rot_i_q4 b, rot_i_d2 *x, rot_i_d2 *y,
                                       rot_i_d2 *z, rot_i_d2 *w)
{
    rot_i_d2 tx = {a.xy[0], b.xy[0]}, ty = {a.xy[1], b.xy[1]};
    rot_i_d2 tz = {a.zw[0], b.zw[0]}, tw = {a.zw[1], b.zw[1]};
    *x = tx, *y = ty, *z = tz, *w = tw;
}

#endif /* ROTKIT_SIMD_QUAT4_VEXT_H */
