/* outfile.h -- output that replaces its target only on success.
 *
 * outfile_open("OUT") writes to a new temporary file next to OUT (same
 * directory, so the final rename is atomic on POSIX file systems);
 * outfile_commit() flushes it, checks for write errors and renames it over
 * OUT; outfile_abort() removes it. So a failed run never leaves a partial
 * file or clobbers an existing OUT. No fsync: this protects against failed
 * runs, not against power loss. NULL or "-" is standard output (written
 * directly: a failed run may leave partial output there; the exit status
 * says so). */
#ifndef ROTKIT_OUTFILE_H
#define ROTKIT_OUTFILE_H

#include <stdio.h>

typedef struct outfile {
    FILE *f;
    char *path; /* NULL for stdout */
    char *tmp;
    const char *prog;
} outfile;

/* 0, or -1 after a message. */
int outfile_open(outfile *o, const char *prog, const char *path);
/* 0, or -1 after a message (the temporary file is then removed). */
int outfile_commit(outfile *o);
/* Discards the output (no-op after commit, and safe to call twice). */
void outfile_abort(outfile *o);

#endif
