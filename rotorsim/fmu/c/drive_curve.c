/* drive_curve.c: a drive's torque-speed curve and supply ramp (drive_curve.h; rotorsim/drive/curves.py). */
#include "drive_curve.h"

double drive_supply(double ramp, double start_supply, double t) {
    if (ramp <= 0 || t >= ramp) return 1.0;
    return start_supply + (1.0 - start_supply) * (t > 0 ? t : 0.0) / ramp;
}

/* The table's PCHIP piece of W (clamped to the table) and its offset d = W - speed[i]. */
static const double *table_piece(const DriveCurve *k, double W, double *d) {
    const double lo = k->speed[0], hi = k->speed[k->n_points - 1];
    const double x = W < lo ? lo : W > hi ? hi : W;
    int a = 0, b = k->n_points - 1;           /* speed[a] <= x, the last piece for x = hi */
    while (b - a > 1) {
        const int c = (a + b) / 2;
        if (k->speed[c] <= x) a = c; else b = c;
    }
    *d = x - k->speed[a];
    return k->pieces + 4 * a;
}

void drive_curve_torque(const DriveCurve *k, double W, double s, double *T, double *dT) {
    if (k->kind == DRIVE_DC) {
        *T = k->a * (s - W / k->b);
        *dT = -k->a / k->b;
    } else if (k->kind == DRIVE_INDUCTION) {
        const double x = s * k->b - W, xb = k->c * k->b, den = x * x + xb * xb;
        *T = 2 * k->a * x * xb / den;
        *dT = -2 * k->a * xb * (xb * xb - x * x) / (den * den);
    } else {
        double d;
        const double *c = table_piece(k, W, &d);
        *T = s * (((c[0] * d + c[1]) * d + c[2]) * d + c[3]);
        const int inside = W >= k->speed[0] && W <= k->speed[k->n_points - 1];
        *dT = inside ? s * ((3 * c[0] * d + 2 * c[1]) * d + c[2]) : 0.0;
    }
}
