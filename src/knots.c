/*
 * knots.c -- knot times, the time check, segment search and the
 * extrapolation policy shared by every curve (see knots.h for the
 * segment-index convention and the time index).
 */
#include "knots.h"

#include "internal.h"
#include "simd/quat4.h"

#include <float.h>

size_t rot_i_knots_bytes(size_t n)
{
    size_t per = sizeof(double) + (n > 1 ? sizeof(size_t) : 0);
    if (n == 0 || !rot_i_size_ok(n, per))
        return 0;
    return n * per;
}

rot_status rot_i_knots_check(const double *times, size_t n)
{
    int range = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(times[i]))
            return ROT_EDOM;
        if (i == 0)
            continue;
        if (!(times[i] > times[i - 1]))
            return ROT_EDOM;
        double h = times[i] - times[i - 1];
        if (!isfinite(h))
            return ROT_EDOM; /* spacing overflows */
        if (h < ROT_CURVE_MIN_SPACING)
            range = 1; /* reported after every ROT_EDOM check */
    }
    return range ? ROT_ERANGE : ROT_OK;
}

static void build_bucket_index(rot_i_knots *k)
{
    const double *t = k->t;
    size_t n = k->n, nb = n - 1, s = 0;
    double t0 = t[0], span = t[n - 1] - t0;
    k->bucket_scale = (double)nb / span;
    if (!(isfinite(span) && isfinite(k->bucket_scale) && k->bucket_scale > 0.0)) {
        /* span overflows: one bucket holding everything (plain search) */
        k->bucket_scale = 0.0;
    k->extend_max[0] = k->extend_max[1] = ROT_CURVE_EXTEND_MAX;
        k->bucket[0] = 0;
        for (size_t j = 1; j <= nb; j++)
            k->bucket[j] = n - 2;
        return;
    }
    for (size_t j = 0; j < nb; j++) {
        double tj = t0 + span * ((double)j / (double)nb);
        while (s < n - 2 && tj >= t[s + 1])
            s++;
        k->bucket[j] = s;
    }
    k->bucket[nb] = n - 2;
}

void rot_i_knots_init(rot_i_knots *k, const double *times, size_t n,
                      rot_curve_extrapolate extrapolate, void *memory)
{
    double *t = (double *)memory;
    memcpy(t, times, n * sizeof *t);
    k->t = t;
    k->n = n;
    k->extrapolate = extrapolate;
    k->bucket_scale = 0.0;
    k->extend_max[0] = k->extend_max[1] = ROT_CURVE_EXTEND_MAX;
    k->bucket = n > 1 ? (size_t *)(void *)(t + n) : NULL;
    if (n > 1)
        build_bucket_index(k);
}

rot_status rot_i_knots_time_ok(const rot_i_knots *k, double t)
{
    if (!isfinite(t))
        return ROT_EDOM;
    const double *tk = k->t;
    size_t n = k->n;
    double t0 = tk[0], t1 = tk[n - 1];
    if (t >= t0 && t <= t1)
        return ROT_OK;
    if (k->extrapolate == ROT_CURVE_EXTRAPOLATE_ERROR)
        return ROT_EDOM;
    if (k->extrapolate == ROT_CURVE_EXTRAPOLATE_EXTEND && n > 1) {
        double h = t < t0 ? tk[1] - t0 : t1 - tk[n - 2];
        double d = t < t0 ? t0 - t : t - t1;
        if (!(d <= k->extend_max[t < t0 ? 0 : 1] * h))
            return ROT_ERANGE;
    }
    return ROT_OK;
}

/* Samples per block of the check's fast pass. */
#define KNOTS_CHECK_BLOCK 256

/* 1 when every t[i], i < m, is in [t0, t1] (NaN is not), else 0: no exit
 * inside, four samples a step as two pairs of simd/quat4.h's lanes
 * (compares to masks, and-ed: branch-free), the rest one by one. */
