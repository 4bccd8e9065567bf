/* Outputs (README "Outputs"): the '#' lines hgvopt's CSV reader skips and
 * the file lines it keeps for messages; the output-path check every command
 * makes before computing (base/path.h) and the names a JSON gives the
 * files beside it; a failed solve's solution kept and marked
 * (hgv_entry_has_solution, the CSV mark); the checks of a guess file
 * (entry.h, "a guess from an earlier result"), each error naming the file,
 * line and column the contract says. */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "base/path.h"
#include "hgvopt/hgvopt.h"
#include "test_helpers.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/hgv-outputs.XXXXXX");
    return mkdtemp(dir) == NULL;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[96];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) != 0;
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* Entries of dir, "." and ".." included: the probes must leave none. */
static int entries(const char *d)
{
    char cmd[160], buf[32] = "";
    snprintf(cmd, sizeof cmd, "ls -a %s | wc -l", d);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    assert_non_null(fgets(buf, sizeof buf, p));
    pclose(p);
    return atoi(buf);
}

/* Comment lines before the header and between rows are skipped like blank
 * lines; each row keeps its own line number (1-based). */
static void test_csv_comments(void **state)
{
    (void)state;
    hgv_csv_table t;
    hgv_error err;
    const char *text = "# hgvopt: recheck-failed: a mark\n\na,b\n1,2\n  # an indented comment\n 3,4\r\n";
    assert_int_equal(hgv_csv_parse(text, "m.csv", &t, &err), HGV_OK);
    assert_int_equal(t.ncols, 2);
    assert_string_equal(t.names[0], "a");
    assert_int_equal(t.nrows, 2);
    assert_int_equal(t.line[0], 4);
    assert_int_equal(t.line[1], 6);
    assert_true(hgv_csv_value(&t, 1, 0) == 3.0 && hgv_csv_value(&t, 1, 1) == 4.0);
    hgv_csv_free(&t);
    /* a bad row still names its own line, after the comments */
    assert_int_equal(hgv_csv_parse("# x\na\n# y\nz\n", "bad.csv", &t, &err), HGV_ERR_INPUT);
    assert_int_equal(err.line, 4);
    hgv_csv_free(&t);
}

/* The writability check (path.h), each case the reason the contract names;
 * nothing is left behind. */
static void test_output_paths(void **state)
{
    (void)state;
    char file[128], sub[160], deep[200];
    hgv_error err;
    int before = entries(dir);
    snprintf(file, sizeof file, "%s/f.json", dir);
    assert_int_equal(hgv_path_check_output(file, HGV_PATH_FILE, &err), HGV_OK); /* a new file */
    write_text(file, "{}\n");
    before++;
    assert_int_equal(hgv_path_check_output(file, HGV_PATH_FILE, &err), HGV_OK); /* replaced */
    assert_int_equal(hgv_path_check_output(dir, HGV_PATH_FILE, &err), HGV_ERR_IO);
    assert_non_null(strstr(err.message, "is a directory"));
    snprintf(sub, sizeof sub, "%s/no/f.csv", dir);
    assert_int_equal(hgv_path_check_output(sub, HGV_PATH_FILE, &err), HGV_ERR_IO);
    assert_non_null(strstr(err.message, "does not exist"));
    snprintf(sub, sizeof sub, "%s/f.csv", file); /* below a regular file */
    assert_int_equal(hgv_path_check_output(sub, HGV_PATH_FILE, &err), HGV_ERR_IO);
    assert_non_null(strstr(err.message, "is not a directory"));
    assert_int_equal(hgv_path_check_output("/dev/null", HGV_PATH_FILE, &err), HGV_OK); /* in place */
    /* directories: existing, or made below the nearest existing ancestor */
    assert_int_equal(hgv_path_check_output(dir, HGV_PATH_DIR, &err), HGV_OK);
    snprintf(deep, sizeof deep, "%s/a/b/c", dir);
    assert_int_equal(hgv_path_check_output(deep, HGV_PATH_DIR, &err), HGV_OK);
    assert_int_equal(hgv_path_check_output(file, HGV_PATH_DIR, &err), HGV_ERR_IO);
    assert_non_null(strstr(err.message, "not a directory"));
    snprintf(deep, sizeof deep, "%s/x/y", file);
    assert_int_equal(hgv_path_check_output(deep, HGV_PATH_DIR, &err), HGV_ERR_IO);
    assert_int_equal(hgv_path_check_output("", HGV_PATH_DIR, &err), HGV_ERR_IO);
    assert_int_equal(entries(dir), before); /* no probe, no directory made */
}

