/*
 * smooth_timed.c -- smoothing in time: the options, the engine shared by
 * every timed smoother (see smooth_timed.h), rot_smooth_timed and the
 * streaming rot_timed_smoother_*. The pose versions are in
 * src/pose_smooth_timed.c.
 *
 * A window is the run of samples of one segment within H of its centre,
 * weighted by the kernel of the time offset; its mean is that of the
 * method's row in the method table (the window kernels of rot_smooth_ex).
 * rot_smooth_timed runs the streaming engine over the whole sequence with a
 * ring just large enough (the largest window plus one sample), so the
 * streaming outputs are its outputs bit for bit.
 */
#include "smooth_timed.h"

#include "options.h"
#include "pose_window.h"

/* ---- options ---------------------------------------------------------- */

static const rot_timed_options timed_defaults = ROT_TIMED_OPTIONS_INIT;
/* sizes[v]: bytes of rot_timed_options at version v (sizes[0] unused) */
static const size_t timed_options_sizes[] = {0, sizeof(rot_timed_options)};
_Static_assert(sizeof timed_options_sizes / sizeof timed_options_sizes[0] ==
                   ROT_TIMED_OPTIONS_VERSION + 1,
               "one size per rot_timed_options version");
static const rot_i_options_layout timed_options_layout = {
    &timed_defaults, timed_options_sizes, ROT_TIMED_OPTIONS_VERSION};

rot_status rot_timed_options_init(rot_timed_options *opt, unsigned int version)
{
    return rot_i_options_init(opt, version, &timed_options_layout);
}

rot_status rot_i_timed_config(rot_smooth_method method, double half_width,
                              const rot_timed_options *opt, rot_i_timed_cfg *cfg)
{
    const rot_i_mean_method *row = rot_i_smooth_row(method);
    if (!row || !(half_width > 0.0) || !isfinite(half_width))
        return ROT_EINVAL;
    rot_timed_options o;
    rot_status st = rot_i_options_read(opt, &o, &timed_options_layout);
    if (st != ROT_OK)
        return st;
    if ((unsigned)o.kernel >= (unsigned)ROT_TIME_KERNEL_COUNT)
        return ROT_EINVAL;
    if (!(o.sigma >= 0.0) || !isfinite(o.sigma) ||
        (o.sigma != 0.0 && o.kernel != ROT_TIME_KERNEL_GAUSSIAN))
        return ROT_EINVAL;
    if (!(o.max_gap >= 0.0)) /* negative or NaN; +INFINITY is fine */
        return ROT_EINVAL;
    if (!(o.tolerance > 0.0) || !isfinite(o.tolerance) || o.max_iterations < 1)
        return ROT_EINVAL;
    cfg->row = row;
    cfg->kernel = o.kernel;
    cfg->h = half_width;
    cfg->scale = half_width;
    if (o.kernel == ROT_TIME_KERNEL_GAUSSIAN)
        cfg->scale = o.sigma > 0.0 ? o.sigma : half_width / 3.0;
    cfg->gap = o.max_gap > 0.0 ? o.max_gap : (double)INFINITY;
    cfg->tol = o.tolerance;
    cfg->max_iter = o.max_iterations;
    return ROT_OK;
}

/* ---- the kernel ----------------------------------------------------------
 * K(d) at a time offset |d| <= H; K(0) = 1 exactly, so every weight is in
 * [0, 1] and the largest weight of a window (its centre's) is 1: no window
 * needs the scaled copy of extreme weights (rot_i_weights_need_scaling
 * only fires for a largest weight outside [2^-500, 2^500]); weights that
 * underflow far from the centre are negligible next to it. d/scale is a
 * correctly rounded division, so |d| <= H gives |u| <= 1 and a weight
 * >= 0, and it stays finite for any H or sigma > 0 (even subnormal).
 * Gaussian: exp(-x^2/2) with x = d/sigma, as rot_smooth_kernel_gaussian. */
