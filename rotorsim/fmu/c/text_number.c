/* text_number.c: numbers of the controller and motor FMUs' text resources (text_number.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text_number.h"

/* The decimal point of the current locale, as strtod reads it: the characters snprintf puts between the
 * 1 and the 5 of 1.5 (thread-safe, unlike localeconv's static struct; the host may have called
 * setlocale(LC_ALL, ""), which makes it ',' in de_DE and many other locales). */
static void decimal_point(char *out, size_t len) {
    char one_half[32];
    snprintf(one_half, sizeof one_half, "%.1f", 1.5);
    const size_t n = strlen(one_half);
    const size_t k = n >= 2 && n - 2 < len ? n - 2 : 0;
    memcpy(out, one_half + 1, k);
    out[k] = '\0';
}

/* The '.' becomes the locale's decimal point, then strtod (correctly rounded) reads it.  A ',' is an error
 * whatever the locale. */
int read_number(const char *token, double *value) {
    char point[8], text[160];
    decimal_point(point, sizeof point);
    const size_t k = strlen(point);
    size_t n = 0;
    for (const char *c = token; *c; c++) {
        const char *put = *c == '.' ? point : strchr("0123456789+-eE", *c) ? c : NULL;
        const size_t w = *c == '.' ? k : 1;
        if (!put || n + w >= sizeof text) return -1;
        memcpy(text + n, put, w);
        n += w;
    }
    text[n] = '\0';
    char *end = NULL;
    *value = strtod(text, &end);
    return n == 0 || *end != '\0' ? -1 : 0;
}
