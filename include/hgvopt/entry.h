/* hgvopt — the re-entry optimiser: a problem file's [solve] section as a
 * generic optimal control problem (ocp.h) over the 3-DOF dynamics of
 * dynamics.h, its initial guess, the Ipopt solve and the RK4 recheck.
 *
 * The OCP: states x = (h, theta, phi, V, gamma, psi) of dynamics.h, controls
 * u = (lift control, bank); f(x, u) is hgv_dynamics_eval — the very code
 * the simulator flies. Path constraints: one per finite [limits] entry, in
 * the order heat flux, dynamic pressure, load factor, each c <= limit.
 * Bounds: [initial] fixes x(0); [final] bounds x(tf); [bounds] and the
 * vehicle's control bounds hold along the path, intersected with physical
 * safety bounds (entry.c: h >= min(0, final altitude floor), V >= 1 m/s,
 * |gamma| <= 89 deg, |phi| <= 89 deg). Objectives (minimised form J):
 *   max-downrange   J = -downrange(x(tf))   (hgv_range_eval, initial great circle)
 *   max-crossrange  J = -crossrange(x(tf))  (positive left of the initial heading)
 *   min-heat-load   J = integral of q dt    (Lagrange term, q = heat flux)
 *   min-time        J = tf;   max-time J = -tf
 *   max-velocity    J = -V(tf)
 */
#ifndef HGVOPT_ENTRY_H
#define HGVOPT_ENTRY_H

#include "hgvopt/mesh.h"
#include "hgvopt/colloc.h"
#include "hgvopt/problem.h"
#include "hgvopt/recheck.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* How the NLP variables are made O(1) (design.md, "Scaling").
 * NONDIM: lengths by R, speeds by sqrt(g R), time by sqrt(R / g) with g the
 *   surface gravity (mu / R^2 or the constant g); angles in radians.
 * VARIABLE: each variable by its own size: h by the largest of the
 *   boundary altitudes, V by the largest boundary speed, t by the
 *   problem's time_guess, angles in radians.
 * Either way C_L is scaled by its upper bound, alpha and bank are in
 * radians, path constraints by their limit and the objective by its natural
 * size (R for ranges, the time scale for times, the speed scale for speed,
 * heat-flux scale x time scale for the heat load).
 * VARIABLE is the default: it takes a quarter of NONDIM's iterations to the
 * same optima (results/bench/solver-options.md). */
typedef enum { HGV_ENTRY_SCALE_NONDIM, HGV_ENTRY_SCALE_VARIABLE } hgv_entry_scaling;

/* What the OCP callbacks need (ocp.ctx points at it: keep it alive, and
 * at the same address, as long as the hgv_ocp or any hgv_colloc made from
 * it). */
typedef struct {
    hgv_model model;
    hgv_objective objective;
    double x0[HGV_NX];          /* start, origin of downrange / cross-range */
    int npath;                  /* finite limits */
    int path_quantity[HGV_NP];  /* OCP path function j is quantity HGV_P_*[j] */
    double length, speed, time; /* scales [m], [m/s], [s] */
    /* Range objectives: J = -(weight_down downrange + weight_cross crossrange);
     * setup makes it (1, 0) for max-downrange and (0, 1) for max-crossrange;
     * hgv_entry_options.has_direction sets (cos a, sin a) (footprints). */
    double weight_down, weight_cross;
    /* Rate limits (below): nx = HGV_NX + ncontrol_states OCP states; control
     * i is state control_state[i] (or -1: an OCP control as it is), and
     * then OCP control i is its rate, scaled by rate_ref[i]. */
    int nx, ncontrol_states;
    int control_state[HGV_NU];
    double rate_ref[HGV_NU];  /* the rate limit, or the control's range / time scale */
    double rate_weight;       /* L += rate_weight sum (rate_i / rate_ref_i)^2 [objective unit / s] */
    int heat_lagrange;        /* L includes the heat flux (min-heat-load) */
    /* Path functions after the npath limits (below, "Keep-out zones" and
     * "Equilibrium glide"): the equilibrium residual at path_equilibrium
     * (-1: none), zone z at path_zone + z, and after the zones the side
     * constraint of each zone with a side to hold (zone[z].side_path). */
    int path_equilibrium, path_zone, nzones;
    double equilibrium_tol;   /* [limits] equilibrium_glide */
    double equilibrium_altitude; /* it holds below this [m], fading over HGV_ENTRY_ZONE_BAND x 5 above */
    struct {
        double centre[3];     /* unit vector of the centre */
        double cos_radius;    /* cos(radius / R) */
        double ceiling, band; /* [m]: relaxed from ceiling to ceiling + band (INFINITY: none) */
        /* the side held ("Sides" below): +1 left, -1 right, 0 none; the along- and
         * cross-track unit vectors at the centre; the fence's half-widths (sines) */
        int side, side_path;
        double along[3], cross[3], fence_in, fence_out;
    } zone[HGV_MAX_ZONES];
    /* Waypoints (entry_phases.c): leg k < nlegs - 1 ends over waypoint k
     * (its unit vector w, chord^2 bound); leg[k] is that phase's
     * end-point ctx. */
    int nlegs;
    struct {
        double w[3];
        double chord2; /* (2 sin(capture_radius / 2R))^2 */
    } leg[HGV_MAX_PHASES];
} hgv_entry;

