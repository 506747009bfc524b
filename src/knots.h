/*
 * knots.h -- the knot times of a curve (rot_curve, rot_pose_curve, later
 * B-splines): one copy of the times, the domain, the time check, segment
 * search and the extrapolation policy; not installed.
 *
 * SEGMENT-INDEX CONVENTION (the one used by every curve in rotkit):
 *   segment i, 0 <= i <= n - 2, joins knot i and knot i + 1 and covers
 *   [t_i, t_{i+1}) with local parameter tau = (t - t_i) / h,
 *   h = t_{i+1} - t_i. At a knot t_i (i < n - 1) the segment to the RIGHT
 *   (segment i) is used; the last knot t_{n-1} belongs to the last segment
 *   (n - 2, at tau = 1). Times before t_0 map to segment 0, after t_{n-1} to
 *   segment n - 2 (tau < 0 or > 1 under EXTEND). A curve of one knot has no
 *   segment (it is constant).
 *
 * Memory: the struct is embedded in its owner; its arrays (the n times and,
 * for n >= 2, an index of n buckets) live in the owner's single
 * allocation: rot_i_knots_bytes(n) bytes, 8-byte aligned, handed to
 * rot_i_knots_init. 16 bytes per knot (8 for n = 1).
 *
 * Time index: [t_0, t_{n-1}] is cut into n - 1 equal buckets and
 * bucket[j] is the segment holding the start of bucket j (bucket[n-1] =
 * n - 2). A time in bucket j lies in segments bucket[j] .. bucket[j+1];
 * one segment of margin on each side absorbs the rounding of j and exact
 * comparisons decide, so evenly spread knots need no search (one or two
 * candidates); crowded buckets fall back to a branch-free binary search.
 * If the span t_{n-1} - t_0 overflows (each spacing is finite) the index
 * is one bucket and every lookup is a binary search.
 */
#ifndef ROTKIT_KNOTS_H
#define ROTKIT_KNOTS_H

#include "rotkit.h"

#include <math.h>
#include <stddef.h>

typedef struct rot_i_knots {
    const double *t;       /* n knot times, strictly increasing (owner's memory) */
    size_t *bucket;        /* n entries for n >= 2 (owner's memory), else NULL */
    size_t n;              /* knots, >= 1 */
    double bucket_scale;   /* (n - 1) / (t_{n-1} - t_0), 0 if that overflows */
    rot_curve_extrapolate extrapolate;
    double extend_max[2];  /* EXTEND's reach before t_0 [0] and after
                              t_{n-1} [1], in end-segment lengths:
                              ROT_CURVE_EXTEND_MAX, or less where the owner
                              found its continued formula to overflow
                              (rot_i_knots_limit_extension) */
} rot_i_knots;

/* Where a time falls (rot_i_knots_locate).
 *   seg      the segment (convention above); 0 for a one-knot curve
 *   tau      (t - t_seg) / h, h = t_{seg+1} - t_seg (0 for one knot or when
 *            clamped)
 *   h        the segment's length (0 for one knot)
 *   clamped  0: evaluate segment seg at tau (inside, or EXTEND outside);
 *            otherwise the curve holds knot `key` (CLAMP outside the
 *            domain, or a one-knot curve): value of that key, zero rates.
 *   t        the time evaluated: t itself, or under LOOP t wrapped into
 *            [t_0, t_{n-1}) (rot_i_knots_pos); pose curves evaluate their
 *            positions there. */
typedef struct rot_i_knot_pos {
    size_t seg;
    double tau, h;
    double t;
    int clamped;
    size_t key;    /* the held knot when clamped: 0 or n - 1 */
} rot_i_knot_pos;

/* Bytes of the arrays of n knots (n >= 1): n doubles, plus n size_t for
 * n >= 2. 0 if that overflows size_t (callers check before allocating). */
size_t rot_i_knots_bytes(size_t n);

/* The time check of every curve: times finite and strictly increasing
 * (-0.0 and 0.0 are equal), each spacing finite -> else ROT_EDOM; a spacing
 * below ROT_CURVE_MIN_SPACING -> ROT_ERANGE. ROT_EDOM wins over ROT_ERANGE
 * wherever it occurs; a caller with EDOM checks of its own (keys, options)
 * runs them before returning ROT_ERANGE from here, so that the documented
 * precedence holds. n >= 1, times not NULL. */
rot_status rot_i_knots_check(const double *times, size_t n);

/* Copy the n checked times into memory (rot_i_knots_bytes(n) bytes, 8-byte
 * aligned), build the time index there, and set the extrapolation policy
 * (a valid enum value: the caller validates). Cannot fail. */
void rot_i_knots_init(rot_i_knots *k, const double *times, size_t n,
                      rot_curve_extrapolate extrapolate, void *memory);

