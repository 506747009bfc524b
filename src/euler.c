/*
 * euler.c -- Euler angles for all 12 sequences, intrinsic and extrinsic.
 *
 * Quaternion to angles follows the direct method of Bernardes and Viollet,
 * "Quaternion to Euler angles conversion: a direct, general and
 * computationally efficient method", PLoS ONE 17(11), 2022: a Tait-Bryan
 * sequence is turned into a proper Euler one by a fixed 45-degree change of
 * variables (eq. 20), after which the middle angle and the half sum and half
 * difference of the outer angles are three atan2 calls (eqs. 21-25). No
 * asin/acos, so there is no loss of accuracy near the poles.
 */
#include "internal.h"

/* Axes of each sequence, first to last (0 = x, 1 = y, 2 = z). */
static const int seq_axes[12][3] = {
    {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0},
    {0, 1, 0}, {0, 2, 0}, {1, 0, 1}, {1, 2, 1}, {2, 0, 2}, {2, 1, 2},
};

/* Lock threshold on the middle angle's distance from its singular value. */
#define EULER_LOCK_EPS 1e-7

static int seq_ok(rot_euler_seq seq, rot_euler_frame frame)
{
    return (int)seq >= 0 && (int)seq < 12 &&
           (frame == ROT_EULER_INTRINSIC || frame == ROT_EULER_EXTRINSIC);
}

static rot_quat axis_quat(int axis, double angle)
{
    double c = cos(0.5 * angle), s = sin(0.5 * angle);
    double v[3] = {0.0, 0.0, 0.0};
    v[axis] = s;
    return rot_i_quat(v[0], v[1], v[2], c);
}

rot_status rot_quat_from_euler(const double angles[3], rot_euler_seq seq,
                               rot_euler_frame frame, rot_quat *out)
{
    if (!angles || !out || !seq_ok(seq, frame))
        return ROT_EINVAL;
    if (!isfinite(angles[0]) || !isfinite(angles[1]) || !isfinite(angles[2]))
        return ROT_EDOM;
    const int *ax = seq_axes[seq];
    rot_quat q1 = axis_quat(ax[0], angles[0]);
    rot_quat q2 = axis_quat(ax[1], angles[1]);
    rot_quat q3 = axis_quat(ax[2], angles[2]);
    /* intrinsic: R1 R2 R3; extrinsic: R3 R2 R1 */
    rot_quat q = frame == ROT_EULER_INTRINSIC ? rot_i_qmul(rot_i_qmul(q1, q2), q3)
                                              : rot_i_qmul(rot_i_qmul(q3, q2), q1);
    *out = q;
    return ROT_OK;
}

/* Wrap into (-pi, pi]. */
static double wrap_pi(double a)
{
    if (a > ROT_PI)
        a -= 2.0 * ROT_PI;
    else if (a <= -ROT_PI)
        a += 2.0 * ROT_PI;
    return a;
}

rot_status rot_quat_to_euler(const rot_quat *q, rot_euler_seq seq,
                             rot_euler_frame frame, double angles[3], int *gimbal_lock)
{
    if (!q || !angles || !seq_ok(seq, frame))
        return ROT_EINVAL;
    rot_quat u;
    if (!rot_i_quat_normalize(*q, &u))
        return ROT_EDOM;
    const int *ax = seq_axes[seq];
    int extrinsic = frame == ROT_EULER_EXTRINSIC;
    /* Work with the extrinsic sequence (i, j, k): q = q_k(a2) q_j(a1) q_i(a0).
     * An intrinsic sequence is the extrinsic one reversed, angles reversed. */
    int i = extrinsic ? ax[0] : ax[2];
    int j = ax[1];
    int k = extrinsic ? ax[2] : ax[0];
    int proper = i == k;
    if (proper)
        k = 3 - i - j;
    /* Levi-Civita sign of (i, j, k): +1 for cyclic order. */
    double sign = (double)((i - j) * (j - k) * (k - i) / 2);
    double qv[3] = {u.x, u.y, u.z};
    double a, b, c, d;
    if (proper) {
        a = u.w;
        b = qv[i];
        c = qv[j];
        d = qv[k] * sign;
    } else {
        /* eq. 20: rotate the frame by 45 degrees about the middle axis */
        a = u.w - qv[j];
        b = qv[i] + qv[k] * sign;
        c = qv[j] + u.w;
        d = qv[k] * sign - qv[i];
    }
    double mid = 2.0 * atan2(hypot(c, d), hypot(a, b)); /* in [0, pi] */
    double half_sum = atan2(b, a), half_diff = atan2(d, c);
    double e0, e2;
    int lock = 0;
    if (mid <= EULER_LOCK_EPS) {
        lock = 1; /* only e0 + e2 = 2 half_sum is defined */
        e0 = extrinsic ? 2.0 * half_sum : 0.0;
        e2 = extrinsic ? 0.0 : 2.0 * half_sum;
    } else if (mid >= ROT_PI - EULER_LOCK_EPS) {
        lock = 2; /* only e2 - e0 = 2 half_diff is defined */
        e0 = extrinsic ? -2.0 * half_diff : 0.0;
        e2 = extrinsic ? 0.0 : 2.0 * half_diff;
    } else {
        e0 = half_sum - half_diff;
        e2 = half_sum + half_diff;
    }
    if (!proper) {
        e2 *= sign;
        mid -= 0.5 * ROT_PI;
    }
    e0 = wrap_pi(e0);
    e2 = wrap_pi(e2);
    if (extrinsic) {
        angles[0] = e0;
        angles[1] = mid;
        angles[2] = e2;
    } else {
        angles[0] = e2;
        angles[1] = mid;
        angles[2] = e0;
    }
    if (gimbal_lock)
        *gimbal_lock = lock != 0;
    return ROT_OK;
}
