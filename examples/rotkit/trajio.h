/* trajio.h -- reading and writing trajectories for the rotkit command and
 * the example programs (not part of the library).
 *
 * Formats:
 *   TUM    "timestamp tx ty tz qx qy qz qw", whitespace separated, seconds;
 *          further columns (e.g. rotkit's --omega wx wy wz) are ignored,
 *          with one note per file.
 *   EUROC  "timestamp_ns, p_x, p_y, p_z, q_w, q_x, q_y, q_z, ..." (comma
 *          separated, scalar FIRST, integer nanoseconds; extra columns such
 *          as velocities and biases are ignored).
 *   CSV    comma separated, seconds. Without a header line:
 *          "t,qx,qy,qz,qw" (no positions). With one (a first data line whose
 *          first field is not a number), the columns are found by name in
 *          any order, case-insensitive, surrounding spaces and double
 *          quotes ignored: the time t | time | timestamp, the quaternion
 *          qx qy qz qw (or q_x q_y q_z q_w; any order, e.g. scalar first),
 *          optionally the position x y z | tx ty tz | px py pz | p_x p_y
 *          p_z; other columns are ignored (one note). A header without the
 *          time or a quaternion component is refused with FILE:LINE and
 *          the names it expected.
 * In every format, empty lines and lines starting with '#' are skipped.
 *
 * Every malformed line (wrong field count, a field that is not a number, a
 * NaN or Inf, a zero quaternion, a timestamp before the previous one) is
 * reported on stderr as "FILE:LINE: what" and makes the reader fail;
 * callers exit with status 2 (TRAJ_EXIT_INPUT). A timestamp equal to the
 * previous one is handled by the reader's duplicate policy (traj_dup_policy:
 * an error by default). An I/O error (a file that cannot be opened or read,
 * out of memory) makes callers exit with status 1 (TRAJ_EXIT_FAIL).
 *
 * A times-only reader (the query times of resample --at) reads the first
 * field of each line (for CSV with a header: the time column), and applies
 * none of the key-file rules: times may repeat and come in any order.
 *
 * Timestamps keep full precision: each sample carries its timestamp text,
 * which writers echo when the unit does not change; EuRoC nanoseconds are
 * kept as 64-bit integers; seconds <-> nanoseconds conversions are exact
 * decimal operations on the text; times computed by the program are printed
 * with the fewest digits that read back to the same double, or exactly on a
 * decimal grid (traj_grid). */
#ifndef ROTKIT_TRAJIO_H
#define ROTKIT_TRAJIO_H

#include <stdio.h>

#include "rotkit.h"

/* Exit statuses of the rotkit command and the examples. */
#define TRAJ_EXIT_OK 0
#define TRAJ_EXIT_FAIL 1  /* I/O error, or the library refused the data */
#define TRAJ_EXIT_INPUT 2 /* usage error or malformed input */

typedef enum traj_format { TRAJ_TUM, TRAJ_EUROC, TRAJ_CSV } traj_format;

/* Parses "tum", "euroc", "csv"; returns 0 on success, -1 otherwise. */
int traj_format_parse(const char *s, traj_format *out);
const char *traj_format_name(traj_format f);
/* 1 when the format's timestamps are integer nanoseconds. */
int traj_format_is_ns(traj_format f);

/* The absolute time that relative times are measured from: the first
 * timestamp of the main input. Library times are seconds since it. */
typedef struct traj_origin {
    int set;
    double s;     /* seconds, for TUM/CSV */
    long long ns; /* nanoseconds (EuRoC; for TUM/CSV converted from the
                     timestamp text when it fits in 64 bits) */
    int ns_ok;    /* ns is valid */
    int is_ns;    /* set from a nanosecond (EuRoC) file */
    int ns_exact; /* ns is the timestamp exactly (no digit below 1 ns) */
    int decimals; /* TUM/CSV: decimals of the timestamp text as written */
} traj_origin;

/* One parsed line. tok points into the reader's buffer (valid until the
 * next call). */
