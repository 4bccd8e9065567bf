/* hgvopt — sweeps: a study over a grid of problem keys, with warm-started chains,
 * slopes from the multipliers and from neighbouring points (sweep.c). */
#ifndef HGVOPT_SWEEP_H
#define HGVOPT_SWEEP_H

#include "hgvopt/study.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HGV_SWEEP_MAX_AXES 4

/* One varied key: `steps` values from `from` to `to` inclusive (SI),
 * evenly spaced (steps = 1: `from` only). unit / unit_scale: the unit the
 * user wrote the values in and its size in SI, for tables and plots ("" /
 * 1 when given in SI); si_unit names the SI unit for column names. */
typedef struct {
    char key[HGV_STUDY_KEY_LEN];
    double from, to;
    int steps;
    char unit[16];
    double unit_scale;
    char si_unit[16]; /* SI unit of the key ("W/m2"), "" when unknown (values given bare) */
} hgv_sweep_axis;

/* A grid sweep: the points are the grid in row-major order (the first axis
 * outermost, the last innermost); each row along the last axis is cut into
 * chains of `chain` points (0: one chain per row). s is initialised here
 * (hgv_study_init with kind "sweep"). HGV_ERR_INPUT names a key that
 * hgv_problem_set_number rejects at one of its values. */
hgv_status hgv_sweep_build(hgv_study *s, const hgv_problem *p, const hgv_sweep_axis *axes, int naxes,
                           int chain, hgv_error *err);

/* A sweep's axes and objective, read back from its study (meta). stride:
 * index step between neighbours along each axis. */
typedef struct {
    int naxes;
    hgv_sweep_axis axes[HGV_SWEEP_MAX_AXES];
    long stride[HGV_SWEEP_MAX_AXES];
    char objective[32], objective_unit[16], problem[HGV_NAME_LEN];
} hgv_sweep_info;
hgv_status hgv_sweep_info_get(const hgv_study *s, hgv_sweep_info *info, hgv_error *err);

/* The slope of the optimum with respect to axis a at every point, from the
 * multipliers and from the neighbouring points (see sweep.c for the
 * definitions and the agreement test). */
typedef struct {
    double multiplier; /* d(objective)/d(key) from the multipliers; NAN when the key has none */
    double fd;         /* from the neighbouring points along the axis; NAN when none converged */
    double fd_error;   /* error estimate of fd */
    int checked;       /* both available */
    int agree;         /* |multiplier - fd| <= max(5 % of the larger, 2 fd_error, 1e-5 |O / K|) */
} hgv_sweep_slope;

/* slopes[i * naxes + a] for the n = s->npoints records (read back from
 * the study's meta). */
hgv_status hgv_sweep_slopes(const hgv_study *s, const hgv_study_record *recs, hgv_sweep_slope *slopes,
                            hgv_error *err);

/* OUT/table.csv and OUT/summary.json of a sweep from its records. */
hgv_status hgv_sweep_write(const hgv_study *s, const hgv_study_record *recs, const char *out, hgv_error *err);

#ifdef __cplusplus
}
#endif
#endif
