/*
 * slerp.c -- spherical linear interpolation of rotations: quaternion,
 * matrix and batch forms, with and without the shortest-path flip.
 *
 * Reference: K. Shoemake, "Animating rotation with quaternion curves",
 * SIGGRAPH 1985, eq. for Slerp(q1, q2; u) = sin((1-u)Omega)/sin(Omega) q1 +
 * sin(u Omega)/sin(Omega) q2.
 *
 * Accuracy notes. The half angle Omega between unit a and b is taken as
 * 2 atan2(|b - a|, |b + a|) (|b - a| = 2 sin(Omega/2), |b + a| =
 * 2 cos(Omega/2)), which is accurate at every angle, unlike acos(a.b) near 0
 * and pi. The weights are written as sinc ratios,
 *   w_a = (1-t) sinc((1-t) Omega) / sinc(Omega),
 *   w_b = t sinc(t Omega) / sinc(Omega),
 * which are exact at Omega = 0 and need no switch to lerp (rot_i_sinc is
 * accurate to about an ulp everywhere). With the shortest-path flip Omega is
 * at most pi/2, where sinc >= 2/pi, so nothing is ill-conditioned. The
 * endpoints are reproduced bit for bit. That general form is
 * rot_i_slerp_arc in numerics.h (shared with every other module, with the
 * library's one near-antipodal policy for the no-flip variant); this file
 * adds the input handling and a libm-free fast path.
 */
#include "internal.h"

/* ---- Fast path (shortest path, unit inputs, 0 < t < 1) -----------------
 *
 * The same weights without libm calls, by the shorter chain of
 * simd/slerp_core.h (no square root, one division, a (6,6) rational for
 * the angle, two sinc polynomials, one Newton step for the norm); that
 * core is written once and instantiated for doubles (simd/slerp_one.h:
 * the common case, also built for AVX2 in simd/slerp_avx2.c; below: t
 * outside (0, 1)) and in the SIMD kernels (src/simd/slerp_*.c) for
 * lanes, so rot_slerp and rot_slerp_n give the same bits on every
 * target. */
#include "simd/slerp_lanes.h"

/* sin(sqrt z)/sqrt z for 0 <= z <= 4 ROT_HALF_PI_SQ (arguments up to pi,
 * reached when t is outside [0, 1]): the table directly up to (pi/2)^2,
 * beyond it the double-angle identity sinc(2x) = sinc(x) cos(x) on z/4
 * (both factors from the table, about 1.5 ulp; near x = pi the value is
 * small and its error absolute, about an ulp of 1, which is what the
 * weighted sum below needs). */
static inline double slerp_sinc_z2(double z)
{
    if (z <= ROT_HALF_PI_SQ)
        return rot_i_sinc_z(z);
    double h = 0.25 * z;
    return rot_i_sinc_z(h) * rot_i_cos_z(h);
}

/* An input of the fast path: used as given when unit to within 8 eps in
 * |q|^2 (as slerp_unit, so unit inputs keep their bits), else normalised
 * (numerics.h's near-unit series for | |q|^2 - 1 | <= 2^-20, which covers
 * every float32 quaternion that is unit to float precision; the exact
 * division beyond). Returns 0 for a zero or non-finite q. */
static inline int slerp_fast_unit(rot_quat *q)
{
    double s = rot_i_qdot(*q, *q);
    if (fabs(s - 1.0) <= 8.0 * DBL_EPSILON)
        return 1;
    if (!rot_i_isfinite_quat(q))
        return 0;
    return rot_i_quat_normalize_near_unit(*q, q);
}

/* Returns 1 and writes *out when the fast path applies: finite non-zero
 * inputs (normalised by slerp_fast_unit) and SLERP_FAST_TMIN <= t <=
 * SLERP_FAST_TMAX other than 0 and 1 (NaN fails every comparison and goes
 * to the general path, as do the endpoints, which are returned exactly).
 * For t outside [0, 1] the same weights hold (Shoemake's formula is the
 * great circle for every t): w_b = sin(t Omega)/sin(Omega) = t S(t^2
 * Omega^2) Omega/sin(Omega), with |t Omega| and |(1 - t) Omega| at most
 * pi for t in [-1, 2] (Omega <= pi/2 after the flip), where slerp_sinc_z2
 * holds. The weights then reach |t| + 1 in size and the sum cancels to a
 * unit result: its error is about |t| + 1 ulps, as for the exp form. */
#define SLERP_FAST_TMIN (-1.0)
#define SLERP_FAST_TMAX 2.0

/* The t range of the fast path, without branches (for the float32 batch's
 * block loop; slerp_fast tests the same with && for single calls). */
static inline int slerp_fast_t(double t)
{
    return (t >= SLERP_FAST_TMIN) & (t <= SLERP_FAST_TMAX) & (t != 0.0) & (t != 1.0);
}

