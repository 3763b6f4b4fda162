/* model_variables.c: the model's variables by value reference (model.h):
 * get, check before set, set; inputs, parameters and outputs. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model_private.h"

#if defined(__GLIBC__)
#include <complex.h>
#undef I
/* |z| by cabs, not hypot: glibc 2.35 gave hypot a new symbol version (hypot@GLIBC_2.35), which would
 * make the library refuse to load on an older glibc; glibc's cabs is the same computation (its
 * __hypot) under the symbol's first version.  C99 lays a double complex out as double[2]. */
static double modulus(cplx z) {
    const double parts[2] = {z.re, z.im};
    double complex c;
    memcpy(&c, parts, sizeof c);
    return cabs(c);
}
#else
static double modulus(cplx z) { return hypot(z.re, z.im); }
#endif

static const char *const REAL_NAMES[] = {
    "speed", "angle", "internal_step", "unbalance_me", "unbalance_phase", "backward_amplitude",
    "backward_phase", "ratio_amplitude", "ratio_n", "ratio_phase", "damping_alpha", "damping_beta", "gravity"};
static const char *const INTEGER_NAMES[] = {"unbalance_node", "backward_node", "ratio_node", "sample_every",
                                             "samples_in_buffer"};

static double *param_real(RotorParams *p, unsigned vr) {
    switch (vr) {
    case VR_INTERNAL_STEP: return &p->internal_step;
    case VR_UNBALANCE_ME: return &p->unbalance_me;
    case VR_UNBALANCE_PHASE: return &p->unbalance_phase;
    case VR_BACKWARD_AMPLITUDE: return &p->backward_amplitude;
    case VR_BACKWARD_PHASE: return &p->backward_phase;
    case VR_RATIO_AMPLITUDE: return &p->ratio_amplitude;
    case VR_RATIO_N: return &p->ratio_n;
    case VR_RATIO_PHASE: return &p->ratio_phase;
    case VR_DAMPING_ALPHA: return &p->alpha;
    case VR_DAMPING_BETA: return &p->beta;
    case VR_GRAVITY: return &p->gravity;
    default: return NULL;
    }
}

static int *param_integer(RotorParams *p, unsigned vr) {
    switch (vr) {
    case VR_UNBALANCE_NODE: return &p->unbalance_node;
    case VR_BACKWARD_NODE: return &p->backward_node;
    case VR_RATIO_NODE: return &p->ratio_node;
    case VR_SAMPLE_EVERY: return &p->sample_every;
    default: return NULL;
    }
}

static int unknown_real(const Model *m, unsigned vr, char *msg, size_t len) {
    char drive[64] = "";
    if (m->d->drive) snprintf(drive, sizeof drive, ", %d-%d, %d-%d", VR_TORQUE, VR_SPIN_ACCELERATION, VR_CURVE_A,
                              VR_START_SPEED);
    snprintf(msg, len, "unknown Real value reference %u (Real variables: 0-%d%s, %d-%d, %u ports from %u and %zu "
             "buffer values from %u)", vr, VR_LAST_SCALAR_REAL, drive, VR_OUTPUTS, VR_OUTPUTS + 3 * m->d->n_obs - 1,
             (unsigned)m->d->n_ports, VR_PORTS, (size_t)m->d->buffer * BUFFER_ROW(m->d), VR_BUFFER);
    return -1;
}

/* ---- the drive's variables (a torque-driven FMU only) ------------------------------------------- */

/* The curve's numbers its parameters name (dc: 2, table: none, induction: 3). */
static int curve_numbers(const RotorDrive *r) { return r->curve == DRIVE_DC ? 2 : r->curve == DRIVE_INDUCTION ? 3 : 0; }

