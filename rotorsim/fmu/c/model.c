/* model.c: the model's life cycle (from the resource file), its time, and its
 * state as a flat blob.  Variables by value reference are in model_variables.c,
 * the physics (the Newmark step) in model_step.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_private.h"

/* Bytes of the port inputs (fx, fy and their derivatives per port), at least 1 to allocate. */
#define PORT_BYTES(d) (PORT_STRIDE * (size_t)(d)->n_ports * sizeof(double))
/* Bytes of the output buffer. */
#define BUFFER_BYTES(d) ((size_t)(d)->buffer * BUFFER_ROW(d) * sizeof(double))

/* ---- life cycle ----------------------------------------------------------- */

const char *model_guid(const Model *m) { return m->d->guid; }

void model_reset(Model *m) {
    const int n = m->d->n_dof;
    memset(&m->s, 0, sizeof m->s);
    m->s.p = m->d->defaults;
    m->s.n_dof = n;
    memset(m->z, 0, 3 * (size_t)n * sizeof(cplx));
    memset(m->port_in, 0, PORT_BYTES(m->d));
    buffer_clear(m);
    m->c_ok = m->s0_ok = 0;
    if (m->d->drive) m->s.speed = m->s.p.start_speed;   /* torque-driven: the spin starts at W0 */
}

int model_new(const char *resource_dir, Model **out, char *msg, size_t len) {
    *out = NULL;
    char resource_path[4200];
    snprintf(resource_path, sizeof resource_path, "%s/%s", resource_dir, ROTOR_RESOURCE_FILE);
    RotorData *d = NULL;
    if (rotor_data_read(resource_path, &d, msg, len)) return -1;
    char drive_path[4200];
    snprintf(drive_path, sizeof drive_path, "%s/%s", resource_dir, DRIVE_RESOURCE_FILE);
    if (drive_data_read(drive_path, d, msg, len)) {
        rotor_data_free(d);
        return -1;
    }
    char why[400];
    if (model_check_params(d, &d->defaults, why, sizeof why)) {
        snprintf(msg, len, "resource file '%s': bad default: %s", resource_path, why);
        rotor_data_free(d);
        return -1;
    }
    Model *m = calloc(1, sizeof *m);
    const size_t n = (size_t)d->n_dof, band = n * (size_t)(2 * d->kd + 1);
    if (m) {
        m->z = malloc((10 * n + band) * sizeof(cplx));
        m->C = malloc(2 * band * sizeof(double));
        m->port_in = malloc(PORT_BYTES(d) + 1);
        m->buf = malloc(BUFFER_BYTES(d) + 1);
        if (d->n_bearings)   /* real band of 2n rows, 4 kd + 3 wide, its pivots, 8 values per bearing */
            m->Sr = malloc((2 * n * (size_t)(4 * d->kd + 4) + 8 * (size_t)d->n_bearings) * sizeof(double));
    }
    if (!m || !m->z || !m->C || !m->port_in || !m->buf || (d->n_bearings && !m->Sr)) {
        if (m) { free(m->z); free(m->C); free(m->port_in); free(m->buf); free(m->Sr); free(m); }
        rotor_data_free(d);
        snprintf(msg, len, "out of memory");
        return -1;
    }
    m->d = d;
    m->v = m->z + n; m->a = m->v + n;
    m->rpiv = m->a + n; m->rhs = m->rpiv + n; m->zs = m->rhs + n; m->vs = m->zs + n;
    m->w = m->vs + n; m->S = m->w + n;
    m->rhs2 = m->S + band; m->gz = m->rhs2 + n;
    m->S0 = m->C + band;
    if (m->Sr) m->blk = m->Sr + 2 * n * (size_t)(4 * d->kd + 4);
    model_reset(m);
    *out = m;
    return 0;
}

void model_free(Model *m) {
    if (!m) return;
    rotor_data_free(m->d);
    free(m->z);
    free(m->C);
    free(m->port_in);
    free(m->buf);
    free(m->Sr);
    free(m);
}

double model_time(const Model *m) { return m->s.time; }
void model_set_time(Model *m, double t) { m->s.time = m->s.origin = t; }

/* ---- state blob ------------------------------------------------------------- */

#define STATE_Z_BYTES(d) (3 * (size_t)(d)->n_dof * sizeof(cplx))

/* The blob: Scalars, z v a, the port inputs, the output buffer. */
#define BUFFER_AT(d) (sizeof(Scalars) + STATE_Z_BYTES(d) + PORT_BYTES(d))

size_t model_state_size(const Model *m) { return BUFFER_AT(m->d) + BUFFER_BYTES(m->d); }

void model_state_save(const Model *m, void *blob) {
    memcpy(blob, &m->s, sizeof(Scalars));
    memcpy((char *)blob + sizeof(Scalars), m->z, STATE_Z_BYTES(m->d));
    memcpy((char *)blob + sizeof(Scalars) + STATE_Z_BYTES(m->d), m->port_in, PORT_BYTES(m->d));
    memcpy((char *)blob + BUFFER_AT(m->d), m->buf, BUFFER_BYTES(m->d));
}

int model_state_check(const Model *m, const void *blob, char *msg, size_t len) {
    Scalars s;
    memcpy(&s, blob, sizeof s);
    if (s.n_dof != m->d->n_dof) {
        snprintf(msg, len, "Expected a state of %d DOF but was %d", m->d->n_dof, s.n_dof);
        return -1;
    }
    if (!isfinite(s.time) || !isfinite(s.speed) || !isfinite(s.speed_der) || !isfinite(s.angle) ||
        !isfinite(s.a_speed) || !isfinite(s.a_speed_der) || !isfinite(s.origin) || (s.started != 0 && s.started != 1) ||
        !isfinite(s.accel) || !isfinite(s.torque) || !isfinite(s.a_torque) ||
        s.n_buffered < 0 || s.n_buffered > m->d->buffer) {
        snprintf(msg, len, "the state holds a non-finite time, speed, angle, spin acceleration or torque, or a bad "
                 "sample count");
        return -1;
    }
    double ports[PORT_STRIDE * 64];
    const int n_ports = m->d->n_ports;
    for (int k0 = 0; k0 < n_ports; k0 += 64) {
        const int n = n_ports - k0 < 64 ? n_ports - k0 : 64;
        memcpy(ports, (const char *)blob + sizeof(Scalars) + STATE_Z_BYTES(m->d) +
               PORT_STRIDE * (size_t)k0 * sizeof(double), PORT_STRIDE * (size_t)n * sizeof(double));
        if (!ports_finite(ports, n)) {
            snprintf(msg, len, "the state holds a non-finite port input");
            return -1;
        }
    }
    char why[300];
    if (model_check_params(m->d, &s.p, why, sizeof why)) {
        snprintf(msg, len, "the state holds a bad parameter: %s", why);
        return -1;
    }
    return 0;
}

void model_state_restore(Model *m, const void *blob) {
    memcpy(&m->s, blob, sizeof(Scalars));
    memcpy(m->z, (const char *)blob + sizeof(Scalars), STATE_Z_BYTES(m->d));
    memcpy(m->port_in, (const char *)blob + sizeof(Scalars) + STATE_Z_BYTES(m->d), PORT_BYTES(m->d));
    memcpy(m->buf, (const char *)blob + BUFFER_AT(m->d), BUFFER_BYTES(m->d));
    m->c_ok = m->s0_ok = 0;
}
