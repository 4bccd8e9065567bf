/* Atomic files (atomic.h): PATH.PID.tmp, fsync, rename. */
#include "base/atomic.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

hgv_status hgv_atomic_tmp_name(const char *path, char *tmp, size_t size, hgv_error *err)
{
    if ((size_t)snprintf(tmp, size, "%s.%ld.tmp", path, (long)getpid()) >= size)
        return hgv_error_set(err, HGV_ERR_IO, "hgv_write", "path too long: %s", path);
    return HGV_OK;
}

/* The PID of a temporary's name, or -1. */
static long tmp_pid(const char *name)
{
    size_t n = strlen(name);
    if (n < 7 || strcmp(name + n - 4, ".tmp")) return -1;
    size_t e = n - 4, b = e;
    while (b > 0 && name[b - 1] >= '0' && name[b - 1] <= '9')
        b--;
    if (b == e || b < 2 || name[b - 1] != '.' || e - b > 9) return -1;
    return strtol(name + b, NULL, 10);
}

int hgv_atomic_is_tmp(const char *name)
{
    return tmp_pid(name) > 0;
}

void hgv_atomic_clean_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *de;
    char path[4200];
    while ((de = readdir(d))) {
        long pid = tmp_pid(de->d_name);
        if (pid <= 0) continue;
        if (pid != (long)getpid() && (kill((pid_t)pid, 0) == 0 || errno == EPERM)) continue; /* alive */
        if ((size_t)snprintf(path, sizeof path, "%s/%s", dir, de->d_name) < sizeof path) unlink(path);
    }
    closedir(d);
}

/* 1 when path exists and is neither a regular file nor a directory: a
 * device (/dev/null, /dev/stdout) or a FIFO is written in place, never
 * renamed over (which would replace the device with a file). */
static int special(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && !S_ISREG(sb.st_mode) && !S_ISDIR(sb.st_mode);
}

/* len bytes to the open fd; 0 or an errno. */
static int write_all(int fd, const void *data, size_t len)
{
    const char *p = data;
    while (len > 0) {
        ssize_t n = write(fd, p, len);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return n < 0 ? errno : ENOSPC;
        p += n, len -= (size_t)n;
    }
    return 0;
}

static hgv_status write_in_place(const char *path, const void *data, size_t len, hgv_error *err)
{
    int fd = open(path, O_WRONLY | O_CLOEXEC);
    int e = fd < 0 ? errno : write_all(fd, data, len);
    if (fd >= 0 && close(fd) != 0 && !e) e = errno;
    return e ? hgv_error_set(err, HGV_ERR_IO, "hgv_write", "cannot write %s: %s", path, strerror(e)) : HGV_OK;
}

static hgv_status fail(const char *tmp, const char *path, int e, hgv_error *err)
{
    remove(tmp);
    return hgv_error_set(err, HGV_ERR_IO, "hgv_write", "cannot write %s: %s", path, strerror(e));
}

hgv_status hgv_atomic_commit_tmp(const char *tmp, const char *path, hgv_error *err)
{
    if (special(path)) { /* copy the finished file into the device */
        FILE *f = hgv_atomic_open_read(tmp);
        char *buf = NULL;
        size_t len = 0;
        FILE *m = f ? open_memstream(&buf, &len) : NULL;
        int c, bad = !m;
        while (m && (c = getc(f)) != EOF)
            bad |= putc(c, m) == EOF;
        if (f) bad |= ferror(f), fclose(f);
        if (m) bad |= fclose(m) != 0;
        remove(tmp);
        hgv_status st = bad ? hgv_error_set(err, HGV_ERR_IO, "hgv_write", "cannot write %s", path)
                            : write_in_place(path, buf, len, err);
        free(buf);
        return st;
    }
    int fd = open(tmp, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return fail(tmp, path, errno, err);
    int bad = fsync(fd) != 0 && errno != EINVAL && errno != EROFS; /* some file systems cannot sync */
    int e = errno;
    close(fd);
    if (bad) return fail(tmp, path, e, err);
    if (rename(tmp, path) != 0) return fail(tmp, path, errno, err);
    return HGV_OK;
}

hgv_status hgv_atomic_write(const char *path, const void *data, size_t len, hgv_error *err)
{
    if (special(path)) return write_in_place(path, data, len, err);
    char tmp[4200];
    hgv_status st = hgv_atomic_tmp_name(path, tmp, sizeof tmp, err);
    if (st) return st;
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) return hgv_error_set(err, HGV_ERR_IO, "hgv_write", "cannot create %s: %s", tmp, strerror(errno));
    int e = write_all(fd, data, len);
    if (!e && fsync(fd) != 0 && errno != EINVAL && errno != EROFS) e = errno;
    if (close(fd) != 0 && !e) e = errno;
    if (e) return fail(tmp, path, e, err);
    if (rename(tmp, path) != 0) return fail(tmp, path, errno, err);
    return HGV_OK;
}

hgv_status hgv_atomic_write_json(const char *path, json_t *root, int digits, hgv_error *err)
{
    char *text =
        root ? json_dumps(root, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(digits)) : NULL;
    if (!text) return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_write", "cannot build %s", path);
    size_t n = strlen(text);
    char *buf = realloc(text, n + 2); /* jansson's buffer comes from malloc */
    if (!buf) {
        free(text);
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_write", "no memory for %s", path);
    }
    buf[n] = '\n';
    hgv_status st = hgv_atomic_write(path, buf, n + 1, err);
    free(buf);
    return st;
}

hgv_status hgv_atomic_write_stream(FILE *f, char **buf, size_t *len, const char *path, hgv_error *err)
{
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    hgv_status st = bad ? hgv_error_set(err, HGV_ERR_NOMEM, "hgv_write", "cannot build %s", path)
                        : hgv_atomic_write(path, *buf, *len, err);
    free(*buf);
    *buf = NULL;
    return st;
}

FILE *hgv_atomic_open_read(const char *path)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC); /* O_NONBLOCK: a FIFO without writer */
    if (fd < 0) return NULL;
    struct stat sb;
    if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        int e = S_ISDIR(sb.st_mode) ? EISDIR : EINVAL;
        close(fd);
        errno = e;
        return NULL;
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl >= 0) fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    FILE *f = fdopen(fd, "rb");
    if (!f) close(fd);
    return f;
}

json_t *hgv_atomic_load_json(const char *path, json_error_t *je)
{
    FILE *f = hgv_atomic_open_read(path);
    if (!f) {
        int e = errno;
        snprintf(je->text, sizeof je->text, "%s", e == EINVAL ? "not a regular file" : strerror(e));
        errno = e;
        return NULL;
    }
    json_t *o = json_loadf(f, 0, je);
    fclose(f);
    return o;
}
