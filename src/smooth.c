/*
 * smooth.c -- sliding-window smoothing of rotation sequences: argument
 * checks, the one generic window loop shared by rot_smooth_ex and the
 * streaming smoother, the kernel helpers.
 *
 * Every method is a row of the method table (mean_kernels.h,
 * src/mean_table.c); its window kernel computes one window's mean. The
 * engine: a ring of the last `width` normalised samples, stored twice
 * (slot i % width and i % width + width) so that every window is one
 * contiguous run, and window_eval, which gathers a window (its kernel
 * weights truncated at the ends, their sum) and calls the row's kernel. So
 * the streaming outputs are bit-for-bit those of rot_smooth_ex. A row may
 * bring a faster rot_smooth_ex loop of its own that gives the same bits
 * (`batch`: QUAT up to width 2 ROT_I_CHAIN_H + 1, see src/smooth_quat.c).
 */
#include "mean_kernels.h"
#include "options.h"
#include "simd/quat4.h"

/* rot_smooth_ex keeps the ring on the stack up to this width. */
#define SMOOTH_STACK_WIDTH 32

struct rot_smoother {
    const rot_i_mean_method *row; /* the method */
    size_t width, h;
    const double *kernel; /* width weights, or NULL for a box */
    double tol;
    int max_iter;
    rot_quat *ring;       /* 2 * cap normalised samples (SIGN_CHAIN rows: v_i) */
    uint64_t *sig;        /* SIGN_CHAIN rows: their chain signs (same slots) */
    size_t cap;           /* ring capacity: width, or n if smaller (batch) */
    size_t head;          /* pushed % cap, kept without a division */
    size_t pushed;        /* samples of this sequence */
    size_t emitted;       /* outputs of this sequence produced or skipped */
    size_t last_bad;      /* SIGN_CHAIN: last sample i >= 1 whose link to
                             i - 1 fails the chain test (0 if none) */
    double chain_t;       /* SIGN_CHAIN: the chain test's threshold */
    int max_seen;         /* the most iterations of a window */
    double *own_kernel;   /* the copy made by rot_smoother_create */
    rot_i_defer *defer;   /* rot_smooth_ex only: deferred renormalisations */
};

/* The output for sample k of the current sequence; samples lo .. hi of it
 * are in the ring, sample lo at slot `slot` (lo % width). The generic
 * window: gather, truncated kernel and its sum, the row's kernel. */
static inline rot_status window_eval(rot_smoother *s, size_t k, size_t hi, size_t slot,
                                     rot_quat *out)
{
    size_t lo = k >= s->h ? k - s->h : 0;
    size_t m = hi - lo + 1;
    const rot_quat *win = s->ring + slot;
    const double *w = s->kernel ? s->kernel + (lo + s->h - k) : NULL;
    rot_i_mean_params p = {(double)m, s->tol, s->max_iter, NULL, k - lo, 0, 0, s->defer};
    if (s->sig) {
        p.centre_sign = s->sig[slot + p.centre];
        /* a full window whose links all pass the chain test; its kernel
         * sum is that of the whole kernel, > 0 */
        p.chained = m == s->width && s->last_bad + s->h <= k;
    }
    if (w && !p.chained && rot_i_window_wsum(w, m, &p.wsum) != ROT_OK)
        return ROT_EDOM;
    rot_mean_info info = {0, 0.0};
    rot_status st = s->row->window(win, w, m, &p, out, &info);
    if (info.iterations > s->max_seen)
        s->max_seen = info.iterations;
    return st;
}

/* Append the normalised sample u. SIGN_CHAIN rows: stored as v_i = s_i u_i with
 * s_i = sign(u_i . v_(i-1)) (so v_i . v_(i-1) >= 0; s_0 = +1), and the
 * chain test of the link (i - 1, i) noted in last_bad. */
