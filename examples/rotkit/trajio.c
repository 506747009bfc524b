/* trajio.c -- trajectory readers and writers (see trajio.h). */
#include "trajio.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

int traj_format_parse(const char *s, traj_format *out)
{
    if (strcmp(s, "tum") == 0)
        *out = TRAJ_TUM;
    else if (strcmp(s, "euroc") == 0)
        *out = TRAJ_EUROC;
    else if (strcmp(s, "csv") == 0)
        *out = TRAJ_CSV;
    else
        return -1;
    return 0;
}

const char *traj_format_name(traj_format f)
{
    switch (f) {
    case TRAJ_TUM: return "tum";
    case TRAJ_EUROC: return "euroc";
    case TRAJ_CSV: return "csv";
    }
    return "?";
}

int traj_format_is_ns(traj_format f) { return f == TRAJ_EUROC; }

/* ---- exact decimal conversions ---------------------------------------- */

/* Decimal text [+-]digits[.digits][(e|E)[+-]digits] to integer nanoseconds,
 * rounded half to even. Returns 0, or -1 if the text is not of that form or
 * the value does not fit in a long long. When not NULL, *exact is 1 if no
 * non-zero digit was rounded off, and *decimals the number of decimals of
 * the text as written (fraction digits minus the exponent, >= 0; trailing
 * zeros count: "1.50" has 2). */
static int sec_text_to_ns_ex(const char *s, size_t len, long long *out, int *exact,
                             int *decimals)
{
    size_t i = 0;
    int neg = 0;
    if (i < len && (s[i] == '+' || s[i] == '-'))
        neg = s[i++] == '-';
    char dig[64];
    size_t nd = 0;
    long exp10 = 0, frac = 0;
    int any = 0, dot = 0;
    for (; i < len; i++) {
        char c = s[i];
        if (c >= '0' && c <= '9') {
            any = 1;
            if (dot)
                frac++;
            if (nd == 0 && c == '0') {
                if (dot)
                    exp10--;
                continue;
            }
            if (nd >= sizeof dig)
                return -1;
            dig[nd++] = c;
            if (dot)
                exp10--;
        } else if (c == '.' && !dot) {
            dot = 1;
        } else {
            break;
        }
    }
    if (!any)
        return -1;
    long e = 0;
    int eneg = 0;
    if (i < len) {
        if (s[i] != 'e' && s[i] != 'E')
            return -1;
        i++;
        if (i < len && (s[i] == '+' || s[i] == '-'))
            eneg = s[i++] == '-';
        int edig = 0;
        for (; i < len && s[i] >= '0' && s[i] <= '9'; i++, edig = 1) {
            if (e > 100000)
                return -1;
            e = e * 10 + (s[i] - '0');
        }
        if (!edig || i != len)
            return -1;
        exp10 += eneg ? -e : e;
    }
    long decs = frac - (eneg ? -e : e);
    /* value = dig * 10^exp10 seconds = dig * 10^(exp10 + 9) ns */
    long shift = exp10 + 9;
    long keep_l = (long)nd + (shift < 0 ? shift : 0);
    int ex = 1;
    long long v = 0;
    if (keep_l < 0) { /* below 0.1 ns: rounds to 0 */
        ex = nd == 0;
    } else {
        size_t keep = (size_t)keep_l;
        for (size_t k = 0; k < keep; k++) {
            int d = dig[k] - '0';
            if (v > (LLONG_MAX - d) / 10)
                return -1;
            v = v * 10 + d;
        }
        if (shift > 0) {
            for (long k = 0; k < shift; k++) {
                if (v > LLONG_MAX / 10)
                    return -1;
                v *= 10;
            }
        } else if (keep < nd) { /* round half to even on the dropped digits */
            int first = dig[keep] - '0';
            int rest = 0;
            for (size_t k = keep + 1; k < nd; k++)
                rest |= dig[k] != '0';
            ex = first == 0 && !rest;
            if (first > 5 || (first == 5 && (rest || (v & 1)))) {
                if (v == LLONG_MAX)
                    return -1;
                v++;
            }
        }
    }
    *out = neg ? -v : v;
    if (exact)
        *exact = ex;
    if (decimals)
        *decimals = decs > 0 ? (decs > 1000 ? 1000 : (int)decs) : 0;
    return 0;
}

static int sec_text_to_ns(const char *s, size_t len, long long *out)
{
    return sec_text_to_ns_ex(s, len, out, NULL, NULL);
}

/* Integer nanoseconds as exact decimal seconds, trailing zeros dropped. */
static void ns_to_sec_text(long long ns, char *buf, size_t size)
{
    unsigned long long u = ns < 0 ? 0ull - (unsigned long long)ns : (unsigned long long)ns;
    unsigned long long ip = u / 1000000000ull, fp = u % 1000000000ull;
    if (fp == 0) {
        snprintf(buf, size, "%s%llu", ns < 0 ? "-" : "", ip);
        return;
    }
    char frac[16];
    snprintf(frac, sizeof frac, "%09llu", fp);
    size_t l = strlen(frac);
    while (l > 1 && frac[l - 1] == '0')
        frac[--l] = '\0';
    snprintf(buf, size, "%s%llu.%s", ns < 0 ? "-" : "", ip, frac);
}

/* a + round(d) without overflow (saturating at the long long range). */
static long long ns_add(long long a, double d)
{
    if (!(fabs(d) < 9.2e18))
        return d > 0 ? LLONG_MAX : LLONG_MIN;
    long long r = llround(d);
    if (r > 0 && a > LLONG_MAX - r)
        return LLONG_MAX;
    if (r < 0 && a < LLONG_MIN - r)
        return LLONG_MIN;
    return a + r;
}

/* Seconds x as integer nanoseconds; beyond the 64-bit range (about 292
 * years), the nearest double's digits. */
static void sec_double_to_ns_text(double x, char *buf, size_t size)
{
    double d = x * 1e9;
    if (fabs(d) < 9.2e18)
        snprintf(buf, size, "%lld", llround(d));
    else
        snprintf(buf, size, "%.0f", d);
}

