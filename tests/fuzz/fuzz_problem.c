/* libFuzzer target: the problem-file parser and validator on hostile text.
 *
 * Each input is parsed by hgv_problem_parse (as a C string: a NUL ends it,
 * as hgv_problem_read refuses files containing one). On failure the error
 * record must be a complete bad-input (or out-of-memory) report; on success
 * the problem must satisfy the invariants the parser promises (problem.h),
 * and the cheap paths that consume a parsed problem — hgv_problem_set_number,
 * hgv_problem_sim_options, hgv_problem_case_model and one evaluation of the
 * model layer at the initial state — must run without undefined behaviour.
 * A broken invariant calls abort(), which libFuzzer reports as a crash.
 * No output: only src/cli prints.
 *
 * Build: cmake -DHGV_FUZZ=ON with clang (see .ci/fuzz); run:
 *   fuzz_problem -dict=tests/fuzz/problem.dict WORKDIR tests/fuzz/corpus */
#include "hgvopt/hgvopt.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)

static void require(int ok)
{
    if (!ok) abort();
}

/* A failed parse: the status is one the parser may return, it is recorded
 * in err, and the message says something. */
static void check_failure(hgv_status st, const hgv_error *err, int nlines)
{
    require(st == HGV_ERR_INPUT || st == HGV_ERR_NOMEM);
    require(err->status == st);
    require(err->message[0] != '\0');
    require(memchr(err->message, '\0', sizeof err->message) != NULL);
    require(memchr(err->key, '\0', sizeof err->key) != NULL);
    require(err->line >= 0 && err->line <= nlines + 1);
    char buf[1024];
    hgv_error_format(err, buf, sizeof buf);
    require(buf[0] != '\0');
}

static int bound_ok(hgv_bound b)
{
    return !isnan(b.lo) && !isnan(b.hi) && b.lo <= b.hi;
}

static int positive(double v)
{
    return isfinite(v) && v > 0.0;
}

/* What problem.h promises of a parsed problem. */
static void check_problem(const hgv_problem *p)
{
    const hgv_model *m = &p->model;
    require(p->name[0] != '\0');
    require(positive(m->vehicle.mass) && positive(m->vehicle.area) &&
            positive(m->vehicle.heating.nose_radius));
    require(positive(m->planet.radius) && positive(m->planet.mu) && positive(m->planet.g_const));
    require(positive(m->atmosphere.rho0) && positive(m->atmosphere.scale_height));
    require(!isnan(p->lift_min) && !isnan(p->lift_max) && p->lift_min <= p->lift_max);
    require(!isnan(p->bank_min) && !isnan(p->bank_max) && p->bank_min <= p->bank_max);
    for (int i = 0; i < HGV_NX; i++) {
        require(isfinite(p->x0[i]));
        require(bound_ok(p->xf[i]) && bound_ok(p->xpath[i]));
        require(p->x0[i] >= p->xpath[i].lo && p->x0[i] <= p->xpath[i].hi);
    }
    require(p->x0[HGV_X_V] > 0.0 && fabs(p->x0[HGV_X_GAMMA]) < 90.0 * DEG);
    require(fabs(p->x0[HGV_X_PHI]) < 90.0 * DEG);
    require(p->x0[HGV_X_H] > -m->planet.radius); /* r = R + h > 0 */
    require(p->limit[HGV_P_HEAT] > 0.0 && p->limit[HGV_P_QBAR] > 0.0 && p->limit[HGV_P_LOAD] > 0.0);
    require(positive(p->sim_step) && positive(p->sim_max_time));
    require(p->sim_max_time / p->sim_step <= HGV_MAX_STEPS);
    require(p->ncases >= 0 && p->ncases <= HGV_MAX_CASES);
    for (int c = 0; c < p->ncases; c++)
        require(hgv_law_find(p->cases[c].law) != NULL);
    require(p->intervals >= 2 && p->intervals <= 100000);
    require(bound_ok(p->final_time) && p->final_time.lo > 0.0 && isfinite(p->final_time.hi));
    require(positive(p->recheck_step) && p->final_time.hi / p->recheck_step <= HGV_MAX_STEPS);
    require(p->nsolver_options >= 0 && p->nsolver_options <= HGV_MAX_SOLVER_OPTIONS);
    require(strcmp(hgv_objective_name(p->objective), "unknown") != 0);
    require(strcmp(hgv_method_name(p->method), "unknown") != 0);
}

