/* stabilize.c -- video stabilisation of a hand-held camera path.
 *
 * Reads a camera trajectory (by default the recorded TUM RGB-D fr1/xyz
 * ground truth shipped in examples/data/), optionally adds rotation noise,
 * smooths the orientation with the three window smoothers of rotkit
 * (quaternion average, SVD chordal mean, Karcher geodesic mean), prints a
 * table of the angular jitter before and after and the time per sample, and
 * writes an SVG plot of roll, pitch and yaw against time, raw and smoothed.
 *
 * Jitter of a sequence q_k at times t_k is the angle between q_k and the
 * geodesic interpolation of its neighbours at t_k,
 *   j_k = d(q_k, slerp(q_{k-1}, q_{k+1}, (t_k - t_{k-1}) / (t_{k+1} - t_{k-1}))),
 * the rotational analogue of a second difference: it is zero on any
 * constant-rate rotation and grows with shake.
 *
 * usage: stabilize [--in FILE] [--format tum|euroc|csv] [--out SVG]
 *                  [--width N] [--kernel box|binomial|gaussian]
 *                  [--noise DEG] [--seed S] */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "outfile.h"
#include "rotkit.h"
#include "svgplot.h"
#include "trajio.h"

#define PROG "stabilize"
#define DEG (180.0 / 3.14159265358979323846)

static const char usage[] =
    "usage: stabilize [options]\n"
    "\n"
    "Smooth a hand-held camera's orientation with the three rotkit smoothers\n"
    "and compare them: angular jitter before/after, time per sample, and an\n"
    "SVG plot of roll/pitch/yaw (relative to the first pose) raw and smoothed.\n"
    "\n"
    "  --in FILE        trajectory (default: the recorded TUM fr1/xyz ground\n"
    "                   truth, " ROT_EXAMPLE_DATA "/tum-fr1-xyz/groundtruth.txt)\n"
    "  --format FMT     tum (default) | euroc | csv\n"
    "  --out SVG        plot file (default: stabilize.svg)\n"
    "  --width N        window in samples, odd (default 15)\n"
    "  --kernel K       box | binomial | gaussian (default, sigma = N/6)\n"
    "  --noise DEG      add Gaussian rotation noise of DEG degrees RMS angle\n"
    "                   (default 0: the data as recorded)\n"
    "  --seed S         seed of the noise (default 1)\n"
    "  -h, --help       this text\n";

/* splitmix64 and Box-Muller: a deterministic noise source. */
static uint64_t rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double rng_uniform(uint64_t *s) { return (double)(rng_next(s) >> 11) * 0x1.0p-53; }

static double rng_gauss(uint64_t *s)
{
    double u = rng_uniform(s), v = rng_uniform(s);
    return sqrt(-2.0 * log(1.0 - u)) * cos(2.0 * 3.14159265358979323846 * v);
}