static inline double kernel_weight(const rot_i_timed_cfg *c, double d)
{
    switch (c->kernel) {
    case ROT_TIME_KERNEL_TRIWEIGHT: {
        double u = d / c->scale, v = 1.0 - u * u;
        return v * v * v;
    }
    case ROT_TIME_KERNEL_GAUSSIAN: {
        double x = d / c->scale;
        return exp(-0.5 * x * x);
    }
    case ROT_TIME_KERNEL_BOX:
        return 1.0;
    }
    return 1.0; /* not reached: the kernel was checked */
}

/* ---- the engine ---------------------------------------------------------- */

static inline size_t next_slot(const rot_i_timed *s, size_t slot)
{
    return slot + 1 == s->cap ? 0 : slot + 1;
}

/* Per slot: the rotation and the time twice, the segment start and the
 * weight once (and the position twice). */
static size_t slot_bytes(int positions)
{
    size_t b = 2 * sizeof(rot_quat) + 2 * sizeof(double) + sizeof(size_t) + sizeof(double);
    return positions ? b + 2 * sizeof(rot_vec3) : b;
}

size_t rot_i_timed_bytes(size_t cap, int positions)
{
    size_t b = slot_bytes(positions);
    return rot_i_size_ok(cap, b) ? cap * b : 0;
}

void rot_i_timed_init(rot_i_timed *s, const rot_i_timed_cfg *c, size_t cap, int positions,
                      void *mem)
{
    /* every array is made of 8-byte elements, so each stays aligned */
    unsigned char *m = mem;
    memset(s, 0, sizeof *s);
    s->c = *c;
    s->cap = cap;
    s->q = (rot_quat *)(void *)m;
    m += 2 * cap * sizeof(rot_quat);
    s->t = (double *)(void *)m;
    m += 2 * cap * sizeof(double);
    s->seg = (size_t *)(void *)m;
    m += cap * sizeof(size_t);
    s->w = (double *)(void *)m;
    m += cap * sizeof(double);
    s->p = positions ? (rot_vec3 *)(void *)m : NULL;
    rot_i_timed_reset(s);
}

void rot_i_timed_reset(rot_i_timed *s)
{
    s->pushed = 0;
    s->emitted = 0;
    s->head = 0;
    s->e_slot = 0;
    s->lo = 0;
    s->lo_slot = 0;
    s->hi = 0;
    s->hi_slot = 0;
    s->cur_seg = 0;
    s->t_last = 0.0;
    s->max_seen = 0;
}

rot_status rot_i_timed_room(const rot_i_timed *s, double t, size_t *lo, size_t *lo_slot)
{
    size_t l = s->lo, ls = s->lo_slot;
    if (s->pushed == 0 || (s->emitted == s->pushed && t - s->t_last > s->c.gap)) {
        /* the new sample starts a sequence, or a segment with nothing
         * pending: its window starts at itself */
        l = s->pushed;
        ls = s->head;
    } else if (s->emitted == s->pushed) {
        /* nothing pending: the new sample's window starts at the first
         * sample of its segment within H of it */
        while (l < s->pushed && (l < s->cur_seg || t - s->t[ls] > s->c.h)) {
            l++;
            ls = next_slot(s, ls);
        }
    }
    /* otherwise the oldest pending output's window start */
    if (s->pushed + 1 - l > s->cap)
        return ROT_ERANGE;
    *lo = l;
    *lo_slot = ls;
    return ROT_OK;
}

void rot_i_timed_store(rot_i_timed *s, double t, rot_quat u, rot_vec3 p, size_t lo,
                       size_t lo_slot)
{
    size_t slot = s->head, cap = s->cap;
    if (s->pushed == 0 || t - s->t_last > s->c.gap)
        s->cur_seg = s->pushed;
    s->q[slot] = u;
    s->q[slot + cap] = u;
    s->t[slot] = t;
    s->t[slot + cap] = t;
    s->seg[slot] = s->cur_seg;
    if (s->p) {
        s->p[slot] = p;
        s->p[slot + cap] = p;
    }
    s->lo = lo;
    s->lo_slot = lo_slot;
    s->head = next_slot(s, slot);
    s->pushed++;
    s->t_last = t;
}