/* Keep-out zones ([zone NAME]). Zone z is the path constraint
 *   g = P . Z - cos(rho / R) - 2 (1 - cos(rho / R)) S((h - ceiling) / band) <= 0
 * at every collocation point: P and Z the unit vectors of the position and
 * of the centre (sines and cosines of latitude and longitude: smooth
 * everywhere, also at zero distance, where P . Z = 1), rho the zone's
 * radius, R the planet's; scaled by 1 - cos(rho / R), so that g is -1 .. 1
 * between the edge's far side and the centre. S is 0 without a ceiling;
 * with one, S(t) = 0 for t <= 0, 6t^5 - 15t^4 + 10t^3 for 0 < t < 1, 1 for
 * t >= 1 (C2): the zone holds in full below the ceiling and vanishes over
 * a band of HGV_ENTRY_ZONE_BAND above it (g < 0 everywhere once S = 1).
 * The side a zone is passed on is chosen by the first guess (entry_guess.c,
 * hgv_entry_guess_track); `pass = auto` is resolved by hgv_entry_solve (below,
 * "Sides"). */
#define HGV_ENTRY_ZONE_BAND 1000.0 /* [m] */
/* The guess's track passes a zone at this multiple of its radius from the
 * centre (at the least), and bends back to the straight line over
 * HGV_ENTRY_GUESS_TAPER radii on either side. */
#define HGV_ENTRY_GUESS_MARGIN 1.25
#define HGV_ENTRY_GUESS_TAPER 2.0

/* Equilibrium glide: with [limits] equilibrium_glide = TOL the path
 * constraint -TOL <= ((g - V^2/r) cos gamma - (L/m) cos sigma) / g0 <= TOL
 * (g, the density and C_L from the model layer; the planet's rotation
 * terms are not in it): the vertical force balance of a glide whose
 * flight-path angle stays constant, V dgamma/dt = 0, within TOL g0.
 * Scaled by TOL. */

/* One zone's residual g above, unscaled, as a jet (x the OCP's states). */
hgv_jet hgv_entry_zone_eval(const hgv_entry *e, int z, const hgv_jet *x);
/* Zone z's side constraint (below, "Holding a side"); zone[z].side != 0. */
hgv_jet hgv_entry_zone_side_eval(const hgv_entry *e, int z, const hgv_jet *x);
/* The equilibrium residual above [g0], as a jet. */
hgv_jet hgv_entry_equilibrium_eval(const hgv_entry *e, const hgv_jet *x, const hgv_jet *c);

/* Rate limits. With [vehicle] bank_rate_max or lift_rate_max, or [solve]
 * control_rate_weight > 0, the controls concerned become OCP states
 * (after the six states of dynamics.h, lift control before bank), bounded
 * by the control bounds along the path and free at both ends, and their
 * rates the OCP's controls, bounded by the limits. control_rate_weight = w
 * adds  w (J_ref / T_ref) integral of sum_i (rate_i / rate_ref_i)^2 dt  to
 * J: J_ref the objective's scale (entry.h "Scaling"), T_ref the time
 * scale, rate_ref_i the limit (or the control's range / T_ref): w is
 * dimensionless, and w = 1 costs about J_ref when the rates sit at
 * rate_ref for T_ref. The solution's objective_value excludes it
 * (rate_penalty has it). */

