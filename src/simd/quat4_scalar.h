/*
 * simd/quat4_scalar.h -- the reference implementation of the lane API of
 * simd/quat4.h (include that, not this). Every other implementation must
 * give exactly these bits.
 */
#ifndef ROTKIT_SIMD_QUAT4_SCALAR_H
#define ROTKIT_SIMD_QUAT4_SCALAR_H

#define ROT_I_Q4_IMPL "scalar"

/* ---- a quaternion in lanes ---------------------------------------------- */

typedef struct rot_i_q4 {
    double x, y, z, w;
} rot_i_q4;

static inline rot_i_q4 rot_i_q4_load(const rot_quat *q)
{
    rot_i_q4 r = {q->x, q->y, q->z, q->w};
    return r;
}

static inline void rot_i_q4_store(rot_quat *q, rot_i_q4 a)
{
    q->x = a.x;
    q->y = a.y;
    q->z = a.z;
    q->w = a.w;
}

static inline rot_quat rot_i_q4_quat(rot_i_q4 a)
{
    rot_quat q = {a.x, a.y, a.z, a.w};
    return q;
}

static inline rot_i_q4 rot_i_q4_zero(void)
{
    rot_i_q4 r = {0.0, 0.0, 0.0, 0.0};
    return r;
}

static inline rot_i_q4 rot_i_q4_add(rot_i_q4 a, rot_i_q4 b)
{
    rot_i_q4 r = {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
    return r;
}

/* s a, component by component */
static inline rot_i_q4 rot_i_q4_scale(rot_i_q4 a, double s)
{
    rot_i_q4 r = {s * a.x, s * a.y, s * a.z, s * a.w};
    return r;
}

/* acc + s a: a product, then a sum (two roundings, never fused) */
static inline rot_i_q4 rot_i_q4_madd(rot_i_q4 acc, double s, rot_i_q4 a)
{
    rot_i_q4 r = {acc.x + s * a.x, acc.y + s * a.y, acc.z + s * a.z, acc.w + s * a.w};
    return r;
}

static inline double rot_i_q4_flip1_(double x, uint64_t s)
{
    return rot_i_from_bits(rot_i_bits(x) ^ s);
}

/* XOR of s (0 or the sign bit) into the sign of every component: a or -a,
 * exactly, zeros included. */
static inline rot_i_q4 rot_i_q4_flip(rot_i_q4 a, uint64_t s)
{
    rot_i_q4 r = {rot_i_q4_flip1_(a.x, s), rot_i_q4_flip1_(a.y, s), rot_i_q4_flip1_(a.z, s),
                  rot_i_q4_flip1_(a.w, s)};
    return r;
}

/* rot_i_q4_flip, then + (+0.0) per component (a -0 becomes +0). */
static inline rot_i_q4 rot_i_q4_unflip(rot_i_q4 a, uint64_t s)
{
    rot_i_q4 r = rot_i_q4_flip(a, s);
    r.x += 0.0;
    r.y += 0.0;
    r.z += 0.0;
    r.w += 0.0;
    return r;
}

/* a . b in the lane order: (ax bx + az bz) + (ay by + aw bw). */
static inline double rot_i_q4_dot(rot_i_q4 a, rot_i_q4 b)
{
    double p0 = a.x * b.x + a.z * b.z;
    double p1 = a.y * b.y + a.w * b.w;
    return p0 + p1;
}

/* ---- a pair of doubles, one lane per sample ------------------------------ */

typedef struct rot_i_d2 {
    double v0, v1;
} rot_i_d2;

typedef struct rot_i_m2 {
    int m0, m1;
} rot_i_m2;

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
    return a.v0;
}

static inline double rot_i_d2_lane1(rot_i_d2 a)
{
    return a.v1;
}

static inline rot_i_d2 rot_i_d2_add(rot_i_d2 a, rot_i_d2 b)
{
    rot_i_d2 r = {a.v0 + b.v0, a.v1 + b.v1};
    return r;
}

static inline rot_i_d2 rot_i_d2_sub(rot_i_d2 a, rot_i_d2 b)
{
    rot_i_d2 r = {a.v0 - b.v0, a.v1 - b.v1};
    return r;
}

static inline rot_i_d2 rot_i_d2_mul(rot_i_d2 a, rot_i_d2 b)
{
    rot_i_d2 r = {a.v0 * b.v0, a.v1 * b.v1};
    return r;
}

static inline rot_i_d2 rot_i_d2_div(rot_i_d2 a, rot_i_d2 b)
{
    rot_i_d2 r = {a.v0 / b.v0, a.v1 / b.v1};
    return r;
}

static inline rot_i_d2 rot_i_d2_sqrt(rot_i_d2 a)
{
    rot_i_d2 r = {sqrt(a.v0), sqrt(a.v1)};
    return r;
}

/* |a| (clears the sign bit) */
static inline rot_i_d2 rot_i_d2_abs(rot_i_d2 a)
{
    rot_i_d2 r = {fabs(a.v0), fabs(a.v1)};
    return r;
}

/* a with the sign bit of b XORed in (copysign(a, b) for a >= +0) */
static inline rot_i_d2 rot_i_d2_xorsign(rot_i_d2 a, rot_i_d2 b)
{
    rot_i_d2 r = {rot_i_q4_flip1_(a.v0, rot_i_sign_bit(b.v0)),
                  rot_i_q4_flip1_(a.v1, rot_i_sign_bit(b.v1))};
    return r;
}

static inline rot_i_m2 rot_i_d2_gt(rot_i_d2 a, rot_i_d2 b)
{
    rot_i_m2 r = {a.v0 > b.v0, a.v1 > b.v1};
    return r;
}

static inline rot_i_m2 rot_i_d2_lt(rot_i_d2 a, rot_i_d2 b)
{
    rot_i_m2 r = {a.v0 < b.v0, a.v1 < b.v1};
    return r;
}

static inline rot_i_m2 rot_i_d2_le(rot_i_d2 a, rot_i_d2 b)
{
    rot_i_m2 r = {a.v0 <= b.v0, a.v1 <= b.v1};
    return r;
}

static inline rot_i_m2 rot_i_m2_and(rot_i_m2 a, rot_i_m2 b)
{
    rot_i_m2 r = {a.m0 & b.m0, a.m1 & b.m1};
    return r;
}

static inline rot_i_m2 rot_i_m2_true(void)
{
    rot_i_m2 r = {1, 1};
    return r;
}

/* 1 if both lanes are set */
static inline int rot_i_m2_all(rot_i_m2 a)
{
    return a.m0 & a.m1;
}

/* lane by lane: m ? a : b */
static inline rot_i_d2 rot_i_d2_select(rot_i_m2 m, rot_i_d2 a, rot_i_d2 b)
{
    rot_i_d2 r = {m.m0 ? a.v0 : b.v0, m.m1 ? a.v1 : b.v1};
    return r;
}

/* Two quaternions to four pairs, one lane per quaternion: x = (a.x, b.x),
 * y = (a.y, b.y), ... */
static inline void rot_i_q4_transpose2(rot_i_q4 a, rot_i_q4 b, rot_i_d2 *x, rot_i_d2 *y,
                                       rot_i_d2 *z, rot_i_d2 *w)
{
    x->v0 = a.x, x->v1 = b.x;
    y->v0 = a.y, y->v1 = b.y;
    z->v0 = a.z, z->v1 = b.z;
    w->v0 = a.w, w->v1 = b.w;
}

#endif /* ROTKIT_SIMD_QUAT4_SCALAR_H */
