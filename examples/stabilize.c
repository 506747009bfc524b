/* stabilize.c -- video stabilisation of a hand-held camera path.
 *
 * Reads a camera trajectory (by default the recorded TUM RGB-D fr1/xyz
 * ground truth shipped in examples/data/), optionally adds rotation noise,
 * smooths the orientation in time (windows in seconds, weighted at each
 * sample's actual time offset, never crossing a gap in the recording) with
 * the three window smoothers of rotkit (quaternion average, SVD chordal
 * mean, Karcher geodesic mean) and with the exponential smoother of
 * video-stabilisation tools, bounds the correction of the quaternion
 * result to what a crop allows, and prints a table of the angular jitter
 * before and after and the time per sample. With --plot FILE it also
 * writes an SVG plot: roll, pitch and yaw against time, raw and smoothed,
 * the jitter, and the bounded correction against its bound. It writes no
 * file unless asked to.
 *
 * Jitter of a sequence q_k at times t_k is the angle between q_k and the
 * geodesic interpolation of its neighbours at t_k,
 *   j_k = d(q_k, slerp(q_{k-1}, q_{k+1}, (t_k - t_{k-1}) / (t_{k+1} - t_{k-1}))),
 * the rotational analogue of a second difference: it is zero on any
 * constant-rate rotation and grows with shake. It is not measured where
 * t_{k-1} .. t_{k+1} spans a gap (the neighbours are then not a sampling
 * step apart).
 *
 * usage: stabilize [--in FILE] [--format tum|euroc|csv] [--duplicates P] [--plot SVG]
 *                  [--window SECONDS] [--kernel triweight|gaussian|box]
 *                  [--max-gap SECONDS|inf] [--tau SECONDS]
 *                  [--max-correction DEG] [--noise DEG] [--seed S] */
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
#define PI 3.14159265358979323846
#define DEG (180.0 / PI)

static const char usage[] =
    "usage: stabilize [options]\n"
    "\n"
    "Smooth a hand-held camera's orientation in time with the rotkit smoothers\n"
    "and compare them: angular jitter before/after, how far each moved the\n"
    "path, time per sample. Windows are in seconds and do not cross gaps in\n"
    "the recording. The last row bounds the correction of the quat result.\n"
    "\n"
    "  --in FILE          trajectory (default: the recorded TUM fr1/xyz ground\n"
    "                     truth, " ROT_EXAMPLE_DATA "/tum-fr1-xyz/groundtruth.txt)\n"
    "  --format FMT       tum (default) | euroc | csv\n"
    "  --duplicates P     lines with a repeated timestamp: error (default) |\n"
    "                     first | last | mean\n"
    "  --window SECONDS   full width of the time window (default 0.15)\n"
    "  --kernel K         gaussian (default, sigma = SECONDS/6) | triweight |\n"
    "                     box\n"
    "  --max-gap SECONDS  windows do not cross a longer step (default: ten times\n"
    "                     the median step); 'inf': no limit\n"
    "  --tau SECONDS      time constant of the exponential smoother (default\n"
    "                     0.02; forward and backward: zero phase)\n"
    "  --max-correction DEG\n"
    "                     the bound on the correction (default 0.4)\n"
    "  --noise DEG        add Gaussian rotation noise of DEG degrees RMS angle\n"
    "                     (default 0: the data as recorded)\n"
    "  --seed S           seed of the noise (default 1)\n"
    "  --plot SVG         write the plot to SVG (default: no plot; --out is the\n"
    "                     same option)\n"
    "  -h, --help         this text\n";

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
    return sqrt(-2.0 * log(1.0 - u)) * cos(2.0 * PI * v);
}