static const char *drive_name(const RotorDrive *r, unsigned vr) {
    static const char *const DC[] = {"stall_torque", "no_load_speed"};
    static const char *const KLOSS[] = {"breakdown_torque", "synchronous_speed", "breakdown_slip"};
    static const char *const COMMON[] = {"load_torque", "drag", "inertia", "ramp", "start_supply", "start_speed"};
    if (vr >= VR_LOAD_TORQUE) return COMMON[vr - VR_LOAD_TORQUE];
    return r->curve == DRIVE_DC ? DC[vr - VR_CURVE_A] : KLOSS[vr - VR_CURVE_A];
}

/* The drive parameter of vr in p, NULL when this FMU has none there. */
static double *drive_param(const RotorData *d, RotorParams *p, unsigned vr) {
    if (!d->drive || vr < VR_CURVE_A || vr > VR_START_SPEED) return NULL;
    const int k = (int)(vr - VR_CURVE_A);
    if (vr < VR_LOAD_TORQUE) return k < curve_numbers(d->drive) ? &p->curve[k] : NULL;
    double *common[] = {&p->load_torque, &p->drag, &p->inertia, &p->ramp, &p->start_supply, &p->start_speed};
    return common[vr - VR_LOAD_TORQUE];
}

static int is_drive_output(const Model *m, unsigned vr) {
    return m->d->drive && vr >= VR_MOTOR_TORQUE && vr <= VR_SPIN_ACCELERATION;
}

/* The ranges of rotorsim/drive/curves.py: a curve's numbers > 0 (breakdown_slip < 1 too), load, drag,
 * ramp >= 0, the total inertia > 0, start_supply in [0, 1], start_speed >= 0. */
static int check_drive_param(const RotorData *d, unsigned vr, double v, char *msg, size_t len) {
    const char *name = drive_name(d->drive, vr);
    if (!isfinite(v)) { snprintf(msg, len, "%s must be finite, got %g", name, v); return -1; }
    const int positive = vr < VR_LOAD_TORQUE || vr == VR_INERTIA;
    if (positive ? !(v > 0) : v < 0) {
        snprintf(msg, len, "Expected %s %s 0 but was %g", name, positive ? ">" : ">=", v);
        return -1;
    }
    if ((vr == VR_CURVE_C && !(v < 1)) || (vr == VR_START_SUPPLY && v > 1)) {
        snprintf(msg, len, "Expected %s %s 1 (a fraction) but was %g", name, vr == VR_CURVE_C ? "<" : "<=", v);
        return -1;
    }
    return 0;
}

static int is_output(const Model *m, unsigned vr) {
    return vr >= VR_OUTPUTS && vr - VR_OUTPUTS < 3u * (unsigned)m->d->n_obs;
}

static int is_buffered(const Model *m, unsigned vr) {
    return vr >= VR_BUFFER && (size_t)(vr - VR_BUFFER) < (size_t)m->d->buffer * BUFFER_ROW(m->d);
}

static double z_part(const Model *m, int node, int part) {
    const int dof = m->d->node_dof[node];
    if (dof < 0) return 0.0;
    const cplx z = m->z[dof];
    return part == 0 ? z.re : part == 1 ? z.im : modulus(z);
}

static int drive_get(const Model *m, unsigned vr, double *value, char *msg, size_t len) {
    const double *p = drive_param(m->d, (RotorParams *)&m->s.p, vr);
    if (p) *value = *p;
    else if (!m->d->drive || vr < VR_TORQUE || vr > VR_SPIN_ACCELERATION) return unknown_real(m, vr, msg, len);
    else if (vr == VR_TORQUE) *value = m->s.torque;
    else if (vr == VR_MOTOR_TORQUE) *value = drive_motor_torque(m);
    else {
        /* The accelerations at the start are the first step's own (drive_advance takes them when not
         * started): read before it, they are computed now, which changes nothing the step would compute;
         * setting a parameter clears `started` (model_set_real). */
        if (!m->s.started && drive_start((Model *)m)) {
            snprintf(msg, len, "the mass matrix is singular (zero pivot)");
            return -1;
        }
        *value = vr == VR_SPIN_ACCELERATION ? m->s.accel : drive_unbalance_torque(m);
    }
    return 0;
}