/* A JSON names a file beside it relative to its own directory, and the
 * name resolves back to the path (path.h). */
static void test_names(void **state)
{
    (void)state;
    char name[4200], back[4200];
    hgv_error err;
    hgv_path_name_from("out/s.json", "out/s.csv", name, sizeof name);
    assert_string_equal(name, "s.csv");
    assert_int_equal(hgv_path_resolve("out/s.json", name, back, sizeof back, &err), HGV_OK);
    assert_string_equal(back, "out/s.csv");
    hgv_path_name_from("s.json", "t.csv", name, sizeof name); /* both in "." */
    assert_string_equal(name, "t.csv");
    assert_int_equal(hgv_path_resolve("s.json", "t.csv", back, sizeof back, &err), HGV_OK);
    assert_string_equal(back, "t.csv");
    hgv_path_name_from("out/s.json", "/dev/null", name, sizeof name); /* not below: absolute */
    assert_string_equal(name, "/dev/null");
    assert_int_equal(hgv_path_resolve("out/s.json", "/abs/t.csv", back, sizeof back, &err), HGV_OK);
    assert_string_equal(back, "/abs/t.csv");
}

/* HGV-A1 on N = 25 converges but misses the 1e-3 recheck tolerance
 * (test_entry.c): the solution is kept (has_solution) and its CSV's first
 * line is the mark, which the reader skips: the 2N + 1 rows remain and a
 * marked CSV is a valid guess. A precheck failure has no solution. */
static void test_failed_recheck_kept(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini");
    hgv_entry_options o;
    hgv_entry_solution s;
    hgv_error err;
    hgv_entry_options_default(p, &o);
    o.intervals = 25;
    assert_int_equal(hgv_entry_solve(p, &o, &s, &err), HGV_ERR_RECHECK);
    assert_true(hgv_entry_has_solution(&s));
    char csv[128], json[128];
    snprintf(csv, sizeof csv, "%s/kept.csv", dir);
    snprintf(json, sizeof json, "%s/kept.json", dir);
    assert_int_equal(hgv_entry_write_csv(csv, p, &s, &err), HGV_OK);
    hgv_entry_files files = {csv, NULL};
    assert_int_equal(hgv_entry_write_json_files(json, p, &s, &files, &err), HGV_OK);
    char *text = hgv_test_slurp(csv, NULL);
    assert_non_null(text);
    const char *mark = "# hgvopt: recheck-failed: a converged solution that failed a later check: ";
    assert_memory_equal(text, mark, strlen(mark));
    assert_non_null(strstr(text, s.diagnosis.message));
    assert_true(strchr(text, '\n') < strstr(text, "time_s,")); /* the mark is one line, then the header */
    free(text);
    hgv_csv_table t;
    assert_int_equal(hgv_csv_read(csv, &t, &err), HGV_OK);
    assert_int_equal(t.nrows, 2 * 25 + 1);
    assert_int_equal(t.line[0], 3); /* mark, header, first row */
    hgv_csv_free(&t);
    json_error_t je;
    json_t *doc = json_load_file(json, 0, &je);
    assert_non_null(doc);
    assert_true(json_is_true(json_object_get(doc, "has_solution")));
    assert_true(json_is_false(json_object_get(doc, "recheck_passed")));
    assert_string_equal(json_string_value(json_object_get(doc, "reason")), s.diagnosis.message);
    assert_string_equal(json_string_value(json_object_get(doc, "csv")), "kept.csv"); /* beside it */
    assert_true(json_is_null(json_object_get(doc, "flown_csv")));
    /* the solution's numbers, not the null of a failure without one */
    hgv_test_close("objective_value", json_number_value(json_object_get(doc, "objective_value")),
                   s.objective_value, 6e-12, 0.0);
    json_decref(doc);
    assert_int_equal(hgv_entry_guess_file_check(p, json, &err), HGV_OK); /* JSON -> its marked CSV */
    hgv_entry_solution_free(&s);
    free(p);

    hgv_problem *q = malloc(sizeof *q);
    assert_non_null(q);
    assert_int_equal(hgv_problem_read(HGV_SOURCE_DIR "/tests/data/fail/heat-at-entry.ini", q, &err), HGV_OK);
    hgv_entry_options_default(q, &o);
    assert_int_equal(hgv_entry_solve(q, &o, &s, &err), HGV_ERR_INFEASIBLE);
    assert_false(hgv_entry_has_solution(&s));
    hgv_entry_solution_free(&s);
    free(q);
}

