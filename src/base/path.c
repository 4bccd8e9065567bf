/* Output paths (path.h): writability checked by a probe, and names of one
 * output as another one beside it gives them. */
#include "base/path.h"
#include "base/atomic.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static hgv_status cannot(hgv_error *err, const char *path, const char *fmt, const char *what, int e)
{
    char why[4400]; /* a path and a few words (err->message keeps what fits) */
    snprintf(why, sizeof why, fmt, what);
    return hgv_error_set(err, HGV_ERR_IO, "hgv_path", "cannot write %s: %s%s%s", path, why, e ? ": " : "",
                         e ? strerror(e) : "");
}

void hgv_path_dir(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, size, ".");
    else if (slash == path)
        snprintf(dir, size, "/");
    else
        snprintf(dir, size, "%.*s", (int)(slash - path), path);
}

/* Create and remove probe (an atomic.h temporary name, so that a killed
 * run's leftover is cleaned like any other); 0 or an errno. */
static int probe(const char *probe_path)
{
    int fd = open(probe_path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0)
        return errno == EEXIST ? 0 : errno; /* our own name already there: the directory takes files */
    close(fd);
    unlink(probe_path);
    return 0;
}

static hgv_status check_file(const char *path, hgv_error *err)
{
    struct stat sb;
    if (stat(path, &sb) == 0) {
        if (S_ISDIR(sb.st_mode)) return cannot(err, path, "%s", "it is a directory", 0);
        if (!S_ISREG(sb.st_mode)) /* a device or FIFO is written in place (atomic.h) */
            return access(path, W_OK) == 0 ? HGV_OK : cannot(err, path, "%s", "not writable", errno);
    }
    char dir[4200], tmp[4200];
    hgv_path_dir(path, dir, sizeof dir);
    if (stat(dir, &sb) != 0)
        return errno == ENOENT ? cannot(err, path, "directory %s does not exist", dir, 0)
                               : cannot(err, path, "cannot reach directory %s", dir, errno);
    if (!S_ISDIR(sb.st_mode)) return cannot(err, path, "%s is not a directory", dir, 0);
    hgv_status st = hgv_atomic_tmp_name(path, tmp, sizeof tmp, err);
    if (st) return st;
    int e = probe(tmp);
    return e ? cannot(err, path, "cannot create a file in %s", dir, e) : HGV_OK;
}

static hgv_status check_dir(const char *path, hgv_error *err)
{
    char dir[4200], probe_base[4300], tmp[4400];
    if (strlen(path) >= sizeof dir - 32) return cannot(err, path, "%s", "path too long", 0);
    snprintf(dir, sizeof dir, "%s", path);
    struct stat sb;
    int exists;
    /* the nearest existing ancestor: mkdir -p creates the rest below it */
    while (!(exists = stat(dir, &sb) == 0)) {
        if (errno != ENOENT && errno != ENOTDIR) return cannot(err, path, "cannot reach %s", dir, errno);
        char up[4200];
        hgv_path_dir(dir, up, sizeof up);
        if (!strcmp(up, dir)) break;
        snprintf(dir, sizeof dir, "%s", up);
    }
    if (!exists) return cannot(err, path, "%s does not exist", dir, 0);
    if (!S_ISDIR(sb.st_mode))
        return strcmp(dir, path) ? cannot(err, path, "%s is not a directory", dir, 0)
                                 : cannot(err, path, "%s", "it exists and is not a directory", 0);
    snprintf(probe_base, sizeof probe_base, "%s/.write-check", dir);
    hgv_status st = hgv_atomic_tmp_name(probe_base, tmp, sizeof tmp, err);
    if (st) return st;
    int e = probe(tmp);
    return e ? cannot(err, path, "cannot create files in %s", dir, e) : HGV_OK;
}

hgv_status hgv_path_check_output(const char *path, hgv_path_kind kind, hgv_error *err)
{
    if (!path || !path[0]) return hgv_error_set(err, HGV_ERR_IO, "hgv_path", "an empty output path");
    return kind == HGV_PATH_DIR ? check_dir(path, err) : check_file(path, err);
}

void hgv_path_name_from(const char *from, const char *target, char *out, size_t size)
{
    const char *slash = from ? strrchr(from, '/') : NULL;
    size_t n = slash ? (size_t)(slash - from) : 0;
    char abs[PATH_MAX];
    if (!slash && target[0] != '/')
        snprintf(out, size, "%s", target); /* both relative to "." */
    else if (slash && !strncmp(target, from, n) && target[n] == '/')
        snprintf(out, size, "%s", target + n + 1);
    else if (!realpath(target, abs) || snprintf(out, size, "%s", abs) >= (int)size)
        snprintf(out, size, "%s", target); /* cannot make it absolute: as given */
}

hgv_status hgv_path_resolve(const char *from, const char *name, char *out, size_t size, hgv_error *err)
{
    const char *slash = strrchr(from, '/');
    int n = name[0] == '/' || !slash ? snprintf(out, size, "%s", name)
                                     : snprintf(out, size, "%.*s/%s", (int)(slash - from), from, name);
    if (n < 0 || (size_t)n >= size)
        return hgv_error_set(err, HGV_ERR_IO, "hgv_path", "path too long: %s beside %s", name, from);
    return HGV_OK;
}
