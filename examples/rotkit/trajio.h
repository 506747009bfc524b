/* trajio.h -- reading and writing trajectories for the rotkit command and
 * the example programs (not part of the library).
 *
 * Formats:
 *   TUM    "timestamp tx ty tz qx qy qz qw", whitespace separated, seconds.
 *   EUROC  "timestamp_ns, p_x, p_y, p_z, q_w, q_x, q_y, q_z, ..." (comma
 *          separated, scalar FIRST, integer nanoseconds; extra columns such
 *          as velocities and biases are ignored).
 *   CSV    "t,qx,qy,qz,qw" with an optional header line, seconds, no
 *          positions.
 * In every format, empty lines and lines starting with '#' are skipped.
 *
 * Every malformed line (wrong field count, a field that is not a number, a
 * NaN or Inf, a zero quaternion, a timestamp not strictly after the
 * previous one) is reported on stderr as "FILE:LINE: what" and makes the
 * reader fail; callers exit with status 2 (TRAJ_EXIT_INPUT).
 *
 * Timestamps keep full precision: each sample carries its timestamp text,
 * which writers echo when the unit does not change; EuRoC nanoseconds are
 * kept as 64-bit integers; seconds <-> nanoseconds conversions are exact
 * decimal operations on the text; times computed by the program are printed
 * with the fewest digits that read back to the same double. */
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

/* Streaming reader. times_only: only the first field of each data line is
 * read (any separator, any number of further fields), as for --at FILE. */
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
} traj_reader;

/* path "-" is stdin. Returns 0, or -1 after printing why. */
int traj_reader_open(traj_reader *r, const char *prog, const char *path,
                     traj_format fmt, int times_only);
/* 1: a sample was read; 0: end of input; -1: error (message printed). */
int traj_reader_next(traj_reader *r, traj_sample *s);
void traj_reader_close(traj_reader *r);

/* Library time of a sample: seconds since the origin (which is set from the
 * sample when not yet set). */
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
} traj;

/* Reads a whole file (the arrays are shrunk to fit at the end). origin:
 * read (if set) or set from the first sample.
 * Returns 0; -1 after a message for bad input (exit 2); -2 out of memory
 * (message printed; exit 1). An empty input is an error ("no samples"). */
int traj_read(const char *prog, const char *path, traj_format fmt, unsigned flags,
              traj_origin *origin, traj *out);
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