/* The core for doubles: t in (0, 1) (both sinc arguments within pi/2)
 * and t in [-1, 2] (the double-angle sinc past pi/2). */
/* The common case (simd/slerp_one.h: slerp_core_inside, its sign
 * operations and the input test), and here the core for t in [-1, 2]
 * with the double-angle sinc past pi/2. */
#include "simd/slerp_one.h"

#define ROT_I_LANE double
#define ROT_I_LANE_FLIP(d, x) rot_i_slerp1_flip((d), (x))
#define ROT_I_LANE_SEL(d, x, y) rot_i_slerp1_sel((d), (x), (y))
#define ROT_I_LANE_PICK(u, a, r) ((u) == 0.0 ? (a) : (r))
#define ROT_I_LANE_SINC(z) slerp_sinc_z2(z)
#define ROT_I_SLERP_CORE slerp_core_any
#include "simd/slerp_core.h"
#undef ROT_I_LANE
#undef ROT_I_LANE_FLIP
#undef ROT_I_LANE_SEL
#undef ROT_I_LANE_PICK
#undef ROT_I_LANE_SINC

/* The fast path after its input handling: a and b as slerp_fast_unit left
 * them, t passed slerp_fast_t. */
static inline void slerp_fast_core(rot_quat a, rot_quat b, double t, rot_quat *out)
{
    if (t > 0.0 && t < 1.0)
        rot_i_slerp1_core_inside(a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, t, &out->x, &out->y,
                                 &out->z, &out->w);
    else
        slerp_core_any(a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, t, &out->x, &out->y, &out->z,
                       &out->w);
}

static inline int slerp_fast(const rot_quat *pa, const rot_quat *pb, double t, rot_quat *out)
{
    rot_quat a = *pa, b = *pb;
    if (!(t >= SLERP_FAST_TMIN && t <= SLERP_FAST_TMAX && t != 0.0 && t != 1.0) ||
        !slerp_fast_unit(&a) || !slerp_fast_unit(&b))
        return 0;
    slerp_fast_core(a, b, t, out);
    return 1;
}

/* The general path: inputs normalised (NaN for zero or non-finite ones, or
 * a non-finite t), b flipped for the shortest path when asked, then the
 * one slerp of the library on the arc as given (numerics.h, with its
 * near-antipodal policy for the no-flip variant). */
static void slerp_impl(const rot_quat *pa, const rot_quat *pb, double t, int shortest,
                       rot_quat *out)
{
    rot_quat a, b;
    if (!isfinite(t) || !rot_i_quat_unit_as_given(*pa, &a) || !rot_i_quat_unit_as_given(*pb, &b)) {
        *out = rot_i_quat(ROT_NAN, ROT_NAN, ROT_NAN, ROT_NAN);
        return;
    }
    if (shortest && rot_i_qdot(a, b) < 0.0) /* tie-break at a.b == 0: keep b */
        b = rot_i_qneg(b);
    if (a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w) {
        *out = a; /* a = b: a for every t, exactly (the exp form would round it) */
        return;
    }
    *out = shortest ? rot_i_slerp_arc(a, b, t) : rot_i_slerp_no_flip(a, b, t);
}

/* Everything but the common case of simd/slerp_one.h: slerp_fast (inputs
 * to normalise, t outside (0, 1)), else the general path. Out of line, so
 * that the common case is one short block without calls or spills. */
void rot_i_slerp_one_rest(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
    rot_quat o;
    if (!slerp_fast(a, b, t, &o))
        slerp_impl(a, b, t, 1, &o);
    *out = o;
}

static inline void slerp_one(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
    if (!rot_i_slerp1_try(a, b, t, out))
        rot_i_slerp_one_rest(a, b, t, out);
}

void rot_i_slerp_one(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
    slerp_one(a, b, t, out);
}

/* Per call, the AVX2 build of the same code where the dispatch chose it
 * (simd/slerp_avx2.c; the same bits, see simd/slerp_one.h). */
void rot_slerp(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
    if (!a || !b || !out)
        return;
#if ROT_I_BUILD_AVX2
    if (rot_i_isa() == ROT_I_ISA_AVX2) {
        rot_i_slerp_one_avx2(a, b, t, out);
        return;
    }
#endif
    slerp_one(a, b, t, out);
}

void rot_i_slerp_n_scalar(const rot_quat *a, const rot_quat *b, const double *t, size_t n,
                          rot_quat *out)
{
    for (size_t i = 0; i < n; i++)
        slerp_one(&a[i], &b[i], t[i], &out[i]);
}

void rot_slerp_no_flip(const rot_quat *a, const rot_quat *b, double t, rot_quat *out)
{
    if (!a || !b || !out)
        return;
    slerp_impl(a, b, t, 0, out);
}