/* Shortest round-trip printing. printf is the costly part, so the 17
 * significant digits of x are printed once ("%.16e", correctly rounded by
 * the C library) and the 16- and 15-digit candidates are rounded from that
 * text. That equals rounding x itself unless the dropped digits are exactly
 * "5" (16) or "50" (15), where double rounding could differ: then printf
 * is asked directly. The fewest digits that strtod reads back as x win;
 * the result is written as "%.<P>g" would write it (the same text as
 * trying "%.15g", "%.16g", "%.17g" in turn, at about half the cost). */

/* digits: P significant digits (no dot), exp10: decimal exponent of the
 * first; writes the %.<P>g form (trailing zeros dropped). */
static void write_g(char *buf, size_t size, int neg, const char *digits, int P, int exp10)
{
    int nd = P;
    while (nd > 1 && digits[nd - 1] == '0')
        nd--;
    char out[64];
    size_t k = 0;
    if (neg)
        out[k++] = '-';
    if (exp10 < -4 || exp10 >= P) {
        out[k++] = digits[0];
        if (nd > 1) {
            out[k++] = '.';
            for (int i = 1; i < nd; i++)
                out[k++] = digits[i];
        }
        snprintf(out + k, sizeof out - k, "e%c%02d", exp10 < 0 ? '-' : '+',
                 exp10 < 0 ? -exp10 : exp10);
    } else if (exp10 >= 0) {
        for (int i = 0; i <= exp10; i++)
            out[k++] = i < nd ? digits[i] : '0';
        if (nd > exp10 + 1) {
            out[k++] = '.';
            for (int i = exp10 + 1; i < nd; i++)
                out[k++] = digits[i];
        }
        out[k] = '\0';
    } else {
        out[k++] = '0';
        out[k++] = '.';
        for (int i = 0; i < -exp10 - 1; i++)
            out[k++] = '0';
        for (int i = 0; i < nd; i++)
            out[k++] = digits[i];
        out[k] = '\0';
    }
    snprintf(buf, size, "%s", out);
}

/* Rounds the 17 digits d17 to P < 17 digits (half up: ties were excluded
 * by the caller) into dst; *exp10 is incremented on a carry out. */
static void round_digits(const char *d17, int P, char *dst, int *exp10)
{
    memcpy(dst, d17, (size_t)P);
    if (d17[P] >= '5') {
        int i = P - 1;
        while (i >= 0 && dst[i] == '9')
            dst[i--] = '0';
        if (i >= 0) {
            dst[i]++;
        } else { /* 99..9 -> 100..0 */
            dst[0] = '1';
            (*exp10)++;
        }
    }
}

void traj_format_double(char *buf, size_t size, double x)
{
    if (!isfinite(x) || x == 0.0) {
        snprintf(buf, size, "%.17g", x);
        return;
    }
    char e17[40];
    snprintf(e17, sizeof e17, "%.16e", x); /* [-]d.dddddddddddddddde[+-]xx */
    const char *p = e17;
    int neg = *p == '-';
    if (neg)
        p++;
    char d17[17];
    d17[0] = p[0];
    memcpy(d17 + 1, p + 2, 16);
    int exp10 = atoi(p + 19);
    int best = 17, best_exp = exp10;
    char best_d[17];
    memcpy(best_d, d17, 17);
    for (int P = 16; P >= 15; P--) {
        char d[17], tmp[40];
        int e = exp10;
        int tie = P == 16 ? d17[16] == '5' : (d17[15] == '5' && d17[16] == '0');
        if (tie) { /* let printf round x itself */
            snprintf(tmp, sizeof tmp, "%.*e", P - 1, x);
            const char *q = tmp + neg;
            d[0] = q[0];
            memcpy(d + 1, q + 2, (size_t)(P - 1));
            e = atoi(q + 2 + (P - 1) + 1);
        } else {
            round_digits(d17, P, d, &e);
        }
        write_g(tmp, sizeof tmp, neg, d, P, e);
        if (strtod(tmp, NULL) != x)
            continue; /* (15 digits may still read back when 16 do not) */
        best = P;
        best_exp = e;
        memcpy(best_d, d, (size_t)P);
    }
    write_g(buf, size, neg, best_d, best, best_exp);
}

/* ---- reader ------------------------------------------------------------ */

int traj_dup_policy_parse(const char *s, traj_dup_policy *out)
{
    static const char *const names[] = {"error", "first", "last", "mean"};
    for (int i = 0; i < 4; i++)
        if (strcmp(s, names[i]) == 0) {
            *out = (traj_dup_policy)i;
            return 0;
        }
    return -1;
}

const char *traj_dup_policy_name(traj_dup_policy p)
{
    switch (p) {
    case TRAJ_DUP_ERROR: return "error";
    case TRAJ_DUP_FIRST: return "first";
    case TRAJ_DUP_LAST: return "last";
    case TRAJ_DUP_MEAN: return "mean";
    }
    return "?";
}