int model_get_real(const Model *m, unsigned vr, double *value, char *msg, size_t len) {
    if (vr == VR_SPEED) *value = m->s.speed;
    else if (vr == VR_ANGLE) *value = m->s.angle;
    else if (vr <= VR_LAST_SCALAR_REAL) *value = *param_real((RotorParams *)&m->s.p, vr);
    else if (vr < VR_OUTPUTS) return drive_get(m, vr, value, msg, len);
    else if (is_buffered(m, vr)) *value = m->buf[vr - VR_BUFFER];
    else if (vr >= VR_PORTS) {
        int part = 0;
        if (port_of(m, vr, &part) < 0) return unknown_real(m, vr, msg, len);
        *value = port_get(m, vr);
    }
    else if (is_output(m, vr)) {
        const unsigned k = vr - VR_OUTPUTS;
        *value = z_part(m, m->d->observed[k / 3], (int)(k % 3));
    } else return unknown_real(m, vr, msg, len);
    return 0;
}

int model_check_parameters(const Model *m, char *msg, size_t len) {
    (void)m; (void)msg; (void)len;
    return 0;   /* each rotor parameter is checked alone (check_param_real, check_param_integer) */
}

static int check_param_real(const RotorData *d, unsigned vr, double v, char *msg, size_t len) {
    const char *name = REAL_NAMES[vr];
    if (!isfinite(v)) { snprintf(msg, len, "%s must be finite, got %g", name, v); return -1; }
    if (d->drive && (vr == VR_BACKWARD_AMPLITUDE || vr == VR_RATIO_AMPLITUDE) && v != 0) {
        snprintf(msg, len, "Expected %s = 0 but was %g: a torque-driven rotor takes an unbalance only (its reaction "
                 "torque is the spin's load)", name, v);
        return -1;
    }
    if (vr == VR_INTERNAL_STEP && !(v > 0)) {
        snprintf(msg, len, "Expected internal_step > 0 but was %g", v);
        return -1;
    }
    if ((vr == VR_DAMPING_ALPHA || vr == VR_DAMPING_BETA) && v < 0) {
        snprintf(msg, len, "Expected %s >= 0 but was %g", name, v);
        return -1;
    }
    if (vr == VR_RATIO_N && v == 0) { snprintf(msg, len, "Expected ratio_n != 0 but was 0"); return -1; }
    return 0;
}

/* The torque input and the drive's parameters (vr of a torque-driven FMU, not an output). */
static int check_drive_real(const Model *m, unsigned vr, double value, int parameters_settable, char *msg,
                            size_t len) {
    if (vr == VR_TORQUE) {
        if (isfinite(value)) return 0;
        snprintf(msg, len, "torque must be finite, got %g", value);
        return -1;
    }
    if (!drive_param(m->d, (RotorParams *)&m->s.p, vr)) return unknown_real(m, vr, msg, len);
    if (!parameters_settable) {
        snprintf(msg, len, "%s is a fixed parameter: it can be set only before fmi2ExitInitializationMode",
                 drive_name(m->d->drive, vr));
        return -1;
    }
    return check_drive_param(m->d, vr, value, msg, len);
}