static int knots_all_inside(const double *t, size_t m, double t0, double t1)
{
    rot_i_d2 lo = rot_i_d2_splat(t0), hi = rot_i_d2_splat(t1);
    rot_i_m2 in0 = rot_i_m2_true(), in1 = rot_i_m2_true();
    size_t i = 0;
    for (; i + 4 <= m; i += 4) {
        rot_i_d2 x0 = rot_i_d2_set(t[i], t[i + 1]), x1 = rot_i_d2_set(t[i + 2], t[i + 3]);
        in0 = rot_i_m2_and(in0, rot_i_m2_and(rot_i_d2_le(lo, x0), rot_i_d2_le(x0, hi)));
        in1 = rot_i_m2_and(in1, rot_i_m2_and(rot_i_d2_le(lo, x1), rot_i_d2_le(x1, hi)));
    }
    int in = rot_i_m2_all(rot_i_m2_and(in0, in1));
    for (; i < m; i++)
        in &= (t[i] >= t0) & (t[i] <= t1);
    return in;
}

rot_status rot_i_knots_check_n(const rot_i_knots *k, const double *t, size_t m)
{
    double t0 = k->t[0], t1 = k->t[k->n - 1];
    /* The common case first, block by block: every time inside the domain
     * (NaN is not), without an exit (knots_all_inside; the loop below
     * has two branches a sample: about 1 ns a sample, 14% of a SLERP
     * curve's uniform eval_n). The first block with a time outside goes through the
     * exact checks, from its start: the same status as without this pass. */
    size_t j = 0;
    while (j < m) {
        size_t e = m - j < KNOTS_CHECK_BLOCK ? m : j + KNOTS_CHECK_BLOCK;
        if (!knots_all_inside(t + j, e - j, t0, t1))
            break;
        j = e;
    }
    for (; j < m; j++) {
        if (t[j] >= t0 && t[j] <= t1)
            continue; /* the common case, inside the domain */
        rot_status st = rot_i_knots_time_ok(k, t[j]);
        if (st != ROT_OK)
            return st;
    }
    return ROT_OK;
}

size_t rot_i_knots_search(const rot_i_knots *k, size_t lo, size_t hi, double t)
{
    /* the smallest s in [lo, hi] with t < t_{s+1}, or hi: halving over the
     * right ends t_{lo+1} .. t_{hi+1}, the comparison a conditional move
     * (random times cost no branch mispredictions) */
    const double *tk = k->t;
    const double *base = tk + lo + 1;
    size_t len = hi - lo + 1;
    while (len > 1) {
        size_t half = len / 2;
        base = (base[half - 1] <= t) ? base + half : base;
        len -= half;
    }
    size_t s = (size_t)(base - tk) - 1 + (*base <= t);
    return s > hi ? hi : s;
}

size_t rot_i_knots_segment(const rot_i_knots *k, double t)
{
    size_t n = k->n, nb = n - 1;
    double x = (t - k->t[0]) * k->bucket_scale;
    size_t j = x > 0.0 ? (x < (double)(nb - 1) ? (size_t)x : nb - 1) : 0; /* NaN: 0 */
    size_t lo = k->bucket[j], hi = k->bucket[j + 1];
    lo = lo > 0 ? lo - 1 : 0;
    hi = hi + 1 < n - 2 ? hi + 1 : n - 2;
    return rot_i_knots_search(k, lo, hi, t);
}

double rot_i_knots_seg_limit(const rot_i_knots *k, size_t seg)
{
    double hi = k->t[seg + 1];
    /* LOOP: t_{n-1} itself wraps to t_0, so the last segment is half-open
     * too */
    if (seg + 2 == k->n && k->extrapolate != ROT_CURVE_EXTRAPOLATE_LOOP)
        return nextafter(hi, (double)INFINITY);
    return hi;
}

