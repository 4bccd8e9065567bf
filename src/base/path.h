/* hgvopt (private) — output paths: whether a file or directory can be
 * written at a path before anything is computed, and how one output names
 * another beside it (a summary JSON names its CSVs). */
#ifndef HGV_PATH_H
#define HGV_PATH_H

#include "hgvopt/status.h"

#include <stddef.h>

/* What an output path is for. */
typedef enum {
    HGV_PATH_FILE, /* a file written atomically (atomic.h): its directory must exist */
    HGV_PATH_DIR   /* a directory created as needed (mkdir -p) */
} hgv_path_kind;

/* HGV_OK when an output of that kind can be written at path, checked by
 * doing what the writer will do there: a file's temporary (atomic.h) is
 * created and removed in its directory; a directory must be one (or be
 * creatable below its nearest existing ancestor, where a probe file is
 * created and removed). A device or FIFO (/dev/null) must be writable.
 * Otherwise HGV_ERR_IO saying why (the path is a directory, the directory
 * does not exist, a component is not a directory, permission, read-only
 * file system). Nothing is left behind. */
hgv_status hgv_path_check_output(const char *path, hgv_path_kind kind, hgv_error *err);

/* Directory part of path into dir[size]: "." when it has none, "/" for a
 * file at the root. */
void hgv_path_dir(const char *path, char *dir, size_t size);

/* The name under which the file `from` (a summary JSON) refers to the
 * existing file `target` (a CSV written beside it): relative to from's
 * directory when target lies below it, else absolute (realpath; as given
 * when that fails). */
void hgv_path_name_from(const char *from, const char *target, char *out, size_t size);

/* The path of `name` as the file `from` names it (the inverse of
 * hgv_path_name_from): name itself when absolute or when from has no
 * directory, else from's directory, '/', name. HGV_ERR_IO when too long. */
hgv_status hgv_path_resolve(const char *from, const char *name, char *out, size_t size, hgv_error *err);

#endif
