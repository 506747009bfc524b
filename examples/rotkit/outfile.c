/* outfile.c -- see outfile.h. */
#define _POSIX_C_SOURCE 200809L
#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* ---- removing the temporary on a signal ----------------------------------
 * The handler may only call async-signal-safe functions (POSIX.1-2017
 * 2.4.3): unlink, signal and raise are. It reads the path from a static
 * buffer that is written only while the signals are blocked. */

static char sig_tmp[4096 + 64];
static volatile sig_atomic_t sig_armed;
static const int sig_list[] = {SIGINT, SIGTERM, SIGHUP};
#define NSIG_LIST (sizeof sig_list / sizeof sig_list[0])

static void on_signal(int sig)
{
    if (sig_armed)
        (void)unlink(sig_tmp);
    sig_armed = 0;
    /* the default action (terminate), delivered when the handler returns
     * and the signal is unblocked */
    (void)signal(sig, SIG_DFL);
    (void)raise(sig);
}

static void install_handlers(void)
{
    static int installed;
    if (installed)
        return;
    installed = 1;
    for (size_t i = 0; i < NSIG_LIST; i++) {
        struct sigaction old, sa;
        if (sigaction(sig_list[i], NULL, &old) != 0 || old.sa_handler == SIG_IGN)
            continue; /* ignored by the caller (nohup, a background job): keep it so */
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        for (size_t j = 0; j < NSIG_LIST; j++)
            sigaddset(&sa.sa_mask, sig_list[j]);
        sa.sa_flags = 0;
        (void)sigaction(sig_list[i], &sa, NULL);
    }
}

static void block_signals(sigset_t *old)
{
    sigset_t set;
    sigemptyset(&set);
    for (size_t i = 0; i < NSIG_LIST; i++)
        sigaddset(&set, sig_list[i]);
    (void)sigprocmask(SIG_BLOCK, &set, old);
}

static void restore_signals(const sigset_t *old) { (void)sigprocmask(SIG_SETMASK, old, NULL); }

/* ---- the target ----------------------------------------------------------- */

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* The descriptor a path names (/dev/stdout, /dev/stderr, /dev/fd/N,
 * /proc/self/fd/N), or -1. */
static int fd_path(const char *path)
{
    if (strcmp(path, "/dev/stdout") == 0)
        return 1;
    if (strcmp(path, "/dev/stderr") == 0)
        return 2;
    const char *num = NULL;
    if (strncmp(path, "/dev/fd/", 8) == 0)
        num = path + 8;
    else if (strncmp(path, "/proc/self/fd/", 14) == 0)
        num = path + 14;
    if (!num || !*num)
        return -1;
    long v = 0;
    for (const char *p = num; *p; p++) {
        if (*p < '0' || *p > '9' || v > 100000)
            return -1;
        v = v * 10 + (*p - '0');
    }
    return (int)v;
}

/* Follows the symlinks of the last component of path one by one (at most
 * 40, as Linux): returns the final name (malloc'd), with *exists and *st
 * (lstat of it) when it exists. NULL with errno set on failure. */
static char *resolve_target(const char *path, int *exists, struct stat *st)
{
    char *cur = dup_str(path);
    if (!cur)
        return NULL;
    for (int hops = 0;; hops++) {
        if (lstat(cur, st) != 0) {
            if (errno == ENOENT) {
                *exists = 0;
                return cur;
            }
            free(cur);
            return NULL;
        }
        if (!S_ISLNK(st->st_mode)) {
            *exists = 1;
            return cur;
        }
        if (hops >= 40) {
            free(cur);
            errno = ELOOP;
            return NULL;
        }
        size_t cap = st->st_size > 0 ? (size_t)st->st_size + 1 : 256;
        char *link = NULL;
        ssize_t got;
        for (;;) {
            char *nl = realloc(link, cap);
            if (!nl) {
                free(link);
                free(cur);
                errno = ENOMEM;
                return NULL;
            }
            link = nl;
            got = readlink(cur, link, cap);
            if (got < 0) {
                int e = errno;
                free(link);
                free(cur);
                errno = e;
                return NULL;
            }
            if ((size_t)got < cap)
                break;
            cap *= 2; /* the link grew since lstat */
        }
        link[got] = '\0';
        char *next;
        const char *slash = strrchr(cur, '/');
        if (link[0] == '/' || !slash) {
            next = link;
        } else { /* relative to the directory of the link */
            size_t dl = (size_t)(slash - cur) + 1;
            next = malloc(dl + (size_t)got + 1);
            if (!next) {
                free(link);
                free(cur);
                errno = ENOMEM;
                return NULL;
            }
            memcpy(next, cur, dl);
            memcpy(next + dl, link, (size_t)got + 1);
            free(link);
        }
        free(cur);
        cur = next;
    }
}

static int fail_open(outfile *o, const char *what, int err)
{
    fprintf(stderr, "%s: %s %s: %s\n", o->prog, what, o->name, strerror(err));
    free(o->path);
    free(o->tmp);
    o->path = o->tmp = NULL;
    o->f = NULL;
    return -1;
}

