/* core_tour.c -- the rotkit core at work: exp/log, matrices, Euler angles,
 * the nearest rotation to a noisy matrix, and the edges (angle 0 and pi)
 * where naive formulas fail. */
#include <math.h>
#include <stdio.h>

#include "rotkit.h"

static void print_quat(const char *label, const rot_quat *q)
{
    printf("%-34s (% .17g, % .17g, % .17g, % .17g)\n", label, q->x, q->y, q->z, q->w);
}

int main(void)
{
    printf("rotkit %s\n\n", rot_version_string());

    rot_vec3 phi = {0.3, -0.2, 0.9};
    rot_quat q;
    rot_quat_from_rotvec(&phi, &q);
    print_quat("Exp(0.3, -0.2, 0.9):", &q);
    rot_vec3 back;
    rot_quat_to_rotvec(&q, &back);
    printf("%-34s (% .17g, % .17g, % .17g)\n", "Log of it:", back.x, back.y, back.z);

    /* A tiny rotation: 1e-10 rad. acos-based code returns 0 here. */
    rot_vec3 tiny = {1e-10, 0, 0};
    rot_quat qt;
    rot_quat_from_rotvec(&tiny, &qt);
    rot_quat_to_rotvec(&qt, &back);
    printf("%-34s %.17g rad\n", "Log(Exp(1e-10 about x)):", back.x);

    /* Exactly pi about a skew axis, through a matrix and back. */
    rot_vec3 axis = {1, 2, 3};
    rot_quat qpi;
    rot_quat_from_axis_angle(&axis, 3.14159265358979323846, &qpi);
    rot_mat3 R;
    rot_quat_to_mat3(&qpi, &R);
    rot_vec3 lg;
    rot_status st = rot_so3_log(&R, &lg);
    printf("%-34s %s, |phi| = %.17g (pi = %.17g)\n", "so3_log of a pi rotation:",
           rot_strerror(st), sqrt(lg.x * lg.x + lg.y * lg.y + lg.z * lg.z),
           3.14159265358979323846);

    /* Euler angles, with the gimbal-lock flag. */
    double ang[3];
    int lock;
    rot_quat_to_euler(&q, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, ang, &lock);
    printf("%-34s yaw %.6f pitch %.6f roll %.6f (lock %d)\n", "intrinsic ZYX angles:", ang[0],
           ang[1], ang[2], lock);

    /* A noisy estimator matrix projected back onto SO(3). */
    rot_quat_to_mat3(&q, &R);
    R.m[0][1] += 1e-3;
    R.m[2][0] -= 2e-3;
    rot_mat3 Rn;
    st = rot_mat3_nearest_rotation(&R, &Rn);
    rot_quat qn;
    rot_quat_from_mat3(&Rn, &qn);
    printf("%-34s %s, %.3g rad from the clean rotation\n", "nearest rotation to noisy R:",
           rot_strerror(st), rot_quat_distance(&q, &qn));

    /* Bad input is refused with a code, never a crash. */
    rot_quat zero = {0, 0, 0, 0}, out;
    st = rot_quat_normalize(&zero, &out);
    printf("%-34s %d (%s)\n", "normalize(0):", (int)st, rot_strerror(st));
    return 0;
}
