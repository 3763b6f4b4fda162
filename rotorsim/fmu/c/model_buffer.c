/* model_buffer.c: fmi2DoStep's step (model_do_step, model.h) and the output buffer.
 *
 * With the parameter sample_every = 0 (the default) a step is one model_advance
 * from t_c to t_c + H, as without a buffer.  With sample_every = s > 0 the sample
 * times are the grid
 *
 *   g_n = t_0 + n H_s,   H_s = s internal_step,   t_0 the experiment's start time,
 *
 * and a step from t_c to t_c + H stops at every g_n in (t_c, t_c + H]: it is the
 * sequence of model_advance calls that single communication steps from one sample
 * time to the next would make (lengths g_n - g_{n-1}, the first from t_c, the last
 * to t_c + H when that is no grid point), so the run is step for step the same
 * (times, speeds, angles).  At each g_n it writes angle, x and y of every observed
 * node (a torque-driven rotor's speed, spin acceleration, motor torque and unbalance torque
 * after them) into the next row of the buffer (value references VR_BUFFER + row BUFFER_ROW
 * + column); samples_in_buffer is the number of rows written by the last step, rows
 * beyond it hold the state at the step's end (angle, x, y as the outputs angle, x_k, y_k
 * read it: the last sample when the step ends on a sample time), never NaN, which
 * importers such as OMSimulator refuse in any output.  A step end within GRID_SNAP H_s of a grid point ends on it; a
 * step that would hold more sample times than the buffer's rows fails before it moves.
 * Inputs follow their derivative across the whole step (the speed W + W' (t - t_c)),
 * as they do over one communication step.
 */
#include <math.h>
#include <stdio.h>

#include "model_private.h"

static void record(Model *m, int row) {
    const RotorData *d = m->d;
    double *out = m->buf + (size_t)row * BUFFER_ROW(d);
    out[0] = m->s.angle;
    for (int k = 0; k < d->n_obs; k++) {
        const int dof = d->node_dof[d->observed[k]];
        out[1 + 2 * k] = dof < 0 ? 0.0 : m->z[dof].re;
        out[2 + 2 * k] = dof < 0 ? 0.0 : m->z[dof].im;
    }
    if (d->drive) {
        double *spin = out + 1 + 2 * d->n_obs;
        spin[0] = m->s.speed;
        spin[1] = m->s.accel;
        spin[2] = drive_motor_torque(m);
        spin[3] = drive_unbalance_torque(m);
    }
}

/* Rows from `first` on: the current state (record). */
static void pad(Model *m, int first) {
    for (int row = first; row < m->d->buffer; row++) record(m, row);
}

void buffer_clear(Model *m) {
    pad(m, 0);
    m->s.n_buffered = 0;
}

/* The step with sample_every > 0; *rows: the samples it buffered. */
static int sampled_step(Model *m, double tc, double H, int *rows, char *msg, size_t len) {
    const double hs = (double)m->s.p.sample_every * m->s.p.internal_step, t0 = m->s.origin, end = tc + H;
    const double first = floor((tc - t0) / hs + GRID_SNAP) + 1, last = floor((end - t0) / hs + GRID_SNAP);
    if (!(fabs(first) < 1e15 && fabs(last) < 1e15)) {
        snprintf(msg, len, "the step from t = %.17g to %.17g is too far from the sample grid's start %.17g for "
                 "samples every %.17g s", tc, end, t0, hs);
        return -1;
    }
    if (last - first + 1 > m->d->buffer) {
        snprintf(msg, len, "communicationStepSize = %.17g from t = %.17g holds %.0f sample times (every "
                 "sample_every = %d internal steps of %g s) but the output buffer holds %d", H, tc, last - first + 1,
                 m->s.p.sample_every, m->s.p.internal_step, m->d->buffer);
        return -1;
    }
    double at = tc;
    int done = 0;
    for (long n = (long)first; n <= (long)last; n++) {
        const double g = t0 + (double)n * hs;
        done = n == (long)last && !(end - g > GRID_SNAP * hs);
        if (model_advance(m, at, done && at == tc ? H : g - at, msg, len)) return -1;
        record(m, (*rows)++);
        at = g;
    }
    if (!done && model_advance(m, at, at == tc ? H : end - at, msg, len)) return -1;
    m->s.time = tc + H;
    return 0;
}

int model_do_step(Model *m, double tc, double H, char *msg, size_t len) {
    int rows = 0;
    const int status = m->s.p.sample_every > 0 ? sampled_step(m, tc, H, &rows, msg, len)
                                                : model_advance(m, tc, H, msg, len);
    pad(m, rows);
    m->s.n_buffered = rows;
    return status;
}
