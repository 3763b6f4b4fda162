/* band.h: complex banded LU without pivoting, for S = M + h/2 (C - j W G) + h^2/4 (K - j/2 W' G).
 * Row band storage: entry (i, j), |i - j| <= kd, at a[i * (2 kd + 1) + (j - i + kd)]. */
#ifndef ROTORSIM_BAND_H
#define ROTORSIM_BAND_H

#include "internal.h"

typedef struct { double re, im; } cplx;

/* a b */
static inline cplx cmul(cplx a, cplx b) {
    cplx r = {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
    return r;
}

/* Factor a in place into unit-lower L and upper U (same band); rpiv[i] = 1 / U[i][i].
 * Returns 0, or i + 1 when pivot i is zero or not finite. */
ROTORSIM_INTERNAL int band_lu(cplx *a, cplx *rpiv, int n, int kd);

/* Solve (LU) x = b in place, b overwritten by x. */
ROTORSIM_INTERNAL void band_solve(const cplx *lu, const cplx *rpiv, int n, int kd, cplx *b);

#endif
