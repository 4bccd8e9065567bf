/* Loading a study from its directories: the manifest, then every valid
 * record (study_record.c decides validity); missing points marked. */
#include "base/alloc.h"
#include "study/study_impl.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Index of "NNNN.json", or -1. */
static int record_index(const char *name)
{
    char *end;
    long v = strtol(name, &end, 10);
    return (end != name && name[0] >= '0' && name[0] <= '9' && !strcmp(end, ".json") && v >= 0 &&
            v < 100000000)
               ? (int)v
               : -1;
}

/* Records of dir whose hash is the point's: into recs (first one wins). */
static hgv_status load_dir(const char *dir, const hgv_study *s, hgv_study_record *recs, hgv_error *err)
{
    char pdir[1024];
    if (hgv_study_path(pdir, sizeof pdir, dir, "points", err)) return err ? err->status : HGV_ERR_IO;
    DIR *d = opendir(pdir);
    if (!d)
        return errno == ENOENT ? HGV_OK
                               : hgv_error_set(err, HGV_ERR_IO, "hgv_study_load", "cannot list %s: %s", pdir,
                                               strerror(errno));
    struct dirent *de;
    hgv_status st = HGV_OK;
    while (st == HGV_OK && (de = readdir(d))) {
        int i = record_index(de->d_name);
        if (i < 0 || i >= s->npoints || recs[i].present) continue;
        char path[1300];
        snprintf(path, sizeof path, "%s/%s", pdir, de->d_name);
        st = hgv_study_record_valid(path, s, i, &recs[i], err);
    }
    closedir(d);
    return st;
}

hgv_status hgv_study_load(const char *const *dirs, int ndirs, hgv_study *s, hgv_study_record **recs,
                          int *missing, hgv_error *err)
{
    *recs = NULL;
    if (ndirs < 1) return hgv_error_set(err, HGV_ERR_INPUT, __func__, "no study directory given");
    hgv_status st = hgv_study_read_manifest(dirs[0], s, err);
    if (st) return st;
    char h0[HGV_STUDY_HASH_LEN];
    hgv_study_hash(s, h0);
    for (int d = 1; d < ndirs && st == HGV_OK; d++) {
        hgv_study other;
        st = hgv_study_read_manifest(dirs[d], &other, err);
        char h[HGV_STUDY_HASH_LEN];
        if (st == HGV_OK) hgv_study_hash(&other, h);
        if (st == HGV_OK && strcmp(h, h0))
            st = hgv_error_set(err, HGV_ERR_INPUT, __func__, "%s and %s hold different studies (hash %s, %s)",
                               dirs[0], dirs[d], h0, h);
        hgv_study_free(&other);
    }
    if (st == HGV_OK && !(*recs = hgv_calloc((size_t)s->npoints + 1, sizeof **recs)))
        st = hgv_error_set(err, HGV_ERR_NOMEM, __func__, "no memory for %d records", s->npoints);
    for (int d = 0; d < ndirs && st == HGV_OK; d++)
        st = load_dir(dirs[d], s, *recs, err);
    *missing = 0;
    for (int i = 0; st == HGV_OK && i < s->npoints; i++) {
        if (!(*recs)[i].present) hgv_study_record_missing(s, i, &(*recs)[i]);
        *missing += !(*recs)[i].present;
    }
    if (st) {
        hgv_study_records_free(recs);
        hgv_study_free(s);
    }
    return st;
}

void hgv_study_records_free(hgv_study_record **recs)
{
    if (!recs) return;
    hgv_free(*recs);
    *recs = NULL;
}