static void rerr_at(const traj_reader *r, unsigned long line, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: %s:%lu: ", r->prog, r->name, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

#define rerr(r, ...) rerr_at((r), (r)->line, __VA_ARGS__)

static void oom(traj_reader *r)
{
    fprintf(stderr, "%s: %s: out of memory\n", r->prog, r->name);
    r->io_error = 1;
}

int traj_reader_open(traj_reader *r, const char *prog, const char *path,
                     traj_format fmt, int times_only)
{
    memset(r, 0, sizeof *r);
    r->prog = prog;
    r->fmt = fmt;
    r->times_only = times_only;
    if (strcmp(path, "-") == 0) {
        r->f = stdin;
        r->name = "<stdin>";
    } else {
        r->f = fopen(path, "r");
        r->name = path;
        if (!r->f) {
            fprintf(stderr, "%s: cannot open %s: %s\n", prog, path, strerror(errno));
            r->io_error = 1;
            return -1;
        }
        r->close_f = 1;
    }
    return 0;
}

void traj_reader_set_duplicates(traj_reader *r, traj_dup_policy dup) { r->dup = dup; }

int traj_reader_exit_status(const traj_reader *r)
{
    return r->io_error ? TRAJ_EXIT_FAIL : TRAJ_EXIT_INPUT;
}

void traj_reader_close(traj_reader *r)
{
    if (r->close_f && r->f)
        fclose(r->f);
    r->f = NULL;
    free(r->buf);
    r->buf = NULL;
    free(r->tokb[0]);
    free(r->tokb[1]);
    r->tokb[0] = r->tokb[1] = NULL;
    free(r->grp);
    r->grp = NULL;
}

/* Reads one line into r->buf without its end-of-line. 1 = line, 0 = EOF,
 * -1 = error. */
static int read_line(traj_reader *r, size_t *len)
{
    if (!r->buf) {
        r->cap = 256;
        r->buf = malloc(r->cap);
        if (!r->buf) {
            oom(r);
            return -1;
        }
    }
    size_t n = 0;
    for (;;) {
        if (!fgets(r->buf + n, (int)(r->cap - n > INT_MAX ? INT_MAX : r->cap - n), r->f)) {
            if (ferror(r->f)) {
                fprintf(stderr, "%s: %s: read error: %s\n", r->prog, r->name, strerror(errno));
                r->io_error = 1;
                return -1;
            }
            if (n == 0)
                return 0;
            break;
        }
        n += strlen(r->buf + n);
        if (n > 0 && r->buf[n - 1] == '\n')
            break;
        if (n + 1 < r->cap) /* EOF without a newline */
            continue;
        if (r->cap > ((size_t)1 << 24)) {
            r->line++;
            rerr(r, "line longer than 16 MiB");
            return -1;
        }
        char *nb = realloc(r->buf, r->cap * 2);
        if (!nb) {
            oom(r);
            return -1;
        }
        r->buf = nb;
        r->cap *= 2;
    }
    while (n > 0 && (r->buf[n - 1] == '\n' || r->buf[n - 1] == '\r'))
        r->buf[--n] = '\0';
    r->line++;
    if (r->line == 1 && n >= 3 && memcmp(r->buf, "\xEF\xBB\xBF", 3) == 0) {
        /* a UTF-8 byte order mark (written by some editors) */
        memmove(r->buf, r->buf + 3, n - 2);
        n -= 3;
    }
    *len = n;
    return 1;
}

typedef struct field { const char *s; size_t len; } field;

#define MAX_FIELDS 32

static int is_ws(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

/* Splits on whitespace (sep == 0) or on sep with surrounding whitespace
 * trimmed. Returns the number of fields (at most MAX_FIELDS + 1 to signal
 * "too many"). */
static size_t split(const char *s, size_t len, char sep, field *f)
{
    size_t n = 0, i = 0;
    if (sep == 0) {
        while (i < len) {
            while (i < len && is_ws(s[i]))
                i++;
            if (i >= len)
                break;
            size_t b = i;
            while (i < len && !is_ws(s[i]))
                i++;
            if (n < MAX_FIELDS)
                f[n] = (field){s + b, i - b};
            if (++n > MAX_FIELDS)
                return n;
        }
        return n;
    }
    for (;;) {
        size_t b = i;
        while (i < len && s[i] != sep)
            i++;
        size_t e = i;
        while (b < e && is_ws(s[b]))
            b++;
        while (e > b && is_ws(s[e - 1]))
            e--;
        if (n < MAX_FIELDS)
            f[n] = (field){s + b, e - b};
        if (++n > MAX_FIELDS)
            return n;
        if (i >= len)
            break;
        i++; /* skip sep */
    }
    return n;
}

/* 0: ok; -1: not a number; -2: NaN or Inf. */
static int parse_double(const field *f, double *out)
{
    char tmp[80];
    if (f->len == 0 || f->len >= sizeof tmp)
        return -1;
    memcpy(tmp, f->s, f->len);
    tmp[f->len] = '\0';
    char *end;
    double x = strtod(tmp, &end);
    if (end != tmp + f->len)
        return -1;
    if (!isfinite(x))
        return -2;
    *out = x;
    return 0;
}

/* A non-negative integer (EuRoC nanoseconds since the epoch); so that
 * differences of two never overflow. */
static int parse_ns(const field *f, long long *out)
{
    size_t i = 0;
    if (f->len > 0 && f->s[0] == '+')
        i = 1;
    if (i >= f->len)
        return -1;
    long long v = 0;
    for (; i < f->len; i++) {
        char c = f->s[i];
        if (c < '0' || c > '9')
            return -1;
        if (v > (LLONG_MAX - (c - '0')) / 10)
            return -1;
        v = v * 10 + (c - '0');
    }
    *out = v;
    return 0;
}

static int numeric_field(const field *f)
{
    double x;
    return parse_double(f, &x) != -1;
}

static int check_number(traj_reader *r, const field *f, const char *what, double *out)
{
    int e = parse_double(f, out);
    if (e == -1) {
        rerr(r, "%s is not a number: '%.*s'", what, (int)(f->len > 40 ? 40 : f->len), f->s);
        return -1;
    }
    if (e == -2) {
        rerr(r, "%s is NaN or infinite: '%.*s'", what, (int)f->len, f->s);
        return -1;
    }
    return 0;
}

/* ---- CSV header ---- */

/* Column roles of a CSV header: 0 time, 1..4 qx qy qz qw, 5..7 x y z. */
enum { COL_T = 0, COL_QX, COL_QY, COL_QZ, COL_QW, COL_X, COL_Y, COL_Z, NCOL_ROLES };

static const char *const col_role_name[NCOL_ROLES] = {"t", "qx", "qy", "qz", "qw",
                                                      "x", "y", "z"};

/* The role of a header name (-1: not one rotkit reads). */
static int col_role(const field *f)
{
    static const struct { const char *name; int role; } names[] = {
        {"t", COL_T},    {"time", COL_T},  {"timestamp", COL_T}, {"qx", COL_QX},
        {"q_x", COL_QX}, {"qy", COL_QY},   {"q_y", COL_QY},      {"qz", COL_QZ},
        {"q_z", COL_QZ}, {"qw", COL_QW},   {"q_w", COL_QW},      {"x", COL_X},
        {"tx", COL_X},   {"px", COL_X},    {"p_x", COL_X},       {"y", COL_Y},
        {"ty", COL_Y},   {"py", COL_Y},    {"p_y", COL_Y},       {"z", COL_Z},
        {"tz", COL_Z},   {"pz", COL_Z},    {"p_z", COL_Z}};
    const char *s = f->s;
    size_t len = f->len;
    if (len >= 2 && s[0] == '"' && s[len - 1] == '"') {
        s++;
        len -= 2;
        while (len > 0 && is_ws(*s)) {
            s++;
            len--;
        }
        while (len > 0 && is_ws(s[len - 1]))
            len--;
    }
    char low[16];
    if (len == 0 || len >= sizeof low)
        return -1;
    for (size_t i = 0; i < len; i++) {
        char c = s[i];
        low[i] = (char)(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    }
    low[len] = '\0';
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(low, names[i].name) == 0)
            return names[i].role;
    return -1;
}

#define CSV_EXPECTED                                                                     \
    "t (or time, timestamp), qx, qy, qz, qw (or q_x ... q_w; any order), optionally x, " \
    "y, z (or tx ty tz, px py pz, p_x p_y p_z)"

/* Maps the header line's nf fields f (the line: line[0..len-1]) to columns. times_only: only the time
 * column is looked for (its absence is not an error: the first column is
 * read). 0, or -1 after a message. */
static int csv_header(traj_reader *r, const field *f, size_t nf, const char *line, size_t len)
{
    int col[NCOL_ROLES];
    for (int k = 0; k < NCOL_ROLES; k++)
        col[k] = -1;
    if (nf > MAX_FIELDS) {
        if (r->times_only)
            nf = MAX_FIELDS;
        else {
            rerr(r, "CSV header with more than %d columns", MAX_FIELDS);
            return -1;
        }
    }
    size_t ignored = 0;
    char ign[120];
    size_t ign_len = 0;
    ign[0] = '\0';
    for (size_t i = 0; i < nf; i++) {
        int role = col_role(&f[i]);
        if (role < 0) {
            if (ign_len < 80) {
                int w = snprintf(ign + ign_len, sizeof ign - ign_len, "%s'%.*s'",
                                 ignored ? ", " : "", (int)(f[i].len > 20 ? 20 : f[i].len),
                                 f[i].s);
                ign_len += w > 0 ? (size_t)w : 0;
                if (ign_len >= sizeof ign)
                    ign_len = sizeof ign - 1;
            }
            ignored++;
            continue;
        }
        if (col[role] >= 0) {
            if (r->times_only && role != COL_T)
                continue;
            rerr(r, "CSV header names the column %s twice (columns %d and %zu)",
                 col_role_name[role], col[role] + 1, i + 1);
            return -1;
        }
        col[role] = (int)i;
    }
    r->hdr_line = r->line;
    r->hdr_ncols = nf;
    r->col_t = col[COL_T] >= 0 ? col[COL_T] : 0;
    if (r->times_only)
        return 0;
    int missing = col[COL_T] < 0 || col[COL_QX] < 0 || col[COL_QY] < 0 || col[COL_QZ] < 0 ||
                  col[COL_QW] < 0;
    int npos = (col[COL_X] >= 0) + (col[COL_Y] >= 0) + (col[COL_Z] >= 0);
    if (missing || (npos != 0 && npos != 3)) {
        char miss[64];
        size_t ml = 0;
        miss[0] = '\0';
        for (int k = 0; k < NCOL_ROLES; k++) {
            int need = k <= COL_QW || npos != 0;
            if (need && col[k] < 0)
                ml += (size_t)snprintf(miss + ml, sizeof miss - ml, "%s%s", ml ? " " : "",
                                       col_role_name[k]);
        }
        rerr(r, "CSV header '%.*s' lacks %s; expected the columns " CSV_EXPECTED,
             (int)(len > 200 ? 200 : len), line, miss);
        return -1;
    }
    for (int k = 0; k < 4; k++)
        r->col_q[k] = col[COL_QX + k];
    for (int k = 0; k < 3; k++)
        r->col_p[k] = npos ? col[COL_X + k] : -1;
    if (ignored)
        fprintf(stderr, "%s: note: %s:%lu: %zu CSV column%s ignored: %s%s\n", r->prog, r->name,
                r->line, ignored, ignored > 1 ? "s" : "", ign, ign_len >= 80 ? ", ..." : "");
    return 0;
}

/* One data line as read, with the ordering rules of key files. *dup: the
 * time equals the previous sample's (only without TRAJ_DUP_ERROR: with it,
 * that is an error). */
static int raw_next(traj_reader *r, traj_sample *s, int *dup)
{
    field f[MAX_FIELDS];
    *dup = 0;
    for (;;) {
        size_t len;
        int got = read_line(r, &len);
        if (got <= 0)
            return got;
        const char *b = r->buf;
        size_t i = 0;
        while (i < len && is_ws(b[i]))
            i++;
        if (i == len || b[i] == '#')
            continue;
        size_t nf;
        if (r->times_only && r->fmt != TRAJ_CSV) {
            /* first field up to whitespace or a comma */
            size_t e = i;
            while (e < len && !is_ws(b[e]) && b[e] != ',')
                e++;
            f[0] = (field){b + i, e - i};
            nf = 1;
        } else {
            nf = split(b, len, r->fmt == TRAJ_TUM ? 0 : ',', f);
        }
        /* A CSV header (or a header of a --at file): a first data line whose
         * first field is not a number. */
        if (!r->seen_data && (r->fmt == TRAJ_CSV || r->times_only) && nf > 0 &&
            !numeric_field(&f[0])) {
            r->seen_data = 1;
            if (r->fmt == TRAJ_CSV && csv_header(r, f, nf, b + i, len - i) != 0)
                return -1;
            continue;
        }
        r->seen_data = 1;
        memset(s, 0, sizeof *s);
        s->line = r->line;
        size_t tcol = 0;
        if (r->times_only) {
            if (r->hdr_ncols) {
                tcol = (size_t)r->col_t;
                if (nf <= tcol) {
                    rerr(r, "no field %zu (the time column of the header on line %lu)",
                         tcol + 1, r->hdr_line);
                    return -1;
                }
            }
        } else {
            size_t need = r->fmt == TRAJ_CSV ? (r->hdr_ncols ? r->hdr_ncols : 5) : 8;
            const char *layout = r->fmt == TRAJ_TUM   ? "timestamp tx ty tz qx qy qz qw"
                                 : r->fmt == TRAJ_CSV ? "t,qx,qy,qz,qw"
                                                      : "timestamp_ns,p_x,p_y,p_z,q_w,q_x,q_y,q_z,...";
            int bad = r->fmt == TRAJ_CSV ? nf != need : nf < need;
            if (bad) {
                const char *hint = "";
                if (r->fmt == TRAJ_TUM && memchr(b, ',', len))
                    hint = " (comma-separated: try --format euroc or --format csv)";
                if (r->fmt == TRAJ_CSV && r->hdr_ncols) {
                    if (nf > MAX_FIELDS)
                        rerr(r, "expected %zu fields (as the header on line %lu), found more",
                             need, r->hdr_line);
                    else
                        rerr(r, "expected %zu fields (as the header on line %lu), found %zu",
                             need, r->hdr_line, nf);
                } else if (nf > MAX_FIELDS)
                    rerr(r, "expected %zu fields (%s), found more than %d%s", need, layout,
                         MAX_FIELDS, hint);
                else
                    rerr(r, "expected %s%zu fields (%s), found %zu%s",
                         r->fmt == TRAJ_CSV ? "" : "at least ", need, layout, nf, hint);
                return -1;
            }
            if (r->fmt == TRAJ_TUM && nf > need && !r->noted_extra) {
                r->noted_extra = 1;
                fprintf(stderr, "%s: note: %s:%lu: %s%zu columns: only the first 8 (%s) are "
                                "read, further columns are ignored\n",
                        r->prog, r->name, r->line, nf > MAX_FIELDS ? "more than " : "",
                        nf > MAX_FIELDS ? (size_t)MAX_FIELDS : nf, layout);
            }
            if (r->fmt == TRAJ_CSV && r->hdr_ncols)
                tcol = (size_t)r->col_t;
        }
        /* timestamp */
        const field *ft = &f[tcol];
        s->tok = ft->s;
        s->toklen = ft->len;
        if (r->fmt == TRAJ_EUROC) {
            if (parse_ns(ft, &s->t_ns) != 0) {
                double x;
                rerr(r, "timestamp is not a non-negative integer number of nanoseconds: "
                        "'%.*s'%s",
                     (int)(ft->len > 40 ? 40 : ft->len), ft->s,
                     parse_double(ft, &x) == 0 ? " (seconds? the tum and csv formats read "
                                                 "seconds)"
                                               : "");
                return -1;
            }
            s->t_s = (double)s->t_ns * 1e-9;
        } else if (check_number(r, ft, "timestamp", &s->t_s) != 0) {
            return -1;
        }
        if (r->times_only)
            return 1;
        if (r->have_prev) {
            int same = r->fmt == TRAJ_EUROC ? s->t_ns == r->prev_ns : s->t_s == r->prev_s;
            int back = r->fmt == TRAJ_EUROC ? s->t_ns < r->prev_ns : s->t_s < r->prev_s;
            if (same && r->dup == TRAJ_DUP_ERROR) {
                rerr(r, "duplicate timestamp %.*s (also on %s:%lu); --duplicates first, "
                        "last or mean keeps one pose per time",
                     (int)(ft->len > 40 ? 40 : ft->len), ft->s, r->name, r->prev_line);
                return -1;
            }
            if (back) {
                rerr(r, "timestamps not increasing: %.*s comes after a later one (line %lu)",
                     (int)(ft->len > 40 ? 40 : ft->len), ft->s, r->prev_line);
                return -1;
            }
            *dup = same;
        }
        r->have_prev = 1;
        r->prev_s = s->t_s;
        r->prev_ns = s->t_ns;
        r->prev_line = r->line;
        double v[7];
        static const char *const names_tum[7] = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};
        static const char *const names_euroc[7] = {"p_x", "p_y", "p_z", "q_w",
                                                   "q_x", "q_y", "q_z"};
        rot_quat q;
        if (r->fmt == TRAJ_CSV) {
            /* columns: the header's, or t,qx,qy,qz,qw */
            for (int k = 0; k < 4; k++) {
                size_t c = r->hdr_ncols ? (size_t)r->col_q[k] : (size_t)(k + 1);
                if (check_number(r, &f[c], col_role_name[COL_QX + k], &v[k]) != 0)
                    return -1;
            }
            q = (rot_quat){v[0], v[1], v[2], v[3]};
            if (r->hdr_ncols && r->col_p[0] >= 0) {
                for (int k = 0; k < 3; k++)
                    if (check_number(r, &f[r->col_p[k]], col_role_name[COL_X + k], &v[4 + k]) != 0)
                        return -1;
                s->p = (rot_vec3){v[4], v[5], v[6]};
            }
        } else {
            for (size_t k = 0; k < 7; k++) {
                const char *nm = r->fmt == TRAJ_TUM ? names_tum[k] : names_euroc[k];
                if (check_number(r, &f[k + 1], nm, &v[k]) != 0)
                    return -1;
            }
            s->p = (rot_vec3){v[0], v[1], v[2]};
            if (r->fmt == TRAJ_TUM)
                q = (rot_quat){v[3], v[4], v[5], v[6]};
            else
                q = (rot_quat){v[4], v[5], v[6], v[3]};
        }
        if (rot_quat_normalize(&q, &s->q) != ROT_OK) {
            rerr(r, "zero quaternion (not a rotation)");
            return -1;
        }
        return 1;
    }
}

/* Copies the timestamp text of s into token slot k; s->tok then points
 * there. */
static int keep_token(traj_reader *r, int k, traj_sample *s)
{
    if (s->toklen + 1 > r->tokcap[k]) {
        size_t nc = r->tokcap[k] ? r->tokcap[k] : 64;
        while (nc < s->toklen + 1)
            nc *= 2;
        char *nb = realloc(r->tokb[k], nc);
        if (!nb) {
            oom(r);
            return -1;
        }
        r->tokb[k] = nb;
        r->tokcap[k] = nc;
    }
    memcpy(r->tokb[k], s->tok, s->toklen);
    r->tokb[k][s->toklen] = '\0';
    s->tok = r->tokb[k];
    return 0;
}

static int group_push(traj_reader *r, const traj_sample *s)
{
    if (r->grp_n == r->grp_cap) {
        size_t nc = r->grp_cap ? r->grp_cap * 2 : 8;
        rot_pose *ng = realloc(r->grp, nc * sizeof *ng);
        if (!ng) {
            oom(r);
            return -1;
        }
        r->grp = ng;
        r->grp_cap = nc;
    }
    r->grp[r->grp_n++] = (rot_pose){s->q, s->p};
    return 0;
}

static void note_merged(const traj_reader *r)
{
    if (r->merged)
        fprintf(stderr, "%s: note: %s: %lu line%s with a repeated timestamp merged "
                        "(--duplicates %s; the first at line %lu)\n",
                r->prog, r->name, r->merged, r->merged > 1 ? "s" : "",
                traj_dup_policy_name(r->dup), r->first_merged_line);
}

int traj_reader_next(traj_reader *r, traj_sample *s)
{
    int dup;
    if (r->times_only || r->dup == TRAJ_DUP_ERROR)
        return raw_next(r, s, &dup);
    /* a run of equal times: the first sample (held back from the previous
     * call, or read now) and those after it */
    traj_sample cur;
    int slot;
    if (r->have_pend) {
        cur = r->pend;
        slot = r->pend_slot;
        r->have_pend = 0;
    } else {
        if (r->eof)
            return 0;
        int got = raw_next(r, &cur, &dup);
        if (got <= 0) {
            if (got == 0) {
                r->eof = 1;
                note_merged(r);
            }
            return got;
        }
        slot = 0;
        if (keep_token(r, slot, &cur) != 0)
            return -1;
    }
    r->grp_n = 0;
    if (r->dup == TRAJ_DUP_MEAN && group_push(r, &cur) != 0)
        return -1;
    for (;;) {
        traj_sample nx;
        int got = raw_next(r, &nx, &dup);
        if (got < 0)
            return -1;
        if (got == 0) {
            r->eof = 1;
            note_merged(r);
            break;
        }
        if (!dup) {
            r->pend_slot = 1 - slot;
            if (keep_token(r, r->pend_slot, &nx) != 0)
                return -1;
            r->pend = nx;
            r->have_pend = 1;
            break;
        }
        if (r->merged++ == 0)
            r->first_merged_line = nx.line;
        if (r->dup == TRAJ_DUP_LAST) {
            if (keep_token(r, slot, &nx) != 0)
                return -1;
            cur = nx;
        } else if (r->dup == TRAJ_DUP_MEAN && group_push(r, &nx) != 0) {
            return -1;
        }
    }
    if (r->dup == TRAJ_DUP_MEAN && r->grp_n > 1) {
        rot_pose m;
        rot_status st = rot_pose_mean(ROT_MEAN_QUAT, r->grp, NULL, r->grp_n, NULL, NULL, &m, NULL);
        if (st != ROT_OK) {
            if (st == ROT_ENOMEM)
                oom(r);
            else
                rerr_at(r, cur.line, "cannot average the %zu poses at time %s (%s); use "
                                     "--duplicates first or last",
                        r->grp_n, cur.tok, rot_strerror(st));
            return -1;
        }
        cur.q = m.q;
        cur.p = m.t;
    }
    *s = cur;
    return 1;
}

double traj_time_rel(traj_origin *o, traj_format fmt, const traj_sample *s)
{
    int in_ns = traj_format_is_ns(fmt);
    if (!o->set) {
        o->set = 1;
        o->is_ns = in_ns;
        if (in_ns) {
            o->ns = s->t_ns;
            o->s = s->t_s;
            o->ns_ok = 1;
            o->ns_exact = 1;
            o->decimals = 0;
        } else {
            int exact = 0, dec = 0;
            o->s = s->t_s;
            o->ns_ok = sec_text_to_ns_ex(s->tok, s->toklen, &o->ns, &exact, &dec) == 0;
            o->ns_exact = o->ns_ok && exact;
            o->decimals = o->ns_ok ? dec : 0;
        }
    }
    if (o->is_ns) {
        long long ns;
        if (in_ns)
            ns = s->t_ns;
        else if (sec_text_to_ns(s->tok, s->toklen, &ns) != 0)
            return s->t_s - o->s;
        if ((o->ns > 0 && ns < LLONG_MIN + o->ns) || (o->ns < 0 && ns > LLONG_MAX + o->ns))
            return (double)ns * 1e-9 - o->s;
        return (double)(ns - o->ns) * 1e-9;
    }
    if (in_ns) { /* to seconds text, then as a TUM reader reads it */
        char buf[40];
        ns_to_sec_text(s->t_ns, buf, sizeof buf);
        return strtod(buf, NULL) - o->s;
    }
    return s->t_s - o->s;
}

/* ---- in-memory trajectory ---------------------------------------------- */

static int traj_grow(traj *t, unsigned flags)
{
    size_t cap = t->cap ? t->cap * 2 : 1024;
    double *nt = realloc(t->t, cap * sizeof *nt);
    if (!nt)
        return -1;
    t->t = nt;
    if (!(flags & TRAJ_TIMES_ONLY)) {
        rot_pose *np = realloc(t->pose, cap * sizeof *np);
        if (!np)
            return -1;
        t->pose = np;
    }
    if (flags & TRAJ_KEEP_TOKENS) {
        size_t *no = realloc(t->tok_off, cap * sizeof *no);
        if (!no)
            return -1;
        t->tok_off = no;
    }
    t->cap = cap;
    return 0;
}

int traj_read(const char *prog, const char *path, traj_format fmt, unsigned flags,
              traj_origin *origin, traj *out)
{
    return traj_read_dup(prog, path, fmt, flags, TRAJ_DUP_ERROR, origin, out);
}

int traj_read_dup(const char *prog, const char *path, traj_format fmt, unsigned flags,
                  traj_dup_policy dup, traj_origin *origin, traj *out)
{
    traj t;
    memset(&t, 0, sizeof t);
    t.fmt = fmt;
    traj_reader r;
    if (traj_reader_open(&r, prog, path, fmt, (flags & TRAJ_TIMES_ONLY) != 0) != 0)
        return -2;
    traj_reader_set_duplicates(&r, dup);
    int rc = 0;
    traj_sample s;
    int got;
    char last[64];
    size_t last_len = 0;
    while ((got = traj_reader_next(&r, &s)) == 1) {
        if (t.n == t.cap && traj_grow(&t, flags) != 0) {
            rc = -2;
            break;
        }
        t.t[t.n] = traj_time_rel(origin, fmt, &s);
        if (!(flags & TRAJ_TIMES_ONLY)) {
            t.pose[t.n].q = s.q;
            t.pose[t.n].t = s.p;
        }
        if (traj_format_is_ns(fmt)) {
            t.ns_last = s.t_ns;
        } else {
            last_len = s.toklen < sizeof last ? s.toklen : 0;
            memcpy(last, s.tok, last_len);
        }
        if (flags & TRAJ_KEEP_TOKENS) {
            if (t.tok_len + s.toklen + 1 > t.tok_cap) {
                size_t nc = t.tok_cap ? t.tok_cap * 2 : 16384;
                while (nc < t.tok_len + s.toklen + 1)
                    nc *= 2;
                char *nb = realloc(t.tok, nc);
                if (!nb) {
                    rc = -2;
                    break;
                }
                t.tok = nb;
                t.tok_cap = nc;
            }
            t.tok_off[t.n] = t.tok_len;
            memcpy(t.tok + t.tok_len, s.tok, s.toklen);
            t.tok_len += s.toklen;
            t.tok[t.tok_len++] = '\0';
        }
        t.n++;
    }
    if (rc == -2)
        fprintf(stderr, "%s: %s: out of memory after %zu samples\n", prog, r.name, t.n);
    else if (got < 0)
        rc = r.io_error ? -2 : -1;
    else if (t.n == 0) {
        fprintf(stderr, "%s: %s: no samples\n", prog, r.name);
        rc = -1;
    }
    traj_reader_close(&r);
    if (rc != 0) {
        traj_free(&t);
        return rc;
    }
    if (traj_format_is_ns(fmt)) {
        t.ns_last_exact = 1;
    } else {
        int exact = 0;
        t.ns_last_exact = last_len > 0 &&
                          sec_text_to_ns_ex(last, last_len, &t.ns_last, &exact, NULL) == 0 &&
                          exact;
    }
    /* shrink to fit (a failed shrink keeps the larger block) */
    double *nt = realloc(t.t, t.n * sizeof *nt);
    if (nt)
        t.t = nt;
    if (t.pose) {
        rot_pose *np = realloc(t.pose, t.n * sizeof *np);
        if (np)
            t.pose = np;
    }
    if (t.tok_off) {
        size_t *no = realloc(t.tok_off, t.n * sizeof *no);
        if (no)
            t.tok_off = no;
        char *nb = realloc(t.tok, t.tok_len);
        if (nb)
            t.tok = nb;
    }
    t.cap = t.n;
    *out = t;
    return 0;
}

void traj_free(traj *t)
{
    free(t->t);
    free(t->pose);
    free(t->tok);
    free(t->tok_off);
    memset(t, 0, sizeof *t);
}

const char *traj_token(const traj *t, size_t i)
{
    return t->tok ? t->tok + t->tok_off[i] : NULL;
}

/* ---- gaps ------------------------------------------------------------- */

/* The k-th smallest of x[0..n-1] (0-based, k < n), reordering x
 * (Hoare's quickselect with a median-of-three pivot: expected O(n)). */
static double select_kth(double *x, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        double a = x[lo], b = x[mid], c = x[hi];
        double pivot = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b));
        size_t i = lo, j = hi;
        for (;;) {
            while (x[i] < pivot)
                i++;
            while (x[j] > pivot)
                j--;
            if (i >= j)
                break;
            double tmp = x[i];
            x[i] = x[j];
            x[j] = tmp;
            i++;
            j--;
        }
        /* x[lo..j] <= pivot <= x[j+1..hi] */
        if (k <= j)
            hi = j;
        else
            lo = j + 1;
    }
    return x[k];
}