/* The mean of the window of m samples from slot ls whose centre is at
 * offset ci, into *qo (and the pose *po when there are positions): the
 * kernel weights of the time offsets t[j] - t[centre], their sum, the
 * row's window kernel. The one evaluation of every timed smoother. */
static rot_status window_eval(rot_i_timed *s, size_t ls, size_t m, size_t ci, rot_quat *qo,
                              rot_pose *po)
{
    const double *tw = s->t + ls;
    const double tc = tw[ci];
    double *w = NULL;
    rot_i_mean_params p = {(double)m, s->c.tol, s->c.max_iter, NULL, ci, 0, 0, NULL};
    if (s->c.kernel != ROT_TIME_KERNEL_BOX) {
        w = s->w;
        for (size_t j = 0; j < m; j++)
            w[j] = kernel_weight(&s->c, tw[j] - tc);
        /* w[ci] = 1: the sum is >= 1 */
        (void)rot_i_window_wsum(w, m, &p.wsum);
    }
    rot_mean_info info = {0, 0.0};
    rot_quat r;
    rot_status st = s->c.row->window(s->q + ls, w, m, &p, &r, &info);
    if (info.iterations > s->max_seen)
        s->max_seen = info.iterations;
    if (st != ROT_OK)
        return st;
    if (!s->p) {
        *qo = r;
        return ROT_OK;
    }
    const rot_vec3 *pw = s->p + ls;
    rot_vec3 acc = rot_i_vec3(0.0, 0.0, 0.0);
    double ws = 0.0;
    rot_i_pose_window_add(pw, w, m, pw[ci], &acc, &ws);
    *po = rot_i_pose_finish(r, pw[ci], acc, ws, s->body_point);
    return ROT_OK;
}

rot_status rot_i_timed_emit(rot_i_timed *s, int all, rot_quat *qo, rot_pose *po, double *to,
                            size_t *count, size_t *index)
{
    const double h = s->c.h;
    size_t n = *count;
    rot_status st = ROT_OK;
    while (s->emitted < s->pushed) {
        size_t k = s->emitted, ks = s->e_slot;
        const double tk = s->t[ks];
        const size_t segk = s->seg[ks];
        /* due: the newest sample is outside k's window */
        if (!all && segk == s->cur_seg && !(s->t_last - tk > h))
            break;
        /* the window's end: the last sample of k's segment within H (hi
         * >= k is in k's segment: it ended an earlier window of it) */
        if (s->hi < k) {
            s->hi = k;
            s->hi_slot = ks;
        }
        while (s->hi + 1 < s->pushed) {
            size_t ns = next_slot(s, s->hi_slot);
            if (s->seg[ns] != segk || !(s->t[ns] - tk <= h))
                break;
            s->hi++;
            s->hi_slot = ns;
        }
        st = window_eval(s, s->lo_slot, s->hi - s->lo + 1, k - s->lo, qo ? &qo[n] : NULL,
                         po ? &po[n] : NULL);
        *index = k;
        s->emitted = k + 1;
        s->e_slot = next_slot(s, ks);
        if (s->emitted < s->pushed) {
            /* the next output's window start (all of lo .. emitted are in
             * the ring) */
            const double te = s->t[s->e_slot];
            const size_t sege = s->seg[s->e_slot];
            while (s->lo < sege || te - s->t[s->lo_slot] > h) {
                s->lo++;
                s->lo_slot = next_slot(s, s->lo_slot);
            }
        }
        if (st != ROT_OK)
            break;
        if (to)
            to[n] = tk;
        n++;
    }
    *count = n;
    return st;
}

int rot_i_timed_times_ok(const double *t, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (!isfinite(t[k]) || (k > 0 && t[k] < t[k - 1]))
            return 0;
    return 1;
}

