/* hgvopt — studies: many evaluations of one problem with settings changed,
 * run as warm-started chains, in parallel processes, sharded across
 * machines, resumable, and merged into one table.
 *
 * A study is a list of points. A point is a list of (key, value)
 * overrides applied to the base problem with hgv_problem_set_number
 * ("limits.heat_flux" = 2e6, SI), plus what to do with the result:
 * solve the problem's [solve] objective (HGV_STUDY_SOLVE), solve it with
 * the footprint objective cos(a) downrange + sin(a) crossrange
 * (HGV_STUDY_DIRECTION; HGV_STUDY_SLICE holds the final downrange at a
 * value while it does so), or fly a heuristic law of laws.h with the RK4
 * simulator (HGV_STUDY_FLY). Sweeps (sweep.c), footprints (footprint.c),
 * comparisons (compare.c) and sensitivities build their point lists and
 * share this runner and its files.
 *
 * Chains. A point with chain_start = 1 starts from the problem's own
 * guess; every other point starts from the solution of the last point
 * before it in its chain that converged (entry.h warm start). Chains are
 * fixed by the study, never by how it is run: -j N and --shard K/N hand
 * out whole chains, so the same point gets the same start and the same
 * result (to the bit, with OMP_NUM_THREADS=1) whether the study runs in
 * one process, in N, or on N machines.
 *
 * Files of a study directory OUT:
 *   OUT/study.json        the manifest: kind, settings, every point, hashes
 *   OUT/points/NNNN.json  one record per finished point (NNNN = index, 4+
 *                         digits), written atomically (tmp + rename)
 *   OUT/points/NNNN.warm  the warm-start data of the chain's current
 *                         starting solution (binary, exact): kept only
 *                         while its chain is unfinished, so an interrupted
 *                         chain resumes from the same start
 *   OUT/points/NNNN.csv   the point's trajectory (write_trajectories)
 * Resume: a point whose record exists and carries the point's hash is
 * kept, not redone. The hash (64-bit FNV-1a, hex) covers the problem
 * file's bytes, the solve settings, the point and the hash of the point
 * before it in its chain (its warm start), so editing the problem file or
 * any earlier point of a chain invalidates what depends on it.
 */
#ifndef HGVOPT_STUDY_H
#define HGVOPT_STUDY_H

#include "hgvopt/entry.h"
#include "hgvopt/problem.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HGV_STUDY_MAX_OVERRIDES 8
#define HGV_STUDY_KEY_LEN 96
#define HGV_STUDY_LABEL_LEN 64
#define HGV_STUDY_HASH_LEN 17     /* 16 hex digits + NUL */
#define HGV_STUDY_CHAIN_DEFAULT 8 /* points per chain unless the study says otherwise */
#define HGV_STUDY_GUESS_LEN 1024  /* a guess name, or the absolute path of a guess file (entry.h) */

typedef struct {
    char key[HGV_STUDY_KEY_LEN]; /* "section.key", as hgv_problem_set_number takes it */
    double value;                /* SI */
} hgv_study_override;

typedef enum {
    HGV_STUDY_SOLVE,     /* the problem's [solve] objective */
    HGV_STUDY_DIRECTION, /* maximise cos(direction) downrange + sin(direction) crossrange */
    HGV_STUDY_FLY,       /* fly `law` in the 3-DOF model (no optimisation) */
    HGV_STUDY_SLICE      /* as DIRECTION, with the final downrange held at `downrange` */
} hgv_study_action;

typedef struct {
    hgv_study_action action;
    double direction;                /* [rad], HGV_STUDY_DIRECTION and SLICE (else 0) */
    double downrange;                /* [m], HGV_STUDY_SLICE only (else 0) */
    char law[HGV_NAME_LEN];          /* HGV_STUDY_FLY only */
    char label[HGV_STUDY_LABEL_LEN]; /* free text for tables ("" allowed) */
    int chain_start;                 /* 1: start from the problem's guess (point 0 always does) */
    int noverrides;
    hgv_study_override ov[HGV_STUDY_MAX_OVERRIDES];
} hgv_study_point;

/* A study: its kind (names the table writer: "sweep", "footprint",
 * "compare", "sensitivity"), the base problem file, the solve settings
 * every point shares, the points, and the study's own parameters as a
 * JSON object text (meta: axes of a sweep, ...) kept in the manifest for
 * merge. Owned by the caller: hgv_study_free. */