/* LOOP (n >= 2): t mapped into [t_0, t_{n-1}) by the period
 * T = t_{n-1} - t_0: t_0 + r with r = (t - t_0) mod T. fmod is exact, so
 * the only roundings are those of d = t - t_0 and of T (each at most
 * eps/2 relative, together at most eps max(|t|, |t_0|, |t_{n-1}|) in the
 * phase, also after many periods since k T's error is k eps/2 T <= eps/2
 * |d|) and of the final t_0 + r. A time t_0 + k T that the caller computed
 * in double precision carries about as much rounding again, so a phase
 * within tol = 8 eps max(|t|, |t_0|, |t_{n-1}|) of a period boundary (on
 * either side) is taken as the boundary: such times map to t_0 exactly
 * (not to just below t_{n-1}, which would be the far end of the curve).
 * Where tol reaches T/2 (|t| beyond about T / (16 eps)) no phase is
 * resolved at all and every time maps to t_0. If T or d overflows, the
 * same is done in halves (exact scaling). */
static double knots_wrap(const rot_i_knots *k, double t)
{
    double t0 = k->t[0], t1 = k->t[k->n - 1];
    if (t >= t0 && t < t1)
        return t;
    double T = t1 - t0, d = t - t0, unit = 1.0;
    if (!isfinite(T) || !isfinite(d)) {
        T = 0.5 * t1 - 0.5 * t0;
        d = 0.5 * t - 0.5 * t0;
        unit = 0.5;
    }
    double tol = 8.0 * DBL_EPSILON * unit * fmax(fabs(t), fmax(fabs(t0), fabs(t1)));
    double r = fmod(d, T); /* exact, in (-T, T) */
    if (r < 0.0)
        r += T;
    if (!(2.0 * tol < T) || r <= tol || T - r <= tol)
        return t0;
    double tw = unit == 1.0 ? t0 + r : (t0 + r) + r;
    /* the rounding of t_0 + r must not reach t_{n-1} */
    return tw < t1 && tw >= t0 ? tw : t0;
}

void rot_i_knots_pos(const rot_i_knots *k, size_t seg, double t, rot_i_knot_pos *pos)
{
    size_t n = k->n;
    double t0 = k->t[0], t1 = k->t[n - 1];
    pos->t = t;
    if (n > 1 && k->extrapolate == ROT_CURVE_EXTRAPOLATE_LOOP) {
        /* seg is the wrapped time's (locate and the cursor wrap too) */
        double tw = knots_wrap(k, t);
        rot_i_knots_at(k, seg, tw, pos);
        pos->t = tw;
        return;
    }
    if (n == 1 || (k->extrapolate != ROT_CURVE_EXTRAPOLATE_EXTEND && (t < t0 || t > t1))) {
        /* one knot, or CLAMP outside (ERROR outside was refused) */
        pos->seg = n == 1 ? 0 : seg;
        pos->tau = 0.0;
        pos->h = 0.0;
        pos->clamped = 1;
        pos->key = (n == 1 || t < t0) ? 0 : n - 1;
        return;
    }
    rot_i_knots_at(k, seg, t, pos);
}

rot_status rot_i_knots_locate(const rot_i_knots *k, double t, rot_i_knot_pos *pos)
{
    rot_status st = rot_i_knots_time_ok(k, t);
    if (st != ROT_OK)
        return st;
    size_t seg = 0;
    if (k->n > 1)
        seg = rot_i_knots_segment(
            k, k->extrapolate == ROT_CURVE_EXTRAPOLATE_LOOP ? knots_wrap(k, t) : t);
    rot_i_knots_pos(k, seg, t, pos);
    return ROT_OK;
}

size_t rot_i_knots_cursor_seek(const rot_i_knots *k, rot_i_knots_cursor *c, double t)
{
    size_t last = k->n - 2, s = c->seg;
    if (k->extrapolate == ROT_CURVE_EXTRAPOLATE_LOOP)
        t = knots_wrap(k, t); /* the cursor follows the wrapped times */
    if (t >= c->prev) {
        /* walk forward a few segments, then search the rest */
        int steps = 0;
        while (s < last && t >= k->t[s + 1] && steps < 8) {
            s++;
            steps++;
        }
        if (s < last && t >= k->t[s + 1])
            s = rot_i_knots_search(k, s, last, t);
    } else {
        s = rot_i_knots_segment(k, t);
    }
    c->seg = s;
    c->prev = t;
    return s;
}
