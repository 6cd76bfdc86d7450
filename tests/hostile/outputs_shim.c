/* Fault injection for tests/hostile/outputs_test.sh, loaded with LD_PRELOAD into tripla.
 * Each fault is chosen by an environment variable:
 *   TRIPLA_SHIM_NO_TMPFILE=1  open(2) with O_TMPFILE fails with EOPNOTSUPP, as on NFS.
 *   TRIPLA_SHIM_FAIL_PLACE=N  the Nth rename/link whose new name is visible (its last
 *                             component does not start with '.') fails with EIO.
 *   TRIPLA_SHIM_NO_HARDLINK=1 link(2) of a visible name to a hidden one fails with EPERM, as
 *                             on a file system without hard links.
 *   TRIPLA_SHIM_KILL_AT=N     SIGKILL just before the Nth rename, link or unlink (any
 *                             variant): the moments between the steps of a commit.
 *   TRIPLA_SHIM_KILL_WRITE=N  SIGKILL just before the Nth write(2) to a file (fd > 2).
 *   TRIPLA_SHIM_COUNT=FILE    at exit, writes the number of renames, links and unlinks seen.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

static long env_number(const char* name) {
    const char* v = getenv(name);
    return v ? atol(v) : 0;
}

static long g_steps, g_places, g_writes;

static void report_count(void) {
    const char* file = getenv("TRIPLA_SHIM_COUNT");
    if (!file) return;
    FILE* f = fopen(file, "w");
    if (!f) return;
    fprintf(f, "%ld\n", __atomic_load_n(&g_steps, __ATOMIC_SEQ_CST));
    fclose(f);
}

__attribute__((constructor)) static void shim_init(void) { atexit(report_count); }

static void step(void) {
    const long n = __atomic_add_fetch(&g_steps, 1, __ATOMIC_SEQ_CST);
    if (n == env_number("TRIPLA_SHIM_KILL_AT")) raise(SIGKILL);
}

static int visible(const char* path) {
    const char* base = strrchr(path, '/');
    base = base ? base + 1 : path;
    return base[0] != '.';
}

/* 1 when this call must fail with EIO. */
static int fail_place(const char* new_path) {
    if (!visible(new_path)) return 0;
    const long n = __atomic_add_fetch(&g_places, 1, __ATOMIC_SEQ_CST);
    return n == env_number("TRIPLA_SHIM_FAIL_PLACE");
}

#define REAL(name, type) ((type)dlsym(RTLD_NEXT, name))

int rename(const char* a, const char* b) {
    step();
    if (fail_place(b)) return errno = EIO, -1;
    return REAL("rename", int (*)(const char*, const char*))(a, b);
}

int renameat(int da, const char* a, int db, const char* b) {
    step();
    if (fail_place(b)) return errno = EIO, -1;
    return REAL("renameat", int (*)(int, const char*, int, const char*))(da, a, db, b);
}

int renameat2(int da, const char* a, int db, const char* b, unsigned flags) {
    step();
    if (fail_place(b)) return errno = EIO, -1;
    return REAL("renameat2", int (*)(int, const char*, int, const char*, unsigned))(da, a, db, b, flags);
}

int link(const char* a, const char* b) {
    step();
    if (fail_place(b)) return errno = EIO, -1;
    if (getenv("TRIPLA_SHIM_NO_HARDLINK") && visible(a) && !visible(b)) return errno = EPERM, -1;
    return REAL("link", int (*)(const char*, const char*))(a, b);
}

int linkat(int da, const char* a, int db, const char* b, int flags) {
    step();
    if (fail_place(b)) return errno = EIO, -1;
    return REAL("linkat", int (*)(int, const char*, int, const char*, int))(da, a, db, b, flags);
}

int unlink(const char* a) {
    step();
    return REAL("unlink", int (*)(const char*))(a);
}

int unlinkat(int d, const char* a, int flags) {
    step();
    return REAL("unlinkat", int (*)(int, const char*, int))(d, a, flags);
}

ssize_t write(int fd, const void* buf, size_t n) {
    if (fd > 2) {
        const long k = __atomic_add_fetch(&g_writes, 1, __ATOMIC_SEQ_CST);
        if (k == env_number("TRIPLA_SHIM_KILL_WRITE")) raise(SIGKILL);
    }
    return REAL("write", ssize_t (*)(int, const void*, size_t))(fd, buf, n);
}

static int refuse_tmpfile(int flags) {
    return (flags & O_TMPFILE) == O_TMPFILE && getenv("TRIPLA_SHIM_NO_TMPFILE") != NULL;
}

/* The mode argument is there only with O_CREAT or O_TMPFILE. */
#define MODE_OF(flags, mode)                          \
    do {                                              \
        if ((flags) & (O_CREAT | O_TMPFILE)) {        \
            va_list ap;                               \
            va_start(ap, flags);                      \
            mode = va_arg(ap, mode_t);                \
            va_end(ap);                               \
        }                                             \
    } while (0)

int open(const char* path, int flags, ...) {
    mode_t mode = 0;
    MODE_OF(flags, mode);
    if (refuse_tmpfile(flags)) return errno = EOPNOTSUPP, -1;
    return REAL("open", int (*)(const char*, int, ...))(path, flags, mode);
}

int open64(const char* path, int flags, ...) {
    mode_t mode = 0;
    MODE_OF(flags, mode);
    if (refuse_tmpfile(flags)) return errno = EOPNOTSUPP, -1;
    return REAL("open64", int (*)(const char*, int, ...))(path, flags, mode);
}

int openat(int dir, const char* path, int flags, ...) {
    mode_t mode = 0;
    MODE_OF(flags, mode);
    if (refuse_tmpfile(flags)) return errno = EOPNOTSUPP, -1;
    return REAL("openat", int (*)(int, const char*, int, ...))(dir, path, flags, mode);
}

int openat64(int dir, const char* path, int flags, ...) {
    mode_t mode = 0;
    MODE_OF(flags, mode);
    if (refuse_tmpfile(flags)) return errno = EOPNOTSUPP, -1;
    return REAL("openat64", int (*)(int, const char*, int, ...))(dir, path, flags, mode);
}