int model_check_real(const Model *m, unsigned vr, double value, int parameters_settable, char *msg, size_t len) {
    int part = 0;
    if (port_of(m, vr, &part) >= 0) return port_check(m, vr, value, msg, len);
    if (vr == VR_ANGLE || is_output(m, vr) || is_buffered(m, vr) || is_drive_output(m, vr)) {
        snprintf(msg, len, "value reference %u is an output; outputs cannot be set", vr);
        return -1;
    }
    if (vr == VR_SPEED && m->d->drive) {
        snprintf(msg, len, "speed (value reference %u) is an output of this torque-driven FMU (the drive's torque "
                 "sets it; start_speed is its value at the start); outputs cannot be set", vr);
        return -1;
    }
    if (m->d->drive && vr > VR_LAST_SCALAR_REAL && vr < VR_OUTPUTS)
        return check_drive_real(m, vr, value, parameters_settable, msg, len);
    if (vr > VR_LAST_SCALAR_REAL) return unknown_real(m, vr, msg, len);
    if (vr == VR_SPEED) {
        if (isfinite(value)) return 0;
        snprintf(msg, len, "speed must be finite, got %g", value);
        return -1;
    }
    if (!parameters_settable) {
        snprintf(msg, len, "%s is a fixed parameter: it can be set only before fmi2ExitInitializationMode",
                 REAL_NAMES[vr]);
        return -1;
    }
    return check_param_real(m->d, vr, value, msg, len);
}

void model_set_real(Model *m, unsigned vr, double value) {
    if (vr >= VR_PORTS) {
        port_set(m, vr, value);
        return;
    }
    if (vr == VR_TORQUE) {
        m->s.torque = value;
        return;
    }
    if (m->d->drive && vr != VR_SPEED) m->s.started = 0;   /* a new parameter: the start is taken again */
    double *drive = drive_param(m->d, &m->s.p, vr);
    if (drive) {
        *drive = value;
        if (vr == VR_START_SPEED) m->s.speed = value;   /* before the start: the speed output is W0 */
        return;
    }
    if (vr == VR_SPEED) {
        /* The derivative stays as fmi2SetRealInputDerivatives last set it (0 until then): an importer may
         * set the value and the derivative in either order (it used to be reset here, so that a derivative
         * set first was silently dropped). */
        m->s.speed = value;
        return;
    }
    *param_real(&m->s.p, vr) = value;
    if (vr == VR_DAMPING_ALPHA || vr == VR_DAMPING_BETA) m->c_ok = m->s0_ok = 0;
}

int model_get_integer(const Model *m, unsigned vr, int *value, char *msg, size_t len) {
    const int buffered = m->d->buffer > 0;   /* sample_every and samples_in_buffer exist only with a buffer */
    if (vr == VR_SAMPLES_IN_BUFFER && buffered) {
        *value = m->s.n_buffered;
        return 0;
    }
    if (vr == VR_DRIVE_CURVE && m->d->drive) {
        *value = m->d->drive->curve;
        return 0;
    }
    const int *p = vr == VR_SAMPLE_EVERY && !buffered ? NULL : param_integer((RotorParams *)&m->s.p, vr);
    if (!p) {
        snprintf(msg, len, "unknown Integer value reference %u (Integer variables: %d-%d)", vr,
                 VR_UNBALANCE_NODE, buffered ? VR_SAMPLES_IN_BUFFER : VR_RATIO_NODE);
        return -1;
    }
    *value = *p;
    return 0;
}

/* The first free node from `node` (exclusive) in direction `step` (+1 or -1); -1 if none. */
static int next_free(const RotorData *d, int node, int step) {
    for (int i = node + step; i >= 0 && i < d->n_nodes; i += step)
        if (d->node_dof[i] >= 0) return i;
    return -1;
}

static int check_node(const RotorData *d, unsigned vr, int node, char *msg, size_t len) {
    const char *name = INTEGER_NAMES[vr - VR_UNBALANCE_NODE];
    if (node < 0 || node >= d->n_nodes) {
        snprintf(msg, len, "Expected %d <= %s <= %d (the free nodes) but was %d", next_free(d, -1, 1), name,
                 next_free(d, d->n_nodes, -1), node);
        return -1;
    }
    if (d->node_dof[node] < 0) {
        int below = next_free(d, node, -1), above = next_free(d, node, 1);
        char nearest[64];
        if (below >= 0 && above >= 0)
            snprintf(nearest, sizeof nearest, "the nearest free nodes are %d and %d", below, above);
        else
            snprintf(nearest, sizeof nearest, "the nearest free node is %d", below >= 0 ? below : above);
        snprintf(msg, len, "%s = %d is a pinned node (its z is fixed); a force there does nothing; %s", name, node,
                 nearest);
        return -1;
    }
    return 0;
}