#define GUESS_HEADER                                                                                         \
    "time_s,altitude_m,longitude_deg,latitude_deg,velocity_m_s,flight_path_angle_deg,heading_deg,"           \
    "lift_coefficient,bank_deg\n"

/* Guess file at dir/name with text; the status of the check against p,
 * err filled. */
static hgv_status guess(const hgv_problem *p, const char *name, const char *text, hgv_error *err)
{
    char path[160];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (text) write_text(path, text);
    return hgv_entry_guess_file_check(p, path, err);
}

/* Every error of the guess-file contract: bad input naming the file, and
 * the line and column where one is wrong. */
static void test_guess_file_errors(void **state)
{
    (void)state;
    hgv_problem *p = hgv_test_problem("hgv-a1-max-range.ini"); /* lift control C_L */
    hgv_error err;
    const char *rows = "0,80000,0,0,6500,-2,0,0.4,0\n1000,50000,40,0,4000,-1,0,0.4,0\n";
    char good[512];
    snprintf(good, sizeof good, "# comments are fine\n%s%s", GUESS_HEADER, rows);
    assert_int_equal(guess(p, "good.csv", good, &err), HGV_OK);
    assert_true(hgv_entry_guess_is_file("a/good.csv") && hgv_entry_guess_is_file("r.json"));
    assert_false(hgv_entry_guess_is_file("glide") || hgv_entry_guess_is_file(".csv"));

    assert_int_equal(guess(p, "missing.csv", NULL, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.file, "missing.csv"));
    assert_non_null(strstr(err.message, "does not exist"));

    char text[512];
    snprintf(text, sizeof text, "%s0,80000,0,0,6500,-2,0,0.4,0\n1000,50000,40,0,nan,-1,0,0.4,0\n",
             GUESS_HEADER);
    assert_int_equal(guess(p, "nan.csv", text, &err), HGV_ERR_INPUT);
    assert_int_equal(err.line, 3);
    assert_string_equal(err.key, "velocity_m_s");

    snprintf(text, sizeof text, "%s0,80000,0,0,6500,-2,0,0.4,0\n0,50000,40,0,4000,-1,0,0.4,0\n",
             GUESS_HEADER);
    assert_int_equal(guess(p, "time.csv", text, &err), HGV_ERR_INPUT);
    assert_int_equal(err.line, 3);
    assert_string_equal(err.key, "time_s");

    snprintf(text, sizeof text, "%s0,80000,0,0,6500,-2,0,0.4,0\n", GUESS_HEADER);
    assert_int_equal(guess(p, "one.csv", text, &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.message, "at least 2"));

    assert_int_equal(guess(p, "cols.csv", "time_s,altitude_m\n0,1\n1,2\n", &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "longitude_deg");

    snprintf(text, sizeof text,
             "time_s,altitude_m,longitude_deg,latitude_deg,velocity_m_s,flight_path_angle_deg,heading_deg,"
             "angle_of_attack_deg,bank_deg\n%s",
             rows);
    assert_int_equal(guess(p, "alpha.csv", text, &err), HGV_ERR_INPUT); /* the other lift control */
    assert_string_equal(err.key, "lift_coefficient");

    /* a JSON: its "csv", relative to the JSON's directory; null or absent is an error naming the key */
    assert_int_equal(guess(p, "r.json", "{\"csv\": \"good.csv\"}", &err), HGV_OK);
    assert_int_equal(guess(p, "none.json", "{\"csv\": null, \"has_solution\": false}", &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "csv");
    assert_int_equal(guess(p, "other.json", "{\"cases\": []}", &err), HGV_ERR_INPUT);
    assert_string_equal(err.key, "csv");
    assert_int_equal(guess(p, "broken.json", "{\"csv\":\n", &err), HGV_ERR_INPUT);
    assert_int_equal(err.line, 2);
    assert_int_equal(guess(p, "gone.json", "{\"csv\": \"gone.csv\"}", &err), HGV_ERR_INPUT);
    assert_non_null(strstr(err.file, "gone.csv"));
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csv_comments),
        cmocka_unit_test(test_output_paths),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_failed_recheck_kept),
        cmocka_unit_test(test_guess_file_errors),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
