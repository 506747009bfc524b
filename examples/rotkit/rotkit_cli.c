/* rotkit_cli.c -- the `rotkit` command: resample, smooth and average
 * trajectories (TUM, EuRoC CSV, plain CSV) with the rotkit library.
 *
 *   rotkit resample --method KIND (--at FILE | --rate HZ) [-o OUT] IN
 *   rotkit smooth   --method quat|svd|karcher --width N [--kernel K] [-o OUT] IN
 *   rotkit mean     --method karcher|quat|svd|median [-o OUT] IN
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
    "are interpolated separately (decoupled): linearly for slerp, by a natural\n"
    "cubic spline for the other kinds.\n"
    "\n"
    "  --method KIND      slerp | bezier | squad | spline | spline-recursive\n"
    "                     (default spline: Park-Ravani C2 spline; bezier and\n"
    "                     squad are C1, slerp C0; spline-recursive is the\n"
    "                     paper's unstable recursion, for a few keys only)\n"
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

static const char usage_smooth[] =
    "usage: rotkit smooth --width N [--method M] [--kernel K] [options] IN\n"
    "\n"
    "Smooth the rotations of IN with a sliding window of N samples centred on\n"
    "each sample (the window is truncated at the ends and its weights\n"
    "renormalised), and the positions with the same weights. The output has\n"
    "the timestamps of the input. Streams: memory O(N), whatever the length.\n"
    "\n"
    "  --method M         quat (default: sign-aligned quaternion average) |\n"
    "                     svd (chordal mean via SVD) | karcher (geodesic mean)\n"
    "  --width N          window length in samples, odd, >= 1 (required)\n"
    "  --kernel K         box (default) | binomial | gaussian\n"
    "  --sigma S          gaussian standard deviation in samples (default N/6)\n"
    "  --format FMT       input format: tum (default) | euroc | csv\n"
    "  --out-format FMT   output format (default: the input format)\n"
    "  --precision N      significant digits (default: shortest exact)\n"
    "  -o OUT             write OUT (replaced only if the run succeeds)\n"
    "  -h, --help         this text\n";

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
    "  -h, --help         this text\n";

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
    int omega;
    int force;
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
                                         NULL};
    for (int i = 0; common[i]; i++)
        if (strcmp(opt, common[i]) == 0)
            return 1;
    const char *const *list = strcmp(cmd, "resample") == 0 ? resample
                              : strcmp(cmd, "smooth") == 0 ? smooth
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
        if (strcmp(name, "omega") == 0 || strcmp(name, "force") == 0) {
            if (val)
                return usage_error(a->cmd, "--%s takes no value", name);
            if (name[0] == 'o')
                a->omega = 1;
            else
                a->force = 1;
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
        {"spline-recursive", ROT_CURVE_SPLINE_RECURSIVE}};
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

static int cmd_resample(const args *a)
{
    rot_curve_kind kind = ROT_CURVE_SPLINE;
    if (a->method && parse_kind(a->method, &kind) != 0)
        return usage_error(a->cmd, "unknown method '%s' (slerp, bezier, squad, spline, spline-recursive)",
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
     * the chosen kind, the position of the body origin a linear (slerp) or
     * a cubic spline (the other kinds: natural, or periodic with --end
     * periodic), whatever the library's default for the kind. */
    rot_pose_curve_options popt = ROT_POSE_CURVE_OPTIONS_INIT;
    popt.rotation = opt;
    popt.translation = kind == ROT_CURVE_SLERP ? ROT_POSE_TRANSLATION_LINEAR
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
            const char *tok = NULL;
            size_t toklen = 0;
            char gbuf[64];
            if (a->at) {
                tok = traj_token(&at, src[j]);
                toklen = strlen(tok);
            } else if (exact_grid) {
                int l = traj_grid_text(&grid, src[j], gbuf, sizeof gbuf);
                if (l > 0) {
                    tok = gbuf;
                    toklen = (size_t)l;
                }
            }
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

#define TOKMAX 80

/* The last `width` input samples: what an output needs besides its pose
 * (its timestamp text and line, and its input sign). */
typedef struct ring {
    size_t width;
    rot_quat *q;
    unsigned long *line;
    char (*tok)[TOKMAX];
} ring;