int traj_auto_max_gap(const double *t, size_t n, double *out)
{
    size_t m = 0;
    for (size_t i = 0; i + 1 < n; i++)
        m += t[i + 1] - t[i] > 0;
    if (m == 0) {
        *out = (double)INFINITY;
        return 0;
    }
    double *d = malloc(m * sizeof *d);
    if (!d)
        return -1;
    m = 0;
    for (size_t i = 0; i + 1 < n; i++)
        if (t[i + 1] - t[i] > 0)
            d[m++] = t[i + 1] - t[i];
    double med = select_kth(d, m, m / 2);
    if (m % 2 == 0) { /* the lower middle: the largest of x[0 .. m/2 - 1] */
        double lo = d[0];
        for (size_t i = 1; i < m / 2; i++)
            if (d[i] > lo)
                lo = d[i];
        med = 0.5 * (med + lo);
    }
    free(d);
    *out = TRAJ_AUTO_GAP_FACTOR * med;
    return 0;
}

/* ---- exact decimal grid ------------------------------------------------ */

int traj_grid_init(traj_grid *g, const traj_origin *o, const char *rate_text)
{
    if (!o->set || !o->ns_ok || !o->ns_exact)
        return -1;
    /* rate * 1e9 exactly, then 1/rate = 1e18 / (rate * 1e9) ns must be whole */
    long long rate_n;
    int exact = 0;
    if (sec_text_to_ns_ex(rate_text, strlen(rate_text), &rate_n, &exact, NULL) != 0 ||
        !exact || rate_n <= 0)
        return -1;
    const long long e18 = 1000000000000000000ll;
    if (e18 % rate_n != 0)
        return -1;
    g->t0_ns = o->ns;
    g->step_ns = e18 / rate_n;
    g->is_ns = o->is_ns;
    int sd = 9;
    for (long long v = g->step_ns; sd > 0 && v % 10 == 0; v /= 10)
        sd--;
    g->decimals = o->decimals > sd ? o->decimals : sd;
    if (g->decimals > 30)
        g->decimals = 30;
    return 0;
}