/* The controls (lift control, bank) at one point of the OCP: from their
 * states where they are states, else the OCP controls. x[e->nx], u[HGV_NU]. */
void hgv_entry_controls(const hgv_entry *e, const double *x, const double *u, double c[HGV_NU]);

/* The OCP's state, control and final-time bounds for p ([bounds] within
 * the safety bounds, x(0), x(tf)) into an hgv_ocp_init'ed o. */
void hgv_entry_state_bounds(const hgv_problem *p, hgv_ocp *o);

/* Fill e and ocp (ocp->ctx = e) from problem p. HGV_ERR_INPUT when p has no
 * [solve] section or its bounds are inconsistent (e.g. the start outside a
 * safety bound). */
hgv_status hgv_entry_setup(const hgv_problem *p, hgv_entry_scaling scaling, hgv_entry *e, hgv_ocp *ocp,
                           hgv_error *err);

/* ---- initial guess ----------------------------------------------------------- */

/* Straight line from p->x0 to a final state made of the [final] conditions:
 * a fixed value, the midpoint of two finite bounds, or the one finite
 * bound; where the final value is free: altitude, speed, flight-path
 * angle and heading keep their initial value, and position (longitude,
 * latitude) is the point reached along the initial great circle after the
 * distance 0.5 (V_0 + V_f) time_guess. Controls: the lift control of
 * maximum L/D within its bounds, bank 0 (clipped to its bounds). tf =
 * p->time_guess clipped to the final-time bounds. */
hgv_status hgv_entry_guess_straight_line(const hgv_problem *p, const hgv_entry *e, hgv_colloc *c,
                                         hgv_error *err);

/* With keep-out zones, the straight line's ground track is bent around
 * each zone (entry.h, "Keep-out zones"): the track in down- and cross-range
 * angles of the initial great circle gets, at each along-track angle, the
 * cross-track offset that keeps it HGV_ENTRY_GUESS_MARGIN radii from the
 * zone's centre on its pass side over the zone's along-track extent, faded
 * out by a cosine over HGV_ENTRY_GUESS_TAPER radii on either side (never
 * before the start); zones on the same side take the largest offset. The
 * heading follows the bent track. With waypoints the legs' great circles
 * are bent the same way, each zone in the leg passing nearest it, the leg
 * ends held (entry_phases.c). This is that table: n >= 2 rows at
 * tau = k / (n - 1), x[n * HGV_NX], u[n * HGV_NU], *tf. */
hgv_status hgv_entry_guess_track(const hgv_problem *p, const hgv_entry *e, int n, double *tau, double *x,
                                 double *u, double *tf, hgv_error *err);
/* The side the guess passes zone z on: its pass, or for auto the side of
 * the smaller bend (right when the centre lies on or left of the zone's
 * frame: the initial great circle, or with waypoints the nearest leg's;
 * entry_phases.h, hgv_entry_zone_frame). */
hgv_zone_pass hgv_entry_guess_side(const hgv_problem *p, int z);

/* Fly law `law` (a name of laws.h) from p->x0 with the 3-DOF simulator at
 * p->sim_step, stopping at the final altitude / speed targets (the finite
 * lower [final] bound, or [simulate]'s floors) or at the final-time upper
 * bound, and interpolate the flight
 * onto the collocation points by tau = t / t_end; tf = t_end.
 * HGV_ERR_INPUT for an unknown law; the simulator's status when the flight
 * fails. */
hgv_status hgv_entry_guess_law(const hgv_problem *p, const hgv_entry *e, const char *law, hgv_colloc *c,
                                hgv_error *err);

/* A guess table in the entry problem's physical terms: npts >= 1 rows at
 * increasing tau[npts] in [0, 1], x[npts*HGV_NX] the six states and
 * u[npts*HGV_NU] the controls (lift control, bank), final time tf [s];
 * made into the transcription's own variables (e's layout) and linearly
 * interpolated onto its points (hgv_colloc_set_guess). Every guess of the
 * entry problem goes through here. */
hgv_status hgv_entry_guess_table(const hgv_entry *e, hgv_colloc *c, double tf, int npts, const double *tau,
                                 const double *x, const double *u, hgv_error *err);

