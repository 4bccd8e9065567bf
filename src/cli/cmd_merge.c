/* hgvopt merge --out DIR SHARD_DIR [SHARD_DIR ...] [--no-plots] [--quiet]
 *
 * Joins the study directories of the shards of one study (study.h): every
 * SHARD_DIR/points/NNNN.json whose hash is its point's, into DIR's table,
 * summary and figures, exactly as one unsharded run would have written
 * them. DIR may be one of the SHARD_DIRs; it must not hold another study. */
#include "commands.h"
#include "study_cli.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "hgvopt/report.h"

#include <sys/stat.h>

static void usage(FILE *out)
{
    fprintf(out,
            "usage: hgvopt merge --out DIR SHARD_DIR [SHARD_DIR ...] [--no-plots] [--quiet]\n\n"
            "Joins the shards of one sweep, footprint or comparison (hgvopt sweep ... --shard K/N --out\n"
            "SHARD_DIR): reads every SHARD_DIR/points/*.json that belongs to the study and writes\n"
            "DIR/study.json, DIR/table.csv, DIR/summary.json and the figures, the same files one\n"
            "unsharded run writes. The shards must hold the same study (same problem file, settings\n"
            "and points: checked by hash).\n"
            "exit codes: 0 merged and complete, 1 merged but points are missing (listed), 2 bad\n"
            "            input (not a study directory, different studies), 3 file I/O\n");
}

int hgv_cmd_merge(int argc, char **argv)
{
    const char *out = NULL, **dirs = calloc((size_t)argc, sizeof *dirs);
    int ndirs = 0, quiet = 0, no_plots = 0;
    if (!dirs) return hgv_cli_nomem("merge");
    hgv_args g;
    hgv_args_init(&g, "merge", argc, argv, usage);
    while (hgv_args_next(&g))
        (void)(hgv_args_help(&g) || hgv_args_string(&g, "--out", "-o", &out) || hgv_args_quiet(&g, &quiet) ||
               hgv_args_flag(&g, "--no-plots", NULL, &no_plots) ||
               hgv_args_positional_list(&g, dirs, &ndirs));
    int rc = hgv_args_end(&g, !out || ndirs < 1);
    hgv_cli_output o = {"--out", out, HGV_PATH_DIR};
    if (rc < 0) rc = hgv_cli_check_outputs("merge", &o, 1);
    if (rc < 0 && !no_plots) rc = hgv_cli_check_plot("merge");
    if (rc >= 0) {
        free(dirs);
        return rc;
    }
    hgv_study s;
    hgv_study_record *recs;
    hgv_error err;
    int missing = 0;
    if (hgv_study_load(dirs, ndirs, &s, &recs, &missing, &err)) {
        free(dirs);
        return hgv_cli_fail("merge", &err);
    }
    if (hgv_study_check_dir(&s, out, &err) || hgv_report_make_dir(out, &err)) {
        rc = hgv_cli_fail("merge", &err);
    } else if (hgv_study_write_manifest(&s, out, &err)) {
        rc = hgv_cli_fail("merge", &err);
    } else {
        rc = hgv_study_cli_outputs("merge", &s, recs, out, quiet, no_plots);
    }
    if (rc == 0 && missing) {
        fprintf(stderr, "hgvopt merge: %d of %d points have no record:", missing, s.npoints);
        for (int i = 0, shown = 0; i < s.npoints && shown < 20; i++)
            if (!recs[i].present) fprintf(stderr, " %d", i), shown++;
        fprintf(stderr, "%s (their rows say 'missing')\n", missing > 20 ? " ..." : "");
        rc = 1;
    } else if (rc == 0 && !quiet) {
        fprintf(stderr, "hgvopt merge: %d points from %d director%s\n", s.npoints, ndirs,
                ndirs == 1 ? "y" : "ies");
    }
    hgv_study_records_free(&recs);
    hgv_study_free(&s);
    free(dirs);
    return rc;
}
