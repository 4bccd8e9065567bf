/* hgvopt — a problem as read from a problem file (problems/NAME.ini), in SI
 * units and radians. The file format is documented in problems/README.md;
 * the parser (problem.c) is the only place that knows about strings, units
 * and keys. */
#ifndef HGVOPT_PROBLEM_H
#define HGVOPT_PROBLEM_H

#include "hgvopt/dynamics.h"
#include "hgvopt/ocp.h"
#include "hgvopt/laws.h"
#include "hgvopt/sim.h"
#include "hgvopt/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HGV_MAX_CASES 64
#define HGV_MAX_SOLVER_OPTIONS HGV_OCP_MAX_OPTIONS
/* Most RK4 steps one flight may take: [simulate] max_time / step and
 * [solve] final_time_max / recheck_step are at most this (so a problem file
 * cannot ask for an endless flight; 1e6 steps is ~10 s and ~100 MB of
 * samples, 280x the paper's 1800 s / 0.5 s). */
#define HGV_MAX_STEPS 1000000

/* One simulation case of [case NAME]: a law, and optional parameter
 * overrides (NAN = keep the problem's baseline). */
typedef struct {
    char name[HGV_NAME_LEN];
    char law[HGV_NAME_LEN];   /* a name known to hgv_law_find() */
    double lift_to_drag;      /* constant-L/D value, or NAN */
    double nose_radius;       /* [m] or NAN */
    double scale_height;      /* [m] or NAN */
    int line;                 /* line of the section header, for messages */
} hgv_case;

/* Keep-out zones ([zone NAME], problems/README.md "Keep-out zones"): a
 * circle on the ground, forbidden below its ceiling (a cylinder). */
#define HGV_MAX_ZONES 5 /* path functions: 3 limits + equilibrium glide + 5 zones (+ 5 side constraints) + relaxation's 1 <= 16 */
typedef enum { HGV_PASS_AUTO, HGV_PASS_LEFT, HGV_PASS_RIGHT } hgv_zone_pass;
typedef struct {
    char name[HGV_NAME_LEN];
    double latitude, longitude; /* centre [rad] */
    double radius;              /* on the ground [m], > 0 */
    double ceiling;             /* [m]: forbidden only below it; INFINITY = no ceiling */
    double margin;              /* [m] >= 0: the optimiser keeps radius + margin from the centre at its
                                   points, so that the track between them stays outside radius */
    hgv_zone_pass pass;         /* side of the initial great circle it is passed on */
    int line;                   /* line of the section header, for messages */
} hgv_zone;
/* [waypoint NAME] (problems/README.md, "Waypoints"): the track passes over
 * the waypoints in file order, each within capture_radius, at free times
 * (the ends of the legs, entry.h "Waypoints"). */
#define HGV_MAX_WAYPOINTS 8
typedef struct {
    char name[HGV_NAME_LEN];
    double latitude, longitude;         /* [rad] */
    double capture_radius;              /* [m], default 1 km */
    double altitude_min, altitude_max;  /* [m] at the pass, -INFINITY / INFINITY when free */
    int line;                           /* of the section header */
} hgv_waypoint;

/* [phase NAME]: leg k of the flight (one per leg when the file has
 * waypoints). NAN = the problem's value; a limit of INFINITY = none in
 * this phase (the word none). */
#define HGV_MAX_PHASES 16
typedef struct {
    char name[HGV_NAME_LEN];
    int intervals;                      /* 0: the problem's intervals split by leg length */
    double duration_min, duration_max;  /* [s], NAN = 0 .. final_time_max */
    double limit[HGV_NP];               /* NAN = [limits]'s */
    int line;
} hgv_phase;

/* A scalar bound pair; -INFINITY / INFINITY when free. Fixed: lo == hi. */
typedef struct {
    double lo, hi;
} hgv_bound;

/* What the optimiser maximises or minimises. */
typedef enum {
    HGV_OBJ_MAX_DOWNRANGE,
    HGV_OBJ_MAX_CROSSRANGE,
    HGV_OBJ_MIN_HEAT_LOAD, /* integral of q dt */
    HGV_OBJ_MIN_TIME,
    HGV_OBJ_MAX_TIME,
    HGV_OBJ_MAX_VELOCITY   /* final speed */
} hgv_objective;

