/* hgvopt (private) — the one way every output reaches the disk: written
 * whole to PATH.PID.tmp in the same directory, flushed to the device
 * (fsync), then renamed over PATH. A failure at any step removes the
 * temporary file and leaves PATH as it was; a reader never sees half a
 * file. The temporary name is the process's own, so processes sharing a
 * directory (study shards) can write the same file at once: the last
 * rename wins. A PATH that is a device or FIFO (/dev/stdout, /dev/null) is
 * written in place instead: renaming over it would replace it. */
#ifndef HGV_ATOMIC_H
#define HGV_ATOMIC_H

#include "hgvopt/status.h"

#include <jansson.h>
#include <stddef.h>
#include <stdio.h>

/* The temporary name of path for this process; HGV_ERR_IO when too long. */
hgv_status hgv_atomic_tmp_name(const char *path, char *tmp, size_t size, hgv_error *err);

/* 1 when name (a file name, not a path) is a temporary left by
 * hgv_atomic_*: "NAME.DIGITS.tmp". */
int hgv_atomic_is_tmp(const char *name);

/* Remove every temporary of dir whose process is gone (a killed run's
 * leftovers); the live ones of other processes stay. */
void hgv_atomic_clean_dir(const char *dir);

/* fsync the finished temporary tmp, then rename it over path; on failure
 * remove tmp and set err naming path. */
hgv_status hgv_atomic_commit_tmp(const char *tmp, const char *path, hgv_error *err);

/* len bytes to path, atomically. */
hgv_status hgv_atomic_write(const char *path, const void *data, size_t len, hgv_error *err);

/* root as indented JSON with digits significant digits (12 for summaries,
 * 17 for records that must round-trip) and a final newline, atomically. */
hgv_status hgv_atomic_write_json(const char *path, json_t *root, int digits, hgv_error *err);

/* The content of a memory stream (open_memstream) to path: f is closed and
 * *buf freed, whatever the outcome. */
hgv_status hgv_atomic_write_stream(FILE *f, char **buf, size_t *len, const char *path, hgv_error *err);

/* The reading side: path opened for reading ("rb") when it is a regular
 * file; NULL with errno set otherwise (EINVAL for a FIFO, device or
 * socket, which fopen would block on or read forever). */
FILE *hgv_atomic_open_read(const char *path);

/* A JSON file read with hgv_atomic_open_read (NULL and je->text on failure). */
json_t *hgv_atomic_load_json(const char *path, json_error_t *je);

#endif