typedef struct {
    char kind[32];
    char problem_file[256];
    char problem_hash[HGV_STUDY_HASH_LEN]; /* of the file's bytes */
    hgv_method method;
    int intervals;
    char guess[HGV_STUDY_GUESS_LEN];     /* each chain's first start: a name, or a trajectory CSV */
    char guess_hash[HGV_STUDY_HASH_LEN]; /* of that CSV's bytes; "" for a name */
    int recheck;          /* 1: re-fly every solution (entry.h) */
    int warm_multipliers; /* 1: warm starts also take the multipliers (entry.h); sweeps' and
                             footprints' default */
    int infer;            /* what a point takes from its chain besides its warm start (plain
                             solves; study_run.c): HGV_STUDY_INFER_* */
    int npoints, cap;
    hgv_study_point *points;
    char *meta; /* JSON object text or NULL (hgv_malloc'ed) */
} hgv_study;

/* Study.infer. SOLVE_ALL: every point solved as its own problem.
 * OPTIMUM (sweeps' and footprints' default): a point whose overrides
 * differ from those of the point it starts from only in path limits
 * (limits.heat_flux, limits.dynamic_pressure, limits.load_factor), each
 * inactive at that optimum and above its peaks (collocated and re-flown)
 * at the new value, is recorded as that optimum without a solve (near it
 * the two problems are the same; one-leg problems only); and a point after
 * an infeasible point of its chain is solved with Ipopt's
 * expect_infeasible_problem (unless the problem file sets it).
 * INFEASIBLE: also a point whose path limits are as tight as or tighter
 * than those of an infeasible earlier point of its chain (every other
 * override equal) is recorded infeasible without a solve: an inference
 * from Ipopt's verdict there, which is local (another start may find a
 * trajectory), so not a default. Implied records name the point
 * (implied_by) and never start a later point. */
enum { HGV_STUDY_INFER_SOLVE_ALL = 0, HGV_STUDY_INFER_OPTIMUM = 1, HGV_STUDY_INFER_INFEASIBLE = 2 };

/* 1 for a path limit of [limits] (a smaller value is a tighter problem). */
int hgv_study_is_path_limit(const char *key);

/* Start an empty study of `kind` on problem p (read from p->file, whose
 * bytes are hashed): solve settings from p's [solve] section (method,
 * intervals, guess), recheck on, warm multipliers off, infer SOLVE_ALL. HGV_ERR_IO when
 * the file cannot be read again. */
hgv_status hgv_study_init(hgv_study *s, const char *kind, const hgv_problem *p, hgv_error *err);
void hgv_study_free(hgv_study *s);
/* The guess of each chain's first point: "straight-line", a law, or an
 * earlier result (entry.h, hgv_entry_guess_is_file), kept as the absolute
 * path of the trajectory CSV it stands for, whose bytes are hashed into
 * every point's hash (a new result there makes another study, as an
 * edited problem file does). HGV_ERR_INPUT / HGV_ERR_IO when the file
 * cannot be found or read. */
hgv_status hgv_study_set_guess(hgv_study *s, const char *guess, hgv_error *err);
/* Append a copy of pt (index = s->npoints before the call). */
hgv_status hgv_study_add(hgv_study *s, const hgv_study_point *pt, hgv_error *err);
/* A point with one override key = value (SI), action SOLVE. */
void hgv_study_point_init(hgv_study_point *pt);
hgv_status hgv_study_point_set(hgv_study_point *pt, const char *key, double value, hgv_error *err);
/* Replace the meta JSON text (copied; must parse as a JSON object). */
hgv_status hgv_study_set_meta(hgv_study *s, const char *json_text, hgv_error *err);

/* Hash of point i (chained, see above) and of the whole study. */
void hgv_study_point_hash(const hgv_study *s, int i, char out[HGV_STUDY_HASH_LEN]);
void hgv_study_hash(const hgv_study *s, char out[HGV_STUDY_HASH_LEN]);

/* Chains, in point order: chain c spans points [*first, *end). */
int hgv_study_nchains(const hgv_study *s);
void hgv_study_chain_range(const hgv_study *s, int c, int *first, int *end);

/* Shard k of n (1 <= k <= n): chains [floor((k-1) C / n), floor(k C / n))
 * of the C chains, as the point range [*first, *end) (empty when the
 * shard has no chain). Deterministic: depends on the study only. */
void hgv_study_shard_range(const hgv_study *s, int k, int n, int *first, int *end);

/* 1 when point i asks what point k asks with its path limits
 * (limits.heat_flux, limits.dynamic_pressure, limits.load_factor) as
 * tight or tighter and every other override equal: its feasible
 * trajectories are among k's, so when k is infeasible so is i. */
int hgv_study_point_tighter(const hgv_study *s, int i, int k);

/* The problem of point i: base with the point's overrides applied, in
 * order (HGV_ERR_INPUT, naming the key, when one is rejected). */
hgv_status hgv_study_point_problem(const hgv_study *s, const hgv_problem *base, int i, hgv_problem *out,
                                   hgv_error *err);

