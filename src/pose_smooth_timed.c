/*
 * pose_smooth_timed.c -- pose smoothing in time: rot_pose_smooth_timed and
 * the streaming rot_pose_timed_smoother_*. Both run the timed engine of
 * src/smooth_timed.c with a ring of body-point positions beside the
 * rotations: each window's rotation by the method's window kernel and its
 * positions by the same kernel weights, summed relative to the centre by
 * the position sums of rot_pose_smooth (src/pose_window.h). One engine and
 * one window evaluation make batch and streaming bit-identical.
 */
#include "smooth_timed.h"

rot_status rot_pose_smooth_timed(rot_smooth_method method, const double *t, const rot_pose *in,
                                 size_t n, double half_width, const rot_vec3 *body_point,
                                 const rot_timed_options *opt, rot_pose *out,
                                 rot_smooth_info *info)
{
    if (!t || !in || !out || n == 0 || !rot_i_size_ok(n, sizeof *in))
        return ROT_EINVAL;
    /* out may be in; no other overlap */
    if (rot_i_bytes_overlap(out, n * sizeof *out, t, n * sizeof *t) ||
        (out != in && rot_i_bytes_overlap(out, n * sizeof *out, in, n * sizeof *in)))
        return ROT_EINVAL;
    rot_i_timed_cfg cfg;
    rot_status st = rot_i_timed_config(method, half_width, opt, &cfg);
    if (st != ROT_OK)
        return st;
    if ((body_point && !rot_i_isfinite_vec3(body_point)) || !rot_i_times_ok(t, n))
        return ROT_EDOM;
    for (size_t k = 0; k < n; k++) {
        rot_quat u;
        rot_vec3 p;
        if (!rot_i_timed_pose_ok(&in[k], body_point, &u, &p))
            return ROT_EDOM;
    }
    return rot_i_timed_batch(&cfg, t, NULL, in, n, body_point, NULL, out, info);
}

/* ---- streaming ------------------------------------------------------------ */

struct rot_pose_timed_smoother {
    rot_i_timed e;
};

/* The header rounded up so the arrays behind it are aligned for doubles. */
#define POSE_TIMED_HEAD ((sizeof(rot_pose_timed_smoother) + 15) / 16 * 16)

rot_status rot_pose_timed_smoother_create(rot_smooth_method method, double half_width,
                                          size_t capacity, const rot_timed_options *opt,
                                          const rot_vec3 *body_point,
                                          rot_pose_timed_smoother **out)
{
    if (!out)
        return ROT_EINVAL;
    rot_i_timed_cfg cfg;
    rot_status st = rot_i_timed_config(method, half_width, opt, &cfg);
    if (st != ROT_OK)
        return st;
    size_t bytes = rot_i_timed_bytes(&cfg, capacity, 1);
    if (capacity == 0 || bytes == 0 || bytes > SIZE_MAX - POSE_TIMED_HEAD)
        return ROT_EINVAL;
    if (body_point && !rot_i_isfinite_vec3(body_point))
        return ROT_EDOM;
    unsigned char *m = malloc(POSE_TIMED_HEAD + bytes);
    if (!m)
        return ROT_ENOMEM;
    rot_pose_timed_smoother *s = (rot_pose_timed_smoother *)(void *)m;
    rot_i_timed_init(&s->e, &cfg, capacity, 1, m + POSE_TIMED_HEAD);
    if (body_point) {
        s->e.bp = *body_point;
        s->e.body_point = &s->e.bp;
    }
    *out = s;
    return ROT_OK;
}

void rot_pose_timed_smoother_free(rot_pose_timed_smoother *s)
{
    free(s);
}

void rot_pose_timed_smoother_reset(rot_pose_timed_smoother *s)
{
    if (s)
        rot_i_timed_reset(&s->e);
}

rot_status rot_pose_timed_smoother_push(rot_pose_timed_smoother *s, double t,
                                        const rot_pose *pose, double *t_out, rot_pose *out,
                                        size_t *n_out, rot_smooth_info *info)
{
    if (!s || !pose || !out || !n_out)
        return ROT_EINVAL;
    rot_quat u;
    rot_vec3 p;
    if (!isfinite(t) || (s->e.pushed > 0 && t < s->e.t_last) ||
        !rot_i_timed_pose_ok(pose, s->e.body_point, &u, &p))
        return ROT_EDOM;
    return rot_i_timed_push(&s->e, t, u, p, t_out, NULL, out, n_out, info);
}

rot_status rot_pose_timed_smoother_flush(rot_pose_timed_smoother *s, double *t_out,
                                         rot_pose *out, size_t *n_out, rot_smooth_info *info)
{
    if (!s || !n_out || (s->e.emitted < s->e.pushed && !out))
        return ROT_EINVAL;
    return rot_i_timed_flush(&s->e, t_out, NULL, out, n_out, info);
}
