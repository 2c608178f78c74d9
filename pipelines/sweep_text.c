/* SPDX-License-Identifier: MIT
 * Text that a sweep copies from its inputs (plan and axis names, axis values, option values,
 * folder names) into tables, file names and Slurm scripts (issue 24 item 4): what may not be
 * in it, an RFC 4180 CSV field, a Slurm #SBATCH argument, and a safe one-line view of a file's
 * bytes for the terminal. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep.h"

const char *sw_text_bad(const char *s, const char *also)
{
    for (const char *q = s; *q; q++)
        if ((unsigned char)*q < 0x20 || *q == 0x7f || (also && strchr(also, *q)))
            return q;
    return NULL;
}

void sw_text_char(char ch, char out[8])
{
    unsigned char c = (unsigned char)ch;
    if (c == '\t')
        snprintf(out, 8, "TAB");
    else if (c == '\n')
        snprintf(out, 8, "newline");
    else if (c < 0x20 || c >= 0x7f)
        snprintf(out, 8, "\\x%02x", c);
    else
        snprintf(out, 8, "'%c'", c);
}

int sw_csv_put(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\r\n"))
        return fputs(s, f) < 0 ? -1 : 0;
    int bad = fputc('"', f) == EOF;
    for (const char *q = s; *q && !bad; q++)
        bad = (*q == '"' && fputc('"', f) == EOF) || fputc(*q, f) == EOF;
    return bad || fputc('"', f) == EOF ? -1 : 0;
}

char *sw_sbatch_arg(const char *s, int percent)
{
    size_t u = 0;
    char *out = malloc(2 * strlen(s) + 3); /* each character escaped, the quotes, the NUL */
    if (!out)
        return NULL;
    out[u++] = '"';
    for (const char *q = s; *q; q++) {
        if (*q == '"' || *q == '\\')
            out[u++] = '\\';
        else if (*q == '%' && percent)
            out[u++] = '%';
        out[u++] = *q;
    }
    out[u++] = '"';
    out[u] = '\0';
    return out;
}

int sw_text_escape(FILE *f, const char *s, size_t max)
{
    int bad = 0;
    size_t n = 0;
    for (const unsigned char *q = (const unsigned char *)s; *q && !bad; q++, n++) {
        if (n == max) {
            bad = fputs("...", f) < 0;
            break;
        }
        if (*q < 0x20 || *q >= 0x7f || *q == '\\')
            bad = fprintf(f, "\\x%02x", *q) < 0;
        else
            bad = fputc(*q, f) == EOF;
    }
    return bad ? -1 : 0;
}