/* ---- results ------------------------------------------------------------------ */

/* One path constraint of a point's solution. */
typedef struct {
    double limit;        /* [W/m^2 | Pa | g0], INFINITY when the problem has none */
    double peak;         /* max over the collocation points */
    int active_points;   /* points with the value or its multiplier within 1e-6 of active */
    double active_start; /* t of the first / last active point [s]; NAN when none */
    double active_end;
    double dJ_dlimit; /* sum over the points of path_mult: dJopt/d(limit), J minimised */
} hgv_study_constraint;

/* What one point gave. Physical units, radians. */
typedef struct {
    int index;
    char hash[HGV_STUDY_HASH_LEN];
    int present;       /* 1 when read from a record (merge: 0 = missing) */
    hgv_status status; /* HGV_OK, a solver status, HGV_ERR_RECHECK, HGV_ERR_INPUT, ... */
    char message[512]; /* why, when status != HGV_OK */
    char ipopt_status[48];
    int iterations;         /* Ipopt iterations of every solve of the point (coarse start included) */
    int warm_from;          /* index of the warm start's point, -1 = the problem's guess (or
                               not solved: implied_by) */
    int implied_by;         /* not solved: the point its record follows from (study.infer), -1 */
    int minimise;           /* 1: the objective is minimised (min-heat-load, min-time) */
    double objective_value; /* in its natural sign (entry.h); for HGV_STUDY_FLY the downrange */
    double downrange, crossrange, final_time;
    double heat_load; /* integral of q dt [J/m^2]: the solve's (entry.h) or the flight's (every RK4
                         step); NAN when none */
    double final_state[HGV_NX];
    /* least clearance of the collocation points from any keep-out zone's
     * edge, below its ceiling [m] (entry.h); INFINITY without zones, NAN
     * for flights and records written before it was kept */
    double zone_clearance;
    hgv_study_constraint c[HGV_NP];
    double dJ_dinitial[HGV_NX]; /* dJopt/dx(0) (costate; J minimised), NAN for flights */
    double dJ_dfinal[HGV_NX];   /* dJopt/d(final value or active bound), 0 when free */
    int has_recheck, recheck_passed;
    double recheck_error;       /* relative final-state error (recheck.h) */
    double recheck_path_excess; /* worst relative path-limit excess of the re-flight */
    double recheck_peak[HGV_NP];
    char stop_reason[16]; /* HGV_STUDY_FLY: how the flight ended ("altitude", ...) */
    double solve_time_s;  /* Ipopt (or the flight) [s] */
    double total_time_s;  /* the whole point, recheck included [s] */
} hgv_study_record;

/* Evaluate point i of s on base: solve (from warm when not NULL) or fly.
 * rec is filled (rec->status says how it went; a failed solve is a
 * result, not an error). When sol is not NULL and a solve ran, *sol
 * receives the solution (caller frees with hgv_entry_solution_free),
 * else sol->r.npoints == 0. Returns HGV_OK unless memory ran out. */
hgv_status hgv_study_eval(const hgv_study *s, const hgv_problem *base, int i, const hgv_colloc_result *warm,
                          hgv_study_record *rec, hgv_entry_solution *sol, hgv_error *err);

/* Fly point i (action HGV_STUDY_FLY) again, as hgv_study_eval does, into
 * traj (hgv_trajectory_init'ed or zeroed by the caller; for figures). */
hgv_status hgv_study_fly(const hgv_study *s, const hgv_problem *base, int i, hgv_trajectory *traj,
                         hgv_error *err);

/* Status token of records and tables ("ok", "recheck-failed", "infeasible", ...). */
const char *hgv_study_status_token(hgv_status s);

/* Write / read a record as JSON (atomically). A record carries a checksum
 * over its content; reading one that does not match is HGV_ERR_IO. */
hgv_status hgv_study_record_write(const char *path, const hgv_study *s, const hgv_study_record *rec,
                                  hgv_error *err);
hgv_status hgv_study_record_read(const char *path, hgv_study_record *rec, hgv_error *err);

/* ---- running --------------------------------------------------------------------- */

/* Reported once per point of the run's range, in the process that runs
 * the study (also for -j N: workers report through a pipe). */
typedef struct {
    int index;           /* the point just finished (or kept) */
    int finished, total; /* points of the range done so far / in the range */
    int kept;            /* 1: already done, skipped (resume) */
    int worker;          /* 0 .. jobs-1 */
    hgv_status status;
    double objective_value;
    int iterations;
    double seconds; /* the point's time */
    int implied_by; /* >= 0: recorded as that point's optimum, not solved (HGV_STUDY_INFER_*); -1 */
} hgv_study_event;
typedef void (*hgv_study_progress_fn)(void *ctx, const hgv_study_event *ev);

