/*
 * simd/slerp_core.h -- the core of rot_slerp's fast path, written once for
 * every lane width (not installed). A "template by include": define
 *   ROT_I_LANE            the lane type: double (scalar), or a GCC/Clang
 *                         vector of 2 or 4 doubles
 *   ROT_I_LANE_FLIP(d, x) -x where d < 0, else x (lane by lane; the tie at
 *                         d = 0, either zero, keeps x)
 *   ROT_I_LANE_SEL(d, x, y)  x where d < 0, else y (lane by lane)
 *                         Both without a branch (a branch on the sign of
 *                         a.b goes either way at random for random pairs:
 *                         a misprediction every other call).
 *   ROT_I_LANE_PICK(u, a, r)  a where u == 0, else r (lane by lane)
 *   ROT_I_LANE_SINC(z)    sin(sqrt z)/sqrt z for the lanes' z (z <= (pi/2)^2
 *                         when 0 < t < 1; the scalar path also instantiates
 *                         the double-angle form for t in [-1, 2])
 *   ROT_I_SLERP_CORE      the name of the function to define
 * then include this file (no include guard: once per instantiation).
 * Every operation is one IEEE operation in the order written, with
 * contraction off, so every instantiation gives, lane by lane, the bits of
 * the scalar one (the SIMD kernels are tested for exactly that).
 *
 * The chain (issue 14; Shoemake 1985 for the weights). Unit a and b, b'
 * = +-b on a's side (a.b < 0 flips; the tie at 0 keeps b), W the 4-D angle
 * from a to b' (half the rotation angle, W <= pi/2):
 *   u = |b' - a|^2 = 4 sin^2(W/2),  v = |a + b'|^2 = 4 cos^2(W/2),
 *   q = u/v = tan^2(W/2) in [0, 1],  W = 2 sqrt(q) F(q),
 *   F(q) = atan(sqrt q)/sqrt q ~ P(q)/Q(q), a (6,6) rational with all
 *   coefficients positive (tools/gen_slerp_rational.py: 5.8e-18 relative,
 *   2.5e-17 with the coefficients rounded to double);
 *   sin W = sqrt(u v)/2, hence W/sin W = 4 F/v and W^2 = 4 q F^2.
 * P and Q are evaluated homogeneously in (u, v), Pt = v^6 P(u/v) =
 * sum p_k u^k v^(6-k) (likewise Qt): every term is positive, so nothing
 * cancels, and with g = Pt/(v Qt) = F/v,
 *   W/sin W = 4 g,   W^2 = 4 u v g^2,
 * from one division and no square root. Then
 *   w_b = t S(t^2 W^2) W/sin W,  w_a = (1 - t) S((1 - t)^2 W^2) W/sin W,
 * S(z) = sin(sqrt z)/sqrt z, and one Newton step for 1/|o| on o = w_a a +
 * w_b b' ((3 - |o|^2)/2: the norm within an ulp of 1). u = 0 (a = b' up to
 * signed zeros) gives a exactly.
 *
 * The order of the work (not of any rounding). The flip is not applied
 * to b first: |b - a|^2 and |b + a|^2 are formed from b as given, at the
 * same time as a.b, and the sign of a.b then only picks which is u and
 * which is v (b' = -b makes b' - a = -(b + a) and b' + a = -(b - a),
 * exactly, as rounding is symmetric: the same u and v), and flips w_b
 * (w_b (-b) = (-w_b) b, exactly). So the long chain (u, v, the rational,
 * the division, the sines) no longer waits for the dot product and the
 * flip; the bits are those of flipping b first.
 */

#if !defined(ROT_I_LANE) || !defined(ROT_I_SLERP_CORE) || !defined(ROT_I_LANE_SINC) || \
    !defined(ROT_I_LANE_FLIP) || !defined(ROT_I_LANE_SEL) || !defined(ROT_I_LANE_PICK)
#error "define ROT_I_LANE, ROT_I_LANE_FLIP, ROT_I_LANE_SEL, ROT_I_LANE_PICK, ROT_I_LANE_SINC and ROT_I_SLERP_CORE first"
#endif