static double now_seconds(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct jitter_stats { double rms, max; } jitter_stats;

/* j[k] for k = 1 .. n-2 (j[0] = j[n-1] = NaN: not defined at the ends). */
static jitter_stats jitter(const double *t, const rot_quat *q, size_t n, double *j)
{
    jitter_stats js = {0, 0};
    double sum = 0;
    if (n < 3)
        return js;
    j[0] = j[n - 1] = (double)NAN;
    for (size_t k = 1; k + 1 < n; k++) {
        rot_quat mid;
        rot_slerp(&q[k - 1], &q[k + 1], (t[k] - t[k - 1]) / (t[k + 1] - t[k - 1]), &mid);
        double d = rot_quat_distance(&mid, &q[k]);
        j[k] = d;
        sum += d * d;
        if (d > js.max)
            js.max = d;
    }
    js.rms = sqrt(sum / (double)(n - 2));
    return js;
}

/* Roll/pitch/yaw in degrees of q relative to ref (intrinsic Z-Y-X angles
 * of ref^* q: yaw about z, pitch about y, roll about x), unwrapped so the
 * curves have no 360 degree jumps. */
static void rpy_relative(const rot_quat *ref, const rot_quat *q, size_t n, double *roll,
                         double *pitch, double *yaw)
{
    rot_quat rc;
    rot_quat_conj(ref, &rc);
    for (size_t k = 0; k < n; k++) {
        rot_quat r;
        rot_quat_mul(&rc, &q[k], &r);
        double a[3] = {0, 0, 0};
        rot_quat_to_euler(&r, ROT_EULER_ZYX, ROT_EULER_INTRINSIC, a, NULL);
        double v[3] = {a[2] * DEG, a[1] * DEG, a[0] * DEG};
        if (k > 0) {
            double prev[3] = {roll[k - 1], pitch[k - 1], yaw[k - 1]};
            for (int i = 0; i < 3; i++)
                v[i] += 360.0 * round((prev[i] - v[i]) / 360.0);
        }
        roll[k] = v[0];
        pitch[k] = v[1];
        yaw[k] = v[2];
    }
}

/* RMS angle between two sequences. */
static double rms_distance(const rot_quat *a, const rot_quat *b, size_t n)
{
    double s = 0;
    for (size_t k = 0; k < n; k++) {
        double d = rot_quat_distance(&a[k], &b[k]);
        s += d * d;
    }
    return sqrt(s / (double)n);
}

static int next_arg(int argc, char **argv, int *i, const char **val)
{
    const char *eq = strchr(argv[*i], '=');
    if (eq) {
        *val = eq + 1;
        return 0;
    }
    if (*i + 1 >= argc) {
        fprintf(stderr, "%s: option %s needs a value\n", PROG, argv[*i]);
        return -1;
    }
    *val = argv[++*i];
    return 0;
}

static int opt_is(const char *arg, const char *name)
{
    size_t l = strlen(name);
    return strncmp(arg, name, l) == 0 && (arg[l] == '\0' || arg[l] == '=');
}

int main(int argc, char **argv)
{
    const char *in = ROT_EXAMPLE_DATA "/tum-fr1-xyz/groundtruth.txt";
    const char *out = "stabilize.svg";
    const char *kernel = "gaussian";
    traj_format fmt = TRAJ_TUM;
    size_t width = 15;
    double noise_deg = 0;
    uint64_t seed = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL;
        char *end;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            fputs(usage, stdout);
            return 0;
        } else if (opt_is(a, "--in")) {
            if (next_arg(argc, argv, &i, &in))
                return 2;
        } else if (opt_is(a, "--out")) {
            if (next_arg(argc, argv, &i, &out))
                return 2;
        } else if (opt_is(a, "--kernel")) {
            if (next_arg(argc, argv, &i, &kernel))
                return 2;
        } else if (opt_is(a, "--format")) {
            if (next_arg(argc, argv, &i, &v))
                return 2;
            if (traj_format_parse(v, &fmt) != 0) {
                fprintf(stderr, "%s: unknown format '%s'\n", PROG, v);
                return 2;
            }
        } else if (opt_is(a, "--width")) {
            if (next_arg(argc, argv, &i, &v))
                return 2;
            unsigned long w = strtoul(v, &end, 10);
            if (*end || end == v || w % 2 == 0 || w > 100001 || v[0] == '-') {
                fprintf(stderr, "%s: --width must be an odd positive integer\n", PROG);
                return 2;
            }
            width = (size_t)w;
        } else if (opt_is(a, "--noise")) {
            if (next_arg(argc, argv, &i, &v))
                return 2;
            noise_deg = strtod(v, &end);
            if (*end || end == v || !(noise_deg >= 0) || !isfinite(noise_deg)) {
                fprintf(stderr, "%s: --noise must be a non-negative number of degrees\n", PROG);
                return 2;
            }
        } else if (opt_is(a, "--seed")) {
            if (next_arg(argc, argv, &i, &v))
                return 2;
            seed = strtoull(v, &end, 10);
            if (*end || end == v) {
                fprintf(stderr, "%s: --seed must be an integer\n", PROG);
                return 2;
            }
        } else {
            fprintf(stderr, "%s: unknown argument '%s' (see --help)\n", PROG, a);
            return 2;
        }
    }

    double *w = malloc(width * sizeof *w);
    if (!w)
        return 1;
    rot_status st;
    if (strcmp(kernel, "box") == 0)
        st = rot_smooth_kernel_box(width, w);
    else if (strcmp(kernel, "binomial") == 0)
        st = rot_smooth_kernel_binomial(width, w);
    else if (strcmp(kernel, "gaussian") == 0)
        st = rot_smooth_kernel_gaussian(width, (double)width / 6.0, w);
    else {
        fprintf(stderr, "%s: unknown kernel '%s' (box, binomial, gaussian)\n", PROG, kernel);
        free(w);
        return 2;
    }
    if (st != ROT_OK) {
        fprintf(stderr, "%s: kernel: %s\n", PROG, rot_strerror(st));
        free(w);
        return 1;
    }

    traj_origin origin = {0};
    traj tr;
    int rc = traj_read(PROG, in, fmt, 0, &origin, &tr);
    if (rc != 0) {
        free(w);
        return rc == -1 ? 2 : 1;
    }
    size_t n = tr.n;
    printf("stabilize: %zu poses over %.1f s from %s\n", n, tr.t[n - 1] - tr.t[0], in);

    /* Input: the recorded rotations, or a noisy copy (the clean ones are
     * then the reference to measure the error against). */
    rot_quat *clean = malloc(n * sizeof *clean);
    rot_quat *raw = malloc(n * sizeof *raw);
    rot_quat *sm[3];
    double *series = malloc(16 * n * sizeof *series);
    for (int m = 0; m < 3; m++)
        sm[m] = malloc(n * sizeof *sm[m]);
    if (!clean || !raw || !series || !sm[0] || !sm[1] || !sm[2]) {
        fprintf(stderr, "%s: out of memory\n", PROG);
        return 1;
    }
    for (size_t k = 0; k < n; k++)
        clean[k] = tr.pose[k].q;
    if (noise_deg > 0) {
        /* each axis N(0, s^2) with s = DEG / sqrt(3): RMS angle DEG */
        double s = noise_deg / DEG / sqrt(3.0);
        uint64_t r = seed;
        for (size_t k = 0; k < n; k++) {
            rot_vec3 e = {s * rng_gauss(&r), s * rng_gauss(&r), s * rng_gauss(&r)};
            rot_quat dq;
            rot_quat_from_rotvec(&e, &dq);
            rot_quat_mul(&clean[k], &dq, &raw[k]);
        }
        printf("added rotation noise: %.3g deg RMS (seed %llu)\n", noise_deg,
               (unsigned long long)seed);
    } else {
        memcpy(raw, clean, n * sizeof *raw);
    }
    /* Windows count samples, not seconds: where the recording has a gap the
     * smoothed path bends (visible as a jitter spike after smoothing). */
    double mean_dt = (tr.t[n - 1] - tr.t[0]) / (double)(n > 1 ? n - 1 : 1);
    int gaps = 0;
    for (size_t k = 1; k < n; k++)
        if (tr.t[k] - tr.t[k - 1] > 5 * mean_dt && gaps++ < 3)
            printf("note: the input has a gap of %.0f ms at t = %.2f s (windows count "
                   "samples, not seconds)\n", 1e3 * (tr.t[k] - tr.t[k - 1]), tr.t[k - 1] - tr.t[0]);
    printf("window: %zu samples (%.0f ms), %s kernel\n\n", width,
           1e3 * (tr.t[n - 1] - tr.t[0]) / (double)(n - 1) * (double)width, kernel);

    static const char *const names[3] = {"quat", "svd", "karcher"};
    static const rot_smooth_method methods[3] = {ROT_SMOOTH_QUAT, ROT_SMOOTH_SVD,
                                                 ROT_SMOOTH_KARCHER};
    /* series: roll/pitch/yaw of raw and the three smoothed (12 n), then the
     * per-sample jitter of the same four (4 n), in degrees */
    double *jit_of[4];
    for (int s = 0; s < 4; s++)
        jit_of[s] = series + (12 + (size_t)s) * n;
    jitter_stats before = jitter(tr.t, raw, n, jit_of[0]);
    int noisy = noise_deg > 0;
    /* columns: method, jitter RMS, jitter max, moved RMS, [err vs clean],
     * ns/sample */
    printf("%-8s %11s %11s %10s%s %10s\n", "method", "jitter RMS", "jitter max", "moved RMS",
           noisy ? "  err vs clean" : "", "ns/sample");
    printf("%-8s %11s %11s %10s%s\n", "", "(deg)", "(deg)", "(deg)", noisy ? "     RMS (deg)" : "");
    printf("%-8s %11.5f %11.5f %10s", "raw", before.rms * DEG, before.max * DEG, "-");
    if (noisy)
        printf(" %13.5f", rms_distance(raw, clean, n) * DEG);
    printf(" %10s\n", "-");
    int ok[3] = {0, 0, 0};
    for (int m = 0; m < 3; m++) {
        /* time: repeat until at least 0.1 s has passed (one run for long
         * inputs) */
        rot_smooth_info info;
        double t0 = now_seconds(), t1;
        int reps = 0;
        do {
            st = rot_smooth_ex(methods[m], raw, n, w, width, NULL, sm[m], &info);
            reps++;
            t1 = now_seconds();
        } while (st == ROT_OK && t1 - t0 < 0.1);
        if (st != ROT_OK) {
            printf("%-8s refused at sample %zu: %s\n", names[m], info.index, rot_strerror(st));
            continue;
        }
        ok[m] = 1;
        double ns = (t1 - t0) / reps / (double)n * 1e9;
        jitter_stats after = jitter(tr.t, sm[m], n, jit_of[m + 1]);
        printf("%-8s %11.5f %11.5f %10.5f", names[m], after.rms * DEG, after.max * DEG,
               rms_distance(raw, sm[m], n) * DEG);
        if (noisy)
            printf(" %13.5f", rms_distance(sm[m], clean, n) * DEG);
        printf(" %10.1f\n", ns);
    }
    if (ok[0] && ok[1] && ok[2]) {
        double dq = 0, ds = 0;
        for (size_t k = 0; k < n; k++) {
            dq = fmax(dq, rot_quat_distance(&sm[0][k], &sm[2][k]));
            ds = fmax(ds, rot_quat_distance(&sm[1][k], &sm[2][k]));
        }
        printf("largest difference from the karcher result: quat %.2g deg, svd %.2g deg\n",
               dq * DEG, ds * DEG);
    }
    printf("\njitter: angle between each orientation and the slerp of its two neighbours;\n"
           "moved: how far smoothing moved the orientations from the input.\n");

    /* The plot: roll, pitch, yaw relative to the first raw pose. */
    double *t = malloc(n * sizeof *t);
    if (!t)
        return 1;
    for (size_t k = 0; k < n; k++)
        t[k] = tr.t[k] - tr.t[0];
    double *rpy[4][3];
    for (int s = 0; s < 4; s++)
        for (int c = 0; c < 3; c++)
            rpy[s][c] = series + ((size_t)s * 3 + (size_t)c) * n;
    rpy_relative(&raw[0], raw, n, rpy[0][0], rpy[0][1], rpy[0][2]);
    for (int m = 0; m < 3; m++)
        if (ok[m])
            rpy_relative(&raw[0], sm[m], n, rpy[m + 1][0], rpy[m + 1][1], rpy[m + 1][2]);
    static const char *const colors[4] = {"#b0b0b0", "#1f77b4", "#d62728", "#2ca02c"};
    static const char *const labels[4] = {"raw", "quat", "svd", "karcher"};
    static const char *const axes[4] = {"roll (deg)", "pitch (deg)", "yaw (deg)",
                                        "jitter (deg)"};
    for (int s = 0; s < 4; s++)
        for (size_t k = 0; k < n; k++)
            jit_of[s][k] *= DEG;
    /* A zoom on 0.5 s around the sharpest raw shake, on the angle that
     * shakes most there. */
    size_t kmax = 1;
    for (size_t k = 1; k + 1 < n; k++)
        if (jit_of[0][k] > jit_of[0][kmax])
            kmax = k;
    int zc = 0;
    double zbest = -1;
    for (int c = 0; c < 3 && n >= 3; c++) {
        const double *v = rpy[0][c];
        double d2 = fabs(v[kmax + 1] - 2 * v[kmax] + v[kmax - 1]);
        if (d2 > zbest) {
            zbest = d2;
            zc = c;
        }
    }
    static const char *const zoom_axes[3] = {"roll, zoom (deg)", "pitch, zoom (deg)",
                                             "yaw, zoom (deg)"};
    svg_series ser[5][4];
    svg_panel panels[5];
    for (int c = 0; c < 5; c++) {
        size_t ns = 0;
        for (int s = 0; s < 4; s++) {
            if (s > 0 && !ok[s - 1])
                continue;
            const double *y = c < 3 ? rpy[s][c] : c == 3 ? jit_of[s] : rpy[s][zc];
            ser[c][ns] = (svg_series){labels[s], colors[s], t, y, n, s == 0 ? 1.8 : 1.3, s == 3};
            ns++;
        }
        panels[c] = (svg_panel){c < 4 ? axes[c] : zoom_axes[zc], ser[c], ns, NULL, 0, 0, 0};
        if (c == 4) {
            panels[c].xmin = fmax(t[0], t[kmax] - 0.25);
            panels[c].xmax = fmin(t[n - 1], t[kmax] + 0.25);
        }
    }
    char title[256];
    snprintf(title, sizeof title, "Camera orientation, raw and smoothed (%zu-sample %s window)%s",
             width, kernel, noise_deg > 0 ? ", with added noise" : "");
    svg_plot plot = {title, "time (s)", panels, n >= 3 ? 5 : 4, 960, 160, 0, 0};
    outfile of;
    int status = 0;
    if (outfile_open(&of, PROG, out) != 0) {
        status = 1;
    } else {
        svg_write(of.f, &plot);
        if (outfile_commit(&of) != 0)
            status = 1;
    }
    if (status == 0) {
        char cwd[4096];
        if (out[0] != '/' && getcwd(cwd, sizeof cwd))
            printf("\nwrote the plot to %s/%s\n", cwd, out);
        else
            printf("\nwrote the plot to %s\n", out);
    }
    free(t);
    free(series);
    free(raw);
    free(clean);
    for (int m = 0; m < 3; m++)
        free(sm[m]);
    free(w);
    traj_free(&tr);
    return status;
}
