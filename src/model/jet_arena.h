/* hgvopt — jets by reference for the model equations (private to the model layer).
 *
 * model_eqs.h's jet instantiation works on hgv_jref, a pointer to a jet:
 * each operation writes its result into the next free slot of the calling
 * thread's arena and returns the slot, so that a ~550-byte jet is written
 * once where it is computed, never copied between operations (the
 * by-value operations of jet_ops.h cost a copy per operand and result).
 * The values are those of the by-value operations: the same *_to
 * functions compute both.
 *
 * A public model function (dynamics.c, gravity.c, ...) opens an arena on
 * its stack, HGV_ARENA_OPEN(name), calls the _j instantiation, copies its
 * outputs out with hgv_arena_out_to and closes the arena,
 * HGV_ARENA_CLOSE(name), which restores the one it found (the functions
 * nest). The slots of one evaluation are bounded by the equations as
 * written; were they exceeded, every output of that evaluation is NaN,
 * which the callers already refuse as a failed evaluation. */
#ifndef HGV_JET_ARENA_H
#define HGV_JET_ARENA_H

#include "hgvopt/jet.h"

#include <math.h>

/* Slots of one arena (~280 kB of stack): twice the most any model needs,
 * 242 for the dynamics with tabulated aerodynamics, US76 and a rotating
 * planet (tests/test_derivatives.c, test_arena). */
#define HGV_ARENA_SLOTS 512

typedef const hgv_jet *hgv_jref;

typedef struct {
    hgv_jet *slot;
    int used, cap, overflow;
    hgv_jet spare; /* written once the slots are used up (results then NaN) */
} hgv_jet_arena;

/* The calling thread's open arena (one per translation unit that includes
 * this header: the model functions of a unit use the unit's own). */
static _Thread_local hgv_jet_arena *hgv_arena_cur __attribute__((unused));

/* Most slots an evaluation in this process has used (model layer tests). */
int hgv_arena_high_water(void);
void hgv_arena_note_use(int used);

#define HGV_ARENA_OPEN(name)                            \
    hgv_jet name##_slots[HGV_ARENA_SLOTS];              \
    hgv_jet_arena name, *name##_prev = hgv_arena_cur;   \
    name.slot = name##_slots;                           \
    name.used = name.overflow = 0;                      \
    name.cap = HGV_ARENA_SLOTS;                         \
    hgv_arena_cur = &name
#define HGV_ARENA_CLOSE(name)          \
    do {                               \
        hgv_arena_note_use(name.used); \
        hgv_arena_cur = name##_prev;   \
    } while (0)

static inline hgv_jet *hgv_arena_next(void)
{
    hgv_jet_arena *a = hgv_arena_cur;
    if (a->used < a->cap) return &a->slot[a->used++];
    a->overflow = 1;
    return &a->spare;
}

/* *o = an output r of the evaluation (NaN once the arena overflowed). */
static inline void hgv_arena_out_to(hgv_jet *o, const hgv_jet_arena *a, hgv_jref r)
{
    hgv_jet_copy_to(o, r);
    if (a->overflow) o->v = NAN;
}

/* An output of the evaluation, by value. */
static inline hgv_jet hgv_arena_out(const hgv_jet_arena *a, hgv_jref r)
{
    hgv_jet o;
    hgv_arena_out_to(&o, a, r);
    return o;
}

/* hgv_jr_OP(params): the result of hgv_jet_OP_to(slot, args) in a new slot. */
#define HGV_JREF(op, params, args)                    \
    static inline hgv_jref hgv_jr_##op params         \
    {                                                 \
        hgv_jet *r = hgv_arena_next();                \
        hgv_jet_##op##_to args;                       \
        return r;                                     \
    }
HGV_JREF(neg, (hgv_jref a), (r, a))
HGV_JREF(sq, (hgv_jref a), (r, a))
HGV_JREF(sqrt, (hgv_jref a), (r, a))
HGV_JREF(exp, (hgv_jref a), (r, a))
HGV_JREF(sin, (hgv_jref a), (r, a))
HGV_JREF(cos, (hgv_jref a), (r, a))
HGV_JREF(tan, (hgv_jref a), (r, a))
HGV_JREF(add, (hgv_jref a, hgv_jref b), (r, a, b))
HGV_JREF(sub, (hgv_jref a, hgv_jref b), (r, a, b))
HGV_JREF(mul, (hgv_jref a, hgv_jref b), (r, a, b))
HGV_JREF(div, (hgv_jref a, hgv_jref b), (r, a, b))
HGV_JREF(widen, (hgv_jref a, hgv_jref b), (r, a, b))
HGV_JREF(addc, (hgv_jref a, double c), (r, a, c))
HGV_JREF(scale, (hgv_jref a, double c), (r, a, c))
HGV_JREF(powc, (hgv_jref a, double p), (r, a, p))
HGV_JREF(const, (double c), (r, c))
HGV_JREF(rdiv, (double c, hgv_jref a), (r, c, a))
HGV_JREF(poly, (hgv_jref a, const double *c, int deg), (r, a, c, deg))
#undef HGV_JREF

#endif