unsigned long long traj_grid_count(const traj_grid *g, long long last_ns)
{
    if (last_ns < g->t0_ns)
        return 0;
    /* the difference of two long longs fits in an unsigned long long */
    unsigned long long span = (unsigned long long)last_ns - (unsigned long long)g->t0_ns;
    return span / (unsigned long long)g->step_ns + 1;
}

int traj_grid_text(const traj_grid *g, unsigned long long k, char *buf, size_t size)
{
    if (k > (unsigned long long)LLONG_MAX / (unsigned long long)g->step_ns)
        return -1;
    long long d = (long long)k * g->step_ns;
    if (g->t0_ns > 0 && d > LLONG_MAX - g->t0_ns)
        return -1;
    long long v = g->t0_ns + d;
    int n;
    if (g->is_ns) {
        n = snprintf(buf, size, "%lld", v);
    } else {
        unsigned long long u = v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v;
        unsigned long long ip = u / 1000000000ull, fp = u % 1000000000ull;
        const char *sign = v < 0 ? "-" : "";
        if (g->decimals == 0) {
            n = snprintf(buf, size, "%s%llu", sign, ip);
        } else {
            char frac[48];
            snprintf(frac, sizeof frac, "%09llu", fp);
            int dd = g->decimals;
            if (dd < 9)
                frac[dd] = '\0';
            else
                for (int i = 9; i < dd; i++)
                    frac[i] = '0';
            frac[dd] = '\0';
            n = snprintf(buf, size, "%s%llu.%s", sign, ip, frac);
        }
    }
    return n < 0 || (size_t)n >= size ? -1 : n;
}

