/*
 * bspline_basis.h -- the cumulative cubic B-spline basis, generic (no
 * SO(3) in it): knot vectors (uniform and non-uniform), their validation,
 * segment lookup, the extrapolation policy, and the cumulative basis
 * values with their first and second time derivatives. Used by the SO(3)
 * B-spline (bspline.c), the pose B-splines and the fits. Internal, not
 * installed. Every name is rot_i_bspline_ / ROT_I_BSPLINE_ prefixed.
 *
 * KNOT CONVENTION (rotkit.h, rot_bspline_create). n_ctrl >= 4 control
 * points c_0 .. c_{n_ctrl-1}; n_ctrl + 4 non-decreasing knots
 * k_0 .. k_{n_ctrl+3}; the cubic B-spline basis function N_j (de Boor-Cox,
 * degree 3) is supported on [k_j, k_{j+4}). The domain is
 * [k_3, k_{n_ctrl}]; on a knot span [k_m, k_{m+1}) with 3 <= m <= n_ctrl-1
 * and k_m < k_{m+1} the controls c_{m-3} .. c_m act: `first` = m - 3.
 * A uniform grid (t0, dt) has k_k = t0 + (k - 3) dt.
 *
 * CUMULATIVE BASIS of a span with controls first .. first+3 (local index
 * j = 0..3): Btilde_j(t) = sum_{l >= j} N_{first+l}(t), so Btilde_0 = 1 and
 *   x(t) = c_first + sum_{j=1..3} Btilde_j(t) (c_{first+j} - c_{first+j-1})
 * in a vector space, and the Kim-Kim-Shin product on a Lie group. Each
 * Btilde_j is a cubic polynomial in u = (t - k_m)/h, h = k_{m+1} - k_m,
 * u in [0, 1) inside the span. Uniform knots: Btilde = C [1 u u^2 u^3]^T
 * with rows j = 1..3 of C = (1/6) [5 3 -3 1; 1 3 3 -2; 0 0 0 1] (Qin 2000,
 * "General matrix representations for B-splines"; Sommer et al. CVPR 2020
 * eq. 3). Non-uniform: the coefficient rows come from the de Boor-Cox
 * recursion carried out on polynomials in u, per span, at grid creation
 * (with 0/0 = 0, de Boor 1978); at uniform knots they equal C to rounding.
 *
 * SEGMENTS: the grid's segments are the NON-EMPTY spans, in order, i.e. the
 * segments of knots.h over the distinct knot values in [k_3, k_{n_ctrl}]
 * (its breakpoints), with knots.h's convention (at a breakpoint the
 * segment to the right; the domain end belongs to the last segment, at
 * u = 1). Segment s has its own `first` (s for a uniform grid or distinct
 * interior knots; repeated interior knots skip control indices).
 *
 * VALID KNOT VECTORS (rot_i_bspline_check_knots): every knot finite, the
 * vector non-decreasing, each consecutive difference finite, a non-empty
 * first span (k_3 < k_4) and last span (k_{n_ctrl-1} < k_{n_ctrl}), and no
 * value strictly inside (k_3, k_{n_ctrl}) repeated more than 3 times (4
 * equal knots would cut the curve: C^-1). An interior knot of
 * multiplicity r leaves C^(3-r) there (r = 2: C1, r = 3: C0). The outer
 * knots k_0..k_2 and k_{n_ctrl+1}..k_{n_ctrl+3} may coincide with the ends
 * (a clamped vector k_0 = .. = k_3 is valid: the curve then starts at
 * c_0 exactly). Non-empty spans in the domain below ROT_CURVE_MIN_SPACING:
 * ROT_ERANGE (after every ROT_EDOM check).
 *
 * EXTRAPOLATION: knots.h's policy over the breakpoints (CLAMP, EXTEND,
 * ERROR, LOOP as rot_curve's). CLAMP outside the domain evaluates the end
 * segment at u = 0 (before) or u = 1 (after) with `clamped` set: the owner
 * returns zero rates there. EXTEND continues the end segment's cubic (u
 * outside [0, 1]) up to rot_i_bspline_extend_reach(h) end-span lengths.
 *
 * MEMORY: one block owned by the caller, rot_i_bspline_grid_bytes(...)
 * bytes, 8-byte aligned: the n_ctrl + 4 knots, knots.h's arrays for the
 * breakpoints, and for non-uniform grids the segment's first control and
 * its 12 basis coefficients (about 120 bytes per control); a uniform grid
 * stores no per-segment data (about 24 bytes per control).
 */