/* 1 when guess names a first guess hgv_entry_guess knows: "straight-line"
 * or a guidance law (laws.h). */
int hgv_entry_guess_known(const char *guess);

/* ---- a guess from an earlier result (entry_guess_file.c) ----
 * A guess that ends in ".csv" names a trajectory CSV of an earlier solve
 * (or a 3-DOF simulate), one that ends in ".json" a solve's summary JSON,
 * whose "csv" names its trajectory CSV (relative to the JSON's directory
 * unless absolute). The rows' time_s, the six states and the two controls
 * (lift_coefficient or angle_of_attack_deg, as p's aerodynamics take;
 * bank_deg) become a guess table at tau = (t - t0) / (t_end - t0) with
 * tf = t_end - t0, interpolated onto any mesh and method by
 * hgv_entry_guess_table. Blank and '#' lines are skipped (a failed solve's
 * marked CSV is a valid start). Errors: HGV_ERR_INPUT naming the file (and
 * line and column where one is wrong) for a file that does not exist, a
 * JSON without a CSV, a missing column, the other lift control, a
 * paper-mode CSV, fewer than 2 rows, time not increasing, a value that is
 * not finite; HGV_ERR_IO for a file that exists but cannot be read. */

/* 1 when guess names a file: it ends in ".csv" or ".json". */
int hgv_entry_guess_is_file(const char *guess);

/* The trajectory CSV the guess file at path stands for: path itself, or
 * the CSV its JSON names, into csv[size]. */
hgv_status hgv_entry_guess_file_csv(const char *path, char *csv, size_t size, hgv_error *err);

/* Read and check the guess file at path against p, without a transcription
 * (what the command line does before any solve). */
hgv_status hgv_entry_guess_file_check(const hgv_problem *p, const char *path, hgv_error *err);

/* The guess of the file at path, into c. */
hgv_status hgv_entry_guess_file(const hgv_problem *p, const hgv_entry *e, const char *path, hgv_colloc *c,
                                hgv_error *err);

/* The guess the problem names: "straight-line", a law or a file (above). */
hgv_status hgv_entry_guess(const hgv_problem *p, const hgv_entry *e, const char *guess, hgv_colloc *c,
                           hgv_error *err);

/* ---- solve ------------------------------------------------------------------ */

typedef struct {
    hgv_method method;               /* default p->method */
    int intervals;                   /* default p->intervals */
    hgv_entry_scaling scaling;       /* default HGV_ENTRY_SCALE_VARIABLE */
    const char *guess;               /* default p->guess; a file (hgv_entry_guess_is_file) is a warm
                                        start: no coarse start */
    int recheck;                     /* 1 (default): re-fly and compare */
    hgv_colloc_progress_fn progress; /* NULL: none */
    void *progress_ctx;
    /* Warm start (studies): NULL, or a previous solution to start from
     * instead of `guess`. Its physical points are interpolated onto this
     * transcription (exact when the mesh is the same), so a change of
     * scales between the two problems is harmless. warm_multipliers = 1
     * also takes its multipliers (Ipopt warm_start_init_point) when the
     * transcription is the same (mesh, method, phases), converted through
     * physical units to this problem's scales (hgv_colloc_set_guess_result),
     * so any key may differ; on another transcription only the primal
     * point is taken. Studies do (study.h). Not owned. */
    const hgv_colloc_result *warm;
    int warm_multipliers;
    /* Footprints: when has_direction is 1 and the objective is max-downrange
     * or max-crossrange, maximise cos(direction) downrange + sin(direction)
     * crossrange instead (direction [rad], 0 = downrange, pi/2 = left). */
    int has_direction;
    double direction;
    /* Footprint slices: when has_downrange is 1, the final downrange
     * (hgv_range_eval, along the initial great circle) is held at
     * `downrange` [m] by an end-point constraint (ocp.h), so that with
     * direction +-pi/2 the solve finds the largest / smallest cross-range
     * reachable at that downrange. Not carried into relaxations. */
    int has_downrange;
    double downrange;
    /* Mesh refinement (mesh.h): defaults p->mesh_tolerance (0 = solve once
     * on the `intervals` mesh), p->mesh_max_passes, p->mesh_max_intervals
     * (raised to `intervals` when below), p->mesh_max_degree (Radau: hp
     * refinement up to that degree; 0: intervals only split). */
    double mesh_tolerance;
    int mesh_max_passes, mesh_max_intervals, mesh_max_degree;
    /* Coarse start (mesh.h "Coarse start"): p->coarse_intervals; 0 = none.
     * Not used with a warm start. */
    int coarse_intervals;
    /* 1: when Ipopt finds the problem infeasible or stalls, find the
     * constraints to relax (below, "Relaxations"); 0 (default): do not
     * (each takes a few solves). */
    int relax;
    /* 1: when the RK4 recheck fails, try again by the default rules
     * (below, "Recovery"); 0 (default): report the failure. */
    int recover;
} hgv_entry_options;

