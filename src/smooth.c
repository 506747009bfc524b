/*
 * smooth.c -- sliding-window smoothing of rotation sequences (QUAT, SVD and
 * KARCHER windows), the kernel helpers and the streaming smoother.
 *
 * rot_smooth_ex and the streaming smoother run the same engine: a ring of
 * the last `width` normalised samples, stored twice (slot i % width and
 * i % width + width) so that every window is one contiguous run, and one
 * window function. So the streaming outputs are bit-for-bit those of
 * rot_smooth_ex.
 */
#include "internal.h"

#define SMOOTH_DEFAULT_TOL 1e-14
#define SMOOTH_DEFAULT_MAX_ITER 1000
/* rot_smooth_ex keeps the ring on the stack up to this width. */
#define SMOOTH_STACK_WIDTH 32
/* Deferred QUAT renormalisations of rot_smooth_ex (see flush_pending). */
#define SMOOTH_PENDING 16

struct rot_smoother {
    rot_smooth_method method;
    size_t width, h;
    const double *kernel; /* width weights, or NULL for a box */
    double tol;
    int max_iter;
    rot_quat *ring;       /* 2 * cap normalised samples */
    size_t cap;           /* ring capacity: width, or n if smaller (batch) */
    size_t head;          /* pushed % cap, kept without a division */
    size_t pushed;        /* samples of this sequence */
    size_t emitted;       /* outputs of this sequence produced or skipped */
    int max_seen;         /* KARCHER: most iterations of a window */
    double *own_kernel;   /* the copy made by rot_smoother_create */
    /* rot_smooth_ex only (NULL pend_out in streaming): deferred QUAT
     * renormalisations, see flush_pending. */
    rot_quat *pend_out;
    rot_quat pend_sum[SMOOTH_PENDING];
    size_t pend_k[SMOOTH_PENDING];
    size_t npend;
};

/* |q . m| above COS_RULE = cos((pi/2 - tol)/2) (tol = 1e-9): q is less
 * than pi/2 - tol from m (the window rule). */
#define COS_RULE 0.7071067815401009149057
/* |q . c| above COS_QUICK = cos((pi/4 - tol/2)/2): q is less than
 * pi/4 - tol/2 from the centre c. If all samples are, the mean (inside
 * their convex cap) is less than pi/4 - tol/2 from c and every sample less
 * than pi/2 - tol from the mean: the window rule holds without a second
 * loop. */
#define COS_QUICK 0.9238795326069576141906

/* Window rule against the result m: every sample of non-zero weight less
 * than pi/2 - tol from m. */
static int window_rule(const rot_quat *win, const double *w, size_t m, rot_quat r)
{
    for (size_t j = 0; j < m; j++) {
        if (w && w[j] == 0.0)
            continue;
        if (!(fabs(rot_i_qdot(win[j], r)) > COS_RULE))
            return 0;
    }
    return 1;
}

/* QUAT window, first half: align each sample to the centre sample
 * c = win[ci] and convolve; returns the raw sum and, in *cmin, the smallest
 * |q_j . c| over the samples of non-zero weight (for the quick test).
 * boxed is a constant at each call (w == NULL), so the box loop is compiled
 * without the weight loads and tests. */
static inline rot_quat window_quat_sum_impl(const rot_quat *win, const double *w, size_t m,
                                            size_t ci, double *cmin_out, int boxed)
{
    rot_quat c = win[ci];
    double cmin = 1.0;
    rot_quat sum;
#if (defined(__GNUC__) || defined(__clang__)) && !defined(ROTKIT_NO_VECTOR_EXT)
    /* (x, y) and (z, w) in the two lanes of a vector (GCC/Clang vector
     * extensions): the same operations as the scalar loop below. */
    typedef double v2d __attribute__((vector_size(16)));
    v2d cxy = {c.x, c.y}, czw = {c.z, c.w};
    v2d sxy = {0, 0}, szw = {0, 0};
    for (size_t j = 0; j < m; j++) {
        v2d axy = {win[j].x, win[j].y}, azw = {win[j].z, win[j].w};
        v2d p = axy * cxy + azw * czw;
        double d = p[0] + p[1];
        double wj = boxed ? 1.0 : w[j];
        double f = copysign(wj, d);
        sxy += f * axy;
        szw += f * azw;
        double ad = boxed || wj > 0.0 ? fabs(d) : 1.0;
        cmin = ad < cmin ? ad : cmin;
    }
    sum = rot_i_quat(sxy[0], sxy[1], szw[0], szw[1]);
#else
    double sx = 0, sy = 0, sz = 0, sw = 0;
    for (size_t j = 0; j < m; j++) {
        rot_quat a = win[j];
        double d = (a.x * c.x + a.y * c.y) + (a.z * c.z + a.w * c.w);
        double wj = boxed ? 1.0 : w[j];
        double f = copysign(wj, d);
        sx += f * a.x;
        sy += f * a.y;
        sz += f * a.z;
        sw += f * a.w;
        double ad = boxed || wj > 0.0 ? fabs(d) : 1.0;
        cmin = ad < cmin ? ad : cmin;
    }
    sum = rot_i_quat(sx, sy, sz, sw);
#endif
    *cmin_out = cmin;
    return sum;
}