#ifndef ROTKIT_BSPLINE_BASIS_H
#define ROTKIT_BSPLINE_BASIS_H

#include "internal.h"
#include "knots.h"

#include <stddef.h>

typedef struct rot_i_bspline_grid {
    rot_i_knots k;         /* breakpoints (distinct knots in the domain) */
    const double *knots;   /* the n_ctrl + 4 knots (owner's memory) */
    const size_t *first;   /* per segment: its first control; NULL: first = segment */
    const double *coef;    /* per segment 12 doubles, rows j = 1..3 of the
                              cumulative basis, coefficients of u^0..u^3;
                              NULL: the uniform matrix */
    size_t n_ctrl;
    size_t n_seg;          /* non-empty spans (breakpoints - 1), >= 1 */
    double dt;             /* the spacing of a uniform grid, 0 otherwise */
} rot_i_bspline_grid;

/* Where a time falls.
 *   seg      the segment (non-empty span) evaluated
 *   first    index of its first control (controls first .. first+3 act)
 *   u        (t - k_m)/h: in [0, 1] inside, any real under EXTEND, 0 or 1
 *            when clamped
 *   h        the span's length (> 0)
 *   t        the time evaluated (wrapped under LOOP)
 *   clamped  1 under CLAMP outside the domain: the value at the end, rates 0 */
typedef struct rot_i_bspline_pos {
    size_t seg, first;
    double u, h, t;
    int clamped;
} rot_i_bspline_pos;

/* ---- Validation (ROT_EDOM before ROT_ERANGE; nothing else is read) ---- */

/* Uniform grid: n_ctrl < 4 or absurd (its arrays overflow size_t) ->
 * ROT_EINVAL; t0 or dt non-finite, dt <= 0, or an implied knot
 * t0 + (k - 3) dt (k = 0 .. n_ctrl+3) not finite -> ROT_EDOM;
 * dt < ROT_CURVE_MIN_SPACING -> ROT_ERANGE. */
rot_status rot_i_bspline_check_uniform(double t0, double dt, size_t n_ctrl);

/* Knot vector of n_knots = n_ctrl + 4 knots (the rules above): knots NULL
 * or n_knots < 8 or absurd -> ROT_EINVAL; ROT_EDOM; ROT_ERANGE. */
rot_status rot_i_bspline_check_knots(const double *knots, size_t n_knots);

/* ---- The grid ---------------------------------------------------------- */

/* Bytes of a grid's arrays: knots NULL for a uniform grid of n_ctrl
 * controls, else the checked vector of n_ctrl + 4 knots. 0 on overflow. */
size_t rot_i_bspline_grid_bytes(const double *knots, size_t n_ctrl);

/* Build a grid in memory (rot_i_bspline_grid_bytes bytes, 8-byte aligned)
 * from checked input: knots NULL for the uniform grid (t0, dt), else the
 * checked knot vector (t0, dt ignored). extrapolate: a valid enum value.
 * Also sets EXTEND's reach at both ends (rot_i_bspline_extend_reach).
 * Cannot fail. */
void rot_i_bspline_grid_init(rot_i_bspline_grid *g, const double *knots, double t0, double dt,
                             size_t n_ctrl, rot_curve_extrapolate extrapolate, void *memory);