/* ---- writer ------------------------------------------------------------ */

void traj_writer_init(traj_writer *w, FILE *f, traj_format in_fmt, traj_format out_fmt,
                      int omega, int precision, const traj_origin *origin)
{
    w->f = f;
    w->in_fmt = in_fmt;
    w->out_fmt = out_fmt;
    w->omega = omega;
    w->precision = precision;
    w->origin = origin;
}

void traj_write_header(traj_writer *w)
{
    switch (w->out_fmt) {
    case TRAJ_TUM:
        fputs(w->omega ? "# timestamp tx ty tz qx qy qz qw wx wy wz\n"
                       : "# timestamp tx ty tz qx qy qz qw\n",
              w->f);
        break;
    case TRAJ_EUROC:
        fputs("#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w [],q_x [],q_y [],q_z []", w->f);
        if (w->omega)
            fputs(",w_x [rad s^-1],w_y [rad s^-1],w_z [rad s^-1]", w->f);
        fputc('\n', w->f);
        break;
    case TRAJ_CSV:
        fputs(w->omega ? "t,qx,qy,qz,qw,wx,wy,wz\n" : "t,qx,qy,qz,qw\n", w->f);
        break;
    }
}

static void fmt_num(const traj_writer *w, char *buf, size_t size, double x)
{
    if (x == 0.0)
        x = 0.0; /* no "-0" */
    if (w->precision > 0)
        snprintf(buf, size, "%.*g", w->precision, x);
    else
        traj_format_double(buf, size, x);
}