/* Recovery (hgv_entry_options.recover): after a failed recheck, a
 * Hermite-Simpson solution whose free midpoint controls chatter (the
 * midpoint minus the mean of its nodes alternates in sign, by more than
 * 2 % of the control's range, on HGV_ENTRY_CHATTER_RUN intervals in a row)
 * is solved again with hermite-simpson-mean, warm-started; then, while the
 * recheck still fails, the mesh is doubled (warm-started) at most
 * HGV_ENTRY_RECOVER_DOUBLINGS times, never beyond mesh_max_intervals. If
 * the recheck still fails and the problem has no rate limit and no control_rate_weight, the
 * controls swing between the points (a singular or constraint arc): the
 * problem is solved again with control_rate_weight =
 * HGV_ENTRY_RECOVER_RATE_WEIGHT ("Rate limits") and hermite-simpson-mean,
 * from `intervals`, warm-started from the best solution so far, doubling
 * again while the recheck fails; objective_value excludes the penalty and
 * rate_penalty has it. The solution's `recovery` says what was done. A
 * solve that passes its recheck at once is never touched. */
#define HGV_ENTRY_CHATTER_RUN 3
#define HGV_ENTRY_RECOVER_DOUBLINGS 3
#define HGV_ENTRY_RECOVER_RATE_WEIGHT 1e-5

/* Defaults from p. */
void hgv_entry_options_default(const hgv_problem *p, hgv_entry_options *o);

/* ---- failure diagnosis (diagnose.c) -------------------------------------------
 *
 * Every failed solve says why, in one sentence that names the constraint,
 * where along the trajectory and by how much, and in this record:
 *   precheck  found before Ipopt ran (hgv_entry_precheck, and the initial
 *             guess evaluated at every collocation point): the entry state
 *             already above a path limit for every control within bounds,
 *             final conditions that force a path quantity above its limit,
 *             a final state of more specific energy than the entry state
 *             (drag only removes energy), a final altitude that cannot be
 *             reached within final_time_max at the fastest speed the entry
 *             energy allows, initial or final conditions outside the
 *             solver's safety bounds (entry.c), a model that gives a
 *             non-finite value at the guess;
 *   solve     Ipopt stopped without a solution: the largest remaining
 *             violation at its last point (iteration limit, infeasibility,
 *             restoration failure), or the function that became
 *             non-finite and where;
 *   mesh      refinement ran out of passes or intervals: the worst
 *             interval's error against the tolerance;
 *   recheck   the RK4 re-flight missed a tolerance: which quantity, when,
 *             by how much.
 *
 * Relaxations (hgv_entry_options.relax): when Ipopt reports the problem
 * infeasible, stops at its iteration limit or fails in restoration, each
 * path limit, final condition and [bounds] bound of the problem is relaxed
 * in turn, the others kept, and the least relaxation that makes the
 * problem feasible is found by a solve of its own: a path limit or state
 * bound gets a constant non-negative slack s (an extra state, ds/dt = 0)
 * and the solve minimises s; a final condition is freed and the solve
 * brings the final state as close to it as it can ((xf - target)^2). Each
 * key whose relaxation works is reported in the file's own terms
 * ("limits.heat_flux must be at least 4.6 MW/m2 (binding near t = 120 s)",
 * "final.velocity cannot be below 2340 m/s"), the smallest relative change
 * first, and appended to the message. Not with rate limits (controls
 * flown as states): their eight states, a slack and two rates would
 * exceed the jets' HGV_JET_MAX variables, so no relaxation is sought. */