typedef struct {
    char file[256];               /* path the problem was read from */
    char name[HGV_NAME_LEN];      /* [problem] name */
    char description[256];

    hgv_model model;              /* [vehicle] [aero] [heating] [planet] [atmosphere] */
    char aero_table[256];         /* [vehicle] table: the table file as written ("" = none) */
    char aero_table_path[512];    /* the path it was read from (relative to the problem file) */
    double lift_min, lift_max;    /* bounds on the lift control (C_L, or alpha [rad]) */
    double bank_min, bank_max;    /* [rad] */
    double lift_rate_max;         /* |d(lift control)/dt| [1/s for C_L, rad/s for alpha]; INFINITY = none */
    double bank_rate_max;         /* |d(bank)/dt| [rad/s]; INFINITY = none */

    double x0[HGV_NX];            /* [initial] state */
    double u0[HGV_NU];            /* [initial] lift, bank: the controls at t = 0 when rate-limited
                                     (NAN = free) */
    hgv_bound xf[HGV_NX];         /* [final] conditions (free when unset) */
    hgv_bound xpath[HGV_NX];      /* [bounds] on the state along the path */

    double limit[HGV_NP];         /* [limits] by path quantity (HGV_P_*): heat flux [W/m^2],
                                     dynamic pressure [Pa], load factor [g0]; INFINITY = none */
    double equilibrium_glide;     /* [limits] tolerance on |m(g - V^2/r) cos gamma - L cos sigma| / (m g0);
                                     INFINITY = none (entry.h, "Equilibrium glide") */
    double equilibrium_altitude;  /* [limits] equilibrium_glide_altitude: it holds below this [m] */
    int nzones;                   /* [zone NAME] sections, in file order */
    hgv_zone zones[HGV_MAX_ZONES];

    /* [simulate] */
    hgv_sim_model sim_model;
    double sim_step;              /* RK4 step [s] */
    double sim_max_time;          /* [s] */
    double sim_min_altitude;      /* stop when h <= this [m] */
    double sim_min_velocity;      /* stop when V <= this [m/s] */
    int ncases;
    hgv_case cases[HGV_MAX_CASES];

    /* [solve] */
    int has_solve;                /* 1 when the file has a [solve] section */
    hgv_objective objective;
    hgv_method method;
    int intervals;
    char guess[HGV_NAME_LEN];     /* "straight-line" or a law name */
    double time_guess;            /* [s], used by the straight-line guess */
    hgv_bound final_time;         /* [s] */
    double recheck_tolerance;     /* relative final-state tolerance of the recheck */
    double recheck_path_tolerance;/* allowed relative path-limit excess in the recheck */
    double recheck_step;          /* RK4 step of the recheck [s] */
    double mesh_tolerance;        /* relative local error target of mesh refinement (mesh.h); 0 = none */
    int mesh_max_passes;          /* solves of one refinement, 1 .. 100 */
    int mesh_max_intervals;       /* largest refined mesh */
    int mesh_max_degree;          /* Radau: hp refinement up to this degree (mesh.h); 0 = intervals only split */
    int coarse_intervals;         /* coarse start (mesh.h): first coarse mesh, 0 = none */
    double control_rate_weight;   /* smoothness penalty on the control rates (entry.h), 0 = none */
    int nsolver_options;
    hgv_solver_option solver_options[HGV_MAX_SOLVER_OPTIONS];

    /* [waypoint NAME] and [phase NAME] sections, in file order (0 when none) */
    int nwaypoints;
    hgv_waypoint waypoints[HGV_MAX_WAYPOINTS];
    int nphases;
    hgv_phase phases[HGV_MAX_PHASES];
} hgv_problem;

/* Legs of p's flight: nwaypoints + 1, or nphases when larger (1 for a
 * file with neither). */
int hgv_problem_nlegs(const hgv_problem *p);
/* The limit of path quantity q (HGV_P_*) on leg k: its [phase]'s, else
 * [limits]'s (INFINITY: none). */
double hgv_problem_leg_limit(const hgv_problem *p, int k, int q);

/* Read and validate a problem file. On error returns HGV_ERR_INPUT (or
 * HGV_ERR_IO when the file cannot be opened) and fills err with the file,
 * line and "section.key". p is fully written on success. */
hgv_status hgv_problem_read(const char *path, hgv_problem *p, hgv_error *err);