size_t rot_i_timed_batch_cap(const rot_i_timed_cfg *c, const double *t, size_t n)
{
    /* two pointers over the windows: lo and hi only move forward */
    size_t lo = 0, hi = 0, big = 1;
    for (size_t k = 0; k < n; k++) {
        if (k > 0 && t[k] - t[k - 1] > c->gap)
            lo = k;
        if (hi < k)
            hi = k;
        while (hi + 1 < n && !(t[hi + 1] - t[hi] > c->gap) && t[hi + 1] - t[k] <= c->h)
            hi++;
        while (t[k] - t[lo] > c->h)
            lo++;
        if (hi - lo + 1 > big)
            big = hi - lo + 1;
    }
    return big < n ? big + 1 : n;
}

/* ---- the calls, rotations and poses alike --------------------------------- */

rot_status rot_i_timed_batch(const rot_i_timed_cfg *c, const double *t, const rot_quat *qin,
                             const rot_pose *pin, size_t n, const rot_vec3 *body_point,
                             rot_quat *qo, rot_pose *po, rot_smooth_info *info)
{
    size_t cap = rot_i_timed_batch_cap(c, t, n);
    size_t bytes = rot_i_timed_bytes(cap, pin != NULL);
    if (bytes == 0) /* a working ring larger than memory: not for real inputs */
        return ROT_EINVAL;
    void *mem = malloc(bytes);
    if (!mem)
        return ROT_ENOMEM;
    rot_i_timed s;
    rot_i_timed_init(&s, c, cap, pin != NULL, mem);
    if (body_point) {
        s.bp = *body_point;
        s.body_point = &s.bp;
    }
    /* out[k] is written once sample k has been read (so po may be pin) */
    rot_status st = ROT_OK;
    size_t done = 0, index = 0;
    for (size_t i = 0; i < n && st == ROT_OK; i++) {
        size_t lo, ls;
        st = rot_i_timed_room(&s, t[i], &lo, &ls);
        if (st != ROT_OK)
            break; /* not reached: cap is enough */
        rot_quat u = {0, 0, 0, 1};
        rot_vec3 p = {0, 0, 0};
        if (pin)
            (void)rot_i_timed_pose_ok(&pin[i], s.body_point, &u, &p);
        else
            (void)rot_i_quat_normalize_near_unit(qin[i], &u);
        rot_i_timed_store(&s, t[i], u, p, lo, ls);
        st = rot_i_timed_emit(&s, 0, qo, po, NULL, &done, &index);
    }
    if (st == ROT_OK)
        st = rot_i_timed_emit(&s, 1, qo, po, NULL, &done, &index);
    if (info) {
        info->index = st == ROT_OK ? n : index;
        info->max_iterations = s.max_seen;
    }
    free(mem);
    return st;
}

int rot_i_timed_pose_ok(const rot_pose *pose, const rot_vec3 *body_point, rot_quat *u,
                        rot_vec3 *p)
{
    if (!rot_i_isfinite_vec3(&pose->t) || !rot_i_quat_normalize_near_unit(pose->q, u))
        return 0;
    *p = rot_i_pose_body_point(*u, pose->t, body_point);
    return rot_i_isfinite_vec3(p);
}

rot_status rot_i_timed_push(rot_i_timed *e, double t, rot_quat u, rot_vec3 p, double *t_out,
                            rot_quat *qo, rot_pose *po, size_t *n_out, rot_smooth_info *info)
{
    size_t lo, ls;
    rot_status st = rot_i_timed_room(e, t, &lo, &ls);
    if (st != ROT_OK)
        return st;
    rot_i_timed_store(e, t, u, p, lo, ls);
    size_t count = 0, index = SIZE_MAX;
    st = rot_i_timed_emit(e, 0, qo, po, t_out, &count, &index);
    *n_out = count;
    if (info && index != SIZE_MAX) {
        info->index = index;
        info->max_iterations = e->max_seen;
    }
    return st;
}

rot_status rot_i_timed_flush(rot_i_timed *e, double *t_out, rot_quat *qo, rot_pose *po,
                             size_t *n_out, rot_smooth_info *info)
{
    size_t count = 0, index = 0;
    rot_status st = rot_i_timed_emit(e, 1, qo, po, t_out, &count, &index);
    *n_out = count;
    if (info) {
        info->index = st == ROT_OK ? e->pushed : index;
        info->max_iterations = e->max_seen;
    }
    rot_i_timed_reset(e);
    return st;
}

