/* Status table and error record. */
#include "hgvopt/status.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const status_msg[] = {
#define HGV_X_MSG(name, code, msg) msg,
    HGV_STATUS_TABLE(HGV_X_MSG)
#undef HGV_X_MSG
};

static const int status_code[] = {
#define HGV_X_CODE(name, code, msg) code,
    HGV_STATUS_TABLE(HGV_X_CODE)
#undef HGV_X_CODE
};

const char *hgv_status_str(hgv_status s)
{
    if ((int)s < 0 || s >= HGV_STATUS_COUNT) return "unknown status";
    return status_msg[s];
}

int hgv_status_exit_code(hgv_status s)
{
    if ((int)s < 0 || s >= HGV_STATUS_COUNT) return 9;
    return status_code[s];
}

void hgv_error_clear(hgv_error *err)
{
    if (err) memset(err, 0, sizeof *err);
}

static void copy_str(char *dst, size_t size, const char *src)
{
    snprintf(dst, size, "%s", src ? src : "");
}

static hgv_status error_vset(hgv_error *err, hgv_status status, const char *func,
                             const char *file, int line, const char *key,
                             const char *fmt, va_list ap)
{
    if (!err) return status;
    err->status = status;
    copy_str(err->func, sizeof err->func, func);
    copy_str(err->file, sizeof err->file, file);
    err->line = line;
    copy_str(err->key, sizeof err->key, key);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    return status;
}

hgv_status hgv_error_set(hgv_error *err, hgv_status status, const char *func,
                         const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    error_vset(err, status, func, NULL, 0, NULL, fmt, ap);
    va_end(ap);
    return status;
}

hgv_status hgv_error_set_at(hgv_error *err, hgv_status status, const char *func,
                            const char *file, int line, const char *key,
                            const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    error_vset(err, status, func, file, line, key, fmt, ap);
    va_end(ap);
    return status;
}

void hgv_error_format(const hgv_error *err, char *buf, unsigned long size)
{
    char where[400] = "";
    if (err->file[0] && err->line > 0)
        snprintf(where, sizeof where, "%s:%d: ", err->file, err->line);
    else if (err->file[0])
        snprintf(where, sizeof where, "%s: ", err->file);
    if (err->key[0])
        snprintf(buf, size, "%s%s: %s", where, err->key, err->message);
    else
        snprintf(buf, size, "%s%s", where, err->message);
}
