/* The table writer of each study kind, for the runner and merge. */
#include "hgvopt/compare.h"
#include "hgvopt/footprint.h"
#include "hgvopt/sweep.h"

#include <string.h>

hgv_study_writer hgv_study_writer_find(const char *kind)
{
    static const struct {
        const char *kind;
        hgv_study_writer fn;
    } table[] = {
        {"sweep", hgv_sweep_write}, {"footprint", hgv_footprint_write}, {"compare", hgv_compare_write}};
    for (size_t i = 0; kind && i < sizeof table / sizeof table[0]; i++)
        if (!strcmp(kind, table[i].kind)) return table[i].fn;
    return NULL;
}
