/* drive_curve.h: a drive's torque-speed curve and supply ramp, exactly rotorsim/drive/curves.py's; shared by the
 * torque-driven rotor FMU (model_drive.c) and the drive FMU (motor_model.c). */
#ifndef ROTORSIM_DRIVE_CURVE_H
#define ROTORSIM_DRIVE_CURVE_H

#include "internal.h"

enum { DRIVE_DC = 1, DRIVE_TABLE = 2, DRIVE_INDUCTION = 3 };

/* One curve at full supply: kind; a, b, c its numbers (dc: stall_torque, no_load_speed; induction:
 * breakdown_torque, synchronous_speed, breakdown_slip); a table's n_points speeds (strictly increasing) and
 * PCHIP pieces: pieces[4 i + k] on [speed[i], speed[i + 1]], c0 d^3 + c1 d^2 + c2 d + c3, d = W - speed[i]
 * (scipy's PchipInterpolator), W clamped to the table. */
typedef struct {
    int kind;
    double a, b, c;
    int n_points;
    const double *speed, *pieces;
} DriveCurve;

/* The supply fraction s(t), t the time since the start: start_supply rising linearly to 1 over ramp s (1 without
 * a ramp). */
ROTORSIM_INTERNAL double drive_supply(double ramp, double start_supply, double t);
/* The motor's torque at speed W and supply s, and its slope dT/dW (0 beyond a table's ends, as the curve holds
 * its end values there). */
ROTORSIM_INTERNAL void drive_curve_torque(const DriveCurve *k, double W, double s, double *T, double *dT);

#endif
