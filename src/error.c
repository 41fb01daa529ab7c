/* error.c: filling and printing lum_error, the one-line report of any failure. */
#define _POSIX_C_SOURCE 200809L
#include "lumina/error.h"

#include <stdio.h>
#include <string.h>

bool lum_fail(lum_error *err, int status, const char *file, int line, int column, const char *fmt,
              ...)
{
    if (!err)
        return false;
    err->status = status;
    snprintf(err->file, sizeof err->file, "%s", file ? file : "");
    err->line = line;
    err->column = column;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    return false;
}

bool lum_fail_oom(lum_error *err, const char *file)
{
    return lum_fail(err, LUM_EXIT_FAILURE, file, 0, 0, "out of memory");
}

void lum_error_format(const lum_error *err, char *out, int out_size)
{
    if (err->file[0] && err->line > 0 && err->column > 0)
        snprintf(out, (size_t)out_size, "%s:%d:%d: %s", err->file, err->line, err->column,
                 err->message);
    else if (err->file[0] && err->line > 0)
        snprintf(out, (size_t)out_size, "%s:%d: %s", err->file, err->line, err->message);
    else if (err->file[0])
        snprintf(out, (size_t)out_size, "%s: %s", err->file, err->message);
    else
        snprintf(out, (size_t)out_size, "%s", err->message);
}
