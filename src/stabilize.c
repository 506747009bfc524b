/*
 * stabilize.c -- stabilisation with a bounded correction: the smoothed path
 * pulled toward the raw one, smoothly, wherever it strays more than
 * theta_max from it (include/rotkit.h, "Stabilisation with a bounded
 * correction").
 *
 *   v_k = Log(raw_k^-1 smooth_k),  c_k = min(1, theta_max / |v_k|),
 *   m_k = min { c_j : |t_j - t_k| <= T }                    (erosion)
 *   l_k = sum_j K(t_j - t_k) m_j / sum_j K(t_j - t_k)       (triweight, |.| <= T)
 *   out_k = raw_k Exp(l_k v_k).
 *
 * The fraction is an erosion (grey-scale morphology, Serra 1982) followed
 * by a smoothing: the erosion makes room of T on each side of every limited
 * sample, so that the smoothing cannot lift the fraction above the bound.
 *
 * Passes, O(n) each apart from the smoothing:
 *   1. v_k and c_k;
 *   2. m_k by the monotonic deque of indices (Lemire 2006, "Streaming
 *      maximum-minimum filter using no more than three comparisons per
 *      element"), which works as well for the variable windows of uneven
 *      times: indices in increasing time order with increasing c, the front
 *      the window's minimum;
 *   3. l_k: where no m_j < 1 is in k's window (a prefix count tells in
 *      O(1)), l_k = 1 exactly without a sum; elsewhere the triweight sum
 *      over the window, O(window);
 *   4. out_k and correction_k, with the bound checked in double and l_k
 *      shrunk where rounding would cross it.
 */
#include "input_checks.h"

/* q normalised (rot_quat_normalize's bits; q was checked non-zero and
 * finite). */
static inline rot_quat stab_unit(rot_quat q)
{
    rot_quat u = rot_i_quat(0.0, 0.0, 0.0, 1.0);
    (void)rot_i_quat_normalize(q, &u);
    return u;
}

/* Triweight kernel of half-width T at offset d, |d| <= T: (1 - (d/T)^2)^3
 * (the kernel of the timed smoothers' default). */
static inline double stab_kernel(double d, double tr, double inv_t)
{
    /* d * (1/T), or the quotient itself where 1/T is not a normal number
     * (T subnormal: 1/T = inf, and 0 * inf would be NaN at d = 0) */
    double u = inv_t != 0.0 ? d * inv_t : d / tr, e = 1.0 - u * u;
    return e > 0.0 ? e * e * e : 0.0;
}

/* The working arrays, one allocation. */
typedef struct stab_work {
    rot_vec3 *v;  /* n wanted corrections */
    double *c;    /* n admissible fractions c_k, then the fractions l_k */
    double *m;    /* n eroded fractions */
    size_t *idx;  /* n + 1: the deque, then the prefix counts of m_j < 1 */
} stab_work;

/* Bytes per sample of the working arrays (plus one size_t). */
#define STAB_BYTES_PER_SAMPLE (sizeof(rot_vec3) + 2 * sizeof(double) + sizeof(size_t))

/* Pass 2: m_k = min { c_j : |t_j - t_k| <= T }. The window of k is
 * [lo, hi] with lo, hi non-decreasing in k. The deque dq[head .. tail - 1]
 * holds the indices j in [lo, hi] whose c_j is smaller than that of every
 * later index in the window, so c increases from front to back and the
 * front is the minimum (each index enters and leaves once: O(n)). */
static void stab_erode(const double *t, const double *c, size_t n, double tr, size_t *dq,
                       double *m)
{
    size_t head = 0, tail = 0, hi = 0; /* next index to enter */
    for (size_t k = 0; k < n; k++) {
        while (hi < n && t[hi] - t[k] <= tr) {
            while (tail > head && c[dq[tail - 1]] >= c[hi])
                tail--;
            dq[tail++] = hi++;
        }
        while (t[k] - t[dq[head]] > tr) /* k itself stays: the deque is never empty */
            head++;
        m[k] = c[dq[head]];
    }
}

/* Pass 3: l_k, written over c (no longer needed). cnt[j] = the number of
 * i < j with m_i < 1. */