static void smooth_emit(traj_writer *wr, const ring *rg, size_t j, rot_pose p)
{
    size_t slot = j % rg->width;
    /* output sign follows the input sample (easier to compare) */
    const rot_quat *in = &rg->q[slot];
    rot_quat q = p.q;
    if (q.x * in->x + q.y * in->y + q.z * in->z + q.w * in->w < 0) {
        q.x = -q.x;
        q.y = -q.y;
        q.z = -q.z;
        q.w = -q.w;
    }
    traj_write_sample(wr, rg->tok[slot], strlen(rg->tok[slot]), 0.0, &q, &p.t, NULL);
}

static int smooth_window_error(const args *a, const ring *rg, rot_status st, size_t j)
{
    const char *why = st == ROT_EDEGENERATE
                          ? "the window spans too much rotation for a mean (use a smaller --width)"
                      : st == ROT_ENOCONV ? "the Karcher iteration did not converge"
                                          : rot_strerror(st);
    const char *name = strcmp(a->in, "-") == 0 ? "<stdin>" : a->in;
    fprintf(stderr, "%s smooth: %s:%lu: window around sample %zu (t = %s): %s\n", PROG, name,
            rg->line[j % rg->width], j, rg->tok[j % rg->width], why);
    return TRAJ_EXIT_FAIL;
}