static inline void ring_store(rot_smoother *s, rot_quat u)
{
    size_t slot = s->head;
    if (s->sig) {
        uint64_t si = 0;
        if (s->pushed > 0) {
            double d = rot_i_qdot(u, s->ring[slot == 0 ? s->cap - 1 : slot - 1]);
            si = rot_i_sign_bit(d);
            if (!(fabs(d) > s->chain_t))
                s->last_bad = s->pushed;
        }
        u = rot_i_q4_quat(rot_i_q4_flip(rot_i_q4_load(&u), si));
        s->sig[slot] = si;
        s->sig[slot + s->cap] = si;
    }
    s->ring[slot] = u;
    s->ring[slot + s->cap] = u;
    s->head = slot + 1 == s->cap ? 0 : slot + 1;
    s->pushed++;
}

/* The window of output k once sample k + h is the newest: it starts at
 * sample k - h = pushed - width, whose slot is head (or at sample 0). (A
 * window with k >= h at a push needs pushed >= width samples, so then
 * cap = width.) */
static rot_status window_at_push(rot_smoother *s, size_t k, rot_quat *out)
{
    size_t slot = k >= s->h ? s->head : 0;
    return window_eval(s, k, s->pushed - 1, slot, out);
}

/* A window at the end of the sequence (the last h outputs; rare, so the
 * division is fine). */
static rot_status window_at_end(rot_smoother *s, size_t k, rot_quat *out)
{
    size_t lo = k >= s->h ? k - s->h : 0;
    return window_eval(s, k, s->pushed - 1, lo % s->cap, out);
}

/* ---- argument checks -------------------------------------------------- */

/* width odd >= 1; the byte counts of the weights (if given) and of a ring
 * of ring_bytes per unit of width (0: no such ring) fit in size_t; weights
 * finite, >= 0, not all zero. *wmax gets the largest weight (1 for a
 * box). */
static rot_status check_kernel(const double *weights, size_t width, size_t ring_bytes,
                               double *wmax)
{
    if (width == 0 || width % 2 == 0 || (weights && !rot_i_size_ok(width, sizeof(double))) ||
        !rot_i_size_ok(width, ring_bytes))
        return ROT_EINVAL;
    *wmax = 1.0;
    if (!weights)
        return ROT_OK;
    double mx = 0.0;
    for (size_t j = 0; j < width; j++) {
        if (!(weights[j] >= 0.0) || !isfinite(weights[j]))
            return ROT_EDOM;
        mx = weights[j] > mx ? weights[j] : mx;
    }
    *wmax = mx;
    return mx > 0.0 ? ROT_OK : ROT_EDOM;
}

static const rot_smooth_options smooth_defaults = ROT_SMOOTH_OPTIONS_INIT;
/* sizes[v]: bytes of rot_smooth_options at version v (sizes[0] unused) */
static const size_t smooth_options_sizes[] = {0, sizeof(rot_smooth_options)};
_Static_assert(sizeof smooth_options_sizes / sizeof smooth_options_sizes[0] ==
                   ROT_SMOOTH_OPTIONS_VERSION + 1,
               "one size per rot_smooth_options version");
static const rot_i_options_layout smooth_options_layout = {
    &smooth_defaults, smooth_options_sizes, ROT_SMOOTH_OPTIONS_VERSION};

static rot_status read_options(const rot_smooth_options *opt, double *tol, int *max_iter)
{
    rot_smooth_options o;
    rot_status st = rot_i_options_read(opt, &o, &smooth_options_layout);
    if (st != ROT_OK)
        return st;
    if (!(o.tolerance > 0.0) || !isfinite(o.tolerance) || o.max_iterations < 1)
        return ROT_EINVAL;
    *tol = o.tolerance;
    *max_iter = o.max_iterations;
    return ROT_OK;
}

/* No sample zero or non-finite (exactly the samples rot_i_quat_normalize
 * refuses). A squared norm in the safe range says so for most samples in
 * one branch-free pass, two samples at a time (a NaN fails both
 * comparisons); otherwise each sample is looked at. */