/* Evaluates point i with the contract of hgv_study_eval (a study kind
 * whose points are not plain solves, e.g. sensitivity re-solves warm from
 * one base optimum; ctx is the run options' eval_ctx). */
typedef hgv_status (*hgv_study_eval_fn)(void *ctx, const hgv_study *s, const hgv_problem *base, int i,
                                        const hgv_colloc_result *warm, hgv_study_record *rec,
                                        hgv_entry_solution *sol, hgv_error *err);

typedef struct {
    int jobs;                       /* worker processes (>= 1; 1 = this process) */
    int shard, nshards;             /* run shard `shard` of `nshards` (1 of 1 = all) */
    long stop_after;                /* each process stops after this many solved points (tests); 0 = never */
    int write_trajectories;         /* 1: also OUT/points/NNNN.csv per solved point */
    hgv_study_progress_fn progress; /* NULL: none */
    void *progress_ctx;
    hgv_study_eval_fn eval; /* NULL: hgv_study_eval (and study.infer applies) */
    void *eval_ctx;
} hgv_study_run_options;

typedef struct {
    int total;     /* points in the study */
    int assigned;  /* points of this shard */
    int kept;      /* already done (valid record found) */
    int evaluated; /* solved or flown by this run, or recorded as implied */
    int implied;   /* of those, recorded without a solve (implied_by) */
    int failed;    /* of those, status != HGV_OK */
    int stopped;   /* 1: stop_after cut the run short */
    double wall_s;
} hgv_study_stats;

void hgv_study_run_options_default(hgv_study_run_options *o);

/* Run the shard of study s on base into directory out (created as
 * needed): writes the manifest, then every point of the shard that has no
 * valid record yet, chain by chain, each chain in a process forked for it
 * (so that a chain's result does not depend on what the process solved
 * before: the same bits with -j, shards or neither); jobs > 1 forks that
 * many worker processes, each taking a contiguous run of whole chains (the
 * children end with _exit and die with their parent). Chains being run are
 * locked (fcntl): HGV_ERR_INPUT when another run holds them. HGV_ERR_INPUT when out holds the manifest of another
 * study; HGV_ERR_IO when a file cannot be written; HGV_ERR_INTERNAL when
 * a worker process dies. Point failures are not errors (see records). */
hgv_status hgv_study_run(const hgv_study *s, const hgv_problem *base, const char *out,
                         const hgv_study_run_options *o, hgv_study_stats *stats, hgv_error *err);

/* ---- merging --------------------------------------------------------------------- */

/* Read the manifest of dirs[0] into s (hgv_study_free) and the records of
 * every dir into *recs (s->npoints of them, hgv_study_records_free); a
 * record is taken when its hash is the point's, and recs[i].present says
 * whether point i has one. Every dir must hold the same study (same study
 * hash), else HGV_ERR_INPUT. *missing = points without a record. */
hgv_status hgv_study_load(const char *const *dirs, int ndirs, hgv_study *s, hgv_study_record **recs,
                          int *missing, hgv_error *err);
void hgv_study_records_free(hgv_study_record **recs);

/* HGV_OK when out may hold study s: out/study.json is absent or is s's
 * manifest; HGV_ERR_INPUT naming the other study (or the damage) when it
 * is not, so that no run or merge replaces another study's outputs. */
hgv_status hgv_study_check_dir(const hgv_study *s, const char *out, hgv_error *err);

/* Write the manifest of s to OUT/study.json (atomically). */
hgv_status hgv_study_write_manifest(const hgv_study *s, const char *out, hgv_error *err);

/* The figures of a study (plot_study.c, PLplot), into OUT/NAME.ext (ext
 * "png", "pdf" or "svg"): sweep: objective and slope (multipliers and
 * neighbours) against the last key, and active (each point's active time
 * spans as bars, one row per value of the last key); footprint: footprint
 * (the polygon, open edges dashed, failed and left-out points marked);
 * footnotes under the panels, never over data; compare: the standard trajectory
 * figures of plot.h (corridor, states, path, groundtrack) of every law and
 * the optimum (its OUT/points/NNNN.csv). */
hgv_status hgv_study_plot(const hgv_study *s, const hgv_study_record *recs, const char *out, const char *ext,
                          hgv_error *err);

/* The writer of a study kind ("sweep", "footprint", "compare"), or NULL. */
typedef hgv_status (*hgv_study_writer)(const hgv_study *s, const hgv_study_record *recs, const char *out,
                                       hgv_error *err);
hgv_study_writer hgv_study_writer_find(const char *kind);

#ifdef __cplusplus
}
#endif
#endif
