/* outfile.h -- output that replaces a regular file only on success, and
 * writes anything else directly.
 *
 * outfile_open(o, prog, PATH) decides by what PATH is:
 *   - NULL or "-": standard output, written directly.
 *   - /dev/stdout, /dev/stderr, /dev/fd/N, /proc/self/fd/N: that open
 *     descriptor, written directly (a pipe, a tty, or a file the shell
 *     opened, with its own mode: `>>` keeps appending).
 *   - anything that exists and is not a regular file (a character device
 *     such as /dev/null, a FIFO, a socket), after following symlinks:
 *     opened and written directly; never replaced.
 *   - a regular file, a symlink to one (followed: the final target is
 *     found by reading the links one by one, so the link stays a link),
 *     or a name that does not exist yet (also through a dangling symlink):
 *     a new temporary file next to the TARGET (same directory, so the
 *     final rename is atomic on POSIX file systems) named
 *     TARGET.tmp-PID-K, renamed over the target by outfile_commit. The
 *     temporary gets the existing file's permission bits (and its owner
 *     and group where permitted, e.g. as root); a new file gets
 *     0666 & ~umask, as the shell's `>` would.
 * outfile_commit() flushes, checks for write errors and (for a temporary)
 * renames; outfile_abort() removes the temporary. So a failed run never
 * leaves a partial file or clobbers an existing regular OUT (written
 * directly, a device or pipe may have received part of the output; the
 * exit status says so). While a temporary exists, SIGINT, SIGTERM and
 * SIGHUP remove it before the program dies of the signal (the handler
 * unlinks a path kept in a static buffer, then re-raises the signal with
 * its default action); signals the caller ignored (nohup) stay ignored.
 * No fsync: this protects against failed and interrupted runs, not against
 * power loss. One outfile at a time has a temporary. */
#ifndef ROTKIT_OUTFILE_H
#define ROTKIT_OUTFILE_H

#include <stdio.h>

typedef struct outfile {
    FILE *f;
    char *path; /* the target (after symlinks) when writing a temporary,
                   else NULL */
    char *tmp;
    const char *prog;
    const char *name; /* for messages: the path given, or "standard output" */
    int close_f;      /* f was opened here (direct output to a device etc.) */
} outfile;

/* 0, or -1 after a message. */
int outfile_open(outfile *o, const char *prog, const char *path);
/* 0, or -1 after a message (the temporary file is then removed). */
int outfile_commit(outfile *o);
/* Discards the output (no-op after commit, and safe to call twice). */
void outfile_abort(outfile *o);

#endif