static void fmt_time(const traj_writer *w, char *buf, size_t size, const char *tok,
                     size_t toklen, double t_rel)
{
    int in_ns = traj_format_is_ns(w->in_fmt), out_ns = traj_format_is_ns(w->out_fmt);
    if (tok) {
        if (in_ns == out_ns) {
            snprintf(buf, size, "%.*s", (int)toklen, tok);
        } else if (in_ns) {
            char tmp[32];
            size_t l = toklen < sizeof tmp - 1 ? toklen : sizeof tmp - 1;
            memcpy(tmp, tok, l);
            tmp[l] = '\0';
            ns_to_sec_text(strtoll(tmp, NULL, 10), buf, size);
        } else {
            long long ns;
            if (sec_text_to_ns(tok, toklen, &ns) == 0) {
                snprintf(buf, size, "%lld", ns);
            } else {
                char tmp[80];
                size_t l = toklen < sizeof tmp - 1 ? toklen : sizeof tmp - 1;
                memcpy(tmp, tok, l);
                tmp[l] = '\0';
                sec_double_to_ns_text(strtod(tmp, NULL), buf, size);
            }
        }
        return;
    }
    if (in_ns || (out_ns && w->origin->ns_ok)) {
        long long ns = ns_add(w->origin->ns, t_rel * 1e9);
        if (out_ns)
            snprintf(buf, size, "%lld", ns);
        else
            ns_to_sec_text(ns, buf, size);
        return;
    }
    if (out_ns) {
        sec_double_to_ns_text(w->origin->s + t_rel, buf, size);
        return;
    }
    traj_format_double(buf, size, w->origin->s + t_rel);
}