static double now_seconds(void)
{
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct jitter_stats { double rms, max; size_t at; } jitter_stats;

/* j[k] for the k whose neighbours are a sampling step apart (no step of
 * t[k-1] .. t[k+1] longer than max_gap); NaN elsewhere (the ends, around
 * gaps). */
static jitter_stats jitter(const double *t, const rot_quat *q, size_t n, double max_gap,
                           double *j)
{
    jitter_stats js = {0, 0, 0};
    double sum = 0;
    size_t m = 0;
    for (size_t k = 0; k < n; k++)
        j[k] = (double)NAN;
    for (size_t k = 1; k + 1 < n; k++) {
        if (t[k] - t[k - 1] > max_gap || t[k + 1] - t[k] > max_gap || !(t[k + 1] > t[k - 1]))
            continue;
        rot_quat mid;
        rot_slerp(&q[k - 1], &q[k + 1], (t[k] - t[k - 1]) / (t[k + 1] - t[k - 1]), &mid);
        double d = rot_quat_distance(&mid, &q[k]);
        j[k] = d;
        sum += d * d;
        m++;
        if (d > js.max) {
            js.max = d;
            js.at = k;
        }
    }
    js.rms = m ? sqrt(sum / (double)m) : 0;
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

/* RMS and largest angle between two sequences; d[k] the angles (may be
 * NULL). */
static double distances(const rot_quat *a, const rot_quat *b, size_t n, double *dmax, double *d)
{
    double s = 0, m = 0;
    for (size_t k = 0; k < n; k++) {
        double x = rot_quat_distance(&a[k], &b[k]);
        if (d)
            d[k] = x;
        s += x * x;
        m = fmax(m, x);
    }
    if (dmax)
        *dmax = m;
    return sqrt(s / (double)n);
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* The median of the positive steps of t (0 if none). */
static double median_step(const double *t, size_t n)
{
    double *d = n > 1 ? malloc((n - 1) * sizeof *d) : NULL;
    size_t m = 0;
    if (!d)
        return 0;
    for (size_t k = 1; k < n; k++)
        if (t[k] > t[k - 1])
            d[m++] = t[k] - t[k - 1];
    double med = 0;
    if (m) {
        qsort(d, m, sizeof *d, cmp_double);
        med = m % 2 ? d[m / 2] : 0.5 * (d[m / 2 - 1] + d[m / 2]);
    }
    free(d);
    return med;
}

typedef struct gap { double len, at; } gap;

static int cmp_gap(const void *x, const void *y)
{
    const gap *a = x, *b = y;
    return (a->len < b->len) - (a->len > b->len); /* largest first */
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

/* A finite number > 0 (or with allow_inf "inf"); -1 after a message. */
static int positive(const char *opt, const char *v, int allow_inf, double *out)
{
    char *end;
    if (allow_inf && strcmp(v, "inf") == 0) {
        *out = (double)INFINITY;
        return 0;
    }
    double x = strtod(v, &end);
    if (*end || end == v || !(x > 0) || !isfinite(x)) {
        fprintf(stderr, "%s: %s must be a positive number%s, got '%s'\n", PROG, opt,
                allow_inf ? " or 'inf'" : "", v);
        return -1;
    }
    *out = x;
    return 0;
}

enum { S_RAW, S_QUAT, S_SVD, S_KARCHER, S_EXP, S_BOUND, NSER };

int main(int argc, char **argv)
{
    const char *in = ROT_EXAMPLE_DATA "/tum-fr1-xyz/groundtruth.txt";
    const char *plot_path = NULL;
    const char *kernel = "gaussian";
    traj_format fmt = TRAJ_TUM;
    traj_dup_policy dup = TRAJ_DUP_ERROR;
    double window = 0.15, tau = 0.02, bound_deg = 0.4, max_gap = 0;
    int gap_auto = 1;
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
        } else if (opt_is(a, "--plot") || opt_is(a, "--out")) {
            if (next_arg(argc, argv, &i, &plot_path))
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
        } else if (opt_is(a, "--duplicates")) {
            if (next_arg(argc, argv, &i, &v))
                return 2;
            if (traj_dup_policy_parse(v, &dup) != 0) {
                fprintf(stderr, "%s: unknown --duplicates policy '%s' (error, first, last, mean)\n",
                        PROG, v);
                return 2;
            }
        } else if (opt_is(a, "--window")) {
            if (next_arg(argc, argv, &i, &v) || positive("--window", v, 0, &window))
                return 2;
        } else if (opt_is(a, "--tau")) {
            if (next_arg(argc, argv, &i, &v) || positive("--tau", v, 0, &tau))
                return 2;
        } else if (opt_is(a, "--max-correction")) {
            if (next_arg(argc, argv, &i, &v) || positive("--max-correction", v, 0, &bound_deg))
                return 2;
        } else if (opt_is(a, "--max-gap")) {
            if (next_arg(argc, argv, &i, &v) || positive("--max-gap", v, 1, &max_gap))
                return 2;
            gap_auto = 0;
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
    rot_timed_options topt;
    (void)rot_timed_options_init(&topt, ROT_TIMED_OPTIONS_VERSION);
    if (strcmp(kernel, "gaussian") == 0)
        topt.kernel = ROT_TIME_KERNEL_GAUSSIAN; /* sigma 0: H/3 = window/6 */
    else if (strcmp(kernel, "triweight") == 0)
        topt.kernel = ROT_TIME_KERNEL_TRIWEIGHT;
    else if (strcmp(kernel, "box") == 0)
        topt.kernel = ROT_TIME_KERNEL_BOX;
    else {
        fprintf(stderr, "%s: unknown kernel '%s' (gaussian, triweight, box)\n", PROG, kernel);
        return 2;
    }
    double H = window / 2, theta = bound_deg / DEG;

    traj_origin origin = {0};
    traj tr;
    int rc = traj_read_dup(PROG, in, fmt, 0, dup, &origin, &tr);
    if (rc != 0)
        return rc == -1 ? 2 : 1;
    size_t n = tr.n;
    printf("stabilize: %zu poses over %.1f s from %s\n", n, tr.t[n - 1] - tr.t[0], in);

    /* Input: the recorded rotations, or a noisy copy (the clean ones are
     * then the reference to measure the error against). */
    rot_quat *clean = malloc(n * sizeof *clean);
    rot_quat *sm[NSER];
    rot_quat *corr = malloc(n * sizeof *corr);
    /* per series: roll, pitch, yaw, jitter (4 n); then the two correction
     * angles and t (3 n) */
    double *series = malloc((4 * NSER + 3) * n * sizeof *series);
    int nomem = !clean || !corr || !series;
    for (int s = 0; s < NSER; s++)
        nomem |= !(sm[s] = malloc(n * sizeof *sm[s]));
    if (nomem) {
        fprintf(stderr, "%s: out of memory\n", PROG);
        return 1;
    }
    rot_quat *raw = sm[S_RAW];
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

    /* Gaps: steps longer than max_gap (by default ten times the median
     * step), all of them, largest first. Windows and the exponential
     * filter do not cross them. */
    double med = median_step(tr.t, n);
    if (gap_auto)
        max_gap = med > 0 ? 10 * med : (double)INFINITY;
    double list_gap = isfinite(max_gap) ? max_gap : 10 * med;
    gap *gaps = malloc(n * sizeof *gaps);
    double *gap_t = malloc(n * sizeof *gap_t);
    size_t ngaps = 0;
    if (!gaps || !gap_t)
        return 1;
    for (size_t k = 1; k < n; k++)
        if (tr.t[k] - tr.t[k - 1] > list_gap && list_gap > 0) {
            gaps[ngaps].len = tr.t[k] - tr.t[k - 1];
            gaps[ngaps].at = tr.t[k - 1] - tr.t[0];
            gap_t[ngaps] = 0.5 * (tr.t[k] + tr.t[k - 1]) - tr.t[0];
            ngaps++;
        }
    qsort(gaps, ngaps, sizeof *gaps, cmp_gap);
    const char *rule = gap_auto || !isfinite(max_gap) ? "ten times the median step" : "--max-gap";
    if (ngaps == 0)
        printf("gaps: none (no step longer than %.3g s, %s)\n", list_gap, rule);
    else
        printf("gaps: %zu step%s longer than %.3g s (%s)%s; %s:\n", ngaps, ngaps == 1 ? "" : "s",
               list_gap, rule, ngaps > 1 ? ", largest first" : "",
               !isfinite(max_gap) ? "--max-gap inf: windows cross them"
               : ngaps == 1       ? "no window crosses it"
                                  : "no window crosses them");
    for (size_t g = 0; g < ngaps; g++)
        printf("  %8.0f ms at t = %.2f s\n", 1e3 * gaps[g].len, gaps[g].at);
    topt.max_gap = max_gap;
    rot_exp_options eopt;
    (void)rot_exp_options_init(&eopt, ROT_EXP_OPTIONS_VERSION);
    eopt.max_gap = max_gap;
    printf("window: %.3g s (%s kernel%s), about %.0f samples; exp: tau %.3g s, zero phase;\n"
           "bound: %.3g deg on the quat result, blending over %.3g s\n\n",
           window, kernel, strcmp(kernel, "gaussian") == 0 ? ", sigma = window/6" : "",
           med > 0 ? window / med : 1.0, tau, bound_deg, H);

    static const char *const names[NSER] = {"raw", "quat", "svd", "karcher", "exp", "bounded"};
    static const rot_smooth_method methods[3] = {ROT_SMOOTH_QUAT, ROT_SMOOTH_SVD,
                                                 ROT_SMOOTH_KARCHER};
    double *jit[NSER];
    for (int s = 0; s < NSER; s++)
        jit[s] = series + (4 * (size_t)s + 3) * n;
    double *ang_bound = series + 4 * NSER * n, *ang_free = ang_bound + n, *t = ang_free + n;
    int noisy = noise_deg > 0;
    /* columns: method, jitter RMS, jitter max, moved RMS, moved max, [err
     * vs clean], ns/sample */
    printf("%-8s %11s %11s %10s %10s%s %10s\n", "method", "jitter RMS", "jitter max", "moved RMS",
           "moved max", noisy ? "  err vs clean" : "", "ns/sample");
    printf("%-8s %11s %11s %10s %10s%s\n", "", "(deg)", "(deg)", "(deg)", "(deg)",
           noisy ? "     RMS (deg)" : "");
    jitter_stats before = jitter(tr.t, raw, n, max_gap, jit[S_RAW]);
    printf("%-8s %11.5f %11.5f %10s %10s", "raw", before.rms * DEG, before.max * DEG, "-", "-");
    if (noisy)
        printf(" %13.5f", distances(raw, clean, n, NULL, NULL) * DEG);
    printf(" %10s\n", "-");
    int ok[NSER] = {1, 0, 0, 0, 0, 0};
    double ns_quat = 0;
    rot_stabilize_info binfo = {0, 0, 0};
    for (int s = S_QUAT; s < NSER; s++) {
        /* time: repeat until at least 0.1 s has passed (one run for long
         * inputs) */
        rot_smooth_info info = {0, 0};
        rot_status st;
        double t0 = now_seconds(), t1;
        int reps = 0;
        do {
            if (s <= S_KARCHER)
                st = rot_smooth_timed(methods[s - S_QUAT], tr.t, raw, n, H, &topt, sm[s], &info);
            else if (s == S_EXP)
                st = rot_smooth_exp(tr.t, raw, n, tau, &eopt, sm[s]);
            else
                st = ok[S_QUAT] ? rot_stabilize_bound(tr.t, raw, sm[S_QUAT], n, theta, H, sm[s],
                                                      corr, &binfo)
                                : ROT_EINVAL;
            reps++;
            t1 = now_seconds();
        } while (st == ROT_OK && t1 - t0 < 0.1);
        if (st != ROT_OK) {
            if (s <= S_KARCHER)
                printf("%-8s refused at sample %zu: %s\n", names[s], info.index, rot_strerror(st));
            else
                printf("%-8s refused: %s\n", names[s], rot_strerror(st));
            continue;
        }
        ok[s] = 1;
        double ns = (t1 - t0) / reps / (double)n * 1e9;
        if (s == S_QUAT)
            ns_quat = ns;
        if (s == S_BOUND)
            ns += ns_quat; /* the quat smoothing, then the bound */
        jitter_stats after = jitter(tr.t, sm[s], n, max_gap, jit[s]);
        double dmax;
        double drms = distances(raw, sm[s], n, &dmax, s == S_BOUND ? ang_bound : s == S_QUAT ? ang_free : NULL);
        printf("%-8s %11.5f %11.5f %10.5f %10.5f", names[s], after.rms * DEG, after.max * DEG,
               drms * DEG, dmax * DEG);
        if (noisy)
            printf(" %13.5f", distances(sm[s], clean, n, NULL, NULL) * DEG);
        printf(" %10.1f\n", ns);
    }
    if (ok[S_QUAT] && ok[S_SVD] && ok[S_KARCHER]) {
        double dq = 0, ds = 0;
        for (size_t k = 0; k < n; k++) {
            dq = fmax(dq, rot_quat_distance(&sm[S_QUAT][k], &sm[S_KARCHER][k]));
            ds = fmax(ds, rot_quat_distance(&sm[S_SVD][k], &sm[S_KARCHER][k]));
        }
        printf("largest difference from the karcher result: quat %.2g deg, svd %.2g deg\n",
               dq * DEG, ds * DEG);
    }
    if (ok[S_BOUND])
        printf("bounded: the largest correction is %.4g deg (bound %.3g) at t = %.2f s; the "
               "bound holds back %zu of %zu samples\n",
               binfo.max_correction * DEG, bound_deg, tr.t[binfo.index] - tr.t[0], binfo.n_limited,
               n);
    printf("\njitter: angle between each orientation and the slerp of its two neighbours\n"
           "(not measured across gaps); moved: how far smoothing moved the orientations\n"
           "from the input; bounded: the quat result held within the bound of the input.\n");

    int status = 0;
    if (!plot_path)
        printf("\n(--plot FILE.svg writes a plot of the paths, the jitter and the correction)\n");
    else {
        /* The plot: roll, pitch, yaw relative to the first raw pose, the
         * jitter, the correction against its bound, and a half-second zoom
         * on the sharpest raw shake. */
        for (size_t k = 0; k < n; k++) {
            t[k] = tr.t[k] - tr.t[0];
            ang_bound[k] *= DEG;
            ang_free[k] *= DEG;
        }
        double *rpy[NSER][3];
        for (int s = 0; s < NSER; s++) {
            for (int c = 0; c < 3; c++)
                rpy[s][c] = series + (4 * (size_t)s + (size_t)c) * n;
            if (ok[s]) {
                rpy_relative(&raw[0], sm[s], n, rpy[s][0], rpy[s][1], rpy[s][2]);
                for (size_t k = 0; k < n; k++)
                    jit[s][k] *= DEG;
            }
        }
        size_t kmax = before.at > 0 ? before.at : n / 2;
        int zc = 0;
        double zbest = -1;
        for (int c = 0; c < 3 && n >= 3 && kmax + 1 < n; c++) {
            const double *v = rpy[S_RAW][c];
            double d2 = fabs(v[kmax + 1] - 2 * v[kmax] + v[kmax - 1]);
            if (d2 > zbest) {
                zbest = d2;
                zc = c;
            }
        }
        static const char *const colors[NSER] = {"#b0b0b0", "#1f77b4", "#d62728",
                                                 "#2ca02c", "#ff7f0e", "#9467bd"};
        static const char *const axes[4] = {"roll (deg)", "pitch (deg)", "yaw (deg)",
                                            "jitter (deg)"};
        static const char *const zoom_axes[3] = {"roll, zoom (deg)", "pitch, zoom (deg)",
                                                 "yaw, zoom (deg)"};
        enum { NPANEL = 6, P_CORR = 4, P_ZOOM = 5 };
        svg_series ser[NPANEL][NSER];
        svg_panel panels[NPANEL];
        double bx[2] = {t[0], t[n - 1]}, by[2] = {bound_deg, bound_deg};
        for (int c = 0; c < NPANEL; c++) {
            size_t ns = 0;
            if (c == P_CORR) {
                if (ok[S_QUAT])
                    ser[c][ns++] = (svg_series){"quat, unbounded", colors[S_QUAT], t, ang_free, n,
                                                1.0, 0};
                if (ok[S_BOUND])
                    ser[c][ns++] = (svg_series){"bounded", colors[S_BOUND], t, ang_bound, n,
                                                1.4, 0};
                ser[c][ns++] = (svg_series){"bound", "#000000", bx, by, 2, 1.0, 1};
            } else {
                /* drawn in this order: the dashed karcher on top lets quat
                 * and svd (the same to 1e-4 deg) show through */
                static const int order[NSER] = {S_RAW, S_BOUND, S_EXP, S_QUAT, S_SVD, S_KARCHER};
                for (int o = 0; o < NSER; o++) {
                    int s = order[o];
                    if (!ok[s])
                        continue;
                    const double *y = c < 3 ? rpy[s][c] : c == 3 ? jit[s] : rpy[s][zc];
                    ser[c][ns++] = (svg_series){names[s], colors[s], t, y, n,
                                                s == S_RAW ? 1.8 : 1.3, s == S_KARCHER};
                }
            }
            const char *yl = c < 4 ? axes[c] : c == P_CORR ? "correction (deg)" : zoom_axes[zc];
            panels[c] = (svg_panel){yl, ser[c], ns, gap_t, ngaps, 0, 0};
            if (c == P_ZOOM) {
                panels[c].xmin = fmax(t[0], t[kmax] - 0.25);
                panels[c].xmax = fmin(t[n - 1], t[kmax] + 0.25);
            }
        }
        char title[256];
        snprintf(title, sizeof title,
                 "Camera orientation, raw and smoothed (%.3g s %s window, exp tau %.3g s, "
                 "bound %.3g deg)%s",
                 window, kernel, tau, bound_deg, noise_deg > 0 ? ", with added noise" : "");
        svg_plot plot = {title, "time (s); dotted lines: gaps (no window crosses them, no jitter is measured across them)", panels,
                         n >= 3 ? NPANEL : NPANEL - 1, 960, 150, 0, 0};
        outfile of;
        if (outfile_open(&of, PROG, plot_path) != 0) {
            status = 1;
        } else {
            svg_write_labelled(of.f, &plot, "gap");
            if (outfile_commit(&of) != 0)
                status = 1;
        }
        if (status == 0)
            printf("\nwrote the plot to %s\n", plot_path);
    }
    free(gaps);
    free(gap_t);
    free(series);
    free(clean);
    free(corr);
    for (int s = 0; s < NSER; s++)
        free(sm[s]);
    traj_free(&tr);
    return status;
}
