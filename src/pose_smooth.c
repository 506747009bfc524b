/*
 * pose_smooth.c -- decoupled smoothing and averaging of poses: the batch
 * smoother rot_pose_smooth, the streaming rot_pose_smoother_* (bit for bit
 * the batch results), and the mean pose rot_pose_mean.
 *
 * The rotations go through the rotation smoother / mean (smooth.c,
 * mean.c); the world positions p = t + R(q) c of the body point c through
 * the same kernel, truncated at the ends and renormalised:
 *   p'_k = p_k + sum_j w_j (p_{k+j-h} - p_k) / sum_j w_j,
 * the weighted mean written relative to the centre sample so that
 * positions far from the origin keep their digits. One function
 * (rot_i_pose_window_add) accumulates the sums for both smoothers in the same
 * order, which is what makes them bit-identical (src/pose_window.h, shared
 * with the timed pose smoothers).
 */
#include "pose_window.h"

/* The largest of the (validated: finite, >= 0) kernel weights. The
 * positions use the kernel as given, or when it is extreme (see
 * rot_i_weights_need_scaling) the copy scaled by a power of two that the
 * rotation smoother uses too. */
static double ps_wmax(const double *w, size_t width)
{
    double wmax = 0.0;
    for (size_t j = 0; j < width; j++)
        wmax = fmax(wmax, w[j]);
    return wmax;
}

/* ---- batch ---------------------------------------------------------------- */

rot_status rot_pose_smooth(rot_smooth_method method, const rot_pose *in, size_t n,
                           const double *weights, size_t width, const rot_vec3 *body_point,
                           const rot_smooth_options *opt, rot_pose *out,
                           rot_smooth_info *info)
{
    if (!in || !out || n == 0 || width == 0 || width % 2 == 0)
        return ROT_EINVAL;
    if (!rot_i_size_ok(width, sizeof(double))) /* before weights[] is read */
        return ROT_EINVAL;
    if ((unsigned)method >= (unsigned)ROT_SMOOTH_METHOD_COUNT)
        return ROT_EINVAL;
    /* the working copy (2 quaternions and a position per pose) bounds n
     * more tightly than the input array does */
    if (!rot_i_size_ok(n, sizeof(rot_quat) * 2 + sizeof(rot_vec3)))
        return ROT_EINVAL;
    if (body_point && !rot_i_isfinite_vec3(body_point))
        return ROT_EDOM;
    for (size_t k = 0; k < n; k++)
        if (!rot_i_isfinite_vec3(&in[k].t))
            return ROT_EDOM;
    unsigned char *buf = malloc(n * (2 * sizeof(rot_quat) + sizeof(rot_vec3)));
    if (!buf)
        return ROT_ENOMEM;
    rot_quat *qin = (rot_quat *)(void *)buf, *qout = qin + n;
    rot_vec3 *p = (rot_vec3 *)(void *)(qout + n);
    for (size_t k = 0; k < n; k++)
        qin[k] = in[k].q;
    rot_status st = rot_smooth_ex(method, qin, n, weights, width, opt, qout, info);
    if (st != ROT_OK) {
        free(buf);
        return st;
    }
    /* The weights are valid now (rot_smooth_ex checked them); a kernel
     * that needs scaling is copied (width doubles). */
    double *wbuf = NULL;
    const double *w = weights;
    if (weights && rot_i_weights_need_scaling(ps_wmax(weights, width))) {
        wbuf = malloc(width * sizeof *wbuf);
        if (!wbuf) {
            free(buf);
            return ROT_ENOMEM;
        }
        rot_i_weights_scale(weights, width, ps_wmax(weights, width), wbuf);
        w = wbuf;
    }
    /* Every quaternion is non-zero and finite now (rot_smooth_ex checked). */
    for (size_t k = 0; k < n; k++) {
        rot_quat u;
        if (!rot_i_quat_normalize(qin[k], &u)) {
            free(wbuf);
            free(buf);
            return ROT_EDOM;
        }
        p[k] = rot_i_pose_body_point(u, in[k].t, body_point);
        if (!rot_i_isfinite_vec3(&p[k])) {
            free(wbuf);
            free(buf);
            return ROT_EDOM;
        }
    }
    /* The smoothed translations go to qin's slots (no longer needed; a
     * rot_quat slot holds a rot_vec3), and out is written only at the end,
     * so out may alias in. */
    size_t h = width / 2;
    rot_vec3 *tout = (rot_vec3 *)(void *)qin;
    for (size_t k = 0; k < n; k++) {
        size_t lo = k < h ? 0 : k - h;
        size_t hi = (n - 1 - k < h) ? n - 1 : k + h;
        rot_vec3 acc = rot_i_vec3(0.0, 0.0, 0.0);
        double ws = 0.0;
        rot_i_pose_window_add(p + lo, w ? w + (lo + h - k) : NULL, hi - lo + 1, p[k], &acc,
                              &ws);
        /* ws > 0: rot_smooth_ex refuses windows of zero weight. */
        tout[k] = rot_i_pose_finish(qout[k], p[k], acc, ws, body_point).t;
    }
    for (size_t k = 0; k < n; k++) {
        out[k].q = qout[k];
        out[k].t = tout[k];
    }
    free(wbuf);
    free(buf);
    return ROT_OK;
}

