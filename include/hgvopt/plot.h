/* hgvopt — figures of trajectories, drawn with PLplot: the altitude-speed
 * corridor with its heat-flux, dynamic-pressure and load-factor limit lines,
 * states and controls against time, path quantities against time with
 * their limits, and the ground track with the target, zones and waypoints;
 * the leg boundaries of a flight in legs marked on the corridor and the
 * time axes. Several trajectories
 * overlay on one figure, each with its legend entry (a colour and dash of
 * its own for up to 24) in a strip at most ~21 % of the page wide.
 *
 * Output format from the file name's extension: .png (PLplot's pngcairo
 * driver), .pdf (pdfcairo), .svg (PLplot's own svg driver). Files are
 * written atomically (FILE.tmp, then renamed over FILE). PLplot's messages
 * are captured into hgv_error, never printed; its fatal-error exit is
 * intercepted (see plot.c), so the library still never exits.
 *
 * PLplot keeps global state: these functions are not thread-safe. They use
 * a stream of their own and restore the caller's current PLplot stream.
 *
 * The drawing code is a module of its own, hgvopt-plot.so (in LIBDIR/hgvopt/
 * when installed), loaded on the first call of any function here or of
 * hgv_study_plot, so that a program that draws nothing never loads PLplot.
 * $HGVOPT_PLOT_MODULE, when set, is the module's path. Without the module
 * the hgv_status functions return HGV_ERR_IO (hgv_plot_available says
 * why), hgv_plot_figures() an empty set, hgv_plot_format_ext "",
 * hgv_plot_limit_altitude and hgv_plot_boundaries 0;
 * hgv_plot_options_default zeroes *o. */
#ifndef HGVOPT_PLOT_H
#define HGVOPT_PLOT_H

#include "hgvopt/model.h"
#include "hgvopt/problem.h"
#include "hgvopt/status.h"
#include "hgvopt/trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { HGV_PLOT_PNG, HGV_PLOT_PDF, HGV_PLOT_SVG } hgv_plot_format;

/* HGV_OK when the plot module loads (it is loaded once per process);
 * HGV_ERR_IO naming where it was looked for, or why it failed, when not.
 * A program checks it before work whose figures it means to draw. */
hgv_status hgv_plot_available(hgv_error *err);

/* Where leg k of a trajectory flown in legs (waypoints, phases) ends and
 * leg k + 1 begins. */
typedef struct {
    double t;         /* [s] */
    const char *name; /* its label (hgv_plot_boundaries); NULL: "leg K", K the leg that begins */
} hgv_plot_boundary;

/* One trajectory to draw. The caller owns everything pointed to. */
typedef struct {
    const char *label;          /* legend text; NULL or "" draws no legend entry */
    const hgv_trajectory *traj; /* samples in SI / radians (trajectory.h), n >= 1 */
    int lift_is_alpha;          /* u[HGV_U_LIFT] is the angle of attack [rad], else C_L */
    int paper;                  /* paper-mode samples: x[HGV_X_PHI] is the paper's Eq. 5 angle,
                                   not a latitude (the ground track says so) */
    /* nboundaries leg boundaries in time order, marked on the corridor and
     * the time axes (NULL, 0: a flight of one leg) */
    const hgv_plot_boundary *boundaries;
    int nboundaries;
} hgv_plot_series;

typedef struct {
    const char *title;      /* figure title, or NULL */
    double limit[HGV_NP];   /* heat flux [W/m^2], dynamic pressure [Pa], load factor [g0]; INFINITY = none */
    const hgv_model *model; /* model of the corridor's limit lines; NULL draws none */
    double corridor_lift;   /* lift control at which the corridor's load-factor line (and a heat-flux
                               line that depends on alpha, e.g. the Shuttle's) is evaluated; NAN =
                               mean lift control over every sample of every series */
    double target_lon[2];   /* the final longitude's bounds [rad] (lo, hi; equal: fixed), marked on
                               the ground track; -INFINITY / INFINITY = none */
    double target_lat[2];   /* the same for the final latitude */
    const hgv_zone *zones;  /* keep-out zones drawn to scale on the ground track (nzones; NULL: none) */
    int nzones;
    /* waypoints marked and named on the ground track, their capture
     * circles to scale (nwaypoints; NULL: none) */
    const hgv_waypoint *waypoints;
    int nwaypoints;
    double planet_radius;   /* [m]: a zone's radius on the ground as a central angle */
    int width, height;      /* page size: pixels (PNG), points (PDF, SVG) */
} hgv_plot_options;

/* No limits, no model, corridor_lift NAN, no target, 1200 x 900. */
void hgv_plot_options_default(hgv_plot_options *o);
/* The limits, the model, the target ([final] longitude and latitude), the
 * zones and the waypoints of problem p (which must outlive the options);
 * the rest untouched. */
