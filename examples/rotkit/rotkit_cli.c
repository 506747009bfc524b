/* rotkit_cli.c -- the `rotkit` command: resample, smooth and average
 * trajectories (TUM, EuRoC CSV, plain CSV) with the rotkit library.
 *
 *   rotkit resample --method KIND (--at FILE | --rate HZ) [-o OUT] IN
 *   rotkit smooth   (--width N | --window S | --method exp --tau S) [options] IN
 *   rotkit mean     --method karcher|quat|svd|median [-o OUT] IN
 *   rotkit fit      --dt S [--lambda L] [--robust huber|cauchy --scale DEG]
 *                   [--rate HZ | --at FILE] [--omega] [-o OUT] IN
 *
 * Exit status: 0 success; 1 I/O error or the library refused the data (the
 * message says why); 2 usage error or malformed input (the message names the
 * file and line). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "outfile.h"
#include "rotkit.h"
#include "trajio.h"

#define PROG "rotkit"


/* ---- help texts (also the CLI reference in the README) ------------------ */

static const char usage_main[] =
    "usage: rotkit <command> [options] IN\n"
    "\n"
    "Interpolate, smooth and average rotation trajectories.\n"
    "\n"
    "commands:\n"
    "  resample   evaluate a curve through the poses at new times\n"
    "  smooth     smooth the poses with a sliding window\n"
    "  mean       print the mean pose\n"
    "  fit        fit a smooth B-spline to the rotations and resample it\n"
    "  help CMD   the options of CMD (same as: rotkit CMD --help)\n"
    "\n"
    "IN is a trajectory file, '-' for standard input. Formats (--format):\n"
    "  tum    'timestamp tx ty tz qx qy qz qw', whitespace separated (default;\n"
    "         further columns ignored)\n"
    "  euroc  '#timestamp [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, ...' (EuRoC\n"
    "         ground truth; further columns ignored)\n"
    "  csv    't,qx,qy,qz,qw'; a header line names the columns in any order\n"
    "         (t|time|timestamp, qx qy qz qw, optionally x y z|tx ty tz|p_x p_y p_z)\n"
    "Lines starting with '#' are comments. Quaternions are normalised; q and\n"
    "-q are the same rotation.\n"
    "\n"
    "Exit status: 0 ok; 1 I/O error or the data were refused by the library;\n"
    "2 usage error or malformed input (the message names FILE:LINE).\n";

static const char usage_resample[] =
    "usage: rotkit resample [--method KIND] (--at FILE | --rate HZ) [options] IN\n"
    "\n"
    "Evaluate a rotation curve through the poses of IN at new times. Positions\n"
    "are interpolated separately (decoupled): linearly for slerp, held for step,\n"
    "by a natural cubic spline for the other kinds.\n"
    "\n"
    "  --method KIND      slerp | bezier | squad | spline | spline-recursive |\n"
    "                     step (default spline: Park-Ravani C2 spline; bezier\n"
    "                     and squad are C1, slerp C0; step holds each pose\n"
    "                     until the next; spline-recursive is the paper's\n"
    "                     unstable recursion, for a few keys only)\n"
    "  --at FILE          evaluate at the timestamps in the first column of FILE\n"
    "                     (e.g. a ground-truth file as it is; '-' for stdin), in\n"
    "                     the file's order (repeated and unsorted times are fine)\n"
    "  --rate HZ          evaluate at t0, t0 + 1/HZ, ... up to the last key (exact\n"
    "                     decimal times when 1/HZ is a whole number of ns)\n"
    "  --outside POLICY   times of --at outside the key range: drop (default;\n"
    "                     a note says how many), clamp (hold the end pose), or\n"
    "                     error (exit 2); no time inside at all is an error\n"
    "  --max-gap S        invent no samples inside a key step longer than S\n"
    "                     seconds (they are dropped, with a note); 'inf' fills\n"
    "                     every gap; default: ten times the median key spacing\n"
    "  --duplicates P     key lines with a repeated timestamp: error (default) |\n"
    "                     first | last | mean (the average pose)\n"
    "  --force            write more than 10^8 samples\n"
    "  --omega            append body angular velocity columns wx wy wz (rad/s)\n"
    "  --end END          natural (default) | periodic (closed loop: the last\n"
    "                     pose must equal the first, rotation and position)\n"
    "  --tangent RULE     bezier/squad tangents: catmull-rom (default, C1 for\n"
    "                     any knot spacing) | shoemake (C1 only for uniform knots)\n"
    "  --format FMT       input format: tum (default) | euroc | csv\n"
    "  --at-format FMT    format of the --at file (default: --format); seconds\n"
    "                     and nanoseconds mix: times are converted exactly\n"
    "  --out-format FMT   output format (default: the input format)\n"
    "  --precision N      print numbers with N significant digits (default:\n"
    "                     the fewest digits that read back exactly)\n"
    "  -o OUT             write OUT (a regular file is replaced only if the run\n"
    "                     succeeds; a device, FIFO or /dev/stdout is written\n"
    "                     directly); default standard output\n"
    "  -h, --help         this text\n";

static const char usage_fit[] =
    "usage: rotkit fit --dt SECONDS [--lambda L] [--position-lambda L]\n"
    "                  [--robust huber|cauchy --scale DEG [--position-scale D]]\n"
    "                  [--rate HZ | --at FILE] [options] IN\n"
    "\n"
    "Fit a pose B-spline (split: a cumulative cubic B-spline on SO(3) for the\n"
    "rotations and a cubic B-spline in R3 for the positions, uniform knots\n"
    "every --dt seconds) to the poses of IN by least squares, and write it at\n"
    "new times. It smooths as well as interpolates, rotations and positions\n"
    "alike: noise shorter than about dt is averaged out, and gaps in the data\n"
    "are bridged by the smoothness terms. Rotations and positions are fitted\n"
    "separately (an outlier in one does not discount the other).\n"
    "The fit's RMS residual angle and position residual are printed on\n"
    "standard error.\n"
    "\n"
    "  --dt S             knot spacing in seconds (> 0; e.g. 5 sample spacings)\n"
    "  --lambda L         weight of the smoothness term L * integral |alpha|^2 dt\n"
    "                     (alpha in rad/s^2; default 0: least squares only, which\n"
    "                     fails on a gap longer than about 3 dt)\n"
    "  --position-lambda L  weight of L * integral |p''|^2 dt against the squared\n"
    "                     position residuals (positions in the input's length\n"
    "                     unit); default: the --lambda value\n"
    "  --robust LOSS      huber | cauchy: a robust loss for outliers; needs --scale\n"
    "  --scale DEG        the robust loss's scale for rotations, in degrees (> 0)\n"
    "  --position-scale D the robust loss's scale for positions, in the input's\n"
    "                     length unit (> 0); default: the --scale angle in\n"
    "                     radians read as a length (1 deg -> 0.01745)\n"
    "  --at FILE          write at the timestamps in the first column of FILE\n"
    "                     ('-' for stdin), in the file's order; times outside the\n"
    "                     input's time range are dropped (with a note)\n"
    "  --rate HZ          write at t0, t0 + 1/HZ, ... up to the last input time\n"
    "                     (at most one of --at and --rate; with neither, write at\n"
    "                     the input's own timestamps, one row per distinct time\n"
    "                     kept by --duplicates, with their text: the smoothed\n"
    "                     trajectory at the sample times)\n"
    "  --omega            append body angular velocity columns wx wy wz (rad/s),\n"
    "                     the spline's own (analytic) rate\n"
    "  --duplicates P     input lines with a repeated timestamp: error (default) |\n"
    "                     first | last | mean\n"
    "  --format FMT       input format: tum (default) | euroc | csv\n"
    "  --at-format FMT    format of the --at file (default: --format)\n"
    "  --out-format FMT   output format (default: the input format)\n"
    "  --precision N      print numbers with N significant digits\n"
    "  -o OUT             write OUT (a regular file is replaced only if the run\n"
    "                     succeeds); default standard output\n"
    "  -h, --help         this text\n"
    "\n"
    "Exit status: 0 ok; 1 I/O error or the fit failed (e.g. a gap that --lambda 0\n"
    "cannot bridge); 2 usage error or malformed input.\n";

static const char usage_smooth[] =
    "usage: rotkit smooth (--width N | --window SECONDS | --method exp --tau SECONDS)\n"
    "                     [options] IN\n"
    "\n"
    "Smooth the rotations of IN, and the positions with the same weights (with\n"
    "--window: a weighted local linear fit, no lag at gaps and ends). The\n"
    "output has the timestamps of the input. A window is centred on each sample,\n"
    "truncated (and its weights renormalised) at the ends of the data and at\n"
    "gaps: no window, and no exponential filter, crosses a step between two\n"
    "samples longer than --max-gap.\n"
    "\n"
    "  --method M         quat (default: sign-aligned quaternion average) |\n"
    "                     svd (chordal mean via SVD) | karcher (geodesic mean) |\n"
    "                     exp (exponential smoothing with time constant --tau)\n"
    "  --width N          window of N samples, odd, >= 1\n"
    "  --window SECONDS   window of SECONDS in time (full width: the samples\n"
    "                     within SECONDS/2 of each sample, each weighted at its\n"
    "                     actual time offset, so uneven sampling is weighted\n"
    "                     correctly); seconds for every format (EuRoC\n"
    "                     nanoseconds are converted)\n"
    "  --kernel K         with --width: box (default) | binomial | gaussian;\n"
    "                     with --window: triweight (default: (1-(d/H)^2)^3,\n"
    "                     H = SECONDS/2) | gaussian | box\n"
    "  --sigma S          gaussian standard deviation: in SAMPLES with --width\n"
    "                     (default N/6), in SECONDS with --window (default\n"
    "                     SECONDS/6)\n"
    "  --tau SECONDS      time constant of --method exp (per-sample factor\n"
    "                     1 - exp(-dt/tau) for the actual step dt)\n"
    "  --causal           --method exp forward in time only (the live filter;\n"
    "                     lags by about tau); default forward then backward\n"
    "                     (zero phase)\n"
    "  --max-gap SECONDS  no window crosses a step longer than this; 'inf' for\n"
    "                     no limit. Default ('auto'): ten times the median step\n"
    "                     of the first 4096 samples (a note on stderr says when\n"
    "                     it splits the data)\n"
    "  --duplicates P     lines with a repeated timestamp: error (default) |\n"
    "                     first | last | mean (the average pose)\n"
    "  --max-correction DEG\n"
    "                     keep every output rotation within DEG degrees of the\n"
    "                     input's, blending toward the input where the bound is\n"
    "                     active (over the window's half-width, tau, or for\n"
    "                     --width (N-1)/2 median steps); the largest correction\n"
    "                     is reported on stderr. Positions stay smoothed\n"
    "  --correction       write the correction of each sample instead of the\n"
    "                     smoothed pose: the smoothed pose in the raw camera's\n"
    "                     frame, raw^-1 * smoothed (rotation: the correction\n"
    "                     rotation, canonical sign w >= 0; position:\n"
    "                     R_raw^T (p_smoothed - p_raw), the smoothed position\n"
    "                     in the raw camera's axes)\n"
    "  --format FMT       input format: tum (default) | euroc | csv\n"
    "  --out-format FMT   output format (default: the input format)\n"
    "  --precision N      significant digits (default: shortest exact)\n"
    "  -o OUT             write OUT (replaced only if the run succeeds)\n"
    "  -h, --help         this text\n"
    "\n"
    "Memory: --width and --window stream (memory grows with the most samples\n"
    "in one window, not with the length of IN); --method exp and\n"
    "--max-correction read the whole of IN first (about 200 bytes a line).\n";