int rot_i_overlaps(const void *a, size_t na, const void *b, size_t nb)
{
    uintptr_t a0 = (uintptr_t)a, a1 = a0 + na, b0 = (uintptr_t)b, b1 = b0 + nb;
    return a0 < b1 && b0 < a1;
}

/* ---- rot_smooth_timed ---------------------------------------------------- */

rot_status rot_smooth_timed(rot_smooth_method method, const double *t, const rot_quat *in,
                            size_t n, double half_width, const rot_timed_options *opt,
                            rot_quat *out, rot_smooth_info *info)
{
    if (!t || !in || !out || n == 0 || !rot_i_size_ok(n, sizeof *in))
        return ROT_EINVAL;
    if (rot_i_overlaps(out, n * sizeof *out, in, n * sizeof *in) ||
        rot_i_overlaps(out, n * sizeof *out, t, n * sizeof *t))
        return ROT_EINVAL;
    rot_i_timed_cfg cfg;
    rot_status st = rot_i_timed_config(method, half_width, opt, &cfg);
    if (st != ROT_OK)
        return st;
    if (!rot_i_timed_times_ok(t, n) || !rot_i_samples_ok(in, n))
        return ROT_EDOM;
    return rot_i_timed_batch(&cfg, t, in, NULL, n, NULL, out, NULL, info);
}

/* ---- streaming ------------------------------------------------------------ */

struct rot_timed_smoother {
    rot_i_timed e;
};

/* The header rounded up so the arrays behind it are aligned for doubles. */
#define TIMED_HEAD ((sizeof(rot_timed_smoother) + 15) / 16 * 16)

rot_status rot_timed_smoother_create(rot_smooth_method method, double half_width,
                                     size_t capacity, const rot_timed_options *opt,
                                     rot_timed_smoother **out)
{
    if (!out)
        return ROT_EINVAL;
    rot_i_timed_cfg cfg;
    rot_status st = rot_i_timed_config(method, half_width, opt, &cfg);
    if (st != ROT_OK)
        return st;
    size_t bytes = rot_i_timed_bytes(capacity, 0);
    if (capacity == 0 || bytes == 0 || bytes > SIZE_MAX - TIMED_HEAD)
        return ROT_EINVAL;
    unsigned char *m = malloc(TIMED_HEAD + bytes);
    if (!m)
        return ROT_ENOMEM;
    rot_timed_smoother *s = (rot_timed_smoother *)(void *)m;
    rot_i_timed_init(&s->e, &cfg, capacity, 0, m + TIMED_HEAD);
    *out = s;
    return ROT_OK;
}

void rot_timed_smoother_free(rot_timed_smoother *s)
{
    free(s);
}

void rot_timed_smoother_reset(rot_timed_smoother *s)
{
    if (s)
        rot_i_timed_reset(&s->e);
}

rot_status rot_timed_smoother_push(rot_timed_smoother *s, double t, const rot_quat *q,
                                   double *t_out, rot_quat *out, size_t *n_out,
                                   rot_smooth_info *info)
{
    if (!s || !q || !out || !n_out)
        return ROT_EINVAL;
    rot_quat u;
    if (!isfinite(t) || (s->e.pushed > 0 && t < s->e.t_last) ||
        !rot_i_quat_normalize_near_unit(*q, &u))
        return ROT_EDOM;
    const rot_vec3 zero = {0.0, 0.0, 0.0};
    return rot_i_timed_push(&s->e, t, u, zero, t_out, out, NULL, n_out, info);
}

rot_status rot_timed_smoother_flush(rot_timed_smoother *s, double *t_out, rot_quat *out,
                                    size_t *n_out, rot_smooth_info *info)
{
    if (!s || !n_out || (s->e.emitted < s->e.pushed && !out))
        return ROT_EINVAL;
    return rot_i_timed_flush(&s->e, t_out, out, NULL, n_out, info);
}