typedef enum {
    HGV_DIAG_NONE,
    HGV_DIAG_PRECHECK,
    HGV_DIAG_SOLVE,
    HGV_DIAG_MESH,
    HGV_DIAG_RECHECK
} hgv_diag_stage;

#define HGV_ENTRY_MAX_RELAX 8

/* One way to make an infeasible problem feasible: a problem-file key and
 * the value it needs. */
typedef struct {
    char key[64];    /* "limits.heat_flux", "final.velocity_max", "bounds.altitude_min" */
    double value;    /* the least (or largest) value that is feasible, SI (rad for angles) */
    double current;  /* the problem's value, SI */
    double time;     /* [s] where the relaxed constraint binds; NAN for final conditions */
    char unit[16];   /* of value and current: "W/m2", "Pa", "g", "m", "m/s", "rad" */
    char text[160];  /* "limits.heat_flux must be at least 4.6 MW/m2 (binding near t = 120 s)" */
} hgv_entry_relaxation;

typedef struct {
    hgv_diag_stage stage;
    char constraint[64]; /* what: "heat flux", "dynamics of velocity", "final specific energy", ... */
    double time;         /* where [s]; NAN when not one point in time */
    double value;        /* the quantity there, SI (rad for angles) */
    double limit;        /* the bound it breaks, SI; NAN when there is none */
    double excess;       /* by how much, SI, >= 0; NAN when not a number */
    char unit[16];     /* of value, limit and excess: "W/m2", "Pa", "g", "m", "m/s", "rad", "J/kg", "s", "" */
    char message[512]; /* the sentence (the same as err.message) */
    int nrelax;        /* relaxations found (above); 0 when none was sought or none works */
    hgv_entry_relaxation relax[HGV_ENTRY_MAX_RELAX];
} hgv_entry_diagnosis;

/* Checks of p that need no solve (above, "precheck"). HGV_OK, or
 * HGV_ERR_INFEASIBLE / HGV_ERR_EVAL with err and d (may be NULL) saying
 * why; HGV_ERR_INPUT when p has no [solve] section or cannot be set up. */
hgv_status hgv_entry_precheck(const hgv_problem *p, hgv_entry_diagnosis *d, hgv_error *err);

/* "precheck", "solve", "mesh", "recheck" or "none". */
const char *hgv_entry_diag_stage_name(hgv_diag_stage s);

/* Sides (pass = auto). Each side of a zone is its own local optimum,
 * chosen by the first guess. When zones have pass = auto (at most
 * HGV_ENTRY_MAX_AUTO of them), hgv_entry_solve solves every combination of
 * their sides (2^n <= HGV_ENTRY_MAX_SIDES solves, the other zones as given),
 * each from its own bent guess, and keeps the best: the best objective
 * among the solves that passed (recheck included), else among those with a
 * solution, else the first. Every combination is reported (sides[]). A warm
 * start or a guess file fixes the sides itself: no combinations then. */
/* Holding a side. A zone solved for a side (pass = left or right, or one
 * combination of auto) also gets the path constraint
 *   s y + 2 (1 - (1 - S(t)) (1 - S_h)) >= 0,   t = (x^2 - a^2) / (b^2 - a^2),
 * x = P . A and y = P . C the along- and cross-track components of the
 * position in the zone's frame (A along the frame's great circle at the
 * centre, C = Z x A to its left; hgv_entry_zone_frame), s = +1 for left,
 * -1 for right, a = sin(rho / 2R), b = sin(0.9 rho / R) (rho the radius,
 * no margin), S the smootherstep, S_h the ceiling's (0 without one). It
 * forbids the wrong side over the fence |x| <= a, and fades out by |x| = b.
 * A point outside the zone with |x| < sin(rho / R) has y^2 > sin^2(rho / R)
 * - x^2 > 0, so on its own side it satisfies the constraint strictly: it
 * never binds on the side it holds, and keeps the optimiser from drifting
 * to the other side, which is then another local optimum. Scaled by
 * sin(rho / R). On its own side, outside the zone, it is then at least
 * 0.84 in that scale (the least of sqrt(1 - u) + 2 S((u - 1/4) / 0.56),
 * u = x^2 / sin^2(rho / R), over the band); a solution where it is below
 * HGV_ENTRY_SIDE_HELD stopped against it (a maximum range pressed against
 * the fence, say) and is not a track of that side: hgv_entry_solve fails
 * it (HGV_ERR_NOT_CONVERGED). */
