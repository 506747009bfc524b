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

/* The smoothed pose (q', c + d - R(q') b) from the smoothed position d of
 * the body point relative to the centre c (b the body point, NULL: the
 * origin). */
static inline rot_pose rot_i_pose_finish_rel(rot_quat q, rot_vec3 c, rot_vec3 d,
                                             const rot_vec3 *body_point)
{
    rot_pose r;
    rot_vec3 s = rot_i_vec3(c.x + d.x, c.y + d.y, c.z + d.z);
    r.q = q;
    r.t = body_point ? rot_i_sub(s, rot_i_rotate(q, *body_point)) : s;
    return r;
}

/* The local linear fit of the positions of a timed window (the timed pose
 * smoothers): the weighted least-squares line through (d_j, p_j - c),
 * d_j = tw[j] - tw[ci] the time offsets, c = p[ci] the centre, with the
 * kernel weights w (NULL: all 1), evaluated at d = 0 (Fan and Gijbels,
 * "Local Polynomial Modelling and Its Applications", 1996, Sec. 3.1, the
 * local linear estimator):
 *   tbar = sum w_j d_j / ws,  pbar = acc / ws  (acc, ws from
 *   rot_i_pose_window_add),
 *   beta = sum w_j (d_j - tbar) (p_j - c - pbar) / sum w_j (d_j - tbar)^2,
 *   result = pbar - beta tbar   (relative to c).
 * Where the window's weighted mean time is the centre's (tbar = 0: a full
 * window on even times) this is the weighted mean pbar; where it is not (a
 * window truncated by a gap or an end, uneven sampling) it removes the lag
 * v tbar of the weighted mean on a trajectory moving at velocity v. The
 * time offsets all being equal (sum w (d - tbar)^2 = 0), or a fit whose
 * quotient is not finite (offsets near the underflow threshold), leaves
 * pbar. */
static inline rot_vec3 rot_i_pose_local_linear(const rot_vec3 *p, const double *tw,
                                               const double *w, size_t m, size_t ci,
                                               rot_vec3 acc, double ws)
{
    rot_vec3 c = p[ci];
    rot_vec3 pb = rot_i_vec3(acc.x / ws, acc.y / ws, acc.z / ws);
    double st = 0.0;
    for (size_t j = 0; j < m; j++)
        st += (w ? w[j] : 1.0) * (tw[j] - tw[ci]);
    double tb = st / ws;
    double sxx = 0.0;
    rot_vec3 sxp = rot_i_vec3(0.0, 0.0, 0.0);
    for (size_t j = 0; j < m; j++) {
        double wj = w ? w[j] : 1.0, e = (tw[j] - tw[ci]) - tb;
        double we = wj * e;
        sxx += we * e;
        sxp.x += we * ((p[j].x - c.x) - pb.x);
        sxp.y += we * ((p[j].y - c.y) - pb.y);
        sxp.z += we * ((p[j].z - c.z) - pb.z);
    }
    if (!(sxx > 0.0))
        return pb;
    double f = tb / sxx;
    rot_vec3 r = rot_i_vec3(pb.x - f * sxp.x, pb.y - f * sxp.y, pb.z - f * sxp.z);
    return rot_i_isfinite_vec3(&r) ? r : pb;
}

/* The smoothed pose from the window sums: (q', c + acc/ws - R(q') b), b the
 * body point (NULL: the origin). */
static inline rot_pose rot_i_pose_finish(rot_quat q, rot_vec3 c, rot_vec3 acc, double ws,
                                         const rot_vec3 *body_point)
{
    return rot_i_pose_finish_rel(q, c, rot_i_vec3(acc.x / ws, acc.y / ws, acc.z / ws),
                                 body_point);
}

#endif /* ROTKIT_POSE_WINDOW_H */
