/* hgvopt (private) — what study.c, study_record.c, study_run.c and the
 * study kinds (sweep.c, footprint.c, compare.c) share. */
#ifndef HGV_STUDY_IMPL_H
#define HGV_STUDY_IMPL_H

#include "hgvopt/report.h"
#include "hgvopt/study.h"

#include <jansson.h>
#include <stdio.h>

const char *hgv_study_action_name(hgv_study_action a);
int hgv_study_action_parse(const char *name, hgv_study_action *a); /* 0 / -1 */

/* "dir/name" into buf[size]; HGV_ERR_IO when too long. */
hgv_status hgv_study_path(char *buf, size_t size, const char *dir, const char *name, hgv_error *err);
/* root as indented JSON (17 significant digits, so numbers round-trip),
 * atomically (path.PID.tmp renamed over path: shards may share a directory). */
hgv_status hgv_study_write_json(const char *path, json_t *root, hgv_error *err);

/* 64-bit FNV-1a of text, as 16 hex digits. */
void hgv_study_text_hash(const char *text, char out[HGV_STUDY_HASH_LEN]);

hgv_status hgv_study_read_manifest(const char *dir, hgv_study *s, hgv_error *err);
/* Chains [c0, c1) as the point range [*first, *end). */
void hgv_study_chains_points(const hgv_study *s, int c0, int c1, int *first, int *end);

/* Read the record at path into rec when it is point i's (hash matches):
 * rec->present = 1; otherwise rec untouched. HGV_OK either way, unless
 * memory runs out; a malformed record counts as absent. */
hgv_status hgv_study_record_valid(const char *path, const hgv_study *s, int i, hgv_study_record *rec,
                                  hgv_error *err);
/* hgv_study_eval; after_infeasible: the point before it in its chain is
 * infeasible, so Ipopt expects this one to be (expect_infeasible_problem,
 * unless the problem file sets it). */
hgv_status hgv_study_eval_after(const hgv_study *s, const hgv_problem *base, int i, const hgv_colloc_result *warm,
                                int after_infeasible, hgv_study_record *rec, hgv_entry_solution *sol,
                                hgv_error *err);
/* An empty record for point i (present = 0, numbers NAN). */
void hgv_study_record_missing(const hgv_study *s, int i, hgv_study_record *rec);
/* The record of point i, infeasible as implied by the infeasible point k
 * (hgv_study_point_tighter): not solved, its limits filled in. 0 (rec
 * untouched) when point i's problem cannot be built: solve it to say why. */
int hgv_study_record_implied(const hgv_study *s, const hgv_problem *base, int i, int k, hgv_study_record *rec);
/* The record of point i as the optimum of k (its record, status ok):
 * when the points differ only in path limits, each inactive at k's
 * optimum and above its peak (collocation and re-flown) at point i too,
 * k's optimum is i's (the problems coincide near it). One-leg problems
 * only (a leg's own limits are not the record's). 0 otherwise. */
int hgv_study_record_same(const hgv_study *s, const hgv_problem *base, int i, const hgv_study_record *k,
                          hgv_study_record *rec);

/* ---- tables ---------------------------------------------------------------------- */

/* A CSV or text table built in memory (open_memstream), then written
 * atomically. */
typedef struct {
    FILE *f;
    char *buf;
    size_t len;
} hgv_study_text;

hgv_status hgv_study_text_open(hgv_study_text *t, hgv_error *err);
/* Close and write to path atomically, as hgv_study_write_json (also frees). */
hgv_status hgv_study_text_commit(hgv_study_text *t, const char *path, hgv_error *err);
void hgv_study_text_discard(hgv_study_text *t);
/* A CSV number: %.10g, empty when not finite. */
void hgv_study_csv_num(FILE *f, double v);

/* JSON number or null. */
json_t *hgv_study_json_num(double v);
/* The path quantity of a [limits] key ("limits.heat_flux": HGV_P_HEAT), else -1. */
int hgv_study_limit_quantity(const char *key);
/* 1 when points i and k ask the same but for path limits (same action,
 * keys in the same order, every other value equal): differs[q] = 1 for
 * each quantity whose limit differs, *tighter = 1 when each of those is
 * lower at i. */
int hgv_study_limits_differ(const hgv_study *s, int i, int k, int differs[HGV_NP], int *tighter);
/* Short names and units of the path quantities: heat_flux / W_m2, ... */
extern const char *const hgv_study_path_key[HGV_NP];
extern const char *const hgv_study_path_unit[HGV_NP];

/* The study's meta object parsed (new reference; an empty object when none). */
json_t *hgv_study_meta(const hgv_study *s);

#endif