#define HGV_ENTRY_SIDE_HELD 0.5
#define HGV_ENTRY_MAX_AUTO 3
#define HGV_ENTRY_MAX_SIDES 8
typedef struct {
    hgv_zone_pass pass[HGV_MAX_ZONES]; /* the sides solved for (left / right) */
    hgv_zone_pass side[HGV_MAX_ZONES]; /* the sides the solution took (HGV_PASS_AUTO: no solution) */
    hgv_status status;
    double objective_value;            /* natural sign and unit; NAN without a solution */
    double clearance[HGV_MAX_ZONES];   /* re-flown least clearance [m] (collocation points' without a recheck) */
    int iterations;
    double time_s;                     /* wall [s] */
    int chosen;                        /* 1 for the one kept */
    int stopped_at;                    /* the zone whose side constraint stopped it ("Holding a side"), or -1 */
} hgv_entry_side;

/* A solved problem. Physical units; angles in radians. */
typedef struct {
    hgv_colloc_result r;     /* the NLP solution (owns its arrays), in the OCP's layout (hgv_entry) */
    double *x, *u;           /* [npoints * HGV_NX], [npoints * HGV_NU]: the six states and the
                                controls (lift control, bank) at each collocation point */
    double *rate;            /* [npoints * HGV_NU] the control rates [1/s or rad/s] where the
                                controls are states (NAN for one that is not); NULL when none is */
    double rate_penalty;     /* the control-rate penalty's share of J (entry.h), 0 when none */
    int control_state[HGV_NU]; /* r's state index of control i, -1 when it is an r control */
    hgv_status status;       /* what hgv_entry_solve returned */
    hgv_status solve_status; /* what hgv_colloc_solve returned */
    hgv_objective objective;
    double objective_value;       /* the quantity optimised in its natural sign and
                                     unit (downrange [m], tf [s], ...): -J for max-*. */
    double downrange, crossrange; /* of the final state [m] */
    double *path;                 /* [npoints * HGV_NP] all three path quantities */
    double peak[HGV_NP];          /* their maxima over the collocation points */
    double heat_load;             /* integral of q dt [J/m^2]: Simpson's rule on each interval
                                     with a midpoint (Hermite-Simpson), else trapezoidal */
    double limit[HGV_NP];         /* the problem's limits, INFINITY where none */
    int npath;
    int path_quantity[HGV_NP]; /* r.path column j is quantity path_quantity[j] */
    int has_recheck;
    hgv_recheck recheck;
    double setup_time_s;   /* transcription + guess, wall [s] */
    double recheck_time_s; /* [s] */
    hgv_mesh_history mesh; /* every solve: coarse-start stages, then one pass per mesh (mesh.h); its
                             totals are the solution's iterations and times */
    hgv_entry_diagnosis diagnosis; /* stage HGV_DIAG_NONE when status is HGV_OK */
    char recovery[512]; /* what recovery did (above), "" when nothing */
    int warm_multipliers_taken; /* 1: the solve started from the warm start's multipliers */
    /* Keep-out zones: the pass each was solved with (auto resolved), the
     * side the solution took (the side of the initial great circle's
     * cross-track coordinate at the collocation point nearest the centre,
     * relative to the centre's), and the least clearance over the
     * collocation points below the ceiling [m] (INFINITY when none is). */
    int nzones;
    hgv_zone_pass zone_pass[HGV_MAX_ZONES], zone_side[HGV_MAX_ZONES];
    double zone_clearance[HGV_MAX_ZONES];
    /* the side constraint's least value over the collocation points in units
     * of sin(radius / R) (NAN when the zone holds no side; "Holding a side") */
    double zone_fence[HGV_MAX_ZONES];
    double equilibrium_peak; /* largest |equilibrium residual| [g0] over the collocation points (entry.h) */
    double altitude_swing;   /* largest altitude change between successive interior local extrema over
                                the collocation points [m]: the phugoid's swing (0 without one) */
    int nsides; /* combinations solved for pass = auto (above), 0 when none */
    hgv_entry_side sides[HGV_ENTRY_MAX_SIDES];
    /* Waypoints (problems/README.md): per waypoint the time the optimiser's
     * leg ends [s], its distance there [m] (great circle on the planet's
     * surface), and the re-flown RK4 track's closest approach [m] and its
     * time [s] (NAN without a recheck). */
    int nwaypoints;
    double waypoint_time[HGV_MAX_WAYPOINTS], waypoint_miss[HGV_MAX_WAYPOINTS];
    double waypoint_flown_miss[HGV_MAX_WAYPOINTS], waypoint_flown_time[HGV_MAX_WAYPOINTS];
} hgv_entry_solution;