static const char usage_mean[] =
    "usage: rotkit mean [--method M] [options] IN\n"
    "\n"
    "Print the mean pose of IN as one line of the output format: the mean\n"
    "rotation, the mean position, and the mean timestamp.\n"
    "\n"
    "  --method M         karcher (default: geodesic L2 mean) | quat | svd |\n"
    "                     median (geodesic L1 mean, robust to outliers)\n"
    "  --format FMT       input format: tum (default) | euroc | csv\n"
    "  --out-format FMT   output format (default: the input format)\n"
    "  --precision N      significant digits (default: shortest exact)\n"
    "  -o OUT             write OUT (replaced only if the run succeeds)\n"
    "  -h, --help         this text\n"
    "\n"
    "Memory: quat and svd stream in constant memory (quat reads IN a second\n"
    "time when the rotations are not all within 90 degrees of the first one:\n"
    "IN must then be a file, not a pipe); karcher and median read the whole\n"
    "of IN (about 100 bytes a line). The karcher and median means need the\n"
    "rotations within 90 degrees of their mean; quat and svd (the chordal\n"
    "mean) are defined for any spread that has a unique answer.\n";

/* ---- argument parsing ---------------------------------------------------- */

typedef struct args {
    const char *cmd;
    const char *in;
    const char *out;
    const char *method;
    const char *at;
    const char *rate;
    const char *outside;
    const char *end;
    const char *tangent;
    const char *width;
    const char *kernel;
    const char *sigma;
    const char *precision;
    const char *duplicates;
    const char *max_gap;
    const char *window;
    const char *tau;
    const char *max_correction;
    const char *dt;
    const char *lambda;
    const char *robust;
    const char *scale;
    const char *position_lambda;
    const char *position_scale;
    int omega;
    int force;
    int correction;
    int causal;
    traj_format fmt, out_fmt, at_fmt;
    int have_out_fmt, have_at_fmt;
} args;

/* One line: the mistake, and where to read about it. */
static int usage_error(const char *cmd, const char *fmt, const char *what)
{
    fprintf(stderr, "%s%s%s: ", PROG, cmd ? " " : "", cmd ? cmd : "");
    fprintf(stderr, fmt, what);
    fprintf(stderr, " (see: rotkit %s%s--help)\n", cmd ? cmd : "", cmd ? " " : "");
    return TRAJ_EXIT_INPUT;
}

/* Options each command accepts ("o" is -o). */
static int accepts(const char *cmd, const char *opt)
{
    static const char *const common[] = {"format", "out-format", "precision", "o", "method", NULL};
    static const char *const resample[] = {"at",      "rate",       "outside",
                                           "omega",   "end",        "tangent",
                                           "at-format", "duplicates", "max-gap",
                                           "force",   NULL};
    static const char *const smooth[] = {"width", "kernel", "sigma", "duplicates", "max-gap",
                                         "window", "tau", "causal", "max-correction",
                                         "correction",
                                         NULL};
    static const char *const fit[] = {"dt", "lambda", "robust", "scale", "at", "rate",
                                      "omega", "at-format", "duplicates", "position-lambda",
                                      "position-scale", NULL};
    for (int i = 0; common[i]; i++)
        if (strcmp(opt, common[i]) == 0)
            return 1;
    const char *const *list = strcmp(cmd, "resample") == 0 ? resample
                              : strcmp(cmd, "smooth") == 0 ? smooth
                              : strcmp(cmd, "fit") == 0    ? fit
                                                           : NULL;
    for (int i = 0; list && list[i]; i++)
        if (strcmp(opt, list[i]) == 0)
            return 1;
    return 0;
}

/* 0: parsed; 1: --help printed; else an exit status. */
static int parse_args(int argc, char **argv, const char *help, args *a)
{
    for (int i = 2; i < argc; i++) {
        const char *arg = argv[i];
        if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) {
            fputs(help, stdout);
            return 1;
        }
        if (strcmp(arg, "-") == 0 || arg[0] != '-') {
            if (a->in)
                return usage_error(a->cmd, "one input file expected, got also '%s'", arg);
            a->in = arg;
            continue;
        }
        if (strcmp(arg, "--") == 0) {
            if (i + 1 < argc && !a->in)
                a->in = argv[++i];
            if (i + 1 < argc)
                return usage_error(a->cmd, "one input file expected, got also '%s'", argv[i + 1]);
            continue;
        }
        char name[32];
        const char *val = NULL;
        if (strcmp(arg, "-o") == 0) {
            strcpy(name, "o");
        } else if (strncmp(arg, "--", 2) == 0) {
            const char *eq = strchr(arg, '=');
            size_t len = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
            if (len >= sizeof name)
                return usage_error(a->cmd, "unknown option '%s'", arg);
            memcpy(name, arg + 2, len);
            name[len] = '\0';
            if (eq)
                val = eq + 1;
        } else {
            return usage_error(a->cmd, "unknown option '%s'", arg);
        }
        if (!accepts(a->cmd, name))
            return usage_error(a->cmd, "unknown option '%s'", arg);
        /* options without a value */
        int *flag = strcmp(name, "omega") == 0        ? &a->omega
                    : strcmp(name, "force") == 0      ? &a->force
                    : strcmp(name, "correction") == 0 ? &a->correction
                    : strcmp(name, "causal") == 0     ? &a->causal
                                                      : NULL;
        if (flag) {
            if (val)
                return usage_error(a->cmd, "--%s takes no value", name);
            *flag = 1;
            continue;
        }
        if (!val) {
            if (i + 1 >= argc)
                return usage_error(a->cmd, "option '%s' needs a value", arg);
            val = argv[++i];
        }
        if (strcmp(name, "o") == 0)
            a->out = val;
        else if (strcmp(name, "method") == 0)
            a->method = val;
        else if (strcmp(name, "at") == 0)
            a->at = val;
        else if (strcmp(name, "rate") == 0)
            a->rate = val;
        else if (strcmp(name, "outside") == 0)
            a->outside = val;
        else if (strcmp(name, "end") == 0)
            a->end = val;
        else if (strcmp(name, "tangent") == 0)
            a->tangent = val;
        else if (strcmp(name, "width") == 0)
            a->width = val;
        else if (strcmp(name, "kernel") == 0)
            a->kernel = val;
        else if (strcmp(name, "sigma") == 0)
            a->sigma = val;
        else if (strcmp(name, "precision") == 0)
            a->precision = val;
        else if (strcmp(name, "duplicates") == 0)
            a->duplicates = val;
        else if (strcmp(name, "max-gap") == 0)
            a->max_gap = val;
        else if (strcmp(name, "window") == 0)
            a->window = val;
        else if (strcmp(name, "tau") == 0)
            a->tau = val;
        else if (strcmp(name, "max-correction") == 0)
            a->max_correction = val;
        else if (strcmp(name, "dt") == 0)
            a->dt = val;
        else if (strcmp(name, "lambda") == 0)
            a->lambda = val;
        else if (strcmp(name, "robust") == 0)
            a->robust = val;
        else if (strcmp(name, "scale") == 0)
            a->scale = val;
        else if (strcmp(name, "position-lambda") == 0)
            a->position_lambda = val;
        else if (strcmp(name, "position-scale") == 0)
            a->position_scale = val;
        else {
            traj_format f;
            if (traj_format_parse(val, &f) != 0)
                return usage_error(a->cmd, "unknown format '%s' (tum, euroc or csv)", val);
            if (strcmp(name, "format") == 0)
                a->fmt = f;
            else if (strcmp(name, "out-format") == 0) {
                a->out_fmt = f;
                a->have_out_fmt = 1;
            } else {
                a->at_fmt = f;
                a->have_at_fmt = 1;
            }
        }
    }
    if (!a->in)
        return usage_error(a->cmd, "no input file (use '-' for standard input)%s", "");
    if (!a->have_out_fmt)
        a->out_fmt = a->fmt;
    if (!a->have_at_fmt)
        a->at_fmt = a->fmt;
    return 0;
}

/* The number parsers print nothing: the caller prints the one message
 * (what the option needs, and what it got). */
static int parse_double_arg(const char *cmd, const char *opt, const char *s, double *out)
{
    (void)cmd;
    (void)opt;
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(x))
        return -1;
    *out = x;
    return 0;
}

static int parse_size_arg(const char *cmd, const char *opt, const char *s, size_t *out)
{
    (void)cmd;
    (void)opt;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if (end == s || *end != '\0' || errno != 0 || s[0] == '-' || v > SIZE_MAX / 64)
        return -1;
    *out = (size_t)v;
    return 0;
}

static int parse_precision(const args *a, int *out)
{
    *out = 0;
    if (!a->precision)
        return 0;
    size_t p;
    if (parse_size_arg(a->cmd, "--precision", a->precision, &p) != 0 || p < 1 || p > 17) {
        usage_error(a->cmd, "--precision must be an integer 1..17, got '%s'", a->precision);
        return -1;
    }
    *out = (int)p;
    return 0;
}

static int lib_error(const char *cmd, const char *what, rot_status st)
{
    fprintf(stderr, "%s %s: %s: %s\n", PROG, cmd, what, rot_strerror(st));
    return TRAJ_EXIT_FAIL;
}

/* --duplicates (key files of resample and smooth): 0, or the exit status
 * after the message. */
static int parse_duplicates(const args *a, traj_dup_policy *out)
{
    *out = TRAJ_DUP_ERROR;
    if (a->duplicates && traj_dup_policy_parse(a->duplicates, out) != 0)
        return usage_error(a->cmd, "unknown --duplicates policy '%s' (error, first, last, mean)",
                           a->duplicates);
    return 0;
}

/* --max-gap SECONDS | inf | auto: 0, or the exit status after the
 * message. *automatic: not given or "auto" (then *out is unset: the caller
 * computes traj_auto_max_gap of its times). */
static int parse_max_gap(const args *a, double *out, int *automatic)
{
    *automatic = !a->max_gap || strcmp(a->max_gap, "auto") == 0;
    if (*automatic)
        return 0;
    if (strcmp(a->max_gap, "inf") == 0 || strcmp(a->max_gap, "infinity") == 0) {
        *out = (double)INFINITY;
        return 0;
    }
    double g;
    if (parse_double_arg(a->cmd, "--max-gap", a->max_gap, &g) != 0 || !(g > 0))
        return usage_error(a->cmd, "--max-gap must be a positive number of seconds, 'inf' or "
                                   "'auto', got '%s'", a->max_gap);
    *out = g;
    return 0;
}

/* The exit status for a traj_read failure (-1 bad input, -2 I/O). */
static int read_status(int rc) { return rc == -1 ? TRAJ_EXIT_INPUT : TRAJ_EXIT_FAIL; }

/* A progress line on stderr, rewritten in place (\r), when stderr is a
 * terminal and the job has run for more than a second. */
typedef struct progress {
    int tty, shown;
    double start, last;
    const char *cmd;
} progress;

static double now_s(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0)
        return 0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress_init(progress *p, const char *cmd)
{
    memset(p, 0, sizeof *p);
    p->cmd = cmd;
    p->tty = isatty(STDERR_FILENO);
    if (p->tty)
        p->start = p->last = now_s();
}

/* done of total samples (total 0: unknown) */
static void progress_update(progress *p, size_t done, size_t total)
{
    if (!p->tty)
        return;
    double t = now_s();
    if (t - p->start < 1.0 || (p->shown && t - p->last < 0.2))
        return;
    p->last = t;
    p->shown = 1;
    if (total)
        fprintf(stderr, "\r%s %s: %zu of %zu samples (%.0f%%) ", PROG, p->cmd, done, total,
                100.0 * (double)done / (double)total);
    else
        fprintf(stderr, "\r%s %s: %zu samples ", PROG, p->cmd, done);
    fflush(stderr);
}

static void progress_end(progress *p, size_t done)
{
    if (p->shown)
        fprintf(stderr, "\r%s %s: %zu samples, %.1f s%20s\n", PROG, p->cmd, done,
                now_s() - p->start, "");
    p->shown = 0;
}

/* A count the way a person writes it: 123456, or 2e9 / 2.5e9 above 10^6. */
static void fmt_count(char *buf, size_t size, double x)
{
    if (x < 1e6) {
        snprintf(buf, size, "%.0f", x);
        return;
    }
    int e = (int)floor(log10(x));
    double m = x / pow(10.0, e);
    if (m >= 9.995) {
        m /= 10;
        e++;
    }
    snprintf(buf, size, "%.3ge%d", m, e);
}

