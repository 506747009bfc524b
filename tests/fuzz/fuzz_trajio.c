/* fuzz_trajio.c -- libFuzzer harness for the trajectory readers and writers
 * of the rotkit command (trajio.c). The first byte picks the format
 * (byte % 3), the mode (byte / 3 % 2: key file or times only) and the
 * duplicate policy of a key file (byte / 6 % 4: error, first, last, mean;
 * so bytes 0..5 keep their old meaning); the rest is the file. Every parsed
 * sample must be finite with a unit quaternion, key times must not
 * decrease (times-only files may be in any order), and writing it in every
 * output format (echoing and converting the timestamp text) must not fail.
 * The key times also go through traj_auto_max_gap (>= 0) and the sample's
 * text through an exact --rate grid (traj_grid_*: its first time is the
 * origin's text as a decimal).
 *
 * Built by tests/run_fuzz.sh (ROTKIT_FUZZ, with examples/rotkit/trajio.c
 * from tests/fuzz/extra.cmake) and replayed over its corpus and regression
 * inputs by the suite. The readers' messages go to stderr: run with
 * -close_fd_mask=2 by hand to keep the output readable. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "trajio.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    traj_format fmt = (traj_format)(data[0] % 3);
    int times_only = (data[0] / 3) % 2;
    traj_dup_policy dup = (traj_dup_policy)((data[0] / 6) % 4);
    FILE *in = fmemopen((void *)(data + 1), size - 1 ? size - 1 : 1, "r");
    FILE *out = fopen("/dev/null", "w");
    if (!in || !out)
        abort();
    if (size == 1) { /* fmemopen needs a non-empty buffer: read nothing */
        fclose(in);
        in = fmemopen((void *)"", 1, "r");
        if (!in)
            abort();
        fgetc(in);
    }
    traj_reader r;
    memset(&r, 0, sizeof r);
    r.f = in;
    r.name = "<fuzz>";
    r.prog = "fuzz";
    r.fmt = fmt;
    r.times_only = times_only;
    traj_reader_set_duplicates(&r, dup);
    traj_origin origin = {0};
    double times[64];
    size_t nt = 0;
    traj_writer w[3];
    for (int k = 0; k < 3; k++)
        traj_writer_init(&w[k], out, fmt, (traj_format)k, k == 1, k == 2 ? 6 : 0, &origin);
    traj_sample s;
    double prev = -HUGE_VAL;
    int got;
    while ((got = traj_reader_next(&r, &s)) == 1) {
        double t = traj_time_rel(&origin, fmt, &s);
        if (!isfinite(t) || !isfinite(s.t_s))
            abort();
        if (!times_only && !(t >= prev) && fmt != TRAJ_EUROC)
            abort();
        prev = t;
        if (!times_only && nt < 64)
            times[nt++] = t;
        if (!times_only) {
            double n2 = s.q.x * s.q.x + s.q.y * s.q.y + s.q.z * s.q.z + s.q.w * s.q.w;
            if (!(fabs(n2 - 1.0) < 1e-12) || !isfinite(s.p.x + s.p.y + s.p.z))
                abort();
        }
        rot_vec3 om = {1, 2, 3};
        for (int k = 0; k < 3; k++) {
            traj_write_sample(&w[k], s.tok, s.toklen, t, &s.q, &s.p, &om);
            traj_write_sample(&w[k], NULL, 0, t * 0.5, &s.q, &s.p, &om);
        }
    }
    if (!times_only && nt > 0) {
        double g = -1;
        if (traj_auto_max_gap(times, nt, &g) == 0 && !(g >= 0))
            abort();
    }
    if (origin.set) {
        static const char *const rates[] = {"100", "30", "2.5", "1e3", "3200", "1e-3"};
        traj_grid grid;
        char buf[96];
        if (traj_grid_init(&grid, &origin, rates[size % 6]) == 0) {
            if (traj_grid_text(&grid, 0, buf, sizeof buf) < 0)
                abort(); /* the origin itself always prints */
            (void)traj_grid_text(&grid, (unsigned long long)size * 1000003u, buf, sizeof buf);
            (void)traj_grid_count(&grid, origin.ns);
        }
    }
    traj_reader_close(&r);
    fclose(in);
    fclose(out);
    return 0;
}