static rot_quat window_quat_sum(const rot_quat *win, const double *w, size_t m, size_t ci,
                                double *cmin)
{
    return w ? window_quat_sum_impl(win, w, m, ci, cmin, 0)
             : window_quat_sum_impl(win, NULL, m, ci, cmin, 1);
}

/* sum / |sum| with w >= 0, without a branch on the sign of w (the centre
 * sample's sign is arbitrary, so such a branch would be mispredicted half
 * the time, right after the square root and the division). Returns 0 for
 * a zero sum. */
static int quat_normalize_canonical(rot_quat sum, rot_quat *out)
{
    double s2 = rot_i_qdot(sum, sum);
    if (s2 > 1e-290 && s2 < 1e290) {
        double k = copysign(1.0 / sqrt(s2), sum.w);
        *out = rot_i_quat(sum.x * k, sum.y * k, sum.z * k, sum.w * k);
        return 1;
    }
    rot_quat r;
    if (!rot_i_quat_normalize(sum, &r))
        return 0;
    *out = r.w < 0.0 ? rot_i_qneg(r) : r;
    return 1;
}

/* QUAT window, second half: renormalise; the window rule (the quick test
 * against the centre, else the test against the result). */
static rot_status window_quat_finish(rot_quat sum, double cmin, const rot_quat *win,
                                     const double *w, size_t m, rot_quat *out)
{
    rot_quat r;
    if (!quat_normalize_canonical(sum, &r))
        return ROT_EDEGENERATE;
    if (!(cmin > COS_QUICK) && !window_rule(win, w, m, r))
        return ROT_EDEGENERATE;
    *out = r;
    return ROT_OK;
}

static rot_status window_quat(const rot_quat *win, const double *w, size_t m, size_t ci,
                              rot_quat *out)
{
    double cmin;
    rot_quat sum = window_quat_sum(win, w, m, ci, &cmin);
    return window_quat_finish(sum, cmin, win, w, m, out);
}

/* rot_smooth_ex defers the renormalisation of QUAT windows that pass the
 * quick test and does it for SMOOTH_PENDING windows at a time: the square
 * roots and divisions of independent windows then overlap instead of
 * each waiting for the last. The arithmetic is that of window_quat_finish,
 * so the outputs are the same bits as the streaming smoother's. */
static void flush_pending(rot_smoother *s)
{
    for (size_t i = 0; i < s->npend; i++) {
        rot_quat r = {0, 0, 0, 1};
        (void)quat_normalize_canonical(s->pend_sum[i], &r); /* |sum| > 0.92 W */
        s->pend_out[s->pend_k[i]] = r;
    }
    s->npend = 0;
}

/* SVD window. The nearest rotation U diag(1, 1, det U det V) V^T to
 * S = sum w_j R(q_j) is the unit quaternion e maximising tr(R(e)^T S) =
 * e^T (4 M - W I) e with M = sum w_j q_j q_j^T (tr(R(a)^T R(b)) =
 * 4 (a.b)^2 - 1), i.e. the top eigenvector of M (Davenport's q-method, the
 * same rotation as the SVD solution of Wahba's problem; Markley 1988). It
 * is found by power iteration on M from the window's aligned sum, which is
 * within O(spread^3) of it; the ratio l2/l1 of the window's eigenvalues is
 * about spread^2/4, so each step gains several digits. Accepted when the
 * step is below 1e-15 with an observed contraction below 0.1 (so the
 * remaining error is ~1e-16 and the eigenvalue gap far above the
 * degeneracy tolerance); otherwise, and for wide windows, the SVD path of
 * rot_mean (rot_i_mean_svd) decides, with its degeneracy rule. */