/* ---- resample ------------------------------------------------------------ */

static int parse_kind(const char *s, rot_curve_kind *k)
{
    static const struct { const char *name; rot_curve_kind kind; } kinds[] = {
        {"slerp", ROT_CURVE_SLERP},   {"bezier", ROT_CURVE_BEZIER},
        {"squad", ROT_CURVE_SQUAD},   {"spline", ROT_CURVE_SPLINE},
        {"spline-recursive", ROT_CURVE_SPLINE_RECURSIVE}, {"step", ROT_CURVE_STEP}};
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
        if (strcmp(s, kinds[i].name) == 0) {
            *k = kinds[i].kind;
            return 0;
        }
    return -1;
}

#define CHUNK 4096

/* More samples than this are refused without --force (a rate in the wrong
 * unit would otherwise fill the disk). */
#define RESAMPLE_CAP 1e8

/* The key step containing x: i with t[i] <= x < t[i+1] (n - 1 for x at or
 * after the last key, 0 before the first). hint: the previous answer
 * (checked first: increasing runs cost O(1) each). */
static size_t key_step(const double *t, size_t n, double x, size_t hint)
{
    if (hint + 1 < n && t[hint] <= x && x < t[hint + 1])
        return hint;
    if (hint + 2 < n && t[hint + 1] <= x && x < t[hint + 2])
        return hint + 1;
    if (n < 2 || x < t[1])
        return 0;
    size_t lo = 1, hi = n; /* t[lo] <= x; answer in [lo, hi) */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (t[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* x is strictly inside a key step longer than max_gap. A time within a few
 * rounding errors of a key (the times are doubles of absolute times near
 * origin_s, e.g. 1.3e9 s, whose spacing is 2.4e-7 s) is that key, not in
 * the step: tol = 4 eps (|origin_s| + |x|). */
static int in_gap(const traj *k, double x, double max_gap, double origin_s, size_t *hint)
{
    size_t i = key_step(k->t, k->n, x, *hint);
    *hint = i;
    if (i + 1 >= k->n || !(k->t[i + 1] - k->t[i] > max_gap))
        return 0;
    double tol = 4 * DBL_EPSILON * (fabs(origin_s) + fabs(x));
    return x > k->t[i] + tol && x < k->t[i + 1] - tol;
}

/* A time as a person reads it (absolute, shortest digits). */
static void fmt_abs(char *buf, size_t size, const traj_origin *o, double rel)
{
    traj_format_double(buf, size, o->s + rel);
}

/* The time text of output row j: the token of the times file (src_times,
 * NULL when the times are not copied from a file) or of the exact --rate
 * grid (grid NULL otherwise), at source index k; NULL and *len 0 when the
 * time is to be formatted from its value. gbuf holds the grid's text. */
static const char *row_time_text(const traj *src_times, const traj_grid *grid, size_t k,
                                 char *gbuf, size_t cap, size_t *len)
{
    *len = 0;
    if (src_times) {
        const char *tok = traj_token(src_times, k);
        *len = strlen(tok);
        return tok;
    }
    if (grid) {
        int l = traj_grid_text(grid, k, gbuf, cap);
        if (l > 0) {
            *len = (size_t)l;
            return gbuf;
        }
    }
    return NULL;
}

static int cmd_resample(const args *a)
{
    rot_curve_kind kind = ROT_CURVE_SPLINE;
    if (a->method && parse_kind(a->method, &kind) != 0)
        return usage_error(a->cmd, "unknown method '%s' (slerp, bezier, squad, spline, spline-recursive, step)",
                           a->method);
    if (!!a->at == !!a->rate)
        return usage_error(a->cmd, "give exactly one of --at FILE and --rate HZ%s", "");
    double rate = 0;
    if (a->rate && (parse_double_arg(a->cmd, "--rate", a->rate, &rate) != 0 || !(rate > 0)))
        return usage_error(a->cmd, "--rate must be a positive number of samples per second, got '%s'",
                           a->rate);
    enum { OUT_DROP, OUT_CLAMP, OUT_ERROR } outside = OUT_DROP;
    if (a->outside) {
        if (strcmp(a->outside, "drop") == 0)
            outside = OUT_DROP;
        else if (strcmp(a->outside, "clamp") == 0)
            outside = OUT_CLAMP;
        else if (strcmp(a->outside, "error") == 0)
            outside = OUT_ERROR;
        else
            return usage_error(a->cmd, "unknown --outside policy '%s' (drop, clamp, error)", a->outside);
    }
    rot_curve_options opt;
    (void)rot_curve_options_init(&opt, ROT_CURVE_OPTIONS_VERSION);
    if (a->end) {
        if (strcmp(a->end, "natural") == 0)
            opt.end = ROT_CURVE_END_NATURAL;
        else if (strcmp(a->end, "periodic") == 0)
            opt.end = ROT_CURVE_END_PERIODIC;
        else
            return usage_error(a->cmd, "unknown --end '%s' (natural, periodic)", a->end);
    }
    if (a->tangent) {
        if (strcmp(a->tangent, "catmull-rom") == 0)
            opt.tangent = ROT_CURVE_TANGENT_CATMULL_ROM;
        else if (strcmp(a->tangent, "shoemake") == 0)
            opt.tangent = ROT_CURVE_TANGENT_SHOEMAKE;
        else
            return usage_error(a->cmd, "unknown --tangent '%s' (catmull-rom, shoemake)", a->tangent);
    }
    int precision;
    if (parse_precision(a, &precision) != 0)
        return TRAJ_EXIT_INPUT;
    traj_dup_policy dup;
    int rc = parse_duplicates(a, &dup);
    if (rc != 0)
        return rc;
    double max_gap = (double)INFINITY;
    int gap_auto;
    rc = parse_max_gap(a, &max_gap, &gap_auto);
    if (rc != 0)
        return rc;
    if (a->at && strcmp(a->at, "-") == 0 && strcmp(a->in, "-") == 0)
        return usage_error(a->cmd, "IN and --at cannot both be standard input%s", "");
    const char *in_name = strcmp(a->in, "-") == 0 ? "<stdin>" : a->in;
    const char *at_name = a->at && strcmp(a->at, "-") == 0 ? "<stdin>" : a->at;

    traj_origin origin = {0};
    traj keys, at;
    memset(&at, 0, sizeof at);
    rc = traj_read_dup(PROG, a->in, a->fmt, 0, dup, &origin, &keys);
    if (rc != 0)
        return read_status(rc);
    if (a->at) {
        /* query times: any order, repeats allowed, either unit (converted
         * exactly to the keys' unit by traj_time_rel) */
        rc = traj_read(PROG, a->at, a->at_fmt, TRAJ_TIMES_ONLY | TRAJ_KEEP_TOKENS, &origin, &at);
        if (rc != 0) {
            traj_free(&keys);
            return read_status(rc);
        }
    }
    double T0 = keys.t[0], T1 = keys.t[keys.n - 1];
    size_t nout = 0, ntimes = 0;
    int status = TRAJ_EXIT_OK;
    rot_pose_curve *curve = NULL;
    rot_pose *poses = NULL;
    rot_vec3 *w = NULL;
    double *tt = NULL;
    size_t *src = NULL;
    outfile of;
    memset(&of, 0, sizeof of);
    traj_grid grid;
    int exact_grid = 0;
    char b1[40], b2[40], b3[40], b4[40];
    if (gap_auto && traj_auto_max_gap(keys.t, keys.n, &max_gap) != 0) {
        fprintf(stderr, "%s resample: out of memory\n", PROG);
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    if (a->at) {
        size_t inside = 0;
        double lo = at.t[0], hi = at.t[0];
        for (size_t i = 0; i < at.n; i++) {
            double t = at.t[i];
            inside += t >= T0 && t <= T1;
            lo = t < lo ? t : lo;
            hi = t > hi ? t : hi;
        }
        if (inside == 0) {
            fmt_abs(b1, sizeof b1, &origin, lo);
            fmt_abs(b2, sizeof b2, &origin, hi);
            fmt_abs(b3, sizeof b3, &origin, T0);
            fmt_abs(b4, sizeof b4, &origin, T1);
            /* a factor of about 10^9 between the two: seconds against
             * nanoseconds */
            double ma = fabs(origin.s + 0.5 * (lo + hi)), mk = fabs(origin.s + 0.5 * (T0 + T1));
            double r = ma > 0 && mk > 0 ? fabs(log10(ma / mk)) : 0;
            const char *hint = r > 7.5 && r < 10.5
                                   ? "; they differ by a factor of about 10^9: is one file in "
                                     "nanoseconds and the other in seconds? (--format/--at-format "
                                     "euroc reads nanoseconds, tum and csv seconds)"
                                   : "";
            fprintf(stderr, "%s resample: none of the %zu times of %s (%s to %s) is inside the "
                            "key range of %s (%s to %s)%s\n",
                    PROG, at.n, at_name, b1, b2, in_name, b3, b4, hint);
            status = TRAJ_EXIT_INPUT;
            goto done;
        }
        size_t dropped = at.n - inside;
        if (dropped && outside == OUT_ERROR) {
            fprintf(stderr, "%s resample: %s: %zu of %zu times are outside the key range of %s "
                            "(--outside error)\n", PROG, at_name, dropped, at.n, in_name);
            status = TRAJ_EXIT_INPUT;
            goto done;
        }
        if (outside == OUT_DROP && dropped)
            fprintf(stderr, "%s resample: note: dropped %zu of %zu times of %s outside the "
                            "key range of %s (use --outside clamp to keep them)\n",
                    PROG, dropped, at.n, at_name, in_name);
        ntimes = at.n;
    } else {
        double nn = floor((T1 - T0) * rate * (1.0 + 1e-12)) + 1.0;
        if (traj_grid_init(&grid, &origin, a->rate) == 0 && keys.ns_last_exact) {
            exact_grid = 1;
            nn = (double)traj_grid_count(&grid, keys.ns_last);
        }
        if (nn > RESAMPLE_CAP && !a->force) {
            fmt_count(b1, sizeof b1, nn);
            fprintf(stderr, "%s resample: --rate %s on %.3g s of %s would write %s samples "
                            "(more than 1e8: --force to write them); is the rate in Hz?\n",
                    PROG, a->rate, T1 - T0, in_name, b1);
            status = TRAJ_EXIT_INPUT;
            goto done;
        }
        if (nn > 9007199254740992.0 || nn > (double)(SIZE_MAX / 2)) {
            fmt_count(b1, sizeof b1, nn);
            fprintf(stderr, "%s resample: --rate %s on %.3g s would write %s samples: too many\n",
                    PROG, a->rate, T1 - T0, b1);
            status = TRAJ_EXIT_INPUT;
            goto done;
        }
        ntimes = (size_t)nn;
    }
    /* A decoupled pose curve (rotkit's SE(3) module): the rotation follows
     * the chosen kind, the position of the body origin a linear (slerp),
     * held (step: the library's rule for STEP) or a cubic spline (the other
     * kinds: natural, or periodic with --end periodic), whatever the
     * library's default for the kind. */
    rot_pose_curve_options popt = ROT_POSE_CURVE_OPTIONS_INIT;
    popt.rotation = opt;
    popt.translation = kind == ROT_CURVE_SLERP  ? ROT_POSE_TRANSLATION_LINEAR
                       : kind == ROT_CURVE_STEP ? ROT_POSE_TRANSLATION_AUTO /* held */
                                                : ROT_POSE_TRANSLATION_SPLINE;
    rot_status st = rot_pose_curve_create_ex(kind, keys.t, keys.pose, keys.n, &popt, &curve);
    if (st != ROT_OK) {
        const char *hint = "";
        if (kind == ROT_CURVE_SPLINE_RECURSIVE && st == ROT_ERANGE)
            hint = " (the Park-Ravani recursion diverges after a few keys; use --method spline)";
        else if (opt.end == ROT_CURVE_END_PERIODIC && st == ROT_EDOM)
            hint = " (--end periodic needs the last pose equal to the first, rotation and "
                   "position)";
        fprintf(stderr, "%s resample: cannot build the %s curve through the %zu poses of %s: "
                        "%s%s\n",
                PROG, a->method ? a->method : "spline", keys.n, in_name, rot_strerror(st), hint);
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    poses = malloc(CHUNK * sizeof *poses);
    w = malloc(CHUNK * sizeof *w);
    tt = malloc(CHUNK * sizeof *tt);
    src = malloc(CHUNK * sizeof *src);
    if (!poses || !w || !tt || !src) {
        fprintf(stderr, "%s resample: out of memory\n", PROG);
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    if (outfile_open(&of, PROG, a->out) != 0) {
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    traj_writer wr;
    /* the timestamp texts: those of the --at file, or of the grid (in the
     * keys' unit) */
    traj_writer_init(&wr, of.f, a->at ? a->at_fmt : a->fmt, a->out_fmt, a->omega, precision,
                     &origin);
    traj_write_header(&wr);
    progress pg;
    progress_init(&pg, a->cmd);
    size_t in_gaps = 0, hint = 0;
    size_t k = 0;
    while (k < ntimes) {
        /* the next chunk of kept times */
        size_t m = 0;
        for (; k < ntimes && m < CHUNK; k++) {
            double t;
            if (a->at) {
                t = at.t[k];
                if (t < T0 || t > T1) {
                    if (outside == OUT_DROP)
                        continue;
                } else if (in_gap(&keys, t, max_gap, origin.s, &hint)) {
                    in_gaps++;
                    continue;
                }
            } else {
                t = (double)k / rate;
                if (t > T1 - T0)
                    t = T1 - T0; /* rounding of the last sample */
                t += T0;
                if (in_gap(&keys, t, max_gap, origin.s, &hint)) {
                    in_gaps++;
                    continue;
                }
            }
            tt[m] = t;
            src[m] = k;
            m++;
        }
        if (m == 0)
            continue;
        st = rot_pose_curve_eval_n(curve, tt, m, poses, NULL, a->omega ? w : NULL);
        if (st != ROT_OK) {
            status = lib_error(a->cmd, "curve evaluation failed", st);
            goto done;
        }
        for (size_t j = 0; j < m; j++) {
            size_t toklen;
            char gbuf[64];
            const char *tok = row_time_text(a->at ? &at : NULL, exact_grid ? &grid : NULL,
                                            src[j], gbuf, sizeof gbuf, &toklen);
            traj_write_sample(&wr, tok, toklen, tt[j], &poses[j].q, &poses[j].t, &w[j]);
        }
        nout += m;
        if (ferror(of.f))
            break; /* reported by outfile_commit */
        progress_update(&pg, k, ntimes);
    }
    progress_end(&pg, nout);
    if (in_gaps) {
        size_t ngaps = 0, big = 0;
        for (size_t i = 0; i + 1 < keys.n; i++)
            if (keys.t[i + 1] - keys.t[i] > max_gap) {
                if (ngaps == 0 || keys.t[i + 1] - keys.t[i] > keys.t[big + 1] - keys.t[big])
                    big = i;
                ngaps++;
            }
        fmt_abs(b2, sizeof b2, &origin, keys.t[big]);
        fprintf(stderr, "%s resample: note: dropped %zu of %zu times inside %zu gap%s of %s "
                        "longer than %.3g s (%s; the longest %.3g s, after t = %s); --max-gap "
                        "inf fills them\n",
                PROG, in_gaps, ntimes, ngaps, ngaps > 1 ? "s" : "", in_name, max_gap,
                gap_auto ? "the automatic --max-gap: 10 x the median key spacing"
                         : "--max-gap",
                keys.t[big + 1] - keys.t[big], b2);
    }
    if (outfile_commit(&of) != 0)
        status = TRAJ_EXIT_FAIL;
done:
    if (status != TRAJ_EXIT_OK)
        outfile_abort(&of);
    free(poses);
    free(w);
    free(tt);
    free(src);
    rot_pose_curve_free(curve);
    traj_free(&keys);
    traj_free(&at);
    return status;
}

/* ---- smooth ---------------------------------------------------------------- */

static int parse_smooth_method(const char *s, rot_smooth_method *m)
{
    if (strcmp(s, "quat") == 0)
        *m = ROT_SMOOTH_QUAT;
    else if (strcmp(s, "svd") == 0)
        *m = ROT_SMOOTH_SVD;
    else if (strcmp(s, "karcher") == 0)
        *m = ROT_SMOOTH_KARCHER;
    else
        return -1;
    return 0;
}

/* A finite number > 0 (quiet, as the parsers above: the caller prints the
 * one error line). */
static int sm_positive(const char *s, double *out)
{
    double x;
    if (parse_double_arg(NULL, NULL, s, &x) != 0 || !(x > 0))
        return -1;
    *out = x;
    return 0;
}

/* An odd integer >= 1 (quiet). */
static int sm_odd_width(const char *s, size_t *out)
{
    size_t v;
    if (parse_size_arg(NULL, NULL, s, &v) != 0 || v % 2 == 0)
        return -1;
    *out = v;
    return 0;
}

#define TOKMAX 80
/* Samples read before smoothing starts: the automatic --max-gap (ten times
 * their median step) and the first ring size of the timed smoother come
 * from them. */
#define SM_READAHEAD 4096
/* The most samples one --window may hold (the ring of the timed smoother
 * doubles up to this as the data need it). */
#define SM_MAXCAP ((size_t)1 << 24)

/* Input samples lo .. hi-1 (absolute indices), sample i in slot i % cap:
 * what an output needs besides its smoothed pose (time, raw pose,
 * timestamp text and line), and what the timed smoother may need again
 * when its ring grows. */
typedef struct sm_store {
    size_t cap, lo, hi;
    double *t;
    rot_pose *raw;
    unsigned long *line;
    char (*tok)[TOKMAX];
} sm_store;

static void store_free(sm_store *st)
{
    free(st->t);
    free(st->raw);
    free(st->line);
    free(st->tok);
    memset(st, 0, sizeof *st);
}

/* Room for `need` samples (the held ones keep their order). 0 or -1. */
static int store_reserve(sm_store *st, size_t need)
{
    if (need <= st->cap)
        return 0;
    size_t cap = st->cap ? st->cap : 256;
    while (cap < need) {
        if (cap > SIZE_MAX / 2 / TOKMAX)
            return -1;
        cap *= 2;
    }
    sm_store n = {cap, st->lo, st->hi, malloc(cap * sizeof *n.t), malloc(cap * sizeof *n.raw),
                  malloc(cap * sizeof *n.line), malloc(cap * sizeof *n.tok)};
    if (!n.t || !n.raw || !n.line || !n.tok) {
        store_free(&n);
        return -1;
    }
    for (size_t i = st->lo; i < st->hi; i++) {
        size_t a = i % st->cap, b = i % cap;
        n.t[b] = st->t[a];
        n.raw[b] = st->raw[a];
        n.line[b] = st->line[a];
        memcpy(n.tok[b], st->tok[a], TOKMAX);
    }
    store_free(st);
    *st = n;
    return 0;
}

typedef enum sm_mode { SM_WIDTH, SM_WINDOW, SM_EXP } sm_mode;

typedef struct sm_run {
    const args *a;
    sm_mode mode;
    rot_smooth_method method;
    const char *method_name;
    size_t width; /* --width */
    double *w;
    double half;  /* --window: H = SECONDS / 2 */
    rot_timed_options topt;
    double tau;   /* --method exp */
    double max_gap; /* seconds; +INFINITY: none */
    int gap_auto;
    double median_dt; /* median step of the read-ahead (0: none) */
    double theta;   /* --max-correction in radians; 0: none */
    int keep_all;   /* the whole input is kept (exp, --max-correction) */
    sm_store st;
    const char *name; /* IN for messages */
    size_t emitted; /* outputs done: samples 0 .. emitted-1 */
    rot_pose *res;  /* keep_all: the smoothed poses */
    size_t res_cap;
    traj_writer *wr;
    rot_pose_smoother *ps; /* --width */
    rot_pose *flushbuf;
    rot_pose_timed_smoother *ts; /* --window */
    size_t tcap;   /* its ring */
    size_t tbase;  /* absolute index of its first sample */
    size_t tcount; /* outputs (written or failed) since it was created */
    rot_pose *tout;
    size_t ngaps;  /* steps longer than max_gap */
    double gap_largest;
    unsigned long gap_line; /* the line after the largest one */
    double t_prev;  /* time of the sample fed last */
} sm_run;

static size_t slot_of(const sm_run *r, size_t i) { return i % r->st.cap; }

static rot_quat quat_neg(rot_quat q)
{
    rot_quat m = {-q.x, -q.y, -q.z, -q.w};
    return m;
}

/* The canonical sign: w > 0, or where w = 0 the first non-zero of x, y, z
 * positive (as the library writes its means). */
static rot_quat quat_canonical(rot_quat q)
{
    double lead = q.w != 0 ? q.w : q.x != 0 ? q.x : q.y != 0 ? q.y : q.z;
    return lead < 0 ? quat_neg(q) : q;
}

/* Write output sample i: the smoothed pose p, or with --correction the
 * pose raw^-1 p (corr, when given, is the correction rotation computed by
 * rot_stabilize_bound). */
static void sm_write(const sm_run *r, size_t i, rot_pose p, const rot_quat *corr)
{
    size_t slot = slot_of(r, i);
    const rot_pose *raw = &r->st.raw[slot];
    rot_quat q;
    rot_vec3 pos;
    if (r->a->correction) {
        rot_quat rc;
        rot_quat_conj(&raw->q, &rc);
        if (corr)
            q = *corr;
        else
            rot_quat_mul(&rc, &p.q, &q);
        q = quat_canonical(q);
        rot_vec3 d = {p.t.x - raw->t.x, p.t.y - raw->t.y, p.t.z - raw->t.z};
        rot_quat_rotate(&rc, &d, &pos);
    } else {
        /* output sign follows the input sample (easier to compare) */
        q = rot_quat_dot(&p.q, &raw->q) < 0 ? quat_neg(p.q) : p.q;
        pos = p.t;
    }
    traj_write_sample(r->wr, r->st.tok[slot], strlen(r->st.tok[slot]), 0.0, &q, &pos, NULL);
}

/* Forget the samples no output or regrown ring can need any more. */
static void sm_trim(sm_run *r)
{
    sm_store *st = &r->st;
    if (r->keep_all)
        return;
    if (r->mode != SM_WINDOW) {
        st->lo = r->emitted;
        return;
    }
    /* The windows of pending outputs k >= emitted, and of later samples,
     * only hold samples with t >= t_ref - H; those kept back to t_ref - 2 H
     * leave a margin for how the library rounds |t_j - t_k| <= H (more
     * samples than needed are harmless: their outputs are skipped). */
    if (st->hi == st->lo)
        return;
    double tref = r->emitted < st->hi ? st->t[slot_of(r, r->emitted)] : st->t[slot_of(r, st->hi - 1)];
    while (st->lo < st->hi && st->lo < r->emitted && st->t[slot_of(r, st->lo)] < tref - 2 * r->half)
        st->lo++;
}

/* The output of sample i (== r->emitted) is ready. 0, or -1 (no memory). */
static int sm_output(sm_run *r, size_t i, rot_pose p)
{
    if (r->keep_all) {
        if (i >= r->res_cap) {
            size_t cap = r->res_cap ? 2 * r->res_cap : 4096;
            while (cap <= i)
                cap *= 2;
            rot_pose *n = cap <= SIZE_MAX / sizeof *n ? realloc(r->res, cap * sizeof *n) : NULL;
            if (!n)
                return -1;
            r->res = n;
            r->res_cap = cap;
        }
        r->res[i] = p;
    } else {
        sm_write(r, i, p, NULL);
    }
    r->emitted = i + 1;
    sm_trim(r);
    return 0;
}

static int sm_oom(void)
{
    fprintf(stderr, "%s smooth: out of memory\n", PROG);
    return TRAJ_EXIT_FAIL;
}

/* A window (or the bound) failed at sample j. */
static int sm_window_error(const sm_run *r, size_t j, rot_status st)
{
    const char *why =
        st == ROT_EDEGENERATE
            ? (r->mode == SM_WINDOW ? "the window spans too much rotation for a mean (use a shorter "
                                      "--window)"
                                    : "the window spans too much rotation for a mean (use a "
                                      "smaller --width)")
        : st == ROT_ENOCONV ? "the Karcher iteration did not converge"
                            : rot_strerror(st);
    size_t slot = slot_of(r, j);
    fprintf(stderr, "%s smooth: %s:%lu: window around sample %zu (t = %s): %s\n", PROG, r->name,
            r->st.line[slot], j, r->st.tok[slot], why);
    return TRAJ_EXIT_FAIL;
}

/* Outputs out[0 .. n-1] of the timed smoother: absolute samples
 * tbase + tcount, ...; those already written (before a regrowth) are
 * skipped. */
static int sm_timed_emit(sm_run *r, const rot_pose *out, size_t n)
{
    for (size_t m = 0; m < n; m++) {
        size_t i = r->tbase + r->tcount++;
        if (i < r->emitted)
            continue;
        if (sm_output(r, i, out[m]) != 0)
            return sm_oom();
    }
    return 0;
}

static rot_status sm_timed_push_raw(sm_run *r, size_t i, size_t *n, rot_smooth_info *info)
{
    size_t slot = slot_of(r, i);
    return rot_pose_timed_smoother_push(r->ts, r->st.t[slot], &r->st.raw[slot], NULL, r->tout, n,
                                        info);
}

/* The ring of the timed smoother is full at sample i: double it. The new
 * smoother gets the held samples again from the oldest one a pending
 * window can contain (st.lo), which gives the pending outputs the same
 * windows; the outputs it repeats are skipped. */
static int sm_timed_grow(sm_run *r, size_t i)
{
    for (;;) {
        if (r->tcap >= SM_MAXCAP) {
            size_t slot = slot_of(r, i);
            fprintf(stderr, "%s smooth: %s:%lu: more than %zu samples within %g s (one window): "
                            "use a shorter --window\n",
                    PROG, r->name, r->st.line[slot], r->tcap, 2 * r->half);
            return TRAJ_EXIT_FAIL;
        }
        size_t cap = 2 * r->tcap;
        rot_pose_timed_smoother *ns = NULL;
        rot_pose *nout = malloc(cap * sizeof *nout);
        rot_status st = nout ? rot_pose_timed_smoother_create(r->method, r->half, cap, &r->topt,
                                                              NULL, &ns)
                             : ROT_ENOMEM;
        if (st != ROT_OK) {
            free(nout);
            return st == ROT_ENOMEM ? sm_oom() : lib_error("smooth", "timed smoother", st);
        }
        rot_pose_timed_smoother_free(r->ts);
        free(r->tout);
        r->ts = ns;
        r->tout = nout;
        r->tcap = cap;
        r->tbase = r->st.lo;
        r->tcount = 0;
        int full = 0;
        for (size_t j = r->st.lo; j < i && !full; j++) {
            size_t n = 0;
            rot_smooth_info info;
            st = sm_timed_push_raw(r, j, &n, &info);
            if (st == ROT_ERANGE) {
                full = 1;
                break;
            }
            int rc = sm_timed_emit(r, r->tout, n);
            if (rc != 0)
                return rc;
            if (st != ROT_OK) {
                size_t f = r->tbase + info.index;
                if (f >= r->emitted)
                    return sm_window_error(r, f, st);
                r->tcount = info.index + 1; /* a repeated output failed: skip */
            }
        }
        if (!full)
            return 0;
    }
}

/* Feed sample i (the newest in the store) to the smoother. */
static int sm_feed(sm_run *r, size_t i)
{
    size_t slot = slot_of(r, i);
    double step = r->st.t[slot] - r->t_prev;
    r->t_prev = r->st.t[slot];
    if (i > 0) {
        if (step > r->max_gap) {
            if (r->ngaps == 0 || step > r->gap_largest) {
                r->gap_largest = step;
                r->gap_line = r->st.line[slot];
            }
            r->ngaps++;
            if (r->mode == SM_WIDTH) {
                /* a new segment: the windows end here */
                size_t n = 0;
                rot_smooth_info info;
                rot_status st = rot_pose_smoother_flush(r->ps, r->flushbuf, &n, &info);
                for (size_t k = 0; k < n; k++)
                    if (sm_output(r, r->emitted, r->flushbuf[k]) != 0)
                        return sm_oom();
                if (st != ROT_OK)
                    return sm_window_error(r, r->emitted, st);
            }
        }
    }
    switch (r->mode) {
    case SM_WIDTH: {
        rot_pose out;
        size_t n = 0;
        rot_smooth_info info;
        rot_status st = rot_pose_smoother_push(r->ps, &r->st.raw[slot], &out, &n, &info);
        if (st != ROT_OK)
            return sm_window_error(r, r->emitted, st);
        if (n == 1 && sm_output(r, r->emitted, out) != 0)
            return sm_oom();
        return 0;
    }
    case SM_WINDOW:
        for (;;) {
            size_t n = 0;
            rot_smooth_info info;
            rot_status st = sm_timed_push_raw(r, i, &n, &info);
            if (st == ROT_ERANGE) {
                int rc = sm_timed_grow(r, i);
                if (rc != 0)
                    return rc;
                continue;
            }
            int rc = sm_timed_emit(r, r->tout, n);
            if (rc != 0)
                return rc;
            if (st != ROT_OK)
                return sm_window_error(r, r->emitted, st);
            return 0;
        }
    case SM_EXP:
        return 0; /* the whole input is smoothed at the end */
    }
    return 0;
}

/* The end of the input: the pending outputs. */
static int sm_finish(sm_run *r)
{
    size_t n = 0;
    rot_smooth_info info;
    rot_status st = ROT_OK;
    switch (r->mode) {
    case SM_WIDTH:
        st = rot_pose_smoother_flush(r->ps, r->flushbuf, &n, &info);
        for (size_t k = 0; k < n; k++)
            if (sm_output(r, r->emitted, r->flushbuf[k]) != 0)
                return sm_oom();
        break;
    case SM_WINDOW: {
        st = rot_pose_timed_smoother_flush(r->ts, NULL, r->tout, &n, &info);
        int rc = sm_timed_emit(r, r->tout, n);
        if (rc != 0)
            return rc;
        break;
    }
    case SM_EXP: {
        size_t nn = r->st.hi;
        r->res = malloc(nn * sizeof *r->res);
        if (!r->res)
            return sm_oom();
        rot_exp_options eo;
        (void)rot_exp_options_init(&eo, ROT_EXP_OPTIONS_VERSION);
        eo.mode = r->a->causal ? ROT_EXP_CAUSAL : ROT_EXP_ZERO_PHASE;
        eo.max_gap = r->max_gap;
        /* keep_all: sample i is in slot i, the arrays are contiguous */
        st = rot_pose_smooth_exp(r->st.t, r->st.raw, nn, r->tau, NULL, &eo, r->res);
        if (st != ROT_OK)
            return lib_error("smooth", "exponential smoothing", st);
        r->emitted = nn;
        return 0;
    }
    }
    if (st != ROT_OK)
        return sm_window_error(r, r->emitted, st);
    return 0;
}

/* --max-correction: bound the smoothed rotations (rot_stabilize_bound),
 * report the largest correction, write everything. */
static int sm_write_all(sm_run *r)
{
    size_t n = r->st.hi;
    rot_quat *rq = NULL, *sq = NULL, *cq = NULL;
    if (r->theta > 0) {
        rq = malloc(n * sizeof *rq);
        sq = malloc(n * sizeof *sq);
        cq = r->a->correction ? malloc(n * sizeof *cq) : NULL;
        if (!rq || !sq || (r->a->correction && !cq)) {
            free(rq);
            free(sq);
            free(cq);
            return sm_oom();
        }
        for (size_t i = 0; i < n; i++) {
            rq[i] = r->st.raw[i].q;
            sq[i] = r->res[i].q;
        }
        /* the transition: the window's half-width, tau, or for --width the
         * half-width in median steps */
        double T = r->mode == SM_WINDOW ? r->half
                   : r->mode == SM_EXP  ? r->tau
                                        : (double)(r->width / 2) * r->median_dt;
        rot_stabilize_info info;
        rot_status st = rot_stabilize_bound(r->st.t, rq, sq, n, r->theta, T, sq, cq, &info);
        if (st != ROT_OK) {
            free(rq);
            free(sq);
            free(cq);
            return lib_error("smooth", "bounding the correction", st);
        }
        for (size_t i = 0; i < n; i++)
            r->res[i].q = sq[i];
        size_t k = info.index < n ? info.index : 0;
        fprintf(stderr, "%s smooth: note: largest correction %.4g deg (--max-correction %.4g) at "
                        "%s:%lu (t = %s); the bound limited %zu of %zu samples\n",
                PROG, info.max_correction * (180.0 / 3.14159265358979323846),
                r->theta * (180.0 / 3.14159265358979323846), r->name, r->st.line[k],
                r->st.tok[k], info.n_limited, n);
    }
    for (size_t i = 0; i < n; i++)
        sm_write(r, i, r->res[i], cq ? &cq[i] : NULL);
    free(rq);
    free(sq);
    free(cq);
    return 0;
}

/* The first ring of the timed smoother: twice the most read-ahead samples
 * in any time span of 2 H, plus one (it doubles when later data are
 * denser). */
static size_t sm_first_capacity(const sm_run *r)
{
    const sm_store *st = &r->st;
    size_t most = 1;
    size_t j = st->lo;
    for (size_t i = st->lo; i < st->hi; i++) {
        while (st->t[slot_of(r, i)] - st->t[slot_of(r, j)] > 2 * r->half)
            j++;
        if (i - j + 1 > most)
            most = i - j + 1;
    }
    size_t cap = 2 * (most + 1);
    return cap < 64 ? 64 : cap > SM_MAXCAP ? SM_MAXCAP : cap;
}

static int cmd_smooth(const args *a)
{
    sm_run r;
    memset(&r, 0, sizeof r);
    r.a = a;
    r.name = strcmp(a->in, "-") == 0 ? "<stdin>" : a->in;
    r.method = ROT_SMOOTH_QUAT;
    r.method_name = "quat";
    int is_exp = a->method && strcmp(a->method, "exp") == 0;
    if (a->method && !is_exp) {
        if (parse_smooth_method(a->method, &r.method) != 0)
            return usage_error(a->cmd, "unknown method '%s' (quat, svd, karcher, exp)", a->method);
        r.method_name = a->method;
    }
    /* what to smooth with: exactly one of --width, --window, exp --tau */
    if (is_exp) {
        if (a->width || a->window)
            return usage_error(a->cmd, "--method exp takes --tau SECONDS, not %s",
                               a->width ? "--width" : "--window");
        if (!a->tau)
            return usage_error(a->cmd, "--method exp needs --tau SECONDS%s", "");
        if (a->kernel || a->sigma)
            return usage_error(a->cmd, "%s is for --width and --window, not --method exp",
                               a->kernel ? "--kernel" : "--sigma");
        if (sm_positive(a->tau, &r.tau) != 0)
            return usage_error(a->cmd, "--tau must be a positive number of seconds, got '%s'",
                               a->tau);
        r.mode = SM_EXP;
    } else {
        if (a->tau || a->causal)
            return usage_error(a->cmd, "%s is for --method exp", a->tau ? "--tau" : "--causal");
        if (!a->width && !a->window)
            return usage_error(a->cmd, "give --width N (samples) or --window SECONDS (time)%s", "");
        if (a->width && a->window)
            return usage_error(a->cmd, "give one of --width N and --window SECONDS, not both%s", "");
        r.mode = a->width ? SM_WIDTH : SM_WINDOW;
    }
    const char *kernel = a->kernel ? a->kernel : r.mode == SM_WINDOW ? "triweight" : "box";
    if (a->sigma && strcmp(kernel, "gaussian") != 0)
        return usage_error(a->cmd, "--sigma is only for --kernel gaussian%s", "");
    double sigma = 0;
    if (r.mode == SM_WIDTH) {
        if (sm_odd_width(a->width, &r.width) != 0)
            return usage_error(a->cmd, "--width must be an odd positive integer, got '%s'",
                               a->width);
        if (strcmp(kernel, "box") != 0 && strcmp(kernel, "binomial") != 0 &&
            strcmp(kernel, "gaussian") != 0)
            return usage_error(a->cmd, strcmp(kernel, "triweight") == 0
                                           ? "kernel '%s' is for --window (with --width: box, "
                                             "binomial, gaussian)"
                                           : "unknown kernel '%s' (with --width: box, binomial, "
                                             "gaussian)",
                               kernel);
        sigma = (double)r.width / 6.0;
        if (a->sigma && sm_positive(a->sigma, &sigma) != 0)
            return usage_error(a->cmd, "--sigma must be a positive number of samples, got '%s'",
                               a->sigma);
    } else if (r.mode == SM_WINDOW) {
        double win;
        if (sm_positive(a->window, &win) != 0)
            return usage_error(a->cmd, "--window must be a positive number of seconds, got '%s'",
                               a->window);
        r.half = win / 2;
        (void)rot_timed_options_init(&r.topt, ROT_TIMED_OPTIONS_VERSION);
        if (strcmp(kernel, "triweight") == 0)
            r.topt.kernel = ROT_TIME_KERNEL_TRIWEIGHT;
        else if (strcmp(kernel, "gaussian") == 0)
            r.topt.kernel = ROT_TIME_KERNEL_GAUSSIAN;
        else if (strcmp(kernel, "box") == 0)
            r.topt.kernel = ROT_TIME_KERNEL_BOX;
        else
            return usage_error(a->cmd, strcmp(kernel, "binomial") == 0
                                           ? "kernel '%s' is for --width (with --window: "
                                             "triweight, gaussian, box)"
                                           : "unknown kernel '%s' (with --window: triweight, "
                                             "gaussian, box)",
                               kernel);
        if (a->sigma && sm_positive(a->sigma, &r.topt.sigma) != 0)
            return usage_error(a->cmd, "--sigma must be a positive number of seconds, got '%s'",
                               a->sigma);
    }
    r.max_gap = (double)INFINITY;
    int rc = parse_max_gap(a, &r.max_gap, &r.gap_auto);
    if (rc != 0)
        return rc;
    traj_dup_policy dup;
    rc = parse_duplicates(a, &dup);
    if (rc != 0)
        return rc;
    if (a->max_correction) {
        double deg;
        if (sm_positive(a->max_correction, &deg) != 0)
            return usage_error(a->cmd,
                               "--max-correction must be a positive number of degrees, got '%s'",
                               a->max_correction);
        r.theta = deg * (3.14159265358979323846 / 180.0);
    }
    int precision;
    if (parse_precision(a, &precision) != 0)
        return TRAJ_EXIT_INPUT;
    r.keep_all = r.mode == SM_EXP || r.theta > 0;

    int status = TRAJ_EXIT_OK;
    traj_reader rd;
    memset(&rd, 0, sizeof rd);
    outfile of;
    memset(&of, 0, sizeof of);
    traj_origin origin = {0};
    traj_writer wr;
    r.wr = &wr;
    progress pg;
    progress_init(&pg, a->cmd);
    if (traj_reader_open(&rd, PROG, a->in, a->fmt, 0) != 0) {
        status = traj_reader_exit_status(&rd);
        goto done;
    }
    traj_reader_set_duplicates(&rd, dup);
    /* read ahead (everything when the whole input is needed) */
    traj_sample s;
    int got;
    size_t fed = 0;
    int started = 0;
    for (;;) {
        got = traj_reader_next(&rd, &s);
        if (got == 1) {
            if (s.toklen >= TOKMAX) {
                fprintf(stderr, "%s smooth: %s:%lu: timestamp longer than %d characters\n", PROG,
                        rd.name, s.line, TOKMAX - 1);
                status = TRAJ_EXIT_INPUT;
                goto done;
            }
            if (store_reserve(&r.st, r.st.hi - r.st.lo + 1) != 0) {
                status = sm_oom();
                goto done;
            }
            size_t slot = slot_of(&r, r.st.hi);
            r.st.t[slot] = traj_time_rel(&origin, a->fmt, &s);
            r.st.raw[slot].q = s.q;
            r.st.raw[slot].t = s.p;
            r.st.line[slot] = s.line;
            memcpy(r.st.tok[slot], s.tok, s.toklen);
            r.st.tok[slot][s.toklen] = '\0';
            r.st.hi++;
            progress_update(&pg, r.st.hi, 0);
        } else if (got < 0) {
            status = traj_reader_exit_status(&rd);
            goto done;
        }
        if (!started && (got == 0 || (!r.keep_all && r.st.hi >= SM_READAHEAD))) {
            /* smoothing starts: the automatic max-gap, the smoother */
            if (r.st.hi == 0) {
                fprintf(stderr, "%s smooth: %s: no samples\n", PROG, rd.name);
                status = TRAJ_EXIT_INPUT;
                goto done;
            }
            /* the automatic max-gap (ten times the median step) from the
             * first SM_READAHEAD samples: the same whether the input
             * streams or is read whole (sample i is in slot i until the
             * first output) */
            double g;
            size_t m = r.st.hi < SM_READAHEAD ? r.st.hi : SM_READAHEAD;
            if (traj_auto_max_gap(r.st.t, m, &g) != 0) {
                status = sm_oom();
                goto done;
            }
            r.median_dt = isfinite(g) ? g / TRAJ_AUTO_GAP_FACTOR : 0;
            if (r.gap_auto)
                r.max_gap = g;
            rot_status st = ROT_OK;
            if (r.mode == SM_WIDTH) {
                r.w = malloc(r.width * sizeof *r.w);
                r.flushbuf = malloc((r.width / 2 + 1) * sizeof *r.flushbuf);
                if (!r.w || !r.flushbuf) {
                    fprintf(stderr, "%s smooth: out of memory (--width %zu)\n", PROG, r.width);
                    status = TRAJ_EXIT_FAIL;
                    goto done;
                }
                if (strcmp(kernel, "box") == 0)
                    st = rot_smooth_kernel_box(r.width, r.w);
                else if (strcmp(kernel, "binomial") == 0)
                    st = rot_smooth_kernel_binomial(r.width, r.w);
                else
                    st = rot_smooth_kernel_gaussian(r.width, sigma, r.w);
                if (st != ROT_OK) {
                    status = lib_error(a->cmd, "kernel", st);
                    goto done;
                }
                /* the rotations and the positions of the body origin, with
                 * the same kernel (rotkit's streaming pose smoother) */
                st = rot_pose_smoother_create(r.method, r.w, r.width, NULL, NULL, &r.ps);
            } else if (r.mode == SM_WINDOW) {
                r.topt.max_gap = r.max_gap;
                r.tcap = sm_first_capacity(&r);
                r.tout = malloc(r.tcap * sizeof *r.tout);
                st = r.tout ? rot_pose_timed_smoother_create(r.method, r.half, r.tcap, &r.topt,
                                                             NULL, &r.ts)
                            : ROT_ENOMEM;
            }
            if (st != ROT_OK) {
                status = lib_error(a->cmd, "cannot create the smoother", st);
                goto done;
            }
            if (!r.keep_all) {
                if (outfile_open(&of, PROG, a->out) != 0) {
                    status = TRAJ_EXIT_FAIL;
                    goto done;
                }
                traj_writer_init(&wr, of.f, a->fmt, a->out_fmt, 0, precision, &origin);
                traj_write_header(&wr);
            }
            started = 1;
        }
        if (started)
            while (fed < r.st.hi) {
                status = sm_feed(&r, fed++);
                if (status != TRAJ_EXIT_OK)
                    goto done;
            }
        if (got == 0)
            break;
    }
    progress_end(&pg, r.st.hi);
    status = sm_finish(&r);
    if (status != TRAJ_EXIT_OK)
        goto done;
    if (r.keep_all) {
        if (outfile_open(&of, PROG, a->out) != 0) {
            status = TRAJ_EXIT_FAIL;
            goto done;
        }
        traj_writer_init(&wr, of.f, a->fmt, a->out_fmt, 0, precision, &origin);
        traj_write_header(&wr);
        status = sm_write_all(&r);
        if (status != TRAJ_EXIT_OK)
            goto done;
    }
    if (r.gap_auto && r.ngaps > 0)
        fprintf(stderr, "%s smooth: note: %s: %zu gap%s longer than %.3g s (the automatic "
                        "--max-gap: ten times the median step %.3g s; the largest, %.3g s, "
                        "before line %lu): %s %s (--max-gap inf to smooth across)\n",
                PROG, r.name, r.ngaps, r.ngaps == 1 ? "" : "s", r.max_gap, r.median_dt,
                r.gap_largest, r.gap_line,
                r.mode == SM_EXP ? "the filter restarts after" : "no window crosses",
                r.ngaps == 1 ? "it" : "them");
    if (outfile_commit(&of) != 0)
        status = TRAJ_EXIT_FAIL;
done:
    if (status != TRAJ_EXIT_OK)
        outfile_abort(&of);
    traj_reader_close(&rd);
    rot_pose_smoother_free(r.ps);
    rot_pose_timed_smoother_free(r.ts);
    free(r.w);
    free(r.flushbuf);
    free(r.tout);
    free(r.res);
    store_free(&r.st);
    return status;
}


/* ---- mean ------------------------------------------------------------------ */

/* The library's one-pass test of the QUAT mean (rotkit.h, the
 * implementation notes of rot_mean_ex): every sample within a rotation of
 * pi/2 of the first one, |q_k . q_0| > cos(pi/4) + 1e-12. */
#define MEAN_COS_ONE_PASS (0.70710678118654752440 + 1e-12)
/* Sums are formed in blocks of this many samples, as the library forms
 * them (so the streamed means agree with rot_mean to rounding). */
#define MEAN_BLOCK 256

/* What one pass over the input adds up. */
typedef struct mean_acc {
    size_t n;
    double S[9], Sb[9]; /* sum R(q_k): total, current block */
    double q[4], qb[4]; /* sum s_k q_k, s_k = sign(q_k . ref): total, block */
    rot_quat ref;       /* pass 1: the first sample; pass 2: the eigenvector */
    double cmin;        /* min |q_k . ref| */
    rot_vec3 p;         /* sum of positions */
    double t;           /* sum of times (seconds since the first sample) */
} mean_acc;

static void mean_add(mean_acc *m, const rot_quat *q, int pass2)
{
    if (m->n == 0 && !pass2)
        m->ref = *q;
    if (!pass2) {
        rot_mat3 R;
        rot_quat_to_mat3(q, &R);
        for (int i = 0; i < 9; i++)
            m->Sb[i] += R.m[i / 3][i % 3];
    }
    double d = rot_quat_dot(q, &m->ref);
    double f = copysign(1.0, d);
    m->qb[0] += f * q->x;
    m->qb[1] += f * q->y;
    m->qb[2] += f * q->z;
    m->qb[3] += f * q->w;
    m->cmin = fmin(m->cmin, fabs(d));
    if (++m->n % MEAN_BLOCK == 0) {
        for (int i = 0; i < 9; i++) {
            m->S[i] += m->Sb[i];
            m->Sb[i] = 0;
        }
        for (int i = 0; i < 4; i++) {
            m->q[i] += m->qb[i];
            m->qb[i] = 0;
        }
    }
}

static void mean_end_block(mean_acc *m)
{
    for (int i = 0; i < 9; i++) {
        m->S[i] += m->Sb[i];
        m->Sb[i] = 0;
    }
    for (int i = 0; i < 4; i++) {
        m->q[i] += m->qb[i];
        m->qb[i] = 0;
    }
}

/* One pass over IN. 0, or an exit status (the message printed). */
static int mean_pass(const args *a, traj_reader *rd, traj_origin *origin, mean_acc *m, int pass2)
{
    traj_sample s;
    int got;
    progress pg;
    progress_init(&pg, a->cmd);
    while ((got = traj_reader_next(rd, &s)) == 1) {
        double t = traj_time_rel(origin, a->fmt, &s);
        mean_add(m, &s.q, pass2);
        progress_update(&pg, m->n, 0);
        if (!pass2) {
            m->p.x += s.p.x;
            m->p.y += s.p.y;
            m->p.z += s.p.z;
            m->t += t;
        }
    }
    progress_end(&pg, m->n);
    if (got < 0)
        return traj_reader_exit_status(rd);
    if (m->n == 0) {
        fprintf(stderr, "%s mean: %s: no samples\n", PROG, rd->name);
        return TRAJ_EXIT_INPUT;
    }
    mean_end_block(m);
    return 0;
}

static int mean_not_unique(const args *a, const char *name, size_t n, const char *why)
{
    fprintf(stderr, "%s mean: %s: the %s mean of these %zu rotations is not unique (%s)\n", PROG,
            name, a->method ? a->method : "karcher", n, why);
    return TRAJ_EXIT_FAIL;
}

/* The chordal (SVD) mean of the accumulated S, with the library's rule:
 * unique when s2 + d s3 > tol s1 (rotkit.h, "Degenerate input", SVD); for
 * QUAT also the rule on Markley's matrix M, whose top eigenvalues are
 * l1 = (n + s1 + s2 + d s3)/4 and l2 = l1 - (s2 + d s3)/2 (Davenport's
 * K = 4 M - n I has the eigenvalues s1 + s2 + d s3, s1 - s2 - d s3, ...:
 * Markley 1988), unique when l1 - l2 > tol l1. 0 or an exit status. */
static int mean_chordal(const args *a, const char *name, const mean_acc *m, int quat_rule,
                        rot_quat *out)
{
    rot_mat3 S, U, V, R;
    for (int i = 0; i < 9; i++)
        S.m[i / 3][i % 3] = m->S[i];
    rot_vec3 sv;
    if (rot_mat3_svd(&S, &U, &sv, &V) != ROT_OK)
        return mean_not_unique(a, name, m->n, "no SVD of their matrix sum");
    double d = rot_mat3_det(&U) * rot_mat3_det(&V) < 0 ? -1.0 : 1.0;
    double gap = sv.y + d * sv.z;
    double tol = ROT_MEAN_DEGENERATE_TOL;
    int unique = quat_rule ? gap / 2 > tol * ((double)m->n + sv.x + gap) / 4 : gap > tol * sv.x;
    if (!unique || rot_mat3_nearest_rotation(&S, &R) != ROT_OK)
        return mean_not_unique(a, name, m->n, "they are spread too widely");
    rot_quat q;
    if (rot_quat_from_mat3(&R, &q) != ROT_OK)
        return mean_not_unique(a, name, m->n, "they are spread too widely");
    *out = quat_canonical(q);
    return 0;
}

/* --method quat|svd in constant memory: one pass sums S = sum R(q_k) (SVD)
 * and the quaternions aligned to the first sample (QUAT). When some sample
 * lies pi/2 or more from the first, the QUAT signs come from Markley's
 * eigenvector, which is the chordal mean's quaternion (rotkit.h, rot_mean_ex):
 * a second pass over IN (a file, not a pipe) sums with those signs. */
static int mean_stream(const args *a, int quat, rot_quat *q, rot_vec3 *p, double *t,
                       traj_origin *origin)
{
    const char *name = strcmp(a->in, "-") == 0 ? "<stdin>" : a->in;
    traj_reader rd;
    if (traj_reader_open(&rd, PROG, a->in, a->fmt, 0) != 0)
        return traj_reader_exit_status(&rd);
    mean_acc m;
    memset(&m, 0, sizeof m);
    m.cmin = 1;
    int rc = mean_pass(a, &rd, origin, &m, 0);
    if (rc != 0) {
        traj_reader_close(&rd);
        return rc;
    }
    double nn = (double)m.n;
    *t = m.t / nn;
    double inv = 1.0 / nn; /* as rot_pose_mean: the sum times 1/n */
    p->x = m.p.x * inv;
    p->y = m.p.y * inv;
    p->z = m.p.z * inv;
    if (!quat) {
        traj_reader_close(&rd);
        return mean_chordal(a, name, &m, 0, q);
    }
    rot_quat sum = {m.q[0], m.q[1], m.q[2], m.q[3]}, u;
    if (m.cmin > MEAN_COS_ONE_PASS) {
        traj_reader_close(&rd);
        if (rot_quat_normalize(&sum, &u) != ROT_OK)
            return mean_not_unique(a, name, m.n, "their aligned sum vanishes");
        *q = quat_canonical(u);
        return 0;
    }
    rot_quat e;
    rc = mean_chordal(a, name, &m, 1, &e);
    if (rc != 0) {
        traj_reader_close(&rd);
        return rc;
    }
    if (fseek(rd.f, 0, SEEK_SET) != 0) {
        traj_reader_close(&rd);
        fprintf(stderr, "%s mean: %s: the rotations are not all within 90 degrees of the first "
                        "one, so --method quat reads the input twice, which a pipe cannot do: "
                        "give a file, or use --method svd\n",
                PROG, name);
        return TRAJ_EXIT_INPUT;
    }
    traj_reader_close(&rd);
    if (traj_reader_open(&rd, PROG, a->in, a->fmt, 0) != 0)
        return traj_reader_exit_status(&rd);
    mean_acc m2;
    memset(&m2, 0, sizeof m2);
    m2.ref = e;
    m2.cmin = 1;
    traj_origin o2 = {0};
    rc = mean_pass(a, &rd, &o2, &m2, 1);
    traj_reader_close(&rd);
    if (rc != 0)
        return rc;
    if (m2.n != m.n) {
        fprintf(stderr, "%s mean: %s: changed between the two passes (%zu then %zu samples)\n",
                PROG, name, m.n, m2.n);
        return TRAJ_EXIT_FAIL;
    }
    /* a sample a half turn from e has no defined sign */
    if (!(m2.cmin > ROT_MEAN_DEGENERATE_TOL))
        return mean_not_unique(a, name, m.n, "a sample lies a half turn from the mean");
    rot_quat s2 = {m2.q[0], m2.q[1], m2.q[2], m2.q[3]};
    if (rot_quat_normalize(&s2, &u) != ROT_OK)
        return mean_not_unique(a, name, m.n, "their aligned sum vanishes");
    *q = quat_canonical(u);
    return 0;
}

static int cmd_mean(const args *a)
{
    static const struct { const char *name; rot_mean_method m; } methods[] = {
        {"karcher", ROT_MEAN_KARCHER}, {"quat", ROT_MEAN_QUAT},
        {"svd", ROT_MEAN_SVD},         {"median", ROT_MEAN_MEDIAN}};
    rot_mean_method method = ROT_MEAN_KARCHER;
    if (a->method) {
        size_t i = 0;
        while (i < 4 && strcmp(a->method, methods[i].name) != 0)
            i++;
        if (i == 4)
            return usage_error(a->cmd, "unknown method '%s' (karcher, quat, svd, median)", a->method);
        method = methods[i].m;
    }
    int precision;
    if (parse_precision(a, &precision) != 0)
        return TRAJ_EXIT_INPUT;
    const char *name = strcmp(a->in, "-") == 0 ? "<stdin>" : a->in;
    traj_origin origin = {0};
    rot_quat q;
    rot_vec3 p;
    double tmean = 0;
    int status = TRAJ_EXIT_OK;
    switch (method) {
    case ROT_MEAN_QUAT:
    case ROT_MEAN_SVD: {
        int rc = mean_stream(a, method == ROT_MEAN_QUAT, &q, &p, &tmean, &origin);
        if (rc != 0)
            return rc;
        break;
    }
    case ROT_MEAN_KARCHER:
    case ROT_MEAN_MEDIAN: {
        /* iterative: the whole input in memory */
        traj tr;
        int rc = traj_read(PROG, a->in, a->fmt, 0, &origin, &tr);
        if (rc != 0)
            return read_status(rc);
        /* Decoupled mean pose (rotkit's SE(3) module): the rotation mean
         * by the method, the plain mean of the positions. */
        rot_pose mp;
        rot_mean_info info = {0, 0};
        rot_status st = rot_pose_mean(method, tr.pose, NULL, tr.n, NULL, NULL, &mp, &info);
        if (st != ROT_OK) {
            if (st == ROT_EDEGENERATE)
                fprintf(stderr, "%s mean: %s: the %s mean of these %zu rotations is not unique "
                                "(some lie 90 degrees or more from it); --method quat or "
                                "--method svd average any spread\n",
                        PROG, name, a->method ? a->method : "karcher", tr.n);
            else if (st == ROT_ENOCONV)
                fprintf(stderr, "%s mean: %s: the iteration did not converge after %d steps (last "
                                "step %.3g rad)\n", PROG, name, info.iterations, info.final_step);
            else
                fprintf(stderr, "%s mean: %s: %s\n", PROG, name, rot_strerror(st));
            traj_free(&tr);
            return TRAJ_EXIT_FAIL;
        }
        /* the mean time (seconds since the first sample) */
        double tacc = 0;
        for (size_t i = 0; i < tr.n; i++)
            tacc += tr.t[i];
        tmean = tacc / (double)tr.n;
        q = mp.q;
        p = mp.t;
        traj_free(&tr);
        break;
    }
    }
    outfile of;
    if (outfile_open(&of, PROG, a->out) != 0)
        return TRAJ_EXIT_FAIL;
    traj_writer wr;
    traj_writer_init(&wr, of.f, a->fmt, a->out_fmt, 0, precision, &origin);
    traj_write_header(&wr);
    traj_write_sample(&wr, NULL, 0, tmean, &q, &p, NULL);
    if (outfile_commit(&of) != 0)
        status = TRAJ_EXIT_FAIL;
    return status;
}


/* ---- fit ----------------------------------------------------------------- */

/* More knots than this are refused (a --dt in the wrong unit). */
#define FIT_MAX_CTRL 1e8
#define FIT_DEG 0.017453292519943295 /* pi / 180 */

static int cmd_fit(const args *a)
{
    if (a->method)
        return usage_error(a->cmd, "fit has no --method (it fits a cubic B-spline), got '%s'",
                           a->method);
    if (!a->dt)
        return usage_error(a->cmd, "give --dt SECONDS (the knot spacing)%s", "");
    double dt = 0, lambda = 0, scale_deg = 0;
    if (parse_double_arg(a->cmd, "--dt", a->dt, &dt) != 0 || !(dt > 0))
        return usage_error(a->cmd, "--dt must be a positive number of seconds, got '%s'", a->dt);
    if (a->lambda && (parse_double_arg(a->cmd, "--lambda", a->lambda, &lambda) != 0 ||
                      !(lambda >= 0)))
        return usage_error(a->cmd, "--lambda must be a number >= 0, got '%s'", a->lambda);
    rot_robust_loss loss = ROT_LOSS_SQUARED;
    if (a->robust) {
        if (strcmp(a->robust, "huber") == 0)
            loss = ROT_LOSS_HUBER;
        else if (strcmp(a->robust, "cauchy") == 0)
            loss = ROT_LOSS_CAUCHY;
        else
            return usage_error(a->cmd, "unknown --robust loss '%s' (huber, cauchy)", a->robust);
        if (!a->scale)
            return usage_error(a->cmd, "--robust %s needs --scale DEG", a->robust);
        if (parse_double_arg(a->cmd, "--scale", a->scale, &scale_deg) != 0 ||
            !(scale_deg > 0) || !(scale_deg <= 180))
            return usage_error(a->cmd, "--scale must be a positive number of degrees (at most "
                                       "180), got '%s'", a->scale);
    } else if (a->scale) {
        return usage_error(a->cmd, "--scale is for --robust huber|cauchy%s", "");
    } else if (a->position_scale) {
        return usage_error(a->cmd, "--position-scale is for --robust huber|cauchy%s", "");
    }
    double plambda = lambda, pscale = scale_deg * FIT_DEG;
    if (a->position_lambda &&
        (parse_double_arg(a->cmd, "--position-lambda", a->position_lambda, &plambda) != 0 ||
         !(plambda >= 0) || !isfinite(plambda)))
        return usage_error(a->cmd, "--position-lambda must be a number >= 0, got '%s'",
                           a->position_lambda);
    if (a->position_scale &&
        (parse_double_arg(a->cmd, "--position-scale", a->position_scale, &pscale) != 0 ||
         !(pscale > 0) || !isfinite(pscale)))
        return usage_error(a->cmd, "--position-scale must be a positive length, got '%s'",
                           a->position_scale);
    if (a->at && a->rate)
        return usage_error(a->cmd, "give at most one of --at FILE and --rate HZ%s", "");
    /* Neither: write at the input's own (distinct, kept) timestamps. */
    const int at_input = !a->at && !a->rate;
    double rate = 0;
    if (a->rate && (parse_double_arg(a->cmd, "--rate", a->rate, &rate) != 0 || !(rate > 0)))
        return usage_error(a->cmd, "--rate must be a positive number of samples per second, got '%s'",
                           a->rate);
    int precision;
    if (parse_precision(a, &precision) != 0)
        return TRAJ_EXIT_INPUT;
    traj_dup_policy dup;
    int rc = parse_duplicates(a, &dup);
    if (rc != 0)
        return rc;
    if (a->at && strcmp(a->at, "-") == 0 && strcmp(a->in, "-") == 0)
        return usage_error(a->cmd, "IN and --at cannot both be standard input%s", "");
    const char *in_name = strcmp(a->in, "-") == 0 ? "<stdin>" : a->in;
    const char *at_name = a->at && strcmp(a->at, "-") == 0 ? "<stdin>" : a->at;

    traj_origin origin = {0};
    traj keys, at;
    memset(&at, 0, sizeof at);
    rc = traj_read_dup(PROG, a->in, a->fmt, at_input ? TRAJ_KEEP_TOKENS : 0, dup, &origin,
                       &keys);
    if (rc != 0)
        return read_status(rc);
    if (a->at) {
        rc = traj_read(PROG, a->at, a->at_fmt, TRAJ_TIMES_ONLY | TRAJ_KEEP_TOKENS, &origin, &at);
        if (rc != 0) {
            traj_free(&keys);
            return read_status(rc);
        }
    }
    double T0 = keys.t[0], T1 = keys.t[keys.n - 1];
    int status = TRAJ_EXIT_OK;
    rot_pose_bspline *spline = NULL;
    rot_pose_bspline_rates *rates = NULL;
    rot_pose *poses = NULL;
    double *tt = NULL;
    size_t *src = NULL;
    outfile of;
    memset(&of, 0, sizeof of);
    traj_grid grid;
    int exact_grid = 0;
    size_t ntimes = 0, nout = 0;
    char b1[40];
    if ((T1 - T0) / dt > FIT_MAX_CTRL) {
        fmt_count(b1, sizeof b1, (T1 - T0) / dt);
        fprintf(stderr, "%s fit: --dt %s on %.3g s of %s would make %s knots: too many (is "
                        "--dt in seconds?)\n", PROG, a->dt, T1 - T0, in_name, b1);
        status = TRAJ_EXIT_INPUT;
        goto done;
    }
    if (a->at) {
        size_t inside = 0;
        for (size_t i = 0; i < at.n; i++)
            inside += at.t[i] >= T0 && at.t[i] <= T1;
        if (inside == 0) {
            fprintf(stderr, "%s fit: none of the %zu times of %s is inside the time range of "
                            "%s\n", PROG, at.n, at_name, in_name);
            status = TRAJ_EXIT_INPUT;
            goto done;
        }
        if (inside < at.n)
            fprintf(stderr, "%s fit: note: dropped %zu of %zu times of %s outside the time "
                            "range of %s\n", PROG, at.n - inside, at.n, at_name, in_name);
        ntimes = at.n;
    } else if (at_input) {
        ntimes = keys.n;
    } else {
        double nn = floor((T1 - T0) * rate * (1.0 + 1e-12)) + 1.0;
        if (traj_grid_init(&grid, &origin, a->rate) == 0 && keys.ns_last_exact) {
            exact_grid = 1;
            nn = (double)traj_grid_count(&grid, keys.ns_last);
        }
        if (nn > RESAMPLE_CAP) {
            fmt_count(b1, sizeof b1, nn);
            fprintf(stderr, "%s fit: --rate %s on %.3g s of %s would write %s samples (more "
                            "than 1e8); is the rate in Hz?\n",
                    PROG, a->rate, T1 - T0, in_name, b1);
            status = TRAJ_EXIT_INPUT;
            goto done;
        }
        ntimes = (size_t)nn;
    }

    /* The fit: rotations and positions (split pose B-spline). With a robust
     * loss the position residual e is scaled by sqrt(pw) = (loss scale in
     * rad) / (position scale), so the position loss has its own scale; the
     * smoothness weight is multiplied by pw so that --position-lambda stays
     * relative to the squared position residuals. */
    rot_pose_bspline_fit_options fopt = ROT_POSE_BSPLINE_FIT_OPTIONS_INIT;
    fopt.rotation.lambda = lambda;
    fopt.rotation.loss = loss;
    double pw = 1.0;
    if (loss != ROT_LOSS_SQUARED) {
        fopt.rotation.loss_scale = scale_deg * FIT_DEG;
        pw = (fopt.rotation.loss_scale / pscale) * (fopt.rotation.loss_scale / pscale);
    }
    fopt.position_weight = pw;
    fopt.position_lambda = plambda * pw;
    fopt.rotation.extrapolate = ROT_CURVE_EXTRAPOLATE_CLAMP;
    rot_pose_bspline_fit_info info;
    rot_status st = ROT_EDOM;
    if (isfinite(pw) && pw > 0 && isfinite(fopt.position_lambda))
        st = rot_pose_bspline_fit(keys.t, keys.pose, NULL, keys.n, dt, ROT_POSE_BSPLINE_SPLIT,
                                  &fopt, &spline, &info);
    if (st == ROT_ENOCONV) {
        fprintf(stderr, "%s fit: note: the fit did not converge in %u iterations; writing the "
                        "best spline found%s\n", PROG,
                info.rotation.converged ? info.position_iterations : info.rotation.iterations,
                lambda == 0 ? " (with --lambda 0, a gap of 2 to 4 x --dt leaves controls "
                              "ill-conditioned: give --lambda > 0)"
                            : "");
    } else if (st != ROT_OK) {
        const char *hint = st == ROT_EDEGENERATE
                               ? " (a gap longer than about 3 x --dt leaves control poses "
                                 "without data: give --lambda > 0 and --position-lambda > 0 to "
                                 "bridge it, or a larger --dt)"
                               : "";
        fprintf(stderr, "%s fit: cannot fit the %zu poses of %s with --dt %s: %s%s\n", PROG,
                keys.n, in_name, a->dt, rot_strerror(st), hint);
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    poses = malloc(CHUNK * sizeof *poses);
    rates = a->omega ? malloc(CHUNK * sizeof *rates) : NULL;
    tt = malloc(CHUNK * sizeof *tt);
    src = malloc(CHUNK * sizeof *src);
    if ((a->omega && !rates) || !poses || !tt || !src) {
        fprintf(stderr, "%s fit: out of memory\n", PROG);
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    if (outfile_open(&of, PROG, a->out) != 0) {
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    traj_writer wr;
    traj_writer_init(&wr, of.f, a->at ? a->at_fmt : a->fmt, a->out_fmt, a->omega, precision,
                     &origin);
    traj_write_header(&wr);
    size_t k = 0;
    while (k < ntimes) {
        size_t m = 0;
        for (; k < ntimes && m < CHUNK; k++) {
            double t;
            if (a->at) {
                t = at.t[k];
                if (t < T0 || t > T1)
                    continue;
            } else if (at_input) {
                t = keys.t[k];
            } else {
                t = (double)k / rate;
                if (t > T1 - T0)
                    t = T1 - T0;
                t += T0;
            }
            tt[m] = t;
            src[m] = k;
            m++;
        }
        if (m == 0)
            continue;
        st = rot_pose_bspline_eval_n(spline, tt, m, poses, rates);
        if (st != ROT_OK) {
            status = lib_error(a->cmd, "spline evaluation failed", st);
            goto done;
        }
        for (size_t j = 0; j < m; j++) {
            size_t toklen;
            char gbuf[64];
            const char *tok = row_time_text(a->at ? &at : at_input ? &keys : NULL,
                                            exact_grid ? &grid : NULL, src[j], gbuf, sizeof gbuf,
                                            &toklen);
            rot_vec3 om = rates ? rates[j].body_velocity.phi : (rot_vec3){0.0, 0.0, 0.0};
            traj_write_sample(&wr, tok, toklen, tt[j], &poses[j].q, &poses[j].t, &om);
        }
        nout += m;
        if (ferror(of.f))
            break; /* reported by outfile_commit */
    }
    if (outfile_commit(&of) != 0) {
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    fprintf(stderr, "%s fit: rms residual %.6g deg (max %.6g deg), position %.6g (max %.6g) "
                    "over %zu samples; %zu control poses, %u iterations; wrote %zu samples\n",
            PROG, info.rotation.rms_residual / FIT_DEG, info.rotation.max_residual / FIT_DEG,
            info.rms_position, info.max_position, info.rotation.n_samples, info.rotation.n_ctrl,
            info.rotation.iterations, nout);
done:
    if (status != TRAJ_EXIT_OK)
        outfile_abort(&of);
    rot_pose_bspline_free(spline);
    free(rates);
    free(poses);
    free(tt);
    free(src);
    traj_free(&keys);
    traj_free(&at);
    return status;
}

/* ---- main ---------------------------------------------------------------- */

int main(int argc, char **argv)
{
    static const struct {
        const char *name;
        const char *help;
        int (*run)(const args *);
    } cmds[] = {{"resample", usage_resample, cmd_resample},
                {"smooth", usage_smooth, cmd_smooth},
                {"mean", usage_mean, cmd_mean},
                {"fit", usage_fit, cmd_fit}};
    size_t ncmd = sizeof cmds / sizeof cmds[0];
    if (argc < 2) {
        fputs(usage_main, stderr);
        return TRAJ_EXIT_INPUT;
    }
    const char *c = argv[1];
    if (strcmp(c, "-h") == 0 || strcmp(c, "--help") == 0) {
        fputs(usage_main, stdout);
        return 0;
    }
    if (strcmp(c, "--version") == 0) {
        printf("rotkit %s\n", rot_version_string());
        return 0;
    }
    if (strcmp(c, "help") == 0) {
        if (argc < 3) {
            fputs(usage_main, stdout);
            return 0;
        }
        for (size_t i = 0; i < ncmd; i++)
            if (strcmp(argv[2], cmds[i].name) == 0) {
                fputs(cmds[i].help, stdout);
                return 0;
            }
        return usage_error(NULL, "unknown command '%s'", argv[2]);
    }
    for (size_t i = 0; i < ncmd; i++) {
        if (strcmp(c, cmds[i].name) != 0)
            continue;
        args a;
        memset(&a, 0, sizeof a);
        a.cmd = cmds[i].name;
        a.fmt = TRAJ_TUM;
        int rc = parse_args(argc, argv, cmds[i].help, &a);
        if (rc == 1)
            return 0;
        if (rc != 0)
            return rc;
        return cmds[i].run(&a);
    }
    return usage_error(NULL, "unknown command '%s' (resample, smooth, mean, fit)", c);
}