typedef struct traj_sample {
    double t_s;      /* timestamp in seconds as a double (TUM/CSV value) */
    long long t_ns;  /* EuRoC: the exact nanoseconds (>= 0) */
    rot_quat q;      /* normalised */
    rot_vec3 p;      /* zero for CSV */
    const char *tok; /* timestamp text */
    size_t toklen;
    unsigned long line;
} traj_sample;

/* What a key reader does with a timestamp equal to the previous one's
 * (repeated lines in recorded files): TRAJ_DUP_ERROR (default) refuses it
 * with both lines (FILE:LINE) and the --duplicates option; FIRST keeps the
 * first pose of each run of equal times, LAST the last one; MEAN returns
 * the mean of the run, rot_pose_mean(ROT_MEAN_QUAT) (sign-aligned
 * quaternion average, mean position), with the first line's timestamp
 * text. The merged count is stated in one note at the end of the file. */
typedef enum traj_dup_policy {
    TRAJ_DUP_ERROR = 0,
    TRAJ_DUP_FIRST,
    TRAJ_DUP_LAST,
    TRAJ_DUP_MEAN
} traj_dup_policy;

/* Parses "error", "first", "last", "mean"; returns 0, or -1 otherwise. */
int traj_dup_policy_parse(const char *s, traj_dup_policy *out);
const char *traj_dup_policy_name(traj_dup_policy p);

/* Streaming reader. times_only: only the first field of each data line is
 * read (any separator, any number of further fields; the time column of a
 * CSV header), as for --at FILE; no ordering or duplicate rules. The
 * fields below the first group are the reader's own state. */
typedef struct traj_reader {
    FILE *f;
    const char *name; /* for messages: the path, or "<stdin>" */
    const char *prog; /* message prefix */
    traj_format fmt;
    int times_only;
    int close_f;
    unsigned long line;
    int seen_data;
    int have_prev;
    double prev_s;
    long long prev_ns;
    unsigned long prev_line;
    char *buf;
    size_t cap;
    traj_dup_policy dup; /* set with traj_reader_set_duplicates */
    int io_error;        /* the failure was an I/O error (exit 1) */
    /* CSV header: hdr_ncols fields (0: no header), column of each value */
    size_t hdr_ncols;
    int col_t, col_q[4], col_p[3];
    unsigned long hdr_line;
    int noted_extra;
    /* duplicate merging: one sample of look-ahead */
    int have_pend, eof;
    traj_sample pend;
    char *tokb[2];
    size_t tokcap[2];
    int pend_slot;
    rot_pose *grp;
    size_t grp_n, grp_cap;
    unsigned long merged, first_merged_line;
} traj_reader;

/* path "-" is stdin. Returns 0, or -1 after printing why (an I/O error:
 * traj_reader_exit_status gives 1). */
int traj_reader_open(traj_reader *r, const char *prog, const char *path,
                     traj_format fmt, int times_only);
/* The duplicate policy of a key reader (call after open, before the first
 * traj_reader_next; ignored by a times-only reader). */
void traj_reader_set_duplicates(traj_reader *r, traj_dup_policy dup);
/* 1: a sample was read; 0: end of input; -1: error (message printed). */
int traj_reader_next(traj_reader *r, traj_sample *s);
/* The exit status for a failed open or next: TRAJ_EXIT_FAIL after an I/O
 * error (cannot open or read, out of memory), else TRAJ_EXIT_INPUT. */
int traj_reader_exit_status(const traj_reader *r);
void traj_reader_close(traj_reader *r);

/* Library time of a sample: seconds since the origin (which is set from the
 * sample when not yet set). A sample in the other unit than the origin's
 * (EuRoC nanoseconds against a TUM origin, or the reverse) is first
 * converted exactly to the origin's unit (decimal arithmetic on the text),
 * so a time written in either unit gives the same double. */
double traj_time_rel(traj_origin *o, traj_format fmt, const traj_sample *s);

/* A whole trajectory in memory (arrays grow geometrically: memory linear in
 * the number of lines). */