void hgv_plot_options_problem(hgv_plot_options *o, const hgv_problem *p);

/* The nlegs - 1 boundaries b[] of a trajectory flown as nlegs legs, leg k
 * ending at leg_end[k] [s] (a solution's r.phase_t + 1, a CSV's
 * hgv_csv_legs.end): boundary k at leg_end[k], named after p's waypoint k
 * when it has one, else after p's phase k + 1 (the leg that begins there);
 * NULL names when p is NULL or has another number of legs. b points into
 * p. Returns nlegs - 1 (0 for nlegs <= 1). */
int hgv_plot_boundaries(const hgv_problem *p, int nlegs, const double *leg_end, hgv_plot_boundary *b);

/* Zone z's circle on a sphere of radius R [m]: n >= 2 points at central
 * angle z->radius / R from its centre, by bearing from north through
 * east, the last equal to the first; lon[n], lat[n] in degrees (lon
 * continuous through the centre's). */
void hgv_plot_zone_circle(const hgv_zone *z, double R, int n, double *lon, double *lat);
/* The same for waypoint w's capture circle (radius w->capture_radius). */
void hgv_plot_waypoint_circle(const hgv_waypoint *w, double R, int n, double *lon, double *lat);

/* Format of path from its extension (.png, .pdf, .svg; case-insensitive).
 * HGV_ERR_INPUT for anything else. */
hgv_status hgv_plot_format_of(const char *path, hgv_plot_format *f, hgv_error *err);
/* "png", "pdf" or "svg". */
const char *hgv_plot_format_ext(hgv_plot_format f);

/* Every figure function draws the n series s[0..n-1] into the file at path
 * (n >= 1). HGV_ERR_INPUT for bad arguments or an unknown extension,
 * HGV_ERR_IO when the file cannot be written, HGV_ERR_NOMEM, and
 * HGV_ERR_INTERNAL (with PLplot's message) when PLplot reports an error. */
typedef hgv_status (*hgv_plot_fn)(const char *path, const hgv_plot_series *s, int n,
                                  const hgv_plot_options *o, hgv_error *err);

/* Altitude [km] against speed [km/s], with the lines where the heat flux,
 * the dynamic pressure and the load factor reach their limits
 * (hgv_plot_limit_altitude at each speed; the load factor at
 * o->corridor_lift) when o->model is set and the limits are finite; the
 * region below each line, where the limit is exceeded, is shaded and
 * labelled ("heat flux > 5 MW/m2") where no trajectory passes. Each
 * series' leg boundaries: a diamond at the state there, named beside it. */
hgv_status hgv_plot_corridor(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                             hgv_error *err);
/* 2 x 2 panels against time [s]: altitude [km], speed [km/s], flight-path
 * angle [deg], and the controls (lift control above bank angle [deg]);
 * the series' leg boundaries as thin lines, named above the top panels. */
hgv_status hgv_plot_states(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                           hgv_error *err);
/* Heat flux [MW/m^2], dynamic pressure [kPa] and load factor [g] against
 * time [s], each with its limit as a dashed line; leg boundaries as in
 * hgv_plot_states. */
hgv_status hgv_plot_path(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                         hgv_error *err);
/* Latitude against longitude [deg] (paper mode: the paper's phi against
 * theta), each end circled; the target (o->target_lon / target_lat, when
 * either is bounded; not in paper mode) dashed: its box, the lines of its
 * bounds, or a ringed cross where both are fixed. Keep-out zones
 * (o->zones) as their circles on the sphere, to scale (their ceiling, if
 * any, in the label), shaded; waypoints (o->waypoints) as a diamond, their
 * name and their capture circle to scale. */
hgv_status hgv_plot_ground_track(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o,
                                 hgv_error *err);

/* The standard figure set, in order: {"corridor", ...}, {"states", ...},
 * {"path", ...}, {"groundtrack", ...}, then {NULL, NULL, NULL}. File names
 * are NAME.EXT. */
typedef struct {
    const char *name;
    const char *description;
    hgv_plot_fn fn;
} hgv_plot_figure;
const hgv_plot_figure *hgv_plot_figures(void);

/* The altitude h [m] in [h_lo, h_hi] at which path quantity `quantity`
 * (HGV_P_HEAT, HGV_P_QBAR or HGV_P_LOAD) of model m equals `value` at speed
 * v [m/s], level flight, lift control `lift` and zero bank: the model's own
 * hgv_dynamics_eval, inverted by bisection to 1e-6 m (each quantity falls
 * with altitude as the density does). Returns 1 and sets *h when the
 * quantity crosses `value` in the interval, else 0 (then *h is untouched). */
int hgv_plot_limit_altitude(const hgv_model *m, int quantity, double value, double v, double lift,
                            double h_lo, double h_hi, double *h);

#ifdef __cplusplus
}
#endif
#endif