/* Same, from a string (name is used in messages). */
hgv_status hgv_problem_parse(const char *text, const char *name, hgv_problem *p, hgv_error *err);

/* Set a numeric problem key ("section.key", value in SI after unit
 * conversion, e.g. "limits.heat_flux" = 5e6) — used by sweeps and
 * sensitivities. Returns HGV_ERR_INPUT for an unknown or non-numeric key. */
hgv_status hgv_problem_set_number(hgv_problem *p, const char *key, double value, hgv_error *err);

/* The mirror of hgv_problem_set_number: *si receives the SI value of the
 * numeric key "section.key" of p (radians for angles; an integer key as a
 * double; a [final] KEY its fixed value, or NAN when that final value is
 * not fixed; an unset limit INFINITY). HGV_ERR_INPUT for an unknown or
 * non-numeric key (*si is then NAN). */
hgv_status hgv_problem_get_number(const hgv_problem *p, const char *key, double *si, hgv_error *err);

/* Parse text ("5 MW/m2", "80 km"; a bare number is SI) as a value of the
 * numeric key "section.key" of p, as the problem file would: its unit
 * must be of the key's dimension. *si receives the SI value (radians for
 * angles). HGV_ERR_INPUT naming the key for an unknown key, a bad number
 * or a unit of another dimension. Nothing is set in p. */
hgv_status hgv_problem_parse_number(const hgv_problem *p, const char *key, const char *text, double *si,
                                    hgv_error *err);
/* SI unit of numeric key "section.key" ("W/m2", "rad", "g", "" when
 * dimensionless), or NULL for an unknown key. */
const char *hgv_problem_key_unit(const hgv_problem *p, const char *key);

/* Options of a problem's [simulate] section (record_every = 1). */
hgv_sim_options hgv_problem_sim_options(const hgv_problem *p);

/* The model case number icase of p flies: p->model with the case's
 * lift_to_drag / nose_radius / scale_height overrides applied. Returns
 * HGV_ERR_INPUT (naming the file, the case's line and key) when an override
 * does not apply to the model (lift_to_drag needs aero = constant-ld,
 * scale_height an exponential atmosphere) or paper mode lacks constant L/D. */
hgv_status hgv_problem_case_model(const hgv_problem *p, int icase, hgv_model *m, hgv_error *err);

/* The guidance-law context of p: its control bounds and simulator model. */
hgv_law_context hgv_problem_law_context(const hgv_problem *p);

/* Rate limits of the controls (HGV_U_*): |du_i/dt| <= rate[i] [1/s for
 * C_L, rad/s for alpha and bank], INFINITY where none. */
void hgv_problem_rate_limits(const hgv_problem *p, double rate[HGV_NU]);

/* The controls the optimiser flies as states (entry.h, "Rate limits"):
 * control i when its rate is limited or [solve] control_rate_weight > 0.
 * state_of[i] = its state index (HGV_NX, HGV_NX + 1, in control order) or
 * -1. Returns how many. */
int hgv_problem_control_states(const hgv_problem *p, int state_of[HGV_NU]);

/* Fly case icase of p as hgvopt simulate does: its model into *m, its law
 * from [simulate]'s options, samples into tr (may be NULL), res filled.
 * HGV_ERR_INPUT naming the case's line for an unknown law. */
hgv_status hgv_problem_fly_case(const hgv_problem *p, int icase, hgv_model *m, hgv_trajectory *tr,
                                hgv_sim_result *res, hgv_error *err);

/* Zone geometry (value only; the optimiser's constraint is its jet form in
 * entry.c): the cosine of the central angle between (theta, phi) and the
 * zone's centre, and the clearance [m] of that point from the zone's edge
 * along the ground of a sphere of the given radius: the great-circle
 * distance to the centre minus the zone's radius, negative inside. */
double hgv_zone_cos_angle(const hgv_zone *z, double theta, double phi);
double hgv_zone_clearance(double radius, const hgv_zone *z, double theta, double phi);

/* Names of the objective and method, as written in problem files. */
const char *hgv_objective_name(hgv_objective o);
const char *hgv_method_name(hgv_method m);
/* The method of that name into *m: 1, or 0 for no such method. */
int hgv_method_parse(const char *name, hgv_method *m);

#ifdef __cplusplus
}
#endif
#endif