enum { TRAJ_KEEP_TOKENS = 1, TRAJ_TIMES_ONLY = 2 };
typedef struct traj {
    traj_format fmt;
    size_t n, cap;
    double *t;       /* seconds since the origin */
    rot_pose *pose;  /* rotation (normalised) and position; NULL with
                        TRAJ_TIMES_ONLY */
    char *tok;     /* with TRAJ_KEEP_TOKENS: NUL-separated timestamp texts */
    size_t *tok_off;
    size_t tok_len, tok_cap;
    long long ns_last;  /* the last timestamp in integer nanoseconds, */
    int ns_last_exact;  /* when it is exactly that */
} traj;

/* Reads a whole file (the arrays are shrunk to fit at the end). origin:
 * read (if set) or set from the first sample. traj_read refuses repeated
 * timestamps (TRAJ_DUP_ERROR); traj_read_dup applies the policy dup.
 * Returns 0; -1 after a message for bad input (exit 2); -2 after a message
 * for an I/O error or out of memory (exit 1). An empty input is an error
 * ("no samples", -1). */
int traj_read(const char *prog, const char *path, traj_format fmt, unsigned flags,
              traj_origin *origin, traj *out);
int traj_read_dup(const char *prog, const char *path, traj_format fmt, unsigned flags,
                  traj_dup_policy dup, traj_origin *origin, traj *out);

/* The automatic --max-gap: ten times the median of the positive steps
 * t[i+1] - t[i] of n non-decreasing times (for an even count of steps, the
 * mean of the two middle ones); +INFINITY when there is no positive step.
 * Repeated times (zero steps) do not count. Returns 0, or -1 when out of
 * memory (it copies the steps; *out untouched). Shared by resample and
 * smooth. */
int traj_auto_max_gap(const double *t, size_t n, double *out);
#define TRAJ_AUTO_GAP_FACTOR 10.0

/* A --rate grid t0 + k/rate computed exactly in decimal: possible when the
 * origin (the first key time) is exact in integer nanoseconds and 1/rate
 * is a whole number of nanoseconds (rate_text as the user wrote it, e.g.
 * "100", "2.5", "1e3"). Times are printed in the origin's unit: integer
 * nanoseconds, or seconds with the larger of the origin's decimals and
 * the step's (so a 4-decimal TUM file at 100 Hz gives 4-decimal times). */
typedef struct traj_grid {
    long long t0_ns, step_ns;
    int decimals;
    int is_ns;
} traj_grid;
/* 0 and *g set when the grid is exact; -1 otherwise (then print computed
 * times as doubles). */
int traj_grid_init(traj_grid *g, const traj_origin *o, const char *rate_text);
/* The number of grid times t0 + k step <= last_ns (k >= 0); 0 if last_ns
 * is before t0. */
unsigned long long traj_grid_count(const traj_grid *g, long long last_ns);
/* Text of grid time k (NUL-terminated, its length returned), in the
 * origin's unit; -1 if it overflows 64-bit nanoseconds. */
int traj_grid_text(const traj_grid *g, unsigned long long k, char *buf, size_t size);
void traj_free(traj *t);
const char *traj_token(const traj *t, size_t i); /* NULL without tokens */

/* Shortest decimal that reads back as x ("%.15g", "%.16g" or "%.17g"). */
void traj_format_double(char *buf, size_t size, double x);

/* Output. */
typedef struct traj_writer {
    FILE *f;
    traj_format in_fmt;  /* unit of the timestamp texts passed in */
    traj_format out_fmt;
    int omega;           /* append wx wy wz columns */
    int precision;       /* 0: shortest round-trip, else %.<precision>g */
    const traj_origin *origin;
} traj_writer;

void traj_writer_init(traj_writer *w, FILE *f, traj_format in_fmt, traj_format out_fmt,
                      int omega, int precision, const traj_origin *origin);
/* Header line: EuRoC and CSV get one, TUM a '#' comment. */
void traj_write_header(traj_writer *w);
/* tok: the timestamp text (unit of in_fmt) to reproduce, or NULL to print
 * the time origin + t_rel. omega may be NULL when w->omega is 0. */
void traj_write_sample(traj_writer *w, const char *tok, size_t toklen, double t_rel,
                       const rot_quat *q, const rot_vec3 *p, const rot_vec3 *omega);

#endif