/* The rational: numerics.h's one table and evaluation order
 * (rot_i_atanc_rat_P/Q, ROT_I_ATANC_RAT_HOM), the same operations as the
 * code that stood here, hence the same bits. */
#include "numerics.h"

/* The weight formula, written once (simd/slerp_weight.h). */
#include "simd/slerp_weight.h"

#define ROT_I_SLERP_WEIGHT ROT_I_SLERP_CAT(ROT_I_SLERP_CORE, _weight)
#ifndef ROT_I_LANE_WEIGHTS2
ROT_I_SLERP_WEIGHT_DEFINE(ROT_I_LANE, ROT_I_SLERP_WEIGHT, ROT_I_LANE_SINC)
#endif

/* a and b: unit to within 8 eps in |q|^2 (used as given); the caller has
 * checked the t range for ROT_I_LANE_SINC. Optional:
 *   ROT_I_LANE_WEIGHTS2(s, t, uv4, g2, g4, wa, wb)  sets wa and wb by one
 *     call of a ROT_I_SLERP_WEIGHT_DEFINE function on a pair of lanes
 *     (fewer instructions for one element; the same bits). */
static inline void ROT_I_SLERP_CORE(ROT_I_LANE ax, ROT_I_LANE ay, ROT_I_LANE az, ROT_I_LANE aw,
                                    ROT_I_LANE bx, ROT_I_LANE by, ROT_I_LANE bz, ROT_I_LANE bw,
                                    ROT_I_LANE t, ROT_I_LANE *ox, ROT_I_LANE *oy,
                                    ROT_I_LANE *oz, ROT_I_LANE *ow)
{
    ROT_I_LANE dot = ax * bx + ay * by + az * bz + aw * bw;
    ROT_I_LANE dx = bx - ax, dy = by - ay, dz = bz - az, dw = bw - aw;
    ROT_I_LANE px = bx + ax, py = by + ay, pz = bz + az, pw = bw + aw;
    ROT_I_LANE dd = dx * dx + dy * dy + dz * dz + dw * dw; /* |b - a|^2 */
    ROT_I_LANE pp = px * px + py * py + pz * pz + pw * pw; /* |b + a|^2 */
    ROT_I_LANE u = ROT_I_LANE_SEL(dot, pp, dd), v = ROT_I_LANE_SEL(dot, dd, pp);
    ROT_I_LANE uv = u * v, pt, qt;
    ROT_I_ATANC_RAT_HOM(ROT_I_LANE, u, v, pt, qt);
    ROT_I_LANE g = pt / (v * qt);               /* F/v */
    ROT_I_LANE s = 1.0 - t, uv4 = 4.0 * uv, g2 = g * g, g4 = 4.0 * g, wa, wb;
#ifdef ROT_I_LANE_WEIGHTS2
    ROT_I_LANE_WEIGHTS2(s, t, uv4, g2, g4, wa, wb);
#else
    wa = ROT_I_SLERP_WEIGHT(s, uv4, g2, g4);
    wb = ROT_I_SLERP_WEIGHT(t, uv4, g2, g4);
#endif
    wb = ROT_I_LANE_FLIP(dot, wb); /* w_b for b' */
    ROT_I_LANE rx = wa * ax + wb * bx, ry = wa * ay + wb * by, rz = wa * az + wb * bz,
               rw = wa * aw + wb * bw;
    ROT_I_LANE h = 0.5 * (3.0 - (rx * rx + ry * ry + rz * rz + rw * rw));
    *ox = ROT_I_LANE_PICK(u, ax, rx * h);
    *oy = ROT_I_LANE_PICK(u, ay, ry * h);
    *oz = ROT_I_LANE_PICK(u, az, rz * h);
    *ow = ROT_I_LANE_PICK(u, aw, rw * h);
}

#undef ROT_I_SLERP_CORE
#undef ROT_I_SLERP_WEIGHT