int rot_i_samples_ok(const rot_quat *in, size_t n)
{
    const rot_i_d2 lo = rot_i_d2_splat(ROT_SAFE_SQ_MIN), hi = rot_i_d2_splat(ROT_SAFE_SQ_MAX);
    rot_i_m2 good = rot_i_m2_true();
    size_t k = 0;
    for (; k + 1 < n; k += 2) {
        rot_i_d2 x = rot_i_d2_set(in[k].x, in[k + 1].x), y = rot_i_d2_set(in[k].y, in[k + 1].y);
        rot_i_d2 z = rot_i_d2_set(in[k].z, in[k + 1].z), w = rot_i_d2_set(in[k].w, in[k + 1].w);
        rot_i_d2 n2 = rot_i_d2_add(
            rot_i_d2_add(rot_i_d2_add(rot_i_d2_mul(x, x), rot_i_d2_mul(y, y)), rot_i_d2_mul(z, z)),
            rot_i_d2_mul(w, w));
        good = rot_i_m2_and(good, rot_i_m2_and(rot_i_d2_gt(n2, lo), rot_i_d2_lt(n2, hi)));
    }
    int fast = rot_i_m2_all(good);
    for (; k < n; k++) {
        double n2 = rot_i_qdot(in[k], in[k]);
        fast &= rot_i_sq_safe(n2);
    }
    if (fast)
        return 1;
    for (k = 0; k < n; k++) {
        const rot_quat *a = &in[k];
        if (!rot_i_isfinite_quat(a) || (a->x == 0.0 && a->y == 0.0 && a->z == 0.0 && a->w == 0.0))
            return 0;
    }
    return 1;
}

/* The table row of a smoothing method, or NULL for a bad value. */
const rot_i_mean_method *rot_i_smooth_row(rot_smooth_method method)
{
    if ((unsigned)method >= (unsigned)ROT_SMOOTH_METHOD_COUNT)
        return NULL;
    const rot_i_mean_method *row = &rot_i_mean_methods[method];
    return row->window ? row : NULL;
}

/* ---- public -------------------------------------------------------------- */

rot_status rot_smooth_options_init(rot_smooth_options *opt, unsigned int version)
{
    return rot_i_options_init(opt, version, &smooth_options_layout);
}

rot_status rot_smooth(rot_smooth_method method, const rot_quat *in, size_t n,
                      const double *weights, size_t width, rot_quat *out)
{
    return rot_smooth_ex(method, in, n, weights, width, NULL, out, NULL);
}