int outfile_open(outfile *o, const char *prog, const char *path)
{
    memset(o, 0, sizeof *o);
    o->prog = prog;
    if (!path || strcmp(path, "-") == 0) {
        o->f = stdout;
        o->name = "standard output";
        return 0;
    }
    o->name = path;
    int fd = fd_path(path);
    if (fd == 1) {
        o->f = stdout;
        return 0;
    }
    if (fd >= 0) { /* a descriptor the caller opened: write through a copy */
        int d = dup(fd);
        if (d < 0)
            return fail_open(o, "cannot write to", errno);
        o->f = fdopen(d, "w");
        if (!o->f) {
            int e = errno;
            close(d);
            return fail_open(o, "cannot write to", e);
        }
        o->close_f = 1;
        return 0;
    }
    int exists = 0;
    struct stat st;
    char *target = resolve_target(path, &exists, &st);
    if (!target)
        return fail_open(o, "cannot write", errno);
    if (exists && S_ISDIR(st.st_mode)) {
        free(target);
        return fail_open(o, "cannot write", EISDIR);
    }
    if (exists && !S_ISREG(st.st_mode)) {
        /* a device, FIFO or socket: written directly, never replaced (no
         * O_CREAT: if it vanished meanwhile, nothing is created) */
        int d = open(target, O_WRONLY | O_NOCTTY);
        free(target);
        if (d < 0)
            return fail_open(o, "cannot write", errno);
        o->f = fdopen(d, "w");
        if (!o->f) {
            int e = errno;
            close(d);
            return fail_open(o, "cannot write", e);
        }
        o->close_f = 1;
        return 0;
    }
    /* a regular file or a new name: a temporary next to the target */
    size_t len = strlen(target);
    o->path = target;
    o->tmp = malloc(len + 48);
    if (!o->tmp)
        return fail_open(o, "cannot write", ENOMEM);
    install_handlers();
    int err = 0;
    for (unsigned k = 0; k < 100; k++) {
        snprintf(o->tmp, len + 48, "%s.tmp-%ld-%u", target, (long)getpid(), k);
        sigset_t old;
        block_signals(&old);
        /* O_EXCL: an existing name is never opened; 0666 & ~umask for a
         * new file, as the shell's > */
        fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOCTTY, exists ? 0600 : 0666);
        err = errno;
        if (fd >= 0 && strlen(o->tmp) < sizeof sig_tmp) {
            memcpy(sig_tmp, o->tmp, strlen(o->tmp) + 1);
            sig_armed = 1;
        }
        restore_signals(&old);
        if (fd >= 0 || err != EEXIST)
            break;
    }
    if (fd < 0) {
        fprintf(stderr, "%s: cannot create a temporary file next to %s (%s): %s\n", prog,
                o->path, o->tmp, strerror(err));
        free(o->path);
        free(o->tmp);
        o->path = o->tmp = NULL;
        return -1;
    }
    if (exists) {
        /* the existing file's owner (where permitted) and mode; chown
         * first: it may clear the set-user-ID bits */
        if (fchown(fd, st.st_uid, st.st_gid) != 0)
            (void)fchown(fd, (uid_t)-1, st.st_gid);
        (void)fchmod(fd, st.st_mode & 07777);
    }
    o->f = fdopen(fd, "w");
    if (!o->f) {
        err = errno;
        close(fd);
        outfile_abort(o);
        fprintf(stderr, "%s: cannot write %s: %s\n", prog, path, strerror(err));
        return -1;
    }
    return 0;
}

static void remove_tmp(outfile *o)
{
    sigset_t old;
    block_signals(&old);
    (void)unlink(o->tmp);
    sig_armed = 0;
    restore_signals(&old);
}

int outfile_commit(outfile *o)
{
    if (!o->f)
        return -1;
    if (!o->path) { /* direct output */
        int bad = fflush(o->f) != 0 || ferror(o->f);
        int saved = errno;
        if (o->close_f && fclose(o->f) != 0 && !bad) {
            bad = 1;
            saved = errno;
        }
        o->f = NULL;
        if (bad) {
            fprintf(stderr, "%s: error writing %s: %s\n", o->prog, o->name, strerror(saved));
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
                strerror(saved), o->name);
        remove_tmp(o);
    } else {
        sigset_t old;
        block_signals(&old);
        int rc = rename(o->tmp, o->path);
        saved = errno;
        if (rc == 0)
            sig_armed = 0;
        restore_signals(&old);
        if (rc != 0) {
            bad = 1;
            fprintf(stderr, "%s: cannot rename %s to %s: %s\n", o->prog, o->tmp, o->path,
                    strerror(saved));
            remove_tmp(o);
        }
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
        remove_tmp(o);
    } else if (o->f && o->close_f) {
        fclose(o->f);
    } else if (o->f) {
        fflush(o->f);
    }
    o->f = NULL;
    if (o->tmp && !o->f && sig_armed && strcmp(sig_tmp, o->tmp) == 0)
        remove_tmp(o); /* opened but fdopen failed */
    free(o->path);
    free(o->tmp);
    o->path = o->tmp = NULL;
}
