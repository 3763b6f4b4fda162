/* text_number.h: numbers of a text resource file, read the same under any locale. */
#ifndef ROTORSIM_TEXT_NUMBER_H
#define ROTORSIM_TEXT_NUMBER_H

#include "internal.h"

/* A number written with '.' (Python's repr), read correctly rounded whatever the host's locale; only the
 * characters of a decimal number (digits, '.', signs, e/E) are accepted.  0, or -1 for anything else. */
ROTORSIM_INTERNAL int read_number(const char *token, double *value);

#endif