/* ---- streaming ------------------------------------------------------------ */

struct rot_pose_smoother {
    rot_smoother *rot;      /* the rotation smoother */
    size_t width, h;
    size_t pushed;          /* samples of the current sequence */
    const double *w;        /* the kernel the positions use (NULL: box):
                               wcopy, as given or scaled */
    double *wcopy;          /* width weights, or NULL for a box */
    rot_vec3 *p;            /* ring: sample i's body-point position at
                               p[i % width] */
    rot_quat *qflush;       /* max(h, 1) rotations for flush */
    int has_body_point;
    rot_vec3 body_point;
};

rot_status rot_pose_smoother_create(rot_smooth_method method, const double *weights,
                                    size_t width, const rot_smooth_options *opt,
                                    const rot_vec3 *body_point, rot_pose_smoother **out)
{
    /* the rotation smoother checks out, width, method, opt and weights */
    rot_smoother *rs = NULL;
    rot_status st = rot_smoother_create(method, weights, width, opt, out ? &rs : NULL);
    if (st != ROT_OK)
        return st;
    size_t h = width / 2, nq = h > 0 ? h : 1;
    /* width <= SIZE_MAX / (2 sizeof(rot_quat)) now (the rotation ring) */
    if (!rot_i_size_ok(width, sizeof(rot_vec3) + sizeof(double) + sizeof(rot_quat))) {
        rot_smoother_free(rs);
        return ROT_EINVAL;
    }
    if (body_point && !rot_i_isfinite_vec3(body_point)) {
        rot_smoother_free(rs);
        return ROT_EDOM;
    }
    size_t bytes = sizeof(rot_pose_smoother) + width * sizeof(rot_vec3) + nq * sizeof(rot_quat) +
                   (weights ? width * sizeof(double) : 0);
    unsigned char *m = malloc(bytes);
    if (!m) {
        rot_smoother_free(rs);
        return ROT_ENOMEM;
    }
    /* every array is made of doubles and the header's size is a multiple
     * of 8, so they stay aligned */
    rot_pose_smoother *s = (rot_pose_smoother *)(void *)m;
    unsigned char *q = m + sizeof *s;
    s->rot = rs;
    s->width = width;
    s->h = h;
    s->pushed = 0;
    s->p = (rot_vec3 *)(void *)q;
    q += width * sizeof(rot_vec3);
    s->qflush = (rot_quat *)(void *)q;
    q += nq * sizeof(rot_quat);
    s->wcopy = weights ? (double *)(void *)q : NULL;
    s->w = NULL;
    if (weights) {
        double wmax = ps_wmax(weights, width);
        if (rot_i_weights_need_scaling(wmax))
            rot_i_weights_scale(weights, width, wmax, s->wcopy);
        else
            memcpy(s->wcopy, weights, width * sizeof(double));
        s->w = s->wcopy;
    }
    s->has_body_point = body_point != NULL;
    s->body_point = body_point ? *body_point : rot_i_vec3(0.0, 0.0, 0.0);
    *out = s;
    return ROT_OK;
}

void rot_pose_smoother_free(rot_pose_smoother *s)
{
    if (!s)
        return;
    rot_smoother_free(s->rot);
    free(s);
}

void rot_pose_smoother_reset(rot_pose_smoother *s)
{
    if (!s)
        return;
    rot_smoother_reset(s->rot);
    s->pushed = 0;
}

/* Output j of a sequence of `total` samples so far (its window ends at
 * min(j + h, total - 1), all in the ring), with its rotation q. */
static rot_pose ps_output(const rot_pose_smoother *s, size_t j, size_t total, rot_quat q)
{
    size_t W = s->width, h = s->h;
    size_t lo = j >= h ? j - h : 0;
    size_t hi = total - 1 - j < h ? total - 1 : j + h;
    rot_vec3 c = s->p[j % W], acc = rot_i_vec3(0.0, 0.0, 0.0);
    double ws = 0.0;
    /* the ring slots of lo .. hi: one or two contiguous runs */
    size_t i = lo;
    while (i <= hi) {
        size_t slot = i % W, run = W - slot;
        if (run > hi - i + 1)
            run = hi - i + 1;
        rot_i_pose_window_add(s->p + slot, s->w ? s->w + (i + h - j) : NULL, run, c, &acc,
                              &ws);
        i += run;
    }
    return rot_i_pose_finish(q, c, acc, ws, s->has_body_point ? &s->body_point : NULL);
}