static int check_sample_every(int value, char *msg, size_t len) {
    if (value >= 0) return 0;
    snprintf(msg, len, "Expected sample_every >= 0 (0: no buffer) but was %d", value);
    return -1;
}

int model_check_integer(const Model *m, unsigned vr, int value, int parameters_settable, char *msg, size_t len) {
    int dummy;
    if (model_get_integer(m, vr, &dummy, msg, len)) return -1;
    if (vr == VR_SAMPLES_IN_BUFFER) {
        snprintf(msg, len, "samples_in_buffer (value reference %u) is an output; outputs cannot be set", vr);
        return -1;
    }
    if (vr == VR_DRIVE_CURVE) {
        if (value == dummy) return 0;
        snprintf(msg, len, "Expected drive_curve = %d but was %d: the drive's curve (1 dc, 2 table, 3 induction) is "
                 "the one the FMU was exported with", dummy, value);
        return -1;
    }
    if (!parameters_settable) {
        snprintf(msg, len, "%s is a fixed parameter: it can be set only before fmi2ExitInitializationMode",
                 INTEGER_NAMES[vr - VR_UNBALANCE_NODE]);
        return -1;
    }
    return vr == VR_SAMPLE_EVERY ? check_sample_every(value, msg, len) : check_node(m->d, vr, value, msg, len);
}

void model_set_integer(Model *m, unsigned vr, int value) {
    if (vr == VR_DRIVE_CURVE) return;                 /* checked to be the FMU's own */
    *param_integer(&m->s.p, vr) = value;
    if (m->d->drive) m->s.started = 0;                /* a new parameter: the start is taken again */
}

int model_check_input_derivative(const Model *m, unsigned vr, int order, double value, char *msg, size_t len) {
    if (m->d->drive && (vr == VR_SPEED || vr == VR_TORQUE)) {
        snprintf(msg, len, "%s", vr == VR_SPEED ? "speed is an output of this torque-driven FMU; it has no input "
                 "derivative" : "the torque input is held over a communication step; it takes no derivative");
        return -1;
    }
    if (vr != VR_SPEED && !port_is_input(m, vr)) {
        snprintf(msg, len, "value reference %u is not an input (inputs: speed, %d, and the port forces)", vr,
                 VR_SPEED);
        return -1;
    }
    if (order != 1) {
        snprintf(msg, len, "Expected order = 1 but was %d (inputs take their first derivative only)", order);
        return -1;
    }
    if (!isfinite(value)) {
        snprintf(msg, len, "the derivative of input %u must be finite, got %g", vr, value);
        return -1;
    }
    return 0;
}

void model_set_input_derivative(Model *m, unsigned vr, double value) {
    if (vr == VR_SPEED) m->s.speed_der = value;
    else port_set_derivative(m, vr, value);
}

int model_check_params(const RotorData *d, const RotorParams *p, char *msg, size_t len) {
    RotorParams q = *p;
    for (unsigned vr = VR_INTERNAL_STEP; vr <= VR_LAST_SCALAR_REAL; vr++)
        if (check_param_real(d, vr, *param_real(&q, vr), msg, len)) return -1;
    for (unsigned vr = VR_UNBALANCE_NODE; vr <= VR_RATIO_NODE; vr++)
        if (check_node(d, vr, *param_integer(&q, vr), msg, len)) return -1;
    for (unsigned vr = VR_CURVE_A; vr <= VR_START_SPEED; vr++) {
        const double *v = drive_param(d, &q, vr);
        if (v && check_drive_param(d, vr, *v, msg, len)) return -1;
    }
    return check_sample_every(q.sample_every, msg, len);
}