static void stab_blur(const double *t, const double *m, size_t n, double tr, size_t *cnt,
                      double *l)
{
    cnt[0] = 0;
    for (size_t j = 0; j < n; j++)
        cnt[j + 1] = cnt[j] + (m[j] < 1.0);
    double inv_t = 1.0 / tr;
    if (!(inv_t >= DBL_MIN && inv_t <= DBL_MAX))
        inv_t = 0.0; /* see stab_kernel */
    size_t lo = 0, hi = 0; /* k's window is [lo, hi) */
    for (size_t k = 0; k < n; k++) {
        while (t[k] - t[lo] > tr)
            lo++;
        while (hi < n && t[hi] - t[k] <= tr)
            hi++;
        if (cnt[hi] == cnt[lo]) {
            l[k] = 1.0; /* every m_j of the window is 1 */
            continue;
        }
        double s = 0.0, ws = 0.0;
        for (size_t j = lo; j < hi; j++) {
            double w = stab_kernel(t[j] - t[k], tr, inv_t);
            s += w * m[j];
            ws += w;
        }
        /* ws >= K(0) = 1 (k is in its own window); s/ws <= 1 as each m_j
         * is, and s/ws >= 0. */
        l[k] = s / ws;
    }
}

/* The output for fraction l in (0, 1): e = Exp(l v), o = sg r e
 * normalised (r the normalised raw rotation); returns
 * rot_quat_distance(raw, o), the number the bound is checked on. */
static double stab_apply(const rot_quat *raw, rot_quat r, rot_vec3 v, double l, double sg,
                         rot_quat *o, rot_quat *e)
{
    *e = rot_i_quat_exp(rot_i_scale(v, l));
    rot_quat x = rot_i_qmul(r, *e);
    x = rot_i_quat(sg * x.x, sg * x.y, sg * x.z, sg * x.w);
    (void)rot_i_quat_normalize(x, o);
    return rot_quat_distance(raw, o);
}

