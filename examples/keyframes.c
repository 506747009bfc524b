/* keyframes.c -- animation key frames: a few key orientations at uneven
 * times, every rotkit curve kind sampled at 60 Hz, and the angular speed
 * and acceleration of each written as an SVG plot, so the difference
 * between C0 (slerp: the speed jumps at each key), C1 (Bezier, squad: the
 * speed is continuous, the acceleration jumps) and C2 (spline: both are
 * continuous) can be seen. The table printed measures the jumps at the keys
 * from the analytic omega and alpha of the curves, just before and at each
 * key.
 *
 * usage: keyframes [--out SVG] [--rate HZ] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "outfile.h"
#include "rotkit.h"
#include "svgplot.h"

#define PROG "keyframes"
#define DEG (180.0 / 3.14159265358979323846)
#define NKEYS 6
#define NKINDS 5

static double norm3(const rot_vec3 *v) { return sqrt(v->x * v->x + v->y * v->y + v->z * v->z); }

static double dist3(const rot_vec3 *a, const rot_vec3 *b)
{
    rot_vec3 d = {a->x - b->x, a->y - b->y, a->z - b->z};
    return norm3(&d);
}

int main(int argc, char **argv)
{
    const char *out = "keyframes.svg";
    double rate = 60.0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            puts("usage: keyframes [--out SVG] [--rate HZ]\n\n"
                 "Sample every rotkit curve kind through six key orientations at HZ\n"
                 "(default 60) and plot angular speed and acceleration (default\n"
                 "keyframes.svg).");
            return 0;
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--rate") == 0 && i + 1 < argc) {
            char *end;
            rate = strtod(argv[++i], &end);
            if (*end || !(rate > 0) || rate > 1e5) {
                fprintf(stderr, "%s: --rate must be in (0, 1e5]\n", PROG);
                return 2;
            }
        } else {
            fprintf(stderr, "%s: unknown argument '%s' (see --help)\n", PROG, argv[i]);
            return 2;
        }
    }

    /* Key orientations (yaw, pitch, roll in degrees, intrinsic Z-Y-X) at
     * uneven times: a camera panning, tilting and rolling. */
    static const double times[NKEYS] = {0.0, 1.0, 1.5, 3.0, 3.4, 5.0};
    static const double ypr_deg[NKEYS][3] = {{0, 0, 0},     {60, 10, 0},   {90, 30, 20},
                                              {45, -20, 40}, {30, -25, 10}, {-40, 0, 0}};
    rot_quat keys[NKEYS];
    for (int k = 0; k < NKEYS; k++) {
        double a[3] = {ypr_deg[k][0] / DEG, ypr_deg[k][1] / DEG, ypr_deg[k][2] / DEG};
        rot_quat_from_euler(a, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, &keys[k]);
    }

    size_t n = (size_t)floor((times[NKEYS - 1] - times[0]) * rate + 1e-9) + 1;
    double *t = malloc(n * sizeof *t);
    rot_quat *q = malloc(n * sizeof *q);
    rot_vec3 *om = malloc(n * sizeof *om), *al = malloc(n * sizeof *al);
    double *speed = malloc(NKINDS * n * sizeof *speed);
    double *accel = malloc(NKINDS * n * sizeof *accel);
    if (!t || !q || !om || !al || !speed || !accel) {
        fprintf(stderr, "%s: out of memory\n", PROG);
        return 1;
    }
    for (size_t i = 0; i < n; i++)
        t[i] = times[0] + (double)i / rate;

    static const char *const names[NKINDS] = {"slerp", "bezier", "squad", "spline",
                                              "spline-recursive"};
    static const char *const claimed[NKINDS] = {"C0", "C1", "C1", "C2", "C2"};
    static const char *const colors[NKINDS] = {"#7f7f7f", "#1f77b4", "#ff7f0e", "#2ca02c",
                                               "#9467bd"};
    int ok[NKINDS] = {0};
    printf("keyframes: %d keys over %.1f s, each curve kind sampled at %g Hz (%zu samples)\n\n",
           NKEYS, times[NKEYS - 1] - times[0], rate, n);
    printf("%-17s %-7s %16s %18s %-9s %13s %15s\n", "kind", "claimed", "max |omega| jump",
           "max |alpha| jump", "measured", "peak speed", "peak accel");
    printf("%-17s %-7s %16s %18s %-9s %13s %15s\n", "", "", "at keys (deg/s)",
           "at keys (deg/s^2)", "", "(deg/s)", "(deg/s^2)");
    for (int c = 0; c < NKINDS; c++) {
        rot_curve *curve = NULL;
        rot_status st = rot_curve_create((rot_curve_kind)c, times, keys, NKEYS, &curve);
        if (st != ROT_OK) {
            printf("%-17s refused: %s%s\n", names[c], rot_strerror(st),
                   c == ROT_CURVE_SPLINE_RECURSIVE && st == ROT_ERANGE
                       ? "\n                  (Park-Ravani's recursion: errors grow ~3.7x per key)"
                       : "");
            continue;
        }
        st = rot_curve_eval_n(curve, t, n, q, om, al);
        if (st != ROT_OK) {
            printf("%-17s evaluation failed: %s\n", names[c], rot_strerror(st));
            rot_curve_free(curve);
            continue;
        }
        ok[c] = 1;
        double vmax = 0, amax = 0;
        for (size_t i = 0; i < n; i++) {
            speed[(size_t)c * n + i] = norm3(&om[i]) * DEG;
            accel[(size_t)c * n + i] = norm3(&al[i]) * DEG;
            vmax = fmax(vmax, speed[(size_t)c * n + i]);
            amax = fmax(amax, accel[(size_t)c * n + i]);
        }
        /* Jumps at the interior keys: left limit (just before the key) vs
         * the value at the key (the right segment). */
        double jv = 0, ja = 0;
        for (int k = 1; k + 1 < NKEYS; k++) {
            rot_quat ql, qr;
            rot_vec3 wl, wr, alpha_l, alpha_r;
            double tl = times[k] - 1e-9;
            rot_curve_eval(curve, tl, &ql, &wl, &alpha_l);
            rot_curve_eval(curve, times[k], &qr, &wr, &alpha_r);
            jv = fmax(jv, dist3(&wl, &wr) * DEG);
            ja = fmax(ja, dist3(&alpha_l, &alpha_r) * DEG);
        }
        /* Thresholds far above the change over 1e-9 s of a smooth curve
         * and far below a real jump. */
        const char *measured = jv > 1e-3 ? "C0" : ja > 1e-2 ? "C1" : "C2";
        printf("%-17s %-7s %16.4g %18.4g %-9s %13.1f %15.1f\n", names[c], claimed[c], jv, ja,
               measured, vmax, amax);
        rot_curve_free(curve);
    }
    printf("\n(slerp's alpha is 0 inside segments: its acceleration is an impulse at the keys)\n");

    svg_series sv[NKINDS], sa[NKINDS];
    size_t nv = 0, na = 0;
    for (int c = 0; c < NKINDS; c++) {
        if (!ok[c])
            continue;
        sv[nv++] = (svg_series){names[c], colors[c], t, speed + (size_t)c * n, n, 1.6, c == 4};
        if (c != 0)
            sa[na++] = (svg_series){names[c], colors[c], t, accel + (size_t)c * n, n, 1.6, c == 4};
    }
    svg_panel panels[2] = {{"angular speed |omega| (deg/s)", sv, nv, times, NKEYS, 0, 0},
                           {"angular acceleration |alpha| (deg/s^2)", sa, na, times, NKEYS, 0, 0}};
    char title[160];
    snprintf(title, sizeof title,
             "Six key orientations, every curve kind at %g Hz (dotted lines: keys)", rate);
    svg_plot plot = {title, "time (s)", panels, 2, 960, 230, 0, 0};
    outfile of;
    int status = 0;
    if (outfile_open(&of, PROG, out) != 0)
        status = 1;
    else {
        svg_write(of.f, &plot);
        status = outfile_commit(&of) != 0;
    }
    if (status == 0)
        printf("wrote the plot to %s\n", out);
    free(t);
    free(q);
    free(om);
    free(al);
    free(speed);
    free(accel);
    return status;
}