static rot_status window_svd(const rot_quat *win, const double *w, size_t m, size_t ci,
                             rot_quat *out)
{
    rot_quat c = win[ci];
    double sx = 0, sy = 0, sz = 0, sw = 0;
    double m00 = 0, m01 = 0, m02 = 0, m03 = 0, m11 = 0, m12 = 0, m13 = 0, m22 = 0, m23 = 0,
           m33 = 0;
    for (size_t j = 0; j < m; j++) {
        rot_quat a = win[j];
        double wj = w ? w[j] : 1.0;
        double d = a.x * c.x + a.y * c.y + a.z * c.z + a.w * c.w;
        double f = copysign(wj, d);
        sx += f * a.x;
        sy += f * a.y;
        sz += f * a.z;
        sw += f * a.w;
        double bx = wj * a.x, by = wj * a.y, bz = wj * a.z, bw = wj * a.w;
        m00 += bx * a.x;
        m01 += bx * a.y;
        m02 += bx * a.z;
        m03 += bx * a.w;
        m11 += by * a.y;
        m12 += by * a.z;
        m13 += by * a.w;
        m22 += bz * a.z;
        m23 += bz * a.w;
        m33 += bw * a.w;
    }
    rot_quat x;
    int ok = 0;
    if (rot_i_quat_normalize(rot_i_quat(sx, sy, sz, sw), &x)) {
        double prev = (double)INFINITY;
        for (int it = 0; it < 12; it++) {
            rot_quat y = rot_i_quat(m00 * x.x + m01 * x.y + m02 * x.z + m03 * x.w,
                                    m01 * x.x + m11 * x.y + m12 * x.z + m13 * x.w,
                                    m02 * x.x + m12 * x.y + m22 * x.z + m23 * x.w,
                                    m03 * x.x + m13 * x.y + m23 * x.z + m33 * x.w);
            double mu = rot_i_qdot(x, y); /* Rayleigh quotient x^T M x */
            if (!rot_i_quat_normalize(y, &y))
                break;
            double dx = y.x - x.x, dy = y.y - x.y, dz = y.z - x.z, dw = y.w - x.w;
            double step = sqrt(dx * dx + dy * dy + dz * dz + dw * dw);
            x = y;
            /* Accepted only after an observed contraction, and only with a
             * Rayleigh quotient above half the trace W of M: an eigenvalue
             * above W/2 can only be the largest (the eigenvalues are >= 0
             * and sum to W), so a start that happened to be another
             * eigenvector is never taken. */
            if (step <= 1e-15 && step <= 0.1 * prev && isfinite(prev) &&
                mu > 0.5 * (m00 + m11 + m22 + m33)) {
                ok = 1;
                break;
            }
            if (it >= 2 && step > 0.1 * prev)
                break; /* slow: l2/l1 not small */
            prev = step;
        }
    }
    rot_quat r;
    if (ok) {
        r = x.w < 0.0 ? rot_i_qneg(x) : x;
    } else {
        rot_status st = rot_i_mean_svd(win, w, m, &r);
        if (st != ROT_OK)
            return st;
    }
    if (!window_rule(win, w, m, r))
        return ROT_EDEGENERATE;
    *out = r;
    return ROT_OK;
}

/* The output for sample k of the current sequence; samples lo .. hi of it
 * are in the ring, sample lo at slot `slot` (lo % width). */
static rot_status window_eval(rot_smoother *s, size_t k, size_t hi, size_t slot, rot_quat *out)
{
    size_t lo = k >= s->h ? k - s->h : 0;
    size_t m = hi - lo + 1;
    const rot_quat *win = s->ring + slot;
    const double *w = s->kernel ? s->kernel + (lo + s->h - k) : NULL;
    size_t ci = k - lo;
    double wsum = (double)m;
    if (w) {
        wsum = 0.0;
        for (size_t j = 0; j < m; j++)
            wsum += w[j];
        if (!(wsum > 0.0))
            return ROT_EDOM;
    }
    rot_status st;
    rot_quat r;
    switch (s->method) {
    case ROT_SMOOTH_QUAT: {
        double cmin;
        rot_quat sum = window_quat_sum(win, w, m, ci, &cmin);
        if (s->pend_out && cmin > COS_QUICK) {
            s->pend_sum[s->npend] = sum;
            s->pend_k[s->npend] = k;
            if (++s->npend == SMOOTH_PENDING)
                flush_pending(s);
            return ROT_OK;
        }
        return window_quat_finish(sum, cmin, win, w, m, out);
    }
    case ROT_SMOOTH_SVD:
        return window_svd(win, w, m, ci, out);
    default: { /* ROT_SMOOTH_KARCHER */
        rot_quat start;
        st = window_quat(win, w, m, ci, &start);
        if (st != ROT_OK)
            return st;
        rot_mean_info info = {0, 0.0};
        /* rot_i_mean_karcher applies the same rule (ball of pi/2 - tol). */
        st = rot_i_mean_karcher(win, w, m, wsum, start, s->tol, s->max_iter, &r, &info);
        if (info.iterations > s->max_seen)
            s->max_seen = info.iterations;
        if (st != ROT_OK)
            return st;
        *out = r;
        return ROT_OK;
    }
    }
}