rot_status rot_pose_smoother_push(rot_pose_smoother *s, const rot_pose *pose, rot_pose *out,
                                  size_t *n_out, rot_smooth_info *info)
{
    if (!s || !pose || !out || !n_out)
        return ROT_EINVAL;
    /* the sample checks of the rotation smoother, and those of the
     * position, before anything changes */
    rot_quat u;
    if (!rot_i_isfinite_vec3(&pose->t) || !rot_i_quat_normalize(pose->q, &u))
        return ROT_EDOM;
    rot_vec3 p = rot_i_pose_body_point(u, pose->t, s->has_body_point ? &s->body_point : NULL);
    if (!rot_i_isfinite_vec3(&p))
        return ROT_EDOM;
    rot_quat q;
    size_t nq = 0;
    rot_status st = rot_smoother_push(s->rot, &pose->q, &q, &nq, info);
    if (st == ROT_EINVAL)
        return st; /* not reached: every pointer is set */
    /* the sample is taken (also on a window error) */
    s->p[s->pushed % s->width] = p;
    s->pushed++;
    if (st != ROT_OK || nq == 0) {
        *n_out = 0;
        return st;
    }
    /* output j = pushed - 1 - h: its window ends at the sample just pushed */
    *out = ps_output(s, s->pushed - 1 - s->h, s->pushed, q);
    *n_out = 1;
    return ROT_OK;
}

rot_status rot_pose_smoother_flush(rot_pose_smoother *s, rot_pose *out, size_t *n_out,
                                   rot_smooth_info *info)
{
    if (!s || !n_out)
        return ROT_EINVAL;
    size_t total = s->pushed, pending = total < s->h ? total : s->h;
    if (pending > 0 && !out)
        return ROT_EINVAL;
    size_t nq = 0;
    rot_status st = rot_smoother_flush(s->rot, s->qflush, &nq, info);
    if (st == ROT_EINVAL)
        return st; /* not reached */
    size_t first = total - pending;
    for (size_t k = 0; k < nq && k < pending; k++)
        out[k] = ps_output(s, first + k, total, s->qflush[k]);
    *n_out = nq < pending ? nq : pending;
    s->pushed = 0;
    return st;
}

/* ---- mean ----------------------------------------------------------------- */

rot_status rot_pose_mean(rot_mean_method method, const rot_pose *poses, const double *weights,
                         size_t n, const rot_vec3 *body_point, const rot_mean_options *opt,
                         rot_pose *out, rot_mean_info *info)
{
    if (!poses || !out || n == 0)
        return ROT_EINVAL;
    if ((unsigned)method >= (unsigned)ROT_MEAN_METHOD_COUNT)
        return ROT_EINVAL;
    /* before any array is read: the poses (and the copy of n quaternions) */
    if (!rot_i_size_ok(n, sizeof(rot_pose)))
        return ROT_EINVAL;
    if (body_point && !rot_i_isfinite_vec3(body_point))
        return ROT_EDOM;
    for (size_t k = 0; k < n; k++)
        if (!rot_i_isfinite_vec3(&poses[k].t))
            return ROT_EDOM;
    rot_quat *q = malloc(n * sizeof *q);
    if (!q)
        return ROT_ENOMEM;
    for (size_t k = 0; k < n; k++)
        q[k] = poses[k].q;
    rot_quat m;
    rot_status st = rot_mean_ex(method, q, weights, n, opt, &m, info);
    if (st != ROT_OK && st != ROT_ENOCONV) {
        free(q);
        return st;
    }
    /* Weights were validated by rot_mean_ex (finite, >= 0, sum > 0). Far
     * from 1 they are scaled by the power of two that brings the largest
     * into [0.5, 1), as rot_mean_ex does (exact; numerics.h), so subnormal
     * weights and weights whose sum overflows work here too. */
    int e = 0;
    if (weights) {
        double wmax = 0.0;
        for (size_t k = 0; k < n; k++)
            wmax = fmax(wmax, weights[k]);
        if (rot_i_weights_need_scaling(wmax))
            (void)frexp(wmax, &e);
    }
    double ws = 0.0;
    rot_vec3 s = rot_i_vec3(0.0, 0.0, 0.0);
    for (size_t k = 0; k < n; k++) {
        double w = weights ? ldexp(weights[k], -e) : 1.0;
        if (w == 0.0)
            continue;
        rot_quat u = rot_i_quat(0.0, 0.0, 0.0, 1.0);
        (void)rot_i_quat_normalize(q[k], &u); /* checked by rot_mean_ex */
        s = rot_i_add(s, rot_i_scale(rot_i_pose_body_point(u, poses[k].t, body_point), w));
        ws += w;
    }
    free(q);
    s = rot_i_scale(s, 1.0 / ws);
    if (!rot_i_isfinite_vec3(&s))
        return ROT_EDOM;
    rot_quat u = rot_i_quat(0.0, 0.0, 0.0, 1.0);
    (void)rot_i_quat_normalize(m, &u); /* unit already */
    out->q = m;
    out->t = body_point ? rot_i_sub(s, rot_i_rotate(u, *body_point)) : s;
    return st;
}
