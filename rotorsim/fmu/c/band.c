/* band.c: complex banded LU without pivoting.
 *
 * Why no pivoting is safe for the Newmark step matrix
 *     S = B - j s G,  B = M + h/2 C + h^2/4 K,  s = h/2 W + h^2/8 W'
 * (M, C, K, G real symmetric; M positive definite, C, K, G positive
 * semidefinite): the Hermitian part of S is B, which is positive definite,
 * and -j s G is its skew-Hermitian part.  Every leading principal submatrix
 * of S then has a positive definite Hermitian part, hence is nonsingular, so
 * the LU factorization without pivoting exists; its Schur complements keep a
 * positive definite Hermitian part.  Gaussian elimination on such matrices
 * has a growth factor bounded in terms of || B + s^2 G B^-1 G || / || B ||
 * (Golub & Van Loan, Matrix Computations, 4th ed., section 4.4, "unsymmetric
 * positive definite systems").  Physical inertia has G <= 2 M (polar moment
 * at most twice the diametral one: Ip = 2 Id - 2 int(axial^2) dm; shaft
 * G = 2 MR), and B >= M, so s^2 G B^-1 G <= 4 s^2 M <= 4 s^2 B: the growth is
 * at most 1 + 4 s^2 ~ 1 + (h W)^2, close to 1 whenever the step resolves
 * the spin (h W << 1).  A zero or non-finite pivot is still reported.
 */
#include "band.h"

#include <math.h>

int band_lu(cplx *a, cplx *rpiv, int n, int kd) {
    const int w = 2 * kd + 1;
    for (int k = 0; k < n; k++) {
        const cplx p = a[k * w + kd];
        const double m2 = p.re * p.re + p.im * p.im;
        if (!(m2 > 0.0) || !isfinite(m2)) return k + 1;
        const cplx r = {p.re / m2, -p.im / m2};
        rpiv[k] = r;
        const int last = k + kd < n - 1 ? k + kd : n - 1;
        const cplx *uk = a + k * w + kd - k;          /* uk[j] = U[k][j] */
        for (int i = k + 1; i <= last; i++) {
            cplx *ai = a + i * w + kd - i;            /* ai[j] = A[i][j] */
            const cplx l = cmul(ai[k], r);
            ai[k] = l;
            for (int j = k + 1; j <= last; j++) {
                const cplx u = uk[j];
                ai[j].re -= l.re * u.re - l.im * u.im;
                ai[j].im -= l.re * u.im + l.im * u.re;
            }
        }
    }
    return 0;
}

void band_solve(const cplx *lu, const cplx *rpiv, int n, int kd, cplx *b) {
    const int w = 2 * kd + 1;
    for (int i = 1; i < n; i++) {
        const cplx *li = lu + i * w + kd - i;
        const int first = i - kd > 0 ? i - kd : 0;
        cplx s = b[i];
        for (int j = first; j < i; j++) {
            s.re -= li[j].re * b[j].re - li[j].im * b[j].im;
            s.im -= li[j].re * b[j].im + li[j].im * b[j].re;
        }
        b[i] = s;
    }
    for (int i = n - 1; i >= 0; i--) {
        const cplx *ui = lu + i * w + kd - i;
        const int last = i + kd < n - 1 ? i + kd : n - 1;
        cplx s = b[i];
        for (int j = i + 1; j <= last; j++) {
            s.re -= ui[j].re * b[j].re - ui[j].im * b[j].im;
            s.im -= ui[j].re * b[j].im + ui[j].im * b[j].re;
        }
        b[i] = cmul(s, rpiv[i]);
    }
}
