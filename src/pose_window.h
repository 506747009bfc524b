/*
 * pose_window.h -- the position half of the decoupled pose smoothers (not
 * installed): the body-point position of a pose, the weighted window sums
 * relative to the centre sample, and the smoothed pose from them. The one
 * copy, used by rot_pose_smooth and its streaming smoother
 * (src/pose_smooth.c) and by the timed pose smoothers (src/smooth_timed.c):
 * every smoother accumulates in the same order through
 * rot_i_pose_window_add, which is what makes batch and streaming
 * bit-identical.
 */
#ifndef ROTKIT_POSE_WINDOW_H
#define ROTKIT_POSE_WINDOW_H

#include "internal.h"

/* World position t + R(u) c of the body point c (NULL: the origin) of a
 * pose with unit quaternion u. */
static inline rot_vec3 rot_i_pose_body_point(rot_quat u, rot_vec3 t, const rot_vec3 *c)
{
    return c ? rot_i_add(t, rot_i_rotate(u, *c)) : t;
}

/* Add m positions p[0..m-1] with weights w[0..m-1] (NULL: all 1), relative
 * to the centre c, to the sums acc and ws (in this order). */
static inline void rot_i_pose_window_add(const rot_vec3 *p, const double *w, size_t m,
                                         rot_vec3 c, rot_vec3 *acc, double *ws)
{
    rot_vec3 a = *acc;
    double s = *ws;
    for (size_t i = 0; i < m; i++) {
        double wi = w ? w[i] : 1.0;
        a.x += wi * (p[i].x - c.x);
        a.y += wi * (p[i].y - c.y);
        a.z += wi * (p[i].z - c.z);
        s += wi;
    }
    *acc = a;
    *ws = s;
}

/* The smoothed pose from the window sums: (q', c + acc/ws - R(q') b), b the
 * body point (NULL: the origin). */
static inline rot_pose rot_i_pose_finish(rot_quat q, rot_vec3 c, rot_vec3 acc, double ws,
                                         const rot_vec3 *body_point)
{
    rot_pose r;
    rot_vec3 s = rot_i_vec3(c.x + acc.x / ws, c.y + acc.y / ws, c.z + acc.z / ws);
    r.q = q;
    r.t = body_point ? rot_i_sub(s, rot_i_rotate(q, *body_point)) : s;
    return r;
}

#endif /* ROTKIT_POSE_WINDOW_H */