rot_status rot_slerp_mat3(const rot_mat3 *r1, const rot_mat3 *r2, double t, rot_mat3 *out)
{
    if (!r1 || !r2 || !out)
        return ROT_EINVAL;
    if (!isfinite(t))
        return ROT_EDOM;
    rot_quat a, b, q;
    rot_status st = rot_quat_from_mat3(r1, &a);
    if (st != ROT_OK)
        return st;
    st = rot_quat_from_mat3(r2, &b);
    if (st != ROT_OK)
        return st;
    if (!slerp_fast(&a, &b, t, &q))
        slerp_impl(&a, &b, t, 1, &q);
    *out = rot_i_mat3_from_quat_unit(q);
    return ROT_OK;
}

rot_status rot_slerp_n(const rot_quat *a, const rot_quat *b, const double *t, size_t n,
                       rot_quat *out)
{
    if (n == 0)
        return ROT_OK;
    if (!a || !b || !t || !out || !rot_i_size_ok(n, sizeof(rot_quat)))
        return ROT_EINVAL;
    rot_i_slerp_n_dispatch(a, b, t, n, out);
    return ROT_OK;
}

/* float32 data: each quaternion widened to double (exact), the double
 * kernel, the result rounded to float: out[i] is exactly the rounding of
 * rot_slerp on the widened inputs. In blocks of SLERP_F32_BLOCK pairs:
 * first a branch-free loop over the block widens the inputs and applies
 * slerp_fast_unit's rule to each (as given within 8 eps in |q|^2, that is
 * times 1.0, exact; else times rot_i_inv_sqrt_near_unit(e) within
 * ROT_I_NEAR_UNIT: the same bits as slerp_fast_unit), then the fast path's
 * core runs on them. One call of slerp_fast waits for the normalisation of
 * its inputs (a dot product and the series: about 30 cycles of latency
 * before the core, itself one long dependency chain, can start); done
 * ahead for the whole block, whose iterations are independent, that wait
 * overlaps. An element outside that rule (t outside the fast range or at
 * an endpoint, inputs farther from unit, zero or non-finite: |e| <=
 * ROT_I_NEAR_UNIT fails for those) goes through rot_slerp's own sequence
 * (slerp_fast, else the general path) on its widened inputs. */
#define SLERP_F32_BLOCK 64

static inline rot_quat slerp_widen(const float *p)
{
    return rot_i_quat((double)p[0], (double)p[1], (double)p[2], (double)p[3]);
}

/* slerp_fast_unit's scale for |q|^2 = 1 + e (valid when |e| <=
 * ROT_I_NEAR_UNIT). */
static inline double slerp_fast_scale(double e)
{
    return fabs(e) <= 8.0 * DBL_EPSILON ? 1.0 : rot_i_inv_sqrt_near_unit(e);
}

rot_status rot_slerp_n_f32(const float *a, const float *b, const float *t, size_t n, float *out)
{
    if (n == 0)
        return ROT_OK;
    if (!a || !b || !t || !out || !rot_i_size_ok(n, sizeof(rot_quat)))
        return ROT_EINVAL;
    rot_quat ua[SLERP_F32_BLOCK], ub[SLERP_F32_BLOCK];
    int ok[SLERP_F32_BLOCK];
    for (size_t i0 = 0; i0 < n; i0 += SLERP_F32_BLOCK) {
        size_t m = n - i0 < SLERP_F32_BLOCK ? n - i0 : SLERP_F32_BLOCK;
        const float *pa = a + 4 * i0, *pb = b + 4 * i0, *pt = t + i0;
        for (size_t j = 0; j < m; j++) {
            rot_quat qa = slerp_widen(pa + 4 * j), qb = slerp_widen(pb + 4 * j);
            double ea = rot_i_qdot(qa, qa) - 1.0, eb = rot_i_qdot(qb, qb) - 1.0;
            double sa = slerp_fast_scale(ea), sb = slerp_fast_scale(eb);
            ua[j] = rot_i_quat(qa.x * sa, qa.y * sa, qa.z * sa, qa.w * sa);
            ub[j] = rot_i_quat(qb.x * sb, qb.y * sb, qb.z * sb, qb.w * sb);
            ok[j] = slerp_fast_t((double)pt[j]) & (fabs(ea) <= ROT_I_NEAR_UNIT) &
                    (fabs(eb) <= ROT_I_NEAR_UNIT);
        }
        for (size_t j = 0; j < m; j++) {
            double tj = (double)pt[j];
            rot_quat o;
            if (ok[j]) {
                slerp_fast_core(ua[j], ub[j], tj, &o);
            } else {
                rot_quat qa = slerp_widen(pa + 4 * j), qb = slerp_widen(pb + 4 * j);
                if (!slerp_fast(&qa, &qb, tj, &o))
                    slerp_impl(&qa, &qb, tj, 1, &o);
            }
            float *po = out + 4 * (i0 + j);
            po[0] = (float)o.x;
            po[1] = (float)o.y;
            po[2] = (float)o.z;
            po[3] = (float)o.w;
        }
    }
    return ROT_OK;
}