/* 1 for a failure the library diagnosed (not converged, recheck failed,
 * infeasible, iteration limit, evaluation, solver), as opposed to bad
 * input or an I/O or memory error: its JSON is worth writing. */
int hgv_entry_diagnosed(hgv_status st);

/* 1 when s holds a solution worth keeping: the last Ipopt solve converged
 * (solve_status HGV_OK) and s->status is HGV_OK or a diagnosed failure of
 * a later check (the recheck, the mesh tolerance). Its JSON keeps final,
 * peak and objective_value and its CSVs are written, marked (README,
 * "Outputs"); without one there is only the diagnosis. */
int hgv_entry_has_solution(const hgv_entry_solution *s);

/* Set up, precheck, guess, solve (refining the mesh when
 * mesh_tolerance > 0), recheck. s is overwritten and owned by the caller
 * (hgv_entry_solution_free) whenever Ipopt ran, also on failure.
 * Returns HGV_OK; the solver's status when it did not converge;
 * HGV_ERR_NOT_CONVERGED when mesh refinement missed its tolerance;
 * HGV_ERR_RECHECK when it converged but the recheck missed a tolerance;
 * HGV_ERR_INFEASIBLE / HGV_ERR_EVAL from the precheck, or HGV_ERR_INPUT /
 * HGV_ERR_NOMEM, before Ipopt ran (s->r.npoints is then 0: s holds
 * nothing to free, but freeing it is harmless). Every failure fills
 * s->diagnosis and err with the same sentence (above). */
hgv_status hgv_entry_solve(const hgv_problem *p, const hgv_entry_options *o, hgv_entry_solution *s,
                           hgv_error *err);
void hgv_entry_solution_free(hgv_entry_solution *s);

/* Unit of objective_value: "m", "s", "m/s" or "J/m2". */
const char *hgv_entry_objective_unit(hgv_objective o);

/* ---- output (entry_report.c) ------------------------------------------------- */

/* Summary JSON (README, "hgvopt solve"): problem, file, objective, method,
 * intervals, status, has_solution, recheck_passed, reason, csv, flown_csv,
 * ipopt_status, iterations, objective_value, final{}, peak{}, limits{},
 * recheck{}, timing{}. Written atomically. */
hgv_status hgv_entry_write_json(const char *path, const hgv_problem *p, const hgv_entry_solution *s,
                                hgv_error *err);
/* The CSVs written beside a summary JSON: paths as given to their writers,
 * NULL when not written. */
typedef struct {
    const char *csv, *flown;
} hgv_entry_files;
/* The same, naming files->csv and files->flown ("csv", "flown_csv":
 * relative to the JSON's directory when below it, else absolute; null
 * when NULL). files may be NULL. */
hgv_status hgv_entry_write_json_files(const char *path, const hgv_problem *p, const hgv_entry_solution *s,
                                      const hgv_entry_files *files, hgv_error *err);
/* Trajectory CSV, one row per collocation point: time, states, controls,
 * path quantities, path-constraint multipliers, costates (units: README
 * "Outputs"). When s->status is not HGV_OK the first line is a '#'
 * comment with the status token and the reason. Written atomically. */
hgv_status hgv_entry_write_csv(const char *path, const hgv_problem *p, const hgv_entry_solution *s,
                               hgv_error *err);
/* The RK4 re-flight of the recheck (hgv_recheck_run on s->r), every step,
 * as a trajectory CSV (report.h: time, states, controls, path quantities,
 * downrange, cross-range), marked as hgv_entry_write_csv marks. */
hgv_status hgv_entry_write_flown_csv(const char *path, const hgv_problem *p, const hgv_entry_solution *s,
                                     hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