void traj_write_sample(traj_writer *w, const char *tok, size_t toklen, double t_rel,
                       const rot_quat *q, const rot_vec3 *p, const rot_vec3 *omega)
{
    char ts[64], n[10][32];
    fmt_time(w, ts, sizeof ts, tok, toklen, t_rel);
    rot_vec3 zero = {0, 0, 0};
    if (!p)
        p = &zero;
    int k = 0;
    if (w->out_fmt != TRAJ_CSV) {
        fmt_num(w, n[k++], sizeof n[0], p->x);
        fmt_num(w, n[k++], sizeof n[0], p->y);
        fmt_num(w, n[k++], sizeof n[0], p->z);
    }
    if (w->out_fmt == TRAJ_EUROC)
        fmt_num(w, n[k++], sizeof n[0], q->w);
    fmt_num(w, n[k++], sizeof n[0], q->x);
    fmt_num(w, n[k++], sizeof n[0], q->y);
    fmt_num(w, n[k++], sizeof n[0], q->z);
    if (w->out_fmt != TRAJ_EUROC)
        fmt_num(w, n[k++], sizeof n[0], q->w);
    if (w->omega && omega) {
        fmt_num(w, n[k++], sizeof n[0], omega->x);
        fmt_num(w, n[k++], sizeof n[0], omega->y);
        fmt_num(w, n[k++], sizeof n[0], omega->z);
    }
    char sep = w->out_fmt == TRAJ_TUM ? ' ' : ',';
    fputs(ts, w->f);
    for (int i = 0; i < k; i++) {
        fputc(sep, w->f);
        fputs(n[i], w->f);
    }
    fputc('\n', w->f);
}
