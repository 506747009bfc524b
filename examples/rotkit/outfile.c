/* outfile.c -- see outfile.h. */
#define _POSIX_C_SOURCE 200809L
#include "outfile.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int outfile_open(outfile *o, const char *prog, const char *path)
{
    memset(o, 0, sizeof *o);
    o->prog = prog;
    if (!path || strcmp(path, "-") == 0) {
        o->f = stdout;
        return 0;
    }
    size_t len = strlen(path);
    o->path = malloc(len + 1);
    o->tmp = malloc(len + 48);
    if (!o->path || !o->tmp) {
        fprintf(stderr, "%s: out of memory\n", prog);
        free(o->path);
        free(o->tmp);
        o->path = o->tmp = NULL;
        return -1;
    }
    memcpy(o->path, path, len + 1);
    /* "wx" (C11): fails if the name exists, so an existing file is never
     * opened; retry with another suffix. */
    for (unsigned k = 0; k < 100; k++) {
        snprintf(o->tmp, len + 48, "%s.tmp-%ld-%u", path, (long)getpid(), k);
        errno = 0;
        o->f = fopen(o->tmp, "wx");
        if (o->f || errno != EEXIST)
            break;
    }
    if (!o->f) {
        fprintf(stderr, "%s: cannot create a temporary file next to %s (%s): %s\n", prog,
                path, o->tmp, strerror(errno));
        free(o->path);
        free(o->tmp);
        o->path = o->tmp = NULL;
        return -1;
    }
    return 0;
}

int outfile_commit(outfile *o)
{
    if (!o->f)
        return -1;
    if (!o->path) {
        int bad = fflush(o->f) != 0 || ferror(o->f);
        o->f = NULL;
        if (bad) {
            fprintf(stderr, "%s: error writing standard output: %s\n", o->prog, strerror(errno));
            return -1;
        }
        return 0;
    }
    int bad = ferror(o->f);
    int saved = errno;
    if (fclose(o->f) != 0 && !bad) {
        bad = 1;
        saved = errno;
    }
    o->f = NULL;
    if (bad) {
        fprintf(stderr, "%s: error writing %s: %s; %s left unchanged\n", o->prog, o->tmp,
                strerror(saved), o->path);
        remove(o->tmp);
    } else if (rename(o->tmp, o->path) != 0) {
        bad = 1;
        fprintf(stderr, "%s: cannot rename %s to %s: %s\n", o->prog, o->tmp, o->path,
                strerror(errno));
        remove(o->tmp);
    }
    free(o->path);
    free(o->tmp);
    o->path = o->tmp = NULL;
    return bad ? -1 : 0;
}

void outfile_abort(outfile *o)
{
    if (o->f && o->path) {
        fclose(o->f);
        remove(o->tmp);
    } else if (o->f) {
        fflush(o->f);
    }
    o->f = NULL;
    free(o->path);
    free(o->tmp);
    o->path = o->tmp = NULL;
}