/* Lower EXTEND's reach at one end (side 0: before t_0, 1: after t_{n-1})
 * to `lengths` end-segment lengths (0 <= lengths <= ROT_CURVE_EXTEND_MAX):
 * beyond it rot_i_knots_time_ok refuses with ROT_ERANGE. */
static inline void rot_i_knots_limit_extension(rot_i_knots *k, int side, double lengths)
{
    k->extend_max[side] = lengths;
}

static inline double rot_i_knots_t0(const rot_i_knots *k) { return k->t[0]; }
static inline double rot_i_knots_t1(const rot_i_knots *k) { return k->t[k->n - 1]; }

/* ROT_OK if t may be evaluated: finite (else ROT_EDOM); inside
 * [t_0, t_{n-1}], or outside under CLAMP, or within ROT_CURVE_EXTEND_MAX
 * end-segment lengths under EXTEND (else ROT_ERANGE; a one-knot curve takes
 * any finite t); under LOOP any finite t; under ERROR outside the domain ROT_EDOM (a one-knot curve
 * only at t_0). */
rot_status rot_i_knots_time_ok(const rot_i_knots *k, double t);

/* rot_i_knots_time_ok for m times, the first refusal returned (all are
 * checked before anything is evaluated). Times inside the domain cost one
 * comparison pair. */
rot_status rot_i_knots_check_n(const rot_i_knots *k, const double *t, size_t m);

/* Segment of t (n >= 2): the largest i <= n - 2 with t_i <= t (0 below t_0
 * and for NaN), through the time index. */
size_t rot_i_knots_segment(const rot_i_knots *k, double t);

/* Segment among lo..hi (0 <= lo <= hi <= n - 2): the largest i in [lo, hi]
 * with t_i <= t, or lo if there is none. Branch-free binary search. */
size_t rot_i_knots_search(const rot_i_knots *k, size_t lo, size_t hi, double t);

/* The extrapolation policy applied to t: ROT_OK and *pos (see
 * rot_i_knot_pos), or rot_i_knots_time_ok's refusal (pos untouched). */
rot_status rot_i_knots_locate(const rot_i_knots *k, double t, rot_i_knot_pos *pos);

/* Position of t in a known segment (no policy, no check): tau and h. */
static inline void rot_i_knots_at(const rot_i_knots *k, size_t seg, double t,
                                  rot_i_knot_pos *pos)
{
    double a = k->t[seg], h = k->t[seg + 1] - a;
    pos->seg = seg;
    pos->h = h;
    pos->tau = (t - a) / h;
    pos->t = t;
    pos->clamped = 0;
    pos->key = 0;
}

/* Upper limit of segment seg as a half-open interval [t_seg, lim): t_{seg+1},
 * or just above t_{n-1} for the last segment (which holds its end knot),
 * except under LOOP, where t_{n-1} wraps to t_0 (lim = t_{n-1}). */
double rot_i_knots_seg_limit(const rot_i_knots *k, size_t seg);

/* A cursor for runs of increasing times (eval_n): walks forward from the
 * previous sample's segment (a few steps, then a search over the rest); a
 * time before its predecessor restarts with rot_i_knots_segment. */
typedef struct rot_i_knots_cursor {
    size_t seg;
    double prev;
} rot_i_knots_cursor;

static inline void rot_i_knots_cursor_init(rot_i_knots_cursor *c)
{
    c->seg = 0;
    c->prev = (double)INFINITY;
}

/* Segment of t (n >= 2) from the cursor; the cursor moves to t. */
size_t rot_i_knots_cursor_seek(const rot_i_knots *k, rot_i_knots_cursor *c, double t);

/* After a run of samples evaluated in segment seg ending with time t_last:
 * the cursor continues from there. */
static inline void rot_i_knots_cursor_set(rot_i_knots_cursor *c, size_t seg, double t_last)
{
    c->seg = seg;
    c->prev = t_last;
}

/* The policy for a time whose segment came from the cursor (or search): as
 * rot_i_knots_locate after the check, without the search. t must have
 * passed rot_i_knots_time_ok.
 * LOOP (n >= 2): every t outside [t_0, t_{n-1}) (t_{n-1} included) is
 * wrapped into it by the period T = t_{n-1} - t_0 (knots.c: knots_wrap,
 * with its accuracy); rot_i_knots_locate and rot_i_knots_cursor_seek
 * search the wrapped time, so seg is the wrapped time's segment and pos->t
 * the wrapped time. A one-knot curve is constant. */
void rot_i_knots_pos(const rot_i_knots *k, size_t seg, double t, rot_i_knot_pos *pos);

#endif /* ROTKIT_KNOTS_H */