static void ring_store(rot_smoother *s, rot_quat u)
{
    size_t slot = s->head;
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

static rot_status read_options(const rot_smooth_options *opt, double *tol, int *max_iter)
{
    *tol = SMOOTH_DEFAULT_TOL;
    *max_iter = SMOOTH_DEFAULT_MAX_ITER;
    if (!opt)
        return ROT_OK;
    if (opt->size != sizeof *opt || !(opt->tolerance > 0.0) || !isfinite(opt->tolerance) ||
        opt->max_iterations < 1)
        return ROT_EINVAL;
    *tol = opt->tolerance;
    *max_iter = opt->max_iterations;
    return ROT_OK;
}

static int method_ok(rot_smooth_method method)
{
    int mi = (int)method;
    return mi >= 0 && mi <= 2;
}

/* ---- public -------------------------------------------------------------- */

void rot_smooth_options_init(rot_smooth_options *opt)
{
    if (!opt)
        return;
    opt->size = sizeof *opt;
    opt->tolerance = SMOOTH_DEFAULT_TOL;
    opt->max_iterations = SMOOTH_DEFAULT_MAX_ITER;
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
    if (!in || !out || n == 0 || !method_ok(method) || !rot_i_size_ok(n, sizeof *in))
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
    for (size_t k = 0; k < n; k++) {
        /* exactly the samples rot_i_quat_normalize refuses */
        const rot_quat *a = &in[k];
        if (!rot_i_isfinite_quat(a) || (a->x == 0.0 && a->y == 0.0 && a->z == 0.0 && a->w == 0.0))
            return ROT_EDOM;
    }
    /* A box wider than 2n - 1 has the same (fully truncated) windows as
     * one of 2n - 1. */
    if (!weights && width > 2 * n - 1)
        width = 2 * n - 1;
    /* The ring holds a window: at most min(width, n) samples. */
    size_t cap = width < n ? width : n;
    rot_quat stack_ring[2 * SMOOTH_STACK_WIDTH];
    double stack_kernel[SMOOTH_STACK_WIDTH];
    double *scaled = NULL;
    s.method = method;
    s.width = width;
    s.h = width / 2;
    s.cap = cap;
    s.kernel = weights;
    s.ring = cap <= SMOOTH_STACK_WIDTH ? stack_ring : malloc(2 * cap * sizeof *s.ring);
    if (weights && rot_i_weights_need_scaling(wmax)) {
        scaled = width <= SMOOTH_STACK_WIDTH ? stack_kernel : malloc(width * sizeof *scaled);
        if (scaled)
            rot_i_weights_scale(weights, width, wmax, scaled);
        s.kernel = scaled;
    }
    if (!s.ring || (weights && !s.kernel)) {
        if (s.ring != stack_ring)
            free(s.ring);
        if (scaled != stack_kernel)
            free(scaled);
        return ROT_ENOMEM;
    }
    s.pend_out = out;
    size_t k = 0;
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
    flush_pending(&s); /* all pending windows are before any failing one */
    if (s.ring != stack_ring)
        free(s.ring);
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
    if (!out || !method_ok(method))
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
    if (weights)
        s->own_kernel = malloc(width * sizeof *s->own_kernel);
    if (!s->ring || (weights && !s->own_kernel)) {
        free(s->ring);
        free(s->own_kernel);
        free(s);
        return ROT_ENOMEM;
    }
    if (weights) {
        /* scaled exactly as rot_smooth_ex scales it, so the bits agree */
        if (rot_i_weights_need_scaling(wmax))
            rot_i_weights_scale(weights, width, wmax, s->own_kernel);
        else
            memcpy(s->own_kernel, weights, width * sizeof *weights);
    }
    s->method = method;
    s->width = width;
    s->h = width / 2;
    s->cap = width;
    s->kernel = s->own_kernel;
    s->tol = tol;
    s->max_iter = max_iter;
    *out = s;
    return ROT_OK;
}

void rot_smoother_free(rot_smoother *s)
{
    if (!s)
        return;
    free(s->ring);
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