rot_status rot_smooth_ex(rot_smooth_method method, const rot_quat *in, size_t n,
                         const double *weights, size_t width, const rot_smooth_options *opt,
                         rot_quat *out, rot_smooth_info *info)
{
    const rot_i_mean_method *row = rot_i_smooth_row(method);
    if (!in || !out || n == 0 || !row || !rot_i_size_ok(n, sizeof *in))
        return ROT_EINVAL;
    uintptr_t a0 = (uintptr_t)in, a1 = a0 + n * sizeof *in;
    uintptr_t b0 = (uintptr_t)out, b1 = b0 + n * sizeof *out;
    if (a0 < b1 && b0 < a1)
        return ROT_EINVAL;
    rot_smoother s;
    memset(&s, 0, sizeof s);
    rot_status st = read_options(opt, &s.tol, &s.max_iter);
    if (st != ROT_OK)
        return st;
    double wmax;
    st = check_kernel(weights, width, 0, &wmax);
    if (st != ROT_OK)
        return st;
    if (!rot_i_samples_ok(in, n))
        return ROT_EDOM;
    /* A box wider than 2n - 1 has the same (fully truncated) windows as
     * one of 2n - 1. */
    if (!weights && width > 2 * n - 1)
        width = 2 * n - 1;
    /* The ring holds a window: at most min(width, n) samples. */
    size_t cap = width < n ? width : n;
    rot_quat stack_ring[2 * SMOOTH_STACK_WIDTH];
    uint64_t stack_sig[2 * SMOOTH_STACK_WIDTH];
    double stack_kernel[SMOOTH_STACK_WIDTH];
    double *scaled = NULL;
    int batch = row->batch && width <= row->batch_max_width;
    int chained = (row->flags & ROT_I_MEAN_SIGN_CHAIN) != 0;
    s.row = row;
    s.width = width;
    s.h = width / 2;
    s.cap = cap;
    s.kernel = weights;
    s.chain_t = rot_i_chain_threshold(s.h);
    if (!batch) {
        s.ring = cap <= SMOOTH_STACK_WIDTH ? stack_ring : malloc(2 * cap * sizeof *s.ring);
        if (chained) /* a quarter of the ring's bytes */
            s.sig = cap <= SMOOTH_STACK_WIDTH ? stack_sig : malloc(2 * cap * sizeof *s.sig);
    }
    if (weights && (row->flags & ROT_I_MEAN_SCALE_W) && rot_i_weights_need_scaling(wmax)) {
        scaled = width <= SMOOTH_STACK_WIDTH ? stack_kernel : malloc(width * sizeof *scaled);
        if (scaled)
            rot_i_weights_scale(weights, width, wmax, scaled);
        s.kernel = scaled;
    }
    if ((!batch && !s.ring) || (!batch && chained && !s.sig) || (weights && !s.kernel)) {
        if (s.ring != stack_ring)
            free(s.ring);
        if (s.sig != stack_sig)
            free(s.sig);
        if (scaled != stack_kernel)
            free(scaled);
        return ROT_ENOMEM;
    }
    size_t k = 0;
    if (batch) {
        st = row->batch(in, n, s.kernel, width, s.tol, s.max_iter, out, &k, &s.max_seen);
    } else {
        rot_i_defer defer;
        defer.n = 0;
        s.defer = &defer;
        st = ROT_OK;
        for (size_t i = 0; i < n && st == ROT_OK; i++) {
            rot_quat u = {0, 0, 0, 1};
            (void)rot_i_quat_normalize_near_unit(in[i], &u);
            ring_store(&s, u);
            if (i >= s.h) {
                st = window_at_push(&s, k, &out[k]);
                if (st == ROT_OK)
                    k++;
            }
        }
        for (; k < n && st == ROT_OK; k++) {
            st = window_at_end(&s, k, &out[k]);
            if (st != ROT_OK)
                break;
        }
        rot_i_defer_flush(&defer); /* all deferred windows are before any failing one */
    }
    if (s.ring != stack_ring)
        free(s.ring);
    if (s.sig != stack_sig)
        free(s.sig);
    if (scaled != stack_kernel)
        free(scaled);
    if (info) {
        info->index = st == ROT_OK ? n : k;
        info->max_iterations = s.max_seen;
    }
    return st;
}

/* ---- kernels ------------------------------------------------------------- */

static void normalise_kernel(double *w, size_t width)
{
    double sum = 0.0;
    for (size_t j = 0; j < width; j++)
        sum += w[j];
    for (size_t j = 0; j < width; j++)
        w[j] /= sum;
}

rot_status rot_smooth_kernel_box(size_t width, double *weights)
{
    if (!weights || width == 0 || width % 2 == 0 || !rot_i_size_ok(width, sizeof(double)))
        return ROT_EINVAL;
    for (size_t j = 0; j < width; j++)
        weights[j] = 1.0 / (double)width;
    return ROT_OK;
}

rot_status rot_smooth_kernel_binomial(size_t width, double *weights)
{
    if (!weights || width == 0 || width % 2 == 0 || !rot_i_size_ok(width, sizeof(double)))
        return ROT_EINVAL;
    size_t nn = width - 1, h = width / 2;
    /* C(N, j) / C(N, h) outward from the centre: decreasing, never
     * overflowing; C(N, j+1) = C(N, j) (N - j) / (j + 1). */
    weights[h] = 1.0;
    for (size_t j = h; j < nn; j++) {
        weights[j + 1] = weights[j] * (double)(nn - j) / (double)(j + 1);
        weights[nn - j - 1] = weights[j + 1];
    }
    normalise_kernel(weights, width);
    return ROT_OK;
}

rot_status rot_smooth_kernel_gaussian(size_t width, double sigma, double *weights)
{
    if (!weights || width == 0 || width % 2 == 0 || !rot_i_size_ok(width, sizeof(double)))
        return ROT_EINVAL;
    if (!(sigma > 0.0) || !isfinite(sigma))
        return ROT_EDOM;
    size_t h = width / 2;
    for (size_t j = 0; j <= h; j++) {
        double x = (double)j / sigma;
        double g = exp(-0.5 * x * x);
        weights[h + j] = g;
        weights[h - j] = g;
    }
    /* The centre weight is 1, so the sum is >= 1 and never zero. */
    normalise_kernel(weights, width);
    return ROT_OK;
}

