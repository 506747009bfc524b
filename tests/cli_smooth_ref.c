/* cli_smooth_ref.c -- the library's own batch results on a trajectory file,
 * for tests/cli_smooth_test.sh to compare the `rotkit smooth` and
 * `rotkit mean` commands (which stream) against. Reads IN with the same
 * reader as the command (trajio), calls the batch function, prints
 * "timestamp tx ty tz qx qy qz qw" lines with %.17g (every double exactly).
 *
 *   cli_smooth_ref mean METHOD IN
 *       rot_pose_mean (karcher|quat|svd|median), one line: the mean time
 *       (seconds since the first sample) and the pose
 *   cli_smooth_ref timed METHOD KERNEL HALF MAXGAP IN
 *       rot_pose_smooth_timed, kernel triweight|gaussian|box (sigma: the
 *       default), half-width HALF s, max_gap MAXGAP s ("inf": none)
 *   cli_smooth_ref width METHOD KERNEL N MAXGAP IN
 *       rot_pose_smooth with an N-sample box|binomial|gaussian (sigma N/6)
 *       kernel on each segment between steps > MAXGAP
 *   cli_smooth_ref exp TAU MAXGAP IN
 *       rot_pose_smooth_exp, zero phase
 *   cli_smooth_ref bound RAW OUT DEG
 *       exit 0 when every rotation of OUT is within DEG degrees of the
 *       same line's rotation of RAW (rot_quat_distance; 1e-15 rad for the
 *       renormalisation of OUT as it is read back); prints the largest
 *       distance in degrees
 * The smoothed quaternions take the sign of the input sample, as the
 * command writes them. Exit 0, or 2 on bad arguments or data. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rotkit.h"
#include "trajio.h"

#define PI 3.14159265358979323846

static int method_of(const char *s, int *m)
{
    static const char *const names[] = {"karcher", "quat", "svd", "median"};
    static const int values[] = {ROT_MEAN_KARCHER, ROT_MEAN_QUAT, ROT_MEAN_SVD, ROT_MEAN_MEDIAN};
    for (int i = 0; i < 4; i++)
        if (strcmp(s, names[i]) == 0) {
            *m = values[i];
            return 0;
        }
    return -1;
}

static double gap_of(const char *s) { return strcmp(s, "inf") == 0 ? (double)INFINITY : atof(s); }

static void print_pose(const char *tok, const rot_pose *in, const rot_pose *p)
{
    rot_quat q = p->q;
    if (in && rot_quat_dot(&q, &in->q) < 0) {
        q.x = -q.x;
        q.y = -q.y;
        q.z = -q.z;
        q.w = -q.w;
    }
    printf("%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", tok, p->t.x, p->t.y, p->t.z, q.x, q.y,
           q.z, q.w);
}

static int fail(const char *what, rot_status st)
{
    fprintf(stderr, "cli_smooth_ref: %s: %s\n", what, rot_strerror(st));
    return 2;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: see the comment at the top of cli_smooth_ref.c\n");
        return 2;
    }
    const char *mode = argv[1];
    const char *in = strcmp(mode, "bound") == 0 ? argv[2] : argv[argc - 1];
    traj_origin origin = {0};
    traj tr;
    if (traj_read("cli_smooth_ref", in, TRAJ_TUM, TRAJ_KEEP_TOKENS, &origin, &tr) != 0)
        return 2;
    size_t n = tr.n;
    int status = 0;
    rot_pose *out = malloc(n * sizeof *out);
    if (!out)
        return 2;
    int method = 0;
    rot_status st = ROT_OK;
    if (strcmp(mode, "mean") == 0 && argc == 4 && method_of(argv[2], &method) == 0) {
        rot_pose m;
        st = rot_pose_mean((rot_mean_method)method, tr.pose, NULL, n, NULL, NULL, &m, NULL);
        if (st != ROT_OK)
            return fail("rot_pose_mean", st);
        double ts = 0;
        for (size_t i = 0; i < n; i++)
            ts += tr.t[i];
        char tok[64];
        snprintf(tok, sizeof tok, "%.17g", ts / (double)n);
        print_pose(tok, NULL, &m);
    } else if (strcmp(mode, "timed") == 0 && argc == 7 && method_of(argv[2], &method) == 0 &&
               method != ROT_MEAN_MEDIAN) {
        rot_timed_options opt;
        (void)rot_timed_options_init(&opt, ROT_TIMED_OPTIONS_VERSION);
        opt.kernel = strcmp(argv[3], "gaussian") == 0 ? ROT_TIME_KERNEL_GAUSSIAN
                     : strcmp(argv[3], "box") == 0    ? ROT_TIME_KERNEL_BOX
                                                      : ROT_TIME_KERNEL_TRIWEIGHT;
        opt.max_gap = gap_of(argv[5]);
        st = rot_pose_smooth_timed((rot_smooth_method)method, tr.t, tr.pose, n, atof(argv[4]),
                                   NULL, &opt, out, NULL);
        if (st != ROT_OK)
            return fail("rot_pose_smooth_timed", st);
        for (size_t i = 0; i < n; i++)
            print_pose(traj_token(&tr, i), &tr.pose[i], &out[i]);
    } else if (strcmp(mode, "width") == 0 && argc == 7 && method_of(argv[2], &method) == 0 &&
               method != ROT_MEAN_MEDIAN) {
        size_t w = (size_t)atol(argv[4]);
        double *k = malloc(w * sizeof *k);
        if (!k)
            return 2;
        st = strcmp(argv[3], "binomial") == 0   ? rot_smooth_kernel_binomial(w, k)
             : strcmp(argv[3], "gaussian") == 0 ? rot_smooth_kernel_gaussian(w, (double)w / 6, k)
                                                : rot_smooth_kernel_box(w, k);
        if (st != ROT_OK)
            return fail("kernel", st);
        double gap = gap_of(argv[5]);
        for (size_t a = 0; a < n && st == ROT_OK;) {
            size_t b = a + 1;
            while (b < n && !(tr.t[b] - tr.t[b - 1] > gap))
                b++;
            st = rot_pose_smooth((rot_smooth_method)method, tr.pose + a, b - a, k, w, NULL, NULL,
                                 out + a, NULL);
            a = b;
        }
        free(k);
        if (st != ROT_OK)
            return fail("rot_pose_smooth", st);
        for (size_t i = 0; i < n; i++)
            print_pose(traj_token(&tr, i), &tr.pose[i], &out[i]);
    } else if (strcmp(mode, "exp") == 0 && argc == 5) {
        rot_exp_options opt;
        (void)rot_exp_options_init(&opt, ROT_EXP_OPTIONS_VERSION);
        opt.max_gap = gap_of(argv[3]);
        st = rot_pose_smooth_exp(tr.t, tr.pose, n, atof(argv[2]), NULL, &opt, out);
        if (st != ROT_OK)
            return fail("rot_pose_smooth_exp", st);
        for (size_t i = 0; i < n; i++)
            print_pose(traj_token(&tr, i), &tr.pose[i], &out[i]);
    } else if (strcmp(mode, "bound") == 0 && argc == 5) {
        traj_origin o2 = {0};
        traj sm;
        if (traj_read("cli_smooth_ref", argv[3], TRAJ_TUM, 0, &o2, &sm) != 0)
            return 2;
        double theta = atof(argv[4]) * (PI / 180.0), worst = 0;
        if (sm.n != n) {
            fprintf(stderr, "cli_smooth_ref: %zu and %zu samples\n", n, sm.n);
            return 2;
        }
        for (size_t i = 0; i < n; i++) {
            double d = rot_quat_distance(&tr.pose[i].q, &sm.pose[i].q);
            worst = fmax(worst, d);
            /* reading OUT back normalised its quaternions again: a few
             * ulps of each component, at most 1e-15 rad of angle */
            if (!(d <= theta + 1e-15))
                status = 1;
        }
        printf("%.17g\n", worst * (180.0 / PI));
        traj_free(&sm);
    } else {
        fprintf(stderr, "cli_smooth_ref: bad arguments (see the comment at the top of "
                        "cli_smooth_ref.c)\n");
        status = 2;
    }
    free(out);
    traj_free(&tr);
    return status;
}
