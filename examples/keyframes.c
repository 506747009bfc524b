/* keyframes.c -- animation key frames: a few key orientations at uneven
 * times, every rotkit curve kind (and the three glTF 2.0 samplers, and
 * Kochanek-Bartels tangents) sampled at 60 Hz. The table measures, from
 * the curves' analytic omega and alpha just before and at each interior
 * key, what each curve really is at the keys:
 *   step  the rotation itself jumps (STEP, glTF STEP)
 *   C0    continuous, the angular velocity jumps (slerp, glTF LINEAR, TCB
 *         with continuity != 0)
 *   C1    the velocity is continuous, the acceleration jumps (Bezier,
 *         squad, Hermite, glTF CUBICSPLINE, TCB with continuity 0)
 *   C2    both are continuous (the splines)
 * With --out SVG it also plots the angular speed and acceleration of each
 * (nothing is written without --out).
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
#define DEG (180.0 / ROT_PI)
#define NKEYS 6
#define NCURVES 12

static double norm3(const rot_vec3 *v) { return sqrt(v->x * v->x + v->y * v->y + v->z * v->z); }

static double dist3(const rot_vec3 *a, const rot_vec3 *b)
{
    rot_vec3 d = {a->x - b->x, a->y - b->y, a->z - b->z};
    return norm3(&d);
}

typedef struct demo_curve {
    const char *name;
    const char *claimed;
    const char *color;
    int dashed;
} demo_curve;

static const demo_curve demos[NCURVES] = {
    {"slerp", "C0", "#7f7f7f", 0},
    {"bezier", "C1", "#1f77b4", 0},
    {"squad", "C1", "#ff7f0e", 0},
    {"spline", "C2", "#2ca02c", 0},
    {"spline-recursive", "C2", "#9467bd", 1},
    {"step", "step", "#8c564b", 0},
    {"hermite", "C1", "#e377c2", 0},
    {"tcb (t=.5 b=.3)", "C1", "#17becf", 0},
    {"tcb (c=.5)", "C0", "#bcbd22", 1},
    {"gltf-linear", "C0", "#7f7f7f", 1},
    {"gltf-step", "step", "#8c564b", 1},
    {"gltf-cubicspline", "C1", "#d62728", 0},
};

/* Build demo curve c through the keys. */
static rot_status build(int c, const double *times, const rot_quat *keys, rot_curve **out)
{
    rot_curve_options o = ROT_CURVE_OPTIONS_INIT;
    switch (c) {
    case 0: case 1: case 2: case 3: case 4:
        return rot_curve_create((rot_curve_kind)c, times, keys, NKEYS, out);
    case 5:
        return rot_curve_create(ROT_CURVE_STEP, times, keys, NKEYS, out);
    case 6: {
        /* Hermite with user rates: here the knot rates of the C2 spline, so
         * the curve has the spline's velocity at every key (C1 only: its
         * accelerations are not matched). */
        rot_curve *spline = NULL;
        rot_status st = rot_curve_create(ROT_CURVE_SPLINE, times, keys, NKEYS, &spline);
        if (st != ROT_OK)
            return st;
        rot_vec3 rate[NKEYS];
        for (int k = 0; k < NKEYS && st == ROT_OK; k++) {
            rot_quat q;
            st = rot_curve_eval(spline, times[k], &q, &rate[k], NULL);
        }
        rot_curve_free(spline);
        if (st != ROT_OK)
            return st;
        return rot_curve_create_hermite(times, keys, NULL, rate, NKEYS, NULL, out);
    }
    case 7:
        o.tangent = ROT_CURVE_TANGENT_TCB;
        o.tension = 0.5;
        o.bias = 0.3;
        return rot_curve_create_ex(ROT_CURVE_BEZIER, times, keys, NKEYS, &o, out);
    case 8:
        o.tangent = ROT_CURVE_TANGENT_TCB;
        o.continuity = 0.5;
        return rot_curve_create_ex(ROT_CURVE_BEZIER, times, keys, NKEYS, &o, out);
    case 9:
    case 10: {
        double v[4 * NKEYS];
        for (int k = 0; k < NKEYS; k++) {
            v[4 * k] = keys[k].x;
            v[4 * k + 1] = keys[k].y;
            v[4 * k + 2] = keys[k].z;
            v[4 * k + 3] = keys[k].w;
        }
        return rot_curve_create_gltf(c == 9 ? ROT_GLTF_LINEAR : ROT_GLTF_STEP, times, v, NKEYS,
                                     out);
    }
    case 11: {
        /* CUBICSPLINE as an exporter writes it: keys sign-aligned (glTF does
         * not align them), in- and out-tangents the central differences of
         * the quaternion components per second (one-sided at the ends). */
        rot_quat a[NKEYS];
        for (int k = 0; k < NKEYS; k++) {
            a[k] = keys[k];
            if (k > 0 && a[k].x * a[k - 1].x + a[k].y * a[k - 1].y + a[k].z * a[k - 1].z +
                                 a[k].w * a[k - 1].w < 0)
                a[k] = (rot_quat){-a[k].x, -a[k].y, -a[k].z, -a[k].w};
        }
        double v[12 * NKEYS];
        for (int k = 0; k < NKEYS; k++) {
            int lo = k > 0 ? k - 1 : k, hi = k + 1 < NKEYS ? k + 1 : k;
            double dt = times[hi] - times[lo];
            const double *p = &a[lo].x, *r = &a[hi].x, *m = &a[k].x;
            for (int j = 0; j < 4; j++) {
                double d = (r[j] - p[j]) / dt;
                v[12 * k + j] = d;          /* in-tangent */
                v[12 * k + 4 + j] = m[j];   /* value */
                v[12 * k + 8 + j] = d;      /* out-tangent */
            }
        }
        return rot_curve_create_gltf(ROT_GLTF_CUBICSPLINE, times, v, NKEYS, out);
    }
    default:
        return ROT_EINVAL;
    }
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    double rate = 60.0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            puts("usage: keyframes [--out SVG] [--rate HZ]\n\n"
                 "Sample every rotkit curve kind, the glTF samplers and TCB tangents\n"
                 "through six key orientations at HZ (default 60), print what each is\n"
                 "at the keys (step, C0, C1, C2, measured), and with --out write a plot\n"
                 "of angular speed and acceleration to SVG (nothing is written\n"
                 "otherwise).");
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
    double *speed = malloc(NCURVES * n * sizeof *speed);
    double *accel = malloc(NCURVES * n * sizeof *accel);
    if (!t || !q || !om || !al || !speed || !accel) {
        fprintf(stderr, "%s: out of memory\n", PROG);
        return 1;
    }
    for (size_t i = 0; i < n; i++)
        t[i] = times[0] + (double)i / rate;

    int ok[NCURVES] = {0}, status = 0;
    printf("keyframes: %d keys over %.1f s, each curve sampled at %g Hz (%zu samples)\n\n",
           NKEYS, times[NKEYS - 1] - times[0], rate, n);
    printf("%-17s %-7s %11s %16s %18s %-9s %11s %13s\n", "curve", "claimed", "max q jump",
           "max |omega| jump", "max |alpha| jump", "measured", "peak speed", "peak accel");
    printf("%-17s %-7s %11s %16s %18s %-9s %11s %13s\n", "", "", "(deg)", "at keys (deg/s)",
           "at keys (deg/s^2)", "", "(deg/s)", "(deg/s^2)");
    for (int c = 0; c < NCURVES; c++) {
        rot_curve *curve = NULL;
        rot_status st = build(c, times, keys, &curve);
        if (st != ROT_OK) {
            printf("%-17s refused: %s%s\n", demos[c].name, rot_strerror(st),
                   c == ROT_CURVE_SPLINE_RECURSIVE && st == ROT_ERANGE
                       ? "\n                  (Park-Ravani's recursion: errors grow ~3.7x per key)"
                       : "");
            if (c != ROT_CURVE_SPLINE_RECURSIVE)
                status = 1; /* only the recursion may refuse these keys */
            continue;
        }
        st = rot_curve_eval_n(curve, t, n, q, om, al);
        if (st != ROT_OK) {
            printf("%-17s evaluation failed: %s\n", demos[c].name, rot_strerror(st));
            rot_curve_free(curve);
            status = 1;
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
        /* Jumps at the interior keys: the left limit (1e-9 s before the key)
         * against the value at the key (the right segment). */
        double jq = 0, jv = 0, ja = 0;
        for (int k = 1; k + 1 < NKEYS; k++) {
            rot_quat ql, qr;
            rot_vec3 wl, wr, alpha_l, alpha_r;
            double tl = times[k] - 1e-9;
            if (rot_curve_eval(curve, tl, &ql, &wl, &alpha_l) != ROT_OK ||
                rot_curve_eval(curve, times[k], &qr, &wr, &alpha_r) != ROT_OK) {
                status = 1;
                continue;
            }
            jq = fmax(jq, rot_quat_distance(&ql, &qr) * DEG);
            jv = fmax(jv, dist3(&wl, &wr) * DEG);
            ja = fmax(ja, dist3(&alpha_l, &alpha_r) * DEG);
        }
        /* Thresholds far above the change over 1e-9 s of a smooth curve
         * and far below a real jump. */
        const char *measured = jq > 1e-4 ? "step" : jv > 1e-3 ? "C0" : ja > 1e-2 ? "C1" : "C2";
        if (strcmp(measured, demos[c].claimed) != 0)
            status = 1;
        printf("%-17s %-7s %11.4g %16.4g %18.4g %-9s %11.1f %13.1f\n", demos[c].name,
               demos[c].claimed, jq, jv, ja, measured, vmax, amax);
        rot_curve_free(curve);
    }
    printf("\n(slerp's and step's alpha are 0 inside segments: their accelerations are\n"
           "impulses at the keys; hermite uses the spline's knot rates, so it is C1)\n");
    if (status != 0)
        printf("\nMISMATCH: a curve is not what it claims (see the table)\n");

    if (out && status == 0) {
        svg_series sv[NCURVES], sa[NCURVES];
        size_t nv = 0, na = 0;
        for (int c = 0; c < NCURVES; c++) {
            if (!ok[c])
                continue;
            sv[nv++] = (svg_series){demos[c].name, demos[c].color, t, speed + (size_t)c * n, n,
                                    1.4, demos[c].dashed};
            if (strcmp(demos[c].claimed, "C0") != 0 && strcmp(demos[c].claimed, "step") != 0)
                sa[na++] = (svg_series){demos[c].name, demos[c].color, t,
                                        accel + (size_t)c * n, n, 1.4, demos[c].dashed};
        }
        svg_panel panels[2] = {
            {"angular speed |omega| (deg/s)", sv, nv, times, NKEYS, 0, 0},
            {"angular acceleration |alpha| (deg/s^2)", sa, na, times, NKEYS, 0, 0}};
        char title[160];
        snprintf(title, sizeof title,
                 "Six key orientations, every curve kind at %g Hz (dotted lines: keys)", rate);
        svg_plot plot = {title, "time (s)", panels, 2, 960, 230, 0, 0};
        outfile of;
        if (outfile_open(&of, PROG, out) != 0)
            status = 1;
        else {
            svg_write(of.f, &plot);
            status = outfile_commit(&of) != 0;
        }
        if (status == 0)
            printf("wrote the plot to %s\n", out);
    }
    free(t);
    free(q);
    free(om);
    free(al);
    free(speed);
    free(accel);
    return status;
}