static int cmd_smooth(const args *a)
{
    rot_smooth_method method = ROT_SMOOTH_QUAT;
    if (a->method && parse_smooth_method(a->method, &method) != 0)
        return usage_error(a->cmd, "unknown method '%s' (quat, svd, karcher)", a->method);
    if (!a->width)
        return usage_error(a->cmd, "--width N is required%s", "");
    size_t width;
    if (parse_size_arg(a->cmd, "--width", a->width, &width) != 0 || width % 2 == 0)
        return usage_error(a->cmd, "--width must be an odd positive integer, got '%s'", a->width);
    const char *kernel = a->kernel ? a->kernel : "box";
    if (a->sigma && strcmp(kernel, "gaussian") != 0)
        return usage_error(a->cmd, "--sigma is only for --kernel gaussian%s", "");
    double sigma = (double)width / 6.0;
    if (a->sigma && (parse_double_arg(a->cmd, "--sigma", a->sigma, &sigma) != 0 || !(sigma > 0)))
        return usage_error(a->cmd, "--sigma must be a positive number of samples, got '%s'", a->sigma);
    int precision;
    if (parse_precision(a, &precision) != 0)
        return TRAJ_EXIT_INPUT;

    int status = TRAJ_EXIT_OK;
    double *w = malloc(width * sizeof *w);
    ring rg;
    rg.width = width;
    rg.q = malloc(width * sizeof *rg.q);
    rg.line = malloc(width * sizeof *rg.line);
    rg.tok = malloc(width * sizeof *rg.tok);
    rot_pose *flushed = malloc((width / 2 + 1) * sizeof *flushed);
    rot_pose_smoother *sm = NULL;
    traj_reader rd;
    memset(&rd, 0, sizeof rd);
    outfile of;
    memset(&of, 0, sizeof of);
    if (!w || !rg.q || !rg.line || !rg.tok || !flushed) {
        fprintf(stderr, "%s smooth: out of memory (--width %zu)\n", PROG, width);
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    rot_status st;
    if (strcmp(kernel, "box") == 0)
        st = rot_smooth_kernel_box(width, w);
    else if (strcmp(kernel, "binomial") == 0)
        st = rot_smooth_kernel_binomial(width, w);
    else if (strcmp(kernel, "gaussian") == 0)
        st = rot_smooth_kernel_gaussian(width, sigma, w);
    else {
        status = usage_error(a->cmd, "unknown kernel '%s' (box, binomial, gaussian)", kernel);
        goto done;
    }
    if (st != ROT_OK) {
        status = lib_error(a->cmd, "kernel", st);
        goto done;
    }
    /* the rotations and the positions of the body origin, with the same
     * kernel (rotkit's streaming pose smoother) */
    st = rot_pose_smoother_create(method, w, width, NULL, NULL, &sm);
    if (st != ROT_OK) {
        status = lib_error(a->cmd, "cannot create the smoother", st);
        goto done;
    }
    if (traj_reader_open(&rd, PROG, a->in, a->fmt, 0) != 0) {
        status = TRAJ_EXIT_INPUT;
        goto done;
    }
    if (outfile_open(&of, PROG, a->out) != 0) {
        status = TRAJ_EXIT_FAIL;
        goto done;
    }
    traj_origin origin = {0};
    traj_writer wr;
    traj_writer_init(&wr, of.f, a->fmt, a->out_fmt, 0, precision, &origin);
    traj_write_header(&wr);
    size_t pushed = 0, emitted = 0;
    traj_sample s;
    int got;
    rot_smooth_info info;
    while ((got = traj_reader_next(&rd, &s)) == 1) {
        (void)traj_time_rel(&origin, a->fmt, &s);
        if (s.toklen >= TOKMAX) {
            fprintf(stderr, "%s smooth: %s:%lu: timestamp longer than %d characters\n", PROG,
                    rd.name, s.line, TOKMAX - 1);
            status = TRAJ_EXIT_INPUT;
            goto done;
        }
        size_t slot = pushed % width;
        rg.q[slot] = s.q;
        rg.line[slot] = s.line;
        memcpy(rg.tok[slot], s.tok, s.toklen);
        rg.tok[slot][s.toklen] = '\0';
        rot_pose in = {s.q, s.p}, out;
        size_t n_out = 0;
        st = rot_pose_smoother_push(sm, &in, &out, &n_out, &info);
        pushed++;
        if (st != ROT_OK) {
            status = smooth_window_error(a, &rg, st, emitted);
            goto done;
        }
        if (n_out == 1) {
            smooth_emit(&wr, &rg, emitted, out);
            emitted++;
        }
    }
    if (got < 0) {
        status = TRAJ_EXIT_INPUT;
        goto done;
    }
    if (pushed == 0) {
        fprintf(stderr, "%s smooth: %s: no samples\n", PROG, rd.name);
        status = TRAJ_EXIT_INPUT;
        goto done;
    }
    size_t n_out = 0;
    st = rot_pose_smoother_flush(sm, flushed, &n_out, &info);
    for (size_t k = 0; k < n_out; k++, emitted++)
        smooth_emit(&wr, &rg, emitted, flushed[k]);
    if (st != ROT_OK) {
        status = smooth_window_error(a, &rg, st, emitted);
        goto done;
    }
    if (outfile_commit(&of) != 0)
        status = TRAJ_EXIT_FAIL;
done:
    if (status != TRAJ_EXIT_OK)
        outfile_abort(&of);
    traj_reader_close(&rd);
    rot_pose_smoother_free(sm);
    free(w);
    free(rg.q);
    free(rg.line);
    free(rg.tok);
    free(flushed);
    return status;
}


/* ---- mean ------------------------------------------------------------------ */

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
    traj_origin origin = {0};
    traj tr;
    int rc = traj_read(PROG, a->in, a->fmt, 0, &origin, &tr);
    if (rc != 0)
        return rc == -1 ? TRAJ_EXIT_INPUT : TRAJ_EXIT_FAIL;
    int status = TRAJ_EXIT_OK;
    /* Decoupled mean pose (rotkit's SE(3) module): the rotation mean by the
     * method, the plain mean of the positions. */
    rot_pose mp;
    rot_mean_info info = {0, 0};
    rot_status st = rot_pose_mean(method, tr.pose, NULL, tr.n, NULL, NULL, &mp, &info);
    if (st != ROT_OK) {
        const char *name = strcmp(a->in, "-") == 0 ? "<stdin>" : a->in;
        if (st == ROT_EDEGENERATE)
            fprintf(stderr, "%s mean: %s: the %s mean of these %zu rotations is not unique "
                            "(they are spread too widely): %s\n",
                    PROG, name, a->method ? a->method : "karcher", tr.n, rot_strerror(st));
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
    double nn = (double)tr.n;
    rot_quat q = mp.q;
    rot_vec3 p = mp.t;
    outfile of;
    if (outfile_open(&of, PROG, a->out) != 0) {
        traj_free(&tr);
        return TRAJ_EXIT_FAIL;
    }
    traj_writer wr;
    traj_writer_init(&wr, of.f, a->fmt, a->out_fmt, 0, precision, &origin);
    traj_write_header(&wr);
    traj_write_sample(&wr, NULL, 0, tacc / nn, &q, &p, NULL);
    if (outfile_commit(&of) != 0)
        status = TRAJ_EXIT_FAIL;
    traj_free(&tr);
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
                {"mean", usage_mean, cmd_mean}};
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
    return usage_error(NULL, "unknown command '%s' (resample, smooth, mean)", c);
}
