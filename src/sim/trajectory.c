/* Growable sample storage for trajectories. */
#include "hgvopt/trajectory.h"
#include "base/alloc.h"

#include <stdlib.h>
#include <string.h>

hgv_status hgv_trajectory_init(hgv_trajectory *tr, int cap, hgv_error *err)
{
    tr->n = 0;
    tr->cap = cap > 0 ? cap : 16;
    tr->s = hgv_malloc(sizeof(hgv_sample) * (size_t)tr->cap);
    if (!tr->s) {
        int want = tr->cap;
        tr->cap = 0;
        return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot allocate %d trajectory samples", want);
    }
    return HGV_OK;
}

void hgv_trajectory_clear(hgv_trajectory *tr) { tr->n = 0; }

hgv_status hgv_trajectory_push(hgv_trajectory *tr, const hgv_sample *s, hgv_error *err)
{
    if (tr->n == tr->cap) {
        int cap = tr->cap > 0 ? 2 * tr->cap : 64;
        hgv_sample *grown = hgv_realloc(tr->s, sizeof(hgv_sample) * (size_t)cap);
        if (!grown)
            return hgv_error_set(err, HGV_ERR_NOMEM, __func__, "cannot grow trajectory to %d samples", cap);
        tr->s = grown;
        tr->cap = cap;
    }
    tr->s[tr->n++] = *s;
    return HGV_OK;
}

void hgv_trajectory_free(hgv_trajectory *tr)
{
    hgv_free(tr->s);
    memset(tr, 0, sizeof *tr);
}