/* EXTEND's reach, in end-span lengths, for an end span of length h: at most
 * ROT_CURVE_EXTEND_MAX, shortened where the cumulative basis' derivatives
 * (u^2/h, u/h^2) times rotation-sized coefficients (|c_j - c_{j-1}| <= pi)
 * and their squares could overflow 1e300. Owners with larger coefficients
 * (positions) lower it further with rot_i_knots_limit_extension(&g->k, ...). */
double rot_i_bspline_extend_reach(double h);

static inline double rot_i_bspline_t0(const rot_i_bspline_grid *g) { return rot_i_knots_t0(&g->k); }
static inline double rot_i_bspline_t1(const rot_i_bspline_grid *g) { return rot_i_knots_t1(&g->k); }

/* ---- Lookup ------------------------------------------------------------ */

/* The policy applied to t: ROT_OK and *pos, or the refusal of
 * rot_i_knots_time_ok (ROT_EDOM non-finite t or outside under ERROR,
 * ROT_ERANGE beyond EXTEND's reach; pos untouched). */
rot_status rot_i_bspline_locate(const rot_i_bspline_grid *g, double t, rot_i_bspline_pos *pos);

/* The same for a t that passed rot_i_knots_time_ok(&g->k, t) (or
 * rot_i_knots_check_n), its segment found with a cursor
 * (rot_i_knots_cursor_seek(&g->k, c, t)): eval_n's path. */
void rot_i_bspline_pos_at(const rot_i_bspline_grid *g, size_t seg, double t,
                          rot_i_bspline_pos *pos);

/* ---- The cumulative basis ---------------------------------------------- */

/* The 3 x 4 coefficient rows of segment seg: row j-1 holds Btilde_j's
 * coefficients of u^0 .. u^3 (j = 1..3). */
static inline const double *rot_i_bspline_coef(const rot_i_bspline_grid *g, size_t seg);

/* Btilde_j(u) for j = 0..3 into b[4] (b[0] = 1), and when not NULL the time
 * derivatives d/dt Btilde_j = (d/du)/h into db[4] and d^2/dt^2 into ddb[4]
 * (db[0] = ddb[0] = 0). Any real u (EXTEND). */
static inline void rot_i_bspline_basis(const rot_i_bspline_grid *g, size_t seg, double u,
                                       double h, double b[4], double db[4], double ddb[4]);

/* The uniform matrix (rows j = 1..3). */
static const double rot_i_bspline_uniform_coef[12] = {
    5.0 / 6.0, 3.0 / 6.0, -3.0 / 6.0, 1.0 / 6.0,
    1.0 / 6.0, 3.0 / 6.0, 3.0 / 6.0,  -2.0 / 6.0,
    0.0,       0.0,       0.0,        1.0 / 6.0,
};

static inline const double *rot_i_bspline_coef(const rot_i_bspline_grid *g, size_t seg)
{
    return g->coef ? g->coef + 12 * seg : rot_i_bspline_uniform_coef;
}

static inline void rot_i_bspline_basis(const rot_i_bspline_grid *g, size_t seg, double u,
                                       double h, double b[4], double db[4], double ddb[4])
{
    const double *c = rot_i_bspline_coef(g, seg);
    double u2 = u * u, u3 = u2 * u, ih = 1.0 / h;
    b[0] = 1.0;
    for (int j = 0; j < 3; j++) {
        const double *r = c + 4 * j;
        b[j + 1] = (r[0] + r[1] * u) + (r[2] * u2 + r[3] * u3);
    }
    if (db) {
        db[0] = 0.0;
        for (int j = 0; j < 3; j++) {
            const double *r = c + 4 * j;
            db[j + 1] = (r[1] + (2.0 * r[2]) * u + (3.0 * r[3]) * u2) * ih;
        }
    }
    if (ddb) {
        double ih2 = ih * ih;
        ddb[0] = 0.0;
        for (int j = 0; j < 3; j++) {
            const double *r = c + 4 * j;
            ddb[j + 1] = ((2.0 * r[2]) + (6.0 * r[3]) * u) * ih2;
        }
    }
}

#endif /* ROTKIT_BSPLINE_BASIS_H */
