/* hgvopt (private) — reading an aerodynamic table file ([vehicle] table). */
#ifndef HGV_AERO_TABLE_FILE_H
#define HGV_AERO_TABLE_FILE_H

#include <stddef.h>

#include "hgvopt/model.h"

/* Read the CSV table (absolute, or relative to problem_file's directory;
 * the path used goes to resolved[size]) into t. HGV_ERR_INPUT naming the
 * table file, line and column for a bad table; HGV_ERR_IO when it cannot
 * be opened. */
hgv_status hgv_aero_table_read(const char *problem_file, const char *table, char *resolved, size_t size,
                               hgv_aero_table *t, hgv_error *err);

#endif