/* Setting a key to the value it holds must succeed and change nothing;
 * setting it to NaN must fail and change nothing. */
static void check_set_number(hgv_problem *p, const char *key, double value)
{
    static hgv_problem before;
    hgv_error err;
    memcpy(&before, p, sizeof before);
    require(hgv_problem_set_number(p, key, NAN, &err) == HGV_ERR_INPUT);
    require(memcmp(&before, p, sizeof before) == 0);
    require(hgv_problem_set_number(p, key, value, &err) == HGV_OK);
    require(memcmp(&before, p, sizeof before) == 0);
}

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* The model layer at the initial state, with the lift control at both
 * bounds. With zero bank the parser guarantees finite values for the
 * problem's own model (check_initial_model in problem.c); with other banks
 * and for case models the point is that computing them is defined
 * behaviour. */
static void eval_model(const hgv_model *m, const hgv_problem *p, int base)
{
    double xdot[HGV_NX], path[HGV_NP];
    const double lift[2] = {p->lift_min, p->lift_max}, bank[2] = {p->bank_min, p->bank_max};
    for (int b = 0; b < 2; b++) {
        double u[HGV_NU] = {lift[b], 0.0};
        hgv_dynamics_eval_d(m, p->x0, u, xdot, path);
        if (base) require(all_finite(xdot, HGV_NX) && all_finite(path, HGV_NP));
        u[HGV_U_BANK] = bank[b];
        hgv_dynamics_eval_d(m, p->x0, u, xdot, path);
    }
    double T, P, rho;
    hgv_atmosphere_state(&m->atmosphere, p->x0[HGV_X_H], &T, &P, &rho);
    (void)hgv_specific_energy(m, p->x0);
}

static void consume(hgv_problem *p)
{
    check_problem(p);
    check_set_number(p, "vehicle.mass", p->model.vehicle.mass);
    check_set_number(p, "initial.altitude", p->x0[HGV_X_H]);
    check_set_number(p, "atmosphere.scale_height", p->model.atmosphere.scale_height);
    check_set_number(p, "simulate.step", p->sim_step);
    check_set_number(p, "solve.intervals", p->intervals);
    if (isfinite(p->limit[HGV_P_HEAT])) check_set_number(p, "limits.heat_flux", p->limit[HGV_P_HEAT]);
    const hgv_bound *hf = &p->xf[HGV_X_H];
    if (hf->lo == hf->hi) check_set_number(p, "final.altitude", hf->lo);
    hgv_sim_options o = hgv_problem_sim_options(p);
    require(o.step == p->sim_step && o.record_every >= 1);
    eval_model(&p->model, p, 1);
    for (int c = 0; c < p->ncases; c++) {
        hgv_model m;
        hgv_error err;
        hgv_status st = hgv_problem_case_model(p, c, &m, &err);
        require(st == HGV_OK || st == HGV_ERR_INPUT);
        if (st == HGV_OK)
            eval_model(&m, p, 0);
        else
            check_failure(st, &err, INT32_MAX - 1);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static hgv_problem p; /* ~30 kB: off the stack */
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    int nlines = 1;
    for (size_t i = 0; i < size && text[i]; i++)
        nlines += text[i] == '\n';
    hgv_error err;
    hgv_status st = hgv_problem_parse(text, "fuzz.ini", &p, &err);
    if (st == HGV_OK) {
        require(err.status == HGV_OK);
        consume(&p);
    } else {
        check_failure(st, &err, nlines);
    }
    free(text);
    return 0;
}