/* ---- streaming smoother -------------------------------------------------- */

rot_status rot_smoother_create(rot_smooth_method method, const double *weights, size_t width,
                               const rot_smooth_options *opt, rot_smoother **out)
{
    const rot_i_mean_method *row = rot_i_smooth_row(method);
    if (!out || !row)
        return ROT_EINVAL;
    double tol;
    int max_iter;
    rot_status st = read_options(opt, &tol, &max_iter);
    if (st != ROT_OK)
        return st;
    double wmax;
    st = check_kernel(weights, width, 2 * sizeof(rot_quat), &wmax);
    if (st != ROT_OK)
        return st;
    rot_smoother *s = calloc(1, sizeof *s);
    if (!s)
        return ROT_ENOMEM;
    s->ring = malloc(2 * width * sizeof *s->ring);
    int chained = (row->flags & ROT_I_MEAN_SIGN_CHAIN) != 0;
    if (chained) /* a quarter of the ring's bytes */
        s->sig = malloc(2 * width * sizeof *s->sig);
    if (weights)
        s->own_kernel = malloc(width * sizeof *s->own_kernel);
    if (!s->ring || (chained && !s->sig) || (weights && !s->own_kernel)) {
        free(s->ring);
        free(s->sig);
        free(s->own_kernel);
        free(s);
        return ROT_ENOMEM;
    }
    if (weights) {
        /* scaled exactly as rot_smooth_ex scales it, so the bits agree */
        if ((row->flags & ROT_I_MEAN_SCALE_W) && rot_i_weights_need_scaling(wmax))
            rot_i_weights_scale(weights, width, wmax, s->own_kernel);
        else
            memcpy(s->own_kernel, weights, width * sizeof *weights);
    }
    s->row = row;
    s->width = width;
    s->h = width / 2;
    s->cap = width;
    s->kernel = s->own_kernel;
    s->tol = tol;
    s->max_iter = max_iter;
    s->chain_t = rot_i_chain_threshold(s->h);
    *out = s;
    return ROT_OK;
}

void rot_smoother_free(rot_smoother *s)
{
    if (!s)
        return;
    free(s->ring);
    free(s->sig);
    free(s->own_kernel);
    free(s);
}

void rot_smoother_reset(rot_smoother *s)
{
    if (!s)
        return;
    s->pushed = 0;
    s->head = 0;
    s->emitted = 0;
    s->last_bad = 0;
    s->max_seen = 0;
}

rot_status rot_smoother_push(rot_smoother *s, const rot_quat *q, rot_quat *out,
                             size_t *n_out, rot_smooth_info *info)
{
    if (!s || !q || !out || !n_out)
        return ROT_EINVAL;
    rot_quat u;
    if (!rot_i_quat_normalize_near_unit(*q, &u))
        return ROT_EDOM;
    *n_out = 0;
    ring_store(s, u);
    if (s->pushed <= s->h)
        return ROT_OK;
    size_t k = s->emitted++;
    rot_quat r;
    rot_status st = window_at_push(s, k, &r);
    if (info) {
        info->index = k;
        info->max_iterations = s->max_seen;
    }
    if (st != ROT_OK)
        return st;
    *out = r;
    *n_out = 1;
    return ROT_OK;
}

rot_status rot_smoother_flush(rot_smoother *s, rot_quat *out, size_t *n_out,
                              rot_smooth_info *info)
{
    if (!s || !n_out)
        return ROT_EINVAL;
    size_t pending = s->pushed - s->emitted;
    if (pending > 0 && !out)
        return ROT_EINVAL;
    rot_status st = ROT_OK;
    size_t j = 0;
    while (s->emitted < s->pushed) {
        size_t k = s->emitted++;
        st = window_at_end(s, k, &out[j]);
        if (st != ROT_OK) {
            if (info)
                info->index = k;
            break;
        }
        j++;
    }
    if (st == ROT_OK && info)
        info->index = s->pushed;
    if (info)
        info->max_iterations = s->max_seen;
    *n_out = j;
    rot_smoother_reset(s);
    return st;
}