rot_status rot_stabilize_bound(const double *t, const rot_quat *raw, const rot_quat *smooth,
                               size_t n, double theta_max, double transition, rot_quat *out,
                               rot_quat *correction, rot_stabilize_info *info)
{
    if (!t || !raw || !smooth || (!out && !correction) || n == 0 ||
        !rot_i_size_ok(n, sizeof(rot_quat)) || !rot_i_size_ok(n, STAB_BYTES_PER_SAMPLE) ||
        n * STAB_BYTES_PER_SAMPLE > SIZE_MAX - sizeof(size_t))
        return ROT_EINVAL;
    size_t qb = n * sizeof(rot_quat), tb = n * sizeof(double);
    if (out && ((out != smooth && rot_i_bytes_overlap(out, qb, smooth, qb)) ||
                rot_i_bytes_overlap(out, qb, raw, qb) || rot_i_bytes_overlap(out, qb, t, tb)))
        return ROT_EINVAL;
    if (correction && (rot_i_bytes_overlap(correction, qb, smooth, qb) ||
                       rot_i_bytes_overlap(correction, qb, raw, qb) ||
                       rot_i_bytes_overlap(correction, qb, t, tb) ||
                       (out && rot_i_bytes_overlap(correction, qb, out, qb))))
        return ROT_EINVAL;
    if (!(theta_max > 0.0) || !(transition >= 0.0) || !isfinite(transition))
        return ROT_EDOM;
    if (!rot_i_times_ok(t, n))
        return ROT_EDOM;
    for (size_t k = 0; k < n; k++)
        if (!rot_i_quat_usable(&raw[k]) || !rot_i_quat_usable(&smooth[k]))
            return ROT_EDOM;
    unsigned char *buf = malloc(n * STAB_BYTES_PER_SAMPLE + sizeof(size_t));
    if (!buf)
        return ROT_ENOMEM;
    stab_work w;
    w.v = (rot_vec3 *)(void *)buf;
    w.c = (double *)(void *)(w.v + n);
    w.m = w.c + n;
    w.idx = (size_t *)(void *)(w.m + n);

    /* 1. The wanted corrections and the admissible fractions. */
    for (size_t k = 0; k < n; k++) {
        rot_quat r = stab_unit(raw[k]), s = stab_unit(smooth[k]);
        w.v[k] = rot_i_quat_log(rot_i_qmul(rot_i_qconj(r), s));
        double a = rot_i_norm3(w.v[k]);
        /* theta_max / a >= 1 (or +Inf, a = 0) wherever the bound does not bind */
        w.c[k] = a > theta_max ? theta_max / a : 1.0;
    }
    double *l = w.c;
    if (transition > 0.0) {
        /* 2, 3. Erode, then blur.
         * Why l_k <= c_k (the bound of rotkit.h: "Every m_j in k's window is
         * <= c_k"): |t_j - t_k| is the same number computed either way
         * (fl(a - b) = -fl(b - a)), so j is in k's window exactly when k is
         * in j's; m_j is a minimum over j's window, which contains k, so
         * m_j <= c_k for every j of k's window, and the kernel average l_k
         * of those m_j (non-negative weights) is <= c_k too. In double the
         * average can exceed its largest term by rounding (a few ulps):
         * step 4 checks the bound and shrinks l_k there. */
        stab_erode(t, w.c, n, transition, w.idx, w.m);
        stab_blur(t, w.m, n, transition, w.idx, l);
    }
    /* else T = 0: the plain clamp l_k = c_k */

    /* 4. Outputs, with the bound checked as rot_quat_distance computes it. */
    double best = 0.0;
    size_t best_k = 0, limited = 0;
    for (size_t k = 0; k < n; k++) {
        rot_quat r = stab_unit(raw[k]), s = stab_unit(smooth[k]), o, e;
        /* The sign of the result follows smooth[k]'s: raw Exp(v) is smooth
         * or -smooth as the relative rotation's w is >= 0 or < 0. */
        double sg = rot_i_qmul(rot_i_qconj(r), s).w < 0.0 ? -1.0 : 1.0;
        double lk = l[k], dist;
        /* At the bound (the plain clamp, or the smoothed fraction where it
         * touches c_k), aim 8 eps inside it, absolute and relative, which
         * the rounding of rot_quat_distance (at most 4 DBL_EPSILON
         * absolute, see its accuracy) seldom crosses: the check below then
         * rarely needs a second try. */
        double a = rot_i_norm3(w.v[k]);
        double inside = (theta_max - 8.0 * DBL_EPSILON * (1.0 + theta_max)) / a;
        if (lk > inside && inside > 0.0)
            lk = inside;
        if (lk == 1.0) {
            o = s; /* the smoothed rotation itself, bit for bit */
            e = rot_i_quat_exp(w.v[k]);
            dist = rot_quat_distance(&raw[k], &o);
        } else {
            dist = stab_apply(&raw[k], r, w.v[k], lk, sg, &o, &e);
        }
        /* Shrink the fraction until the computed distance is within the
         * bound: by a relative 4 eps first (the rounding of the average),
         * the step doubled each time, so that even a bound at the scale of
         * the rounding of a unit quaternion is met in a few dozen steps. */
        double step = 4.0 * DBL_EPSILON;
        while (!(dist <= theta_max)) {
            lk = step < 1.0 ? lk * (1.0 - step) : 0.0;
            step *= 2.0;
            if (lk > 0.0) {
                dist = stab_apply(&raw[k], r, w.v[k], lk, sg, &o, &e);
                continue;
            }
            /* l = 0: the raw rotation, normalised; if even that is farther
             * than theta_max from raw (by the rounding of a normalisation,
             * about 1e-16 rad), raw as given (with smooth's sign): at
             * distance exactly 0, since both are normalised alike (the
             * normalisation is odd in q) and the vector part of conj(u) u
             * is exactly 0. */
            e = rot_i_quat(0.0, 0.0, 0.0, 1.0);
            o = rot_i_quat(sg * r.x, sg * r.y, sg * r.z, sg * r.w);
            dist = rot_quat_distance(&raw[k], &o);
            if (!(dist <= theta_max)) {
                const rot_quat *q = &raw[k];
                o = rot_i_quat(sg * q->x, sg * q->y, sg * q->z, sg * q->w);
                dist = rot_quat_distance(&raw[k], &o);
            }
            break;
        }
        if (lk < 1.0)
            limited++;
        if (dist > best) {
            best = dist;
            best_k = k;
        }
        if (correction)
            correction[k] = rot_i_quat_canonical(e);
        if (out)
            out[k] = o;
    }
    free(buf);
    if (info) {
        info->max_correction = best;
        info->index = best_k;
        info->n_limited = limited;
    }
    return ROT_OK;
}
