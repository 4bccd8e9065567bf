/* hgvopt check PROBLEM...: validate problem files and describe each in one
 * paragraph. Exit 0 when all are valid, else the exit code of the first
 * failure (2 bad input, 3 unreadable file). */
#include "args.h"
#include "commands.h"
#include "hgvopt/entry.h"
#include "hgvopt/mesh.h"
#include "hgvopt/problem.h"
#include "hgvopt/sim.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define DEG (M_PI / 180.0)

static void usage(FILE *out)
{
    fprintf(out, "usage: hgvopt check [--help] PROBLEM...\n\n"
                 "Read and validate each problem file (format: problems/README.md) without\n"
                 "running it, and describe it in one paragraph. A file is checked as simulate\n"
                 "and solve check it (every [case]'s model; with [solve], the solver's\n"
                 "precheck and bounds), so a file check accepts is not rejected by them as\n"
                 "bad input. A precheck finding (an infeasible problem) is reported in the\n"
                 "paragraph; it is not bad input.\n\n"
                 "exit codes: 0 every file is valid; 2 bad input (the message names the file,\n"
                 "line and section.key); 3 a file cannot be read.\n");
}

/* A growing paragraph in a fixed buffer. */
typedef struct {
    char s[4096];
    size_t n;
} para;

static void add(para *b, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void add(para *b, const char *fmt, ...)
{
    if (b->n >= sizeof b->s) return;
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(b->s + b->n, sizeof b->s - b->n, fmt, ap);
    va_end(ap);
    if (k > 0) b->n += (size_t)k;
    if (b->n > sizeof b->s) b->n = sizeof b->s;
}

/* Print s folded at blanks to lines of at most width characters. */
static void fold(FILE *out, const char *s, size_t width)
{
    while (strlen(s) > width) {
        size_t cut = width;
        while (cut > 0 && s[cut] != ' ')
            cut--;
        if (cut == 0) cut = strcspn(s, " "); /* one word longer than a line */
        fprintf(out, "%.*s\n", (int)cut, s);
        s += cut;
        while (*s == ' ')
            s++;
    }
    if (*s) fprintf(out, "%s\n", s);
}

static const char *aero_name(hgv_aero_kind k)
{
    return k == HGV_AERO_POLAR ? "polar" : k == HGV_AERO_CONSTANT_LD ? "constant-L/D" : k == HGV_AERO_TABLE ? "tabulated" : "Shuttle";
}

static void describe_vehicle(para *b, const hgv_problem *p)
{
    const hgv_vehicle *v = &p->model.vehicle;
    add(b, " Vehicle: %g kg, S = %g m2, R_n = %g m, %s aerodynamics", v->mass, v->area,
        v->heating.nose_radius, aero_name(v->aero.kind));
    if (v->aero.kind == HGV_AERO_POLAR) add(b, " (C_D0 = %g, K = %g)", v->aero.cd0, v->aero.k);
    if (v->aero.kind == HGV_AERO_TABLE)
        add(b, " (%s: Mach %g .. %g, %d x %d points)", p->aero_table_path, v->aero.table.mach[0],
            v->aero.table.mach[v->aero.table.nm - 1], v->aero.table.nm, v->aero.table.na);
    if (!isnan(v->aero.lift_to_drag)) add(b, ", L/D = %g", v->aero.lift_to_drag);
    if (hgv_aero_control_is_alpha(&v->aero))
        add(b, ", alpha %g .. %g deg", p->lift_min / DEG, p->lift_max / DEG);
    else
        add(b, ", C_L %g .. %g", p->lift_min, p->lift_max);
    add(b, ", bank %g .. %g deg; ", p->bank_min / DEG, p->bank_max / DEG);
    if (v->heating.kind == HGV_HEATING_SHUTTLE)
        add(b, "Shuttle heating formula.");
    else
        add(b, "Sutton-Graves heating, k = %g.", v->heating.k);
}

static void describe_world(para *b, const hgv_problem *p)
{
    const hgv_model *m = &p->model;
    add(b, " Planet: R = %g km, ", m->planet.radius / 1e3);
    if (m->planet.gravity == HGV_GRAVITY_CONSTANT)
        add(b, "constant gravity %g m/s2; ", m->planet.g_const);
    else
        add(b, "inverse-square gravity (mu = %.10g m3/s2); ", m->planet.mu);
    if (m->atmosphere.kind == HGV_ATMOSPHERE_USSA76)
        add(b, "US Standard Atmosphere 1976.");
    else
        add(b, "exponential atmosphere, rho0 = %g kg/m3, H = %g m.", m->atmosphere.rho0,
            m->atmosphere.scale_height);
    const double *x = p->x0;
    add(b,
        " Start: h = %g km, V = %g m/s, gamma = %g deg, heading %g deg, latitude %g deg, longitude %g deg.",
        x[HGV_X_H] / 1e3, x[HGV_X_V], x[HGV_X_GAMMA] / DEG, x[HGV_X_PSI] / DEG, x[HGV_X_PHI] / DEG,
        x[HGV_X_THETA] / DEG);
}

/* One state's [final] condition in display units. */
static void describe_final(para *b, const char *name, hgv_bound f, double unit, const char *uname, int *n)
{
    if (isinf(f.lo) && isinf(f.hi)) return;
    add(b, "%s%s ", (*n)++ ? ", " : " Final: ", name);
    if (f.lo == f.hi)
        add(b, "= %g %s", f.lo / unit, uname);
    else if (isinf(f.hi))
        add(b, ">= %g %s", f.lo / unit, uname);
    else if (isinf(f.lo))
        add(b, "<= %g %s", f.hi / unit, uname);
    else
        add(b, "%g .. %g %s", f.lo / unit, f.hi / unit, uname);
}

static void describe_limits(para *b, const hgv_problem *p)
{
    int n = 0;
    describe_final(b, "h", p->xf[HGV_X_H], 1e3, "km", &n);
    describe_final(b, "V", p->xf[HGV_X_V], 1.0, "m/s", &n);
    describe_final(b, "gamma", p->xf[HGV_X_GAMMA], DEG, "deg", &n);
    describe_final(b, "heading", p->xf[HGV_X_PSI], DEG, "deg", &n);
    describe_final(b, "latitude", p->xf[HGV_X_PHI], DEG, "deg", &n);
    describe_final(b, "longitude", p->xf[HGV_X_THETA], DEG, "deg", &n);
    if (n) add(b, ".");
    if (isinf(p->limit[HGV_P_HEAT]) && isinf(p->limit[HGV_P_QBAR]) && isinf(p->limit[HGV_P_LOAD])) {
        add(b, " No path limits.");
        return;
    }
    const char *sep = " Limits: ";
    if (!isinf(p->limit[HGV_P_HEAT])) add(b, "%sq <= %g MW/m2", sep, p->limit[HGV_P_HEAT] / 1e6), sep = ", ";
    if (!isinf(p->limit[HGV_P_QBAR]))
        add(b, "%sqbar <= %g kPa", sep, p->limit[HGV_P_QBAR] / 1e3), sep = ", ";
    if (!isinf(p->limit[HGV_P_LOAD])) add(b, "%sn <= %g g", sep, p->limit[HGV_P_LOAD]);
    add(b, ".");
}

/* " [law, overrides]" of a case, when there is more to say than its name. */
static void describe_case(para *b, const hgv_case *k)
{
    const char *sep = " [";
    if (strcmp(k->name, k->law)) add(b, "%s%s", sep, k->law), sep = ", ";
    if (!isnan(k->lift_to_drag)) add(b, "%sL/D = %g", sep, k->lift_to_drag), sep = ", ";
    if (!isnan(k->nose_radius)) add(b, "%sR_n = %g m", sep, k->nose_radius), sep = ", ";
    if (!isnan(k->scale_height)) add(b, "%sH = %g m", sep, k->scale_height), sep = ", ";
    if (sep[0] == ',') add(b, "]");
}

static void describe_runs(para *b, const hgv_problem *p)
{
    if (p->ncases) {
        add(b, " Simulate %d case%s (", p->ncases, p->ncases == 1 ? "" : "s");
        for (int c = 0; c < p->ncases; c++) {
            const hgv_case *k = &p->cases[c];
            add(b, "%s%s", c ? ", " : "", k->name);
            describe_case(b, k);
        }
        add(b, ") in the %s model, RK4 step %g s, up to %g s.",
            p->sim_model == HGV_SIM_PAPER ? "paper's" : "3-DOF", p->sim_step, p->sim_max_time);
    }
    if (p->has_solve) {
        add(b, " Solve: %s by %s on %d intervals, initial guess %s, ", hgv_objective_name(p->objective),
            hgv_method_name(p->method), p->intervals, p->guess);
        const char *unused = hgv_cli_hp_unused(p, p->method, p->mesh_tolerance);
        if (hgv_mesh_hp(p->method, p->mesh_tolerance, p->mesh_max_degree))
            add(b, "mesh refined to %g (hp, degrees up to %d), ", p->mesh_tolerance, p->mesh_max_degree);
        else if (p->mesh_tolerance > 0.0)
            add(b, "mesh refined to %g, ", p->mesh_tolerance);
        if (unused) add(b, "mesh_max_degree %d not used: %s, ", p->mesh_max_degree, unused);
        if (p->nsolver_options)
            add(b, "%d Ipopt option%s.", p->nsolver_options, p->nsolver_options == 1 ? "" : "s");
        else
            add(b, "Ipopt's defaults.");
    }
    if (!p->ncases && !p->has_solve) add(b, " No [case] and no [solve] section: nothing to run.");
}

/* The input checks `simulate` and `solve` make beyond the parser, by the
 * very functions those commands call: hgv_problem_case_model for every case
 * (overrides that do not apply, paper mode without constant L/D) and, with
 * [solve], hgv_entry_precheck then hgv_entry_setup (the transcription's
 * bounds), in hgv_entry_solve's order. Only HGV_ERR_INPUT rejects the file;
 * a precheck finding (infeasible, non-finite model: exit 6 / 5 of solve,
 * not bad input) is copied into *note, and setup is then not reached, as
 * in solve. */
static hgv_status check_runs(const hgv_problem *p, hgv_error *note, hgv_error *err)
{
    hgv_error_clear(note);
    for (int c = 0; c < p->ncases; c++) {
        hgv_model m;
        hgv_status st = hgv_problem_case_model(p, c, &m, err);
        if (st != HGV_OK) return st;
    }
    if (!p->has_solve) return HGV_OK;
    hgv_status st = hgv_entry_precheck(p, NULL, err);
    if (st == HGV_ERR_INPUT) return st;
    if (st != HGV_OK) {
        *note = *err;
        return HGV_OK;
    }
    static hgv_entry e; /* large: keep them off the stack */
    static hgv_ocp ocp;
    return hgv_entry_setup(p, HGV_ENTRY_SCALE_VARIABLE, &e, &ocp, err);
}

static int report(const hgv_error *err)
{
    char msg[1024];
    hgv_error_format(err, msg, sizeof msg);
    fprintf(stderr, "hgvopt: %s\n", msg);
    return hgv_status_exit_code(err->status);
}

static int check_one(const char *path)
{
    static hgv_problem p; /* large: keep it off the stack */
    hgv_error err, note;
    hgv_status st = hgv_problem_read(path, &p, &err);
    if (st == HGV_OK) st = check_runs(&p, &note, &err);
    if (st != HGV_OK) return report(&err);
    para b = {{0}, 0};
    add(&b, "%s: valid. %s%s%s.", path, p.name, p.description[0] ? ": " : "", p.description);
    describe_vehicle(&b, &p);
    describe_world(&b, &p);
    describe_limits(&b, &p);
    describe_runs(&b, &p);
    if (note.status != HGV_OK)
        add(&b, " The solve would stop before Ipopt runs (%s): %s.", hgv_status_str(note.status),
            note.message);
    fold(stdout, b.s, 78);
    return 0;
}

/* Options come before "--"; every other argument is a problem file. */
static int is_file_arg(char **argv, int i, int *opts)
{
    if (*opts && !strcmp(argv[i], "--")) {
        *opts = 0;
        return 0;
    }
    return 1;
}

int hgv_cmd_check(int argc, char **argv)
{
    int nfiles = 0, rc = 0, opts = 1;
    for (int i = 1; i < argc; i++) {
        if (!is_file_arg(argv, i, &opts)) continue;
        if (opts && (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))) {
            usage(stdout);
            return 0;
        }
        if (opts && argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "hgvopt check: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
        nfiles++;
    }
    if (!nfiles) {
        usage(stderr);
        return 2;
    }
    opts = 1;
    for (int i = 1; i < argc; i++) {
        if (!is_file_arg(argv, i, &opts)) continue;
        int code = check_one(argv[i]);
        if (code && !rc) rc = code;
    }
    return rc;
}
