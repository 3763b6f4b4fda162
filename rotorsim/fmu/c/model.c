/* model.c: the rotor's run-up physics, exactly the scheme of rotorsim/transient.py.
 *
 *   M z'' + (C - j W G) z' + (K - j/2 W' G) z = f(t),   C = alpha M + beta K + Cs
 *
 * Newmark average acceleration, internal step h, t_{k+1} = t_c + (k+1) h:
 *   z* = z + h v + h^2/4 a,   v* = v + h/2 a
 *   S  = M + h/2 (C - j W G) + h^2/4 (K - j/2 W' G)
 *   S a1 = f - (C - j W G) v* - (K - j/2 W' G) z*
 *   z1 = z* + h^2/4 a1,        v1 = v* + h/2 a1
 * with W = W(t_{k+1}), W' and the spin angle phi(t_{k+1}) exact for the input
 * W(t) = W_c + W'_c (t - t_c) within the communication step.  At rest at the
 * first step: M a0 = f(t0).  Forces (complex, on the z of a node):
 *   unbalance  me (W^2 - j W') e^{j (phi + phase)}
 *   backward   F  e^{-j (phi + phase)}
 *   ratio      F  e^{j (phi / n + phase)}
 */
#include "model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "resource.h"

typedef struct {
    RotorParams p;
    double time, speed, speed_der, angle;
    int started, n_dof;
} Scalars;

struct Model {
    RotorData *d;
    Scalars s;
    cplx *z, *v, *a;                    /* state */
    cplx *S, *rpiv, *rhs, *zs, *vs, *w; /* work */
    double *C, *S0;                     /* C for (c_alpha, c_beta), S0 = M + h/2 C + h^2/4 K for s0_h */
    double c_alpha, c_beta, s0_h;
    int c_ok, s0_ok;
};

static const char *const REAL_NAMES[] = {
    "speed", "angle", "internal_step", "unbalance_me", "unbalance_phase", "backward_amplitude",
    "backward_phase", "ratio_amplitude", "ratio_n", "ratio_phase", "damping_alpha", "damping_beta"};
static const char *const INTEGER_NAMES[] = {"unbalance_node", "backward_node", "ratio_node"};

/* ---- variables ---------------------------------------------------------- */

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
    default: return NULL;
    }
}

static int *param_integer(RotorParams *p, unsigned vr) {
    switch (vr) {
    case VR_UNBALANCE_NODE: return &p->unbalance_node;
    case VR_BACKWARD_NODE: return &p->backward_node;
    case VR_RATIO_NODE: return &p->ratio_node;
    default: return NULL;
    }
}

static int unknown_real(const Model *m, unsigned vr, char *msg, size_t len) {
    snprintf(msg, len, "unknown Real value reference %u (Real variables: 0-%d and %d-%d)", vr,
             VR_LAST_SCALAR_REAL, VR_OUTPUTS, VR_OUTPUTS + 3 * m->d->n_obs - 1);
    return -1;
}

static int is_output(const Model *m, unsigned vr) {
    return vr >= VR_OUTPUTS && vr - VR_OUTPUTS < 3u * (unsigned)m->d->n_obs;
}

static double z_part(const Model *m, int node, int part) {
    const int dof = m->d->node_dof[node];
    if (dof < 0) return 0.0;
    const cplx z = m->z[dof];
    return part == 0 ? z.re : part == 1 ? z.im : hypot(z.re, z.im);
}

int model_get_real(const Model *m, unsigned vr, double *value, char *msg, size_t len) {
    if (vr == VR_SPEED) *value = m->s.speed;
    else if (vr == VR_ANGLE) *value = m->s.angle;
    else if (vr <= VR_LAST_SCALAR_REAL) *value = *param_real((RotorParams *)&m->s.p, vr);
    else if (is_output(m, vr)) {
        const unsigned k = vr - VR_OUTPUTS;
        *value = z_part(m, m->d->observed[k / 3], (int)(k % 3));
    } else return unknown_real(m, vr, msg, len);
    return 0;
}

static int check_param_real(unsigned vr, double v, char *msg, size_t len) {
    const char *name = REAL_NAMES[vr];
    if (!isfinite(v)) { snprintf(msg, len, "%s must be finite, got %g", name, v); return -1; }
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

int model_check_real(const Model *m, unsigned vr, double value, int parameters_settable, char *msg, size_t len) {
    if (vr == VR_ANGLE || is_output(m, vr)) {
        snprintf(msg, len, "value reference %u is an output; outputs cannot be set", vr);
        return -1;
    }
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
    return check_param_real(vr, value, msg, len);
}

void model_set_real(Model *m, unsigned vr, double value) {
    if (vr == VR_SPEED) {
        m->s.speed = value;
        m->s.speed_der = 0.0;   /* a new value holds until a derivative is set */
        return;
    }
    *param_real(&m->s.p, vr) = value;
    if (vr == VR_DAMPING_ALPHA || vr == VR_DAMPING_BETA) m->c_ok = m->s0_ok = 0;
}

int model_get_integer(const Model *m, unsigned vr, int *value, char *msg, size_t len) {
    const int *p = param_integer((RotorParams *)&m->s.p, vr);
    if (!p) {
        snprintf(msg, len, "unknown Integer value reference %u (Integer variables: %d-%d)", vr,
                 VR_UNBALANCE_NODE, VR_RATIO_NODE);
        return -1;
    }
    *value = *p;
    return 0;
}

static int check_node(const RotorData *d, unsigned vr, int node, char *msg, size_t len) {
    const char *name = INTEGER_NAMES[vr - VR_UNBALANCE_NODE];
    if (node < 0 || node >= d->n_nodes) {
        snprintf(msg, len, "Expected 0 <= %s < %d but was %d", name, d->n_nodes, node);
        return -1;
    }
    if (d->node_dof[node] < 0) {
        snprintf(msg, len, "%s = %d is a pinned node (its z is fixed); a force there does nothing", name, node);
        return -1;
    }
    return 0;
}

int model_check_integer(const Model *m, unsigned vr, int value, int parameters_settable, char *msg, size_t len) {
    int dummy;
    if (model_get_integer(m, vr, &dummy, msg, len)) return -1;
    if (!parameters_settable) {
        snprintf(msg, len, "%s is a fixed parameter: it can be set only before fmi2ExitInitializationMode",
                 INTEGER_NAMES[vr - VR_UNBALANCE_NODE]);
        return -1;
    }
    return check_node(m->d, vr, value, msg, len);
}

void model_set_integer(Model *m, unsigned vr, int value) { *param_integer(&m->s.p, vr) = value; }

int model_check_input_derivative(const Model *m, unsigned vr, int order, double value, char *msg, size_t len) {
    (void)m;
    if (vr != VR_SPEED) {
        snprintf(msg, len, "value reference %u is not an input (the only input is speed, %d)", vr, VR_SPEED);
        return -1;
    }
    if (order != 1) {
        snprintf(msg, len, "Expected order = 1 but was %d (speed takes its first derivative only)", order);
        return -1;
    }
    if (!isfinite(value)) {
        snprintf(msg, len, "the derivative of speed must be finite, got %g", value);
        return -1;
    }
    return 0;
}

void model_set_input_derivative(Model *m, unsigned vr, double value) {
    (void)vr;
    m->s.speed_der = value;
}

static int check_params(const RotorData *d, const RotorParams *p, char *msg, size_t len) {
    RotorParams q = *p;
    for (unsigned vr = VR_INTERNAL_STEP; vr <= VR_LAST_SCALAR_REAL; vr++)
        if (check_param_real(vr, *param_real(&q, vr), msg, len)) return -1;
    for (unsigned vr = VR_UNBALANCE_NODE; vr <= VR_RATIO_NODE; vr++)
        if (check_node(d, vr, *param_integer(&q, vr), msg, len)) return -1;
    return 0;
}

/* ---- life cycle ----------------------------------------------------------- */

const char *model_guid(const Model *m) { return m->d->guid; }

void model_reset(Model *m) {
    const int n = m->d->n_dof;
    memset(&m->s, 0, sizeof m->s);
    m->s.p = m->d->defaults;
    m->s.n_dof = n;
    memset(m->z, 0, 3 * (size_t)n * sizeof(cplx));
    m->c_ok = m->s0_ok = 0;
}

int model_new(const char *resource_path, Model **out, char *msg, size_t len) {
    *out = NULL;
    RotorData *d = NULL;
    if (rotor_data_read(resource_path, &d, msg, len)) return -1;
    char why[400];
    if (check_params(d, &d->defaults, why, sizeof why)) {
        snprintf(msg, len, "resource file '%s': bad default: %s", resource_path, why);
        rotor_data_free(d);
        return -1;
    }
    Model *m = calloc(1, sizeof *m);
    const size_t n = (size_t)d->n_dof, band = n * (size_t)(2 * d->kd + 1);
    if (m) {
        m->z = malloc((8 * n + band) * sizeof(cplx));
        m->C = malloc(2 * band * sizeof(double));
    }
    if (!m || !m->z || !m->C) {
        if (m) { free(m->z); free(m->C); free(m); }
        rotor_data_free(d);
        snprintf(msg, len, "out of memory");
        return -1;
    }
    m->d = d;
    m->v = m->z + n; m->a = m->v + n;
    m->rpiv = m->a + n; m->rhs = m->rpiv + n; m->zs = m->rhs + n; m->vs = m->zs + n;
    m->w = m->vs + n; m->S = m->w + n;
    m->S0 = m->C + band;
    model_reset(m);
    *out = m;
    return 0;
}

void model_free(Model *m) {
    if (!m) return;
    rotor_data_free(m->d);
    free(m->z);
    free(m->C);
    free(m);
}

double model_time(const Model *m) { return m->s.time; }
void model_set_time(Model *m, double t) { m->s.time = t; }

/* ---- the step --------------------------------------------------------------- */

static void ensure_matrices(Model *m, double h) {
    const RotorData *d = m->d;
    const size_t band = (size_t)d->n_dof * (size_t)(2 * d->kd + 1);
    const double alpha = m->s.p.alpha, beta = m->s.p.beta;
    if (!m->c_ok || m->c_alpha != alpha || m->c_beta != beta) {
        for (size_t k = 0; k < band; k++) m->C[k] = (alpha * d->M[k] + beta * d->K[k]) + d->Cs[k];
        m->c_alpha = alpha; m->c_beta = beta; m->c_ok = 1; m->s0_ok = 0;
    }
    if (!m->s0_ok || m->s0_h != h) {
        for (size_t k = 0; k < band; k++) m->S0[k] = d->M[k] + (h / 2) * m->C[k] + (h * h / 4) * d->K[k];
        m->s0_h = h; m->s0_ok = 1;
    }
}

static void add_force(Model *m, int node, double fre, double fim) {
    cplx *r = &m->rhs[m->d->node_dof[node]];
    r->re += fre;
    r->im += fim;
}

static void add_forces(Model *m, double W, double dW, double phi) {
    const RotorParams *p = &m->s.p;
    if (p->unbalance_me != 0) {
        const double c = cos(phi + p->unbalance_phase), s = sin(phi + p->unbalance_phase);
        const double fr = p->unbalance_me * (W * W), fi = -p->unbalance_me * dW;
        add_force(m, p->unbalance_node, fr * c - fi * s, fr * s + fi * c);
    }
    if (p->backward_amplitude != 0) {
        const double t = phi + p->backward_phase;
        add_force(m, p->backward_node, p->backward_amplitude * cos(t), -p->backward_amplitude * sin(t));
    }
    if (p->ratio_amplitude != 0) {
        const double t = phi / p->ratio_n + p->ratio_phase;
        add_force(m, p->ratio_node, p->ratio_amplitude * cos(t), p->ratio_amplitude * sin(t));
    }
}

/* rhs = f - C vs - K zs + j G w */
static void right_hand_side(Model *m, double W, double dW, double phi) {
    const RotorData *d = m->d;
    const int n = d->n_dof, kd = d->kd, bw = 2 * kd + 1;
    for (int i = 0; i < n; i++) {
        const int lo = i - kd > 0 ? i - kd : 0, hi = i + kd < n - 1 ? i + kd : n - 1;
        const double *c = m->C + i * bw + kd - i, *k = d->K + i * bw + kd - i, *g = d->G + i * bw + kd - i;
        double re = 0, im = 0, gre = 0, gim = 0;
        for (int j = lo; j <= hi; j++) {
            re += c[j] * m->vs[j].re + k[j] * m->zs[j].re;
            im += c[j] * m->vs[j].im + k[j] * m->zs[j].im;
            gre += g[j] * m->w[j].re;
            gim += g[j] * m->w[j].im;
        }
        m->rhs[i].re = -re - gim;
        m->rhs[i].im = -im + gre;
    }
    add_forces(m, W, dW, phi);
}

static int solve(Model *m, const double *real_part, double sigma) {
    const RotorData *d = m->d;
    const size_t band = (size_t)d->n_dof * (size_t)(2 * d->kd + 1);
    for (size_t k = 0; k < band; k++) {
        m->S[k].re = real_part[k];
        m->S[k].im = -sigma * d->G[k];
    }
    if (band_lu(m->S, m->rpiv, d->n_dof, d->kd)) return -1;
    band_solve(m->S, m->rpiv, d->n_dof, d->kd, m->rhs);
    return 0;
}

static int initial_acceleration(Model *m) {
    const int n = m->d->n_dof;
    memset(m->rhs, 0, (size_t)n * sizeof(cplx));
    add_forces(m, m->s.speed, m->s.speed_der, m->s.angle);
    if (solve(m, m->d->M, 0.0)) return -1;
    memcpy(m->a, m->rhs, (size_t)n * sizeof(cplx));
    return 0;
}

static int newmark(Model *m, double h, double tau) {
    const int n = m->d->n_dof;
    const double dW = m->s.speed_der, W = m->s.speed + dW * tau;
    const double phi = m->s.angle + m->s.speed * tau + 0.5 * dW * tau * tau;
    const double q = h * h / 4, hh = h / 2;
    for (int i = 0; i < n; i++) {
        const cplx z = m->z[i], v = m->v[i], a = m->a[i];
        cplx zs = {z.re + h * v.re + q * a.re, z.im + h * v.im + q * a.im};
        cplx vs = {v.re + hh * a.re, v.im + hh * a.im};
        m->zs[i] = zs;
        m->vs[i] = vs;
        m->w[i].re = W * vs.re + 0.5 * dW * zs.re;
        m->w[i].im = W * vs.im + 0.5 * dW * zs.im;
    }
    right_hand_side(m, W, dW, phi);
    if (solve(m, m->S0, hh * W + h * h / 8 * dW)) return -1;
    for (int i = 0; i < n; i++) {
        const cplx a1 = m->rhs[i];
        m->z[i].re = m->zs[i].re + q * a1.re;
        m->z[i].im = m->zs[i].im + q * a1.im;
        m->v[i].re = m->vs[i].re + hh * a1.re;
        m->v[i].im = m->vs[i].im + hh * a1.im;
        m->a[i] = a1;
    }
    return 0;
}

static int finite_state(const Model *m) {
    for (int i = 0; i < 3 * m->d->n_dof; i++)
        if (!isfinite(m->z[i].re) || !isfinite(m->z[i].im)) return 0;
    return 1;
}

int model_do_step(Model *m, double tc, double H, char *msg, size_t len) {
    const double ratio = H / m->s.p.internal_step;
    if (!(ratio <= MAX_INTERNAL_STEPS)) {
        snprintf(msg, len, "communicationStepSize = %g would take %g internal steps of internal_step = %g; "
                 "at most %g are allowed per fmi2DoStep", H, ratio, m->s.p.internal_step, MAX_INTERNAL_STEPS);
        return -1;
    }
    long steps = (long)ceil(ratio - 1e-9);
    if (steps < 1) steps = 1;
    const double h = H / (double)steps;
    ensure_matrices(m, h);
    if (!m->s.started) {
        if (initial_acceleration(m)) {
            snprintf(msg, len, "the mass matrix is singular (zero pivot)");
            return -1;
        }
        m->s.started = 1;
    }
    for (long k = 1; k <= steps; k++) {
        if (newmark(m, h, k == steps ? H : (double)k * h)) {
            snprintf(msg, len, "singular step matrix (zero pivot) at t = %.17g", tc + (double)k * h);
            return -1;
        }
    }
    m->s.angle += m->s.speed * H + 0.5 * m->s.speed_der * H * H;
    m->s.speed += m->s.speed_der * H;
    m->s.time = tc + H;
    if (!finite_state(m) || !isfinite(m->s.angle) || !isfinite(m->s.speed)) {
        snprintf(msg, len, "the state is no longer finite at t = %.17g (inputs too large?)", m->s.time);
        return -1;
    }
    return 0;
}

/* ---- state blob ------------------------------------------------------------- */

size_t model_state_size(const Model *m) { return sizeof(Scalars) + 3 * (size_t)m->d->n_dof * sizeof(cplx); }

void model_state_save(const Model *m, void *blob) {
    memcpy(blob, &m->s, sizeof(Scalars));
    memcpy((char *)blob + sizeof(Scalars), m->z, 3 * (size_t)m->d->n_dof * sizeof(cplx));
}

int model_state_check(const Model *m, const void *blob, char *msg, size_t len) {
    Scalars s;
    memcpy(&s, blob, sizeof s);
    if (s.n_dof != m->d->n_dof) {
        snprintf(msg, len, "Expected a state of %d DOF but was %d", m->d->n_dof, s.n_dof);
        return -1;
    }
    if (!isfinite(s.time) || !isfinite(s.speed) || !isfinite(s.speed_der) || !isfinite(s.angle) ||
        (s.started != 0 && s.started != 1)) {
        snprintf(msg, len, "the state holds a non-finite time, speed or angle");
        return -1;
    }
    char why[300];
    if (check_params(m->d, &s.p, why, sizeof why)) {
        snprintf(msg, len, "the state holds a bad parameter: %s", why);
        return -1;
    }
    return 0;
}

void model_state_restore(Model *m, const void *blob) {
    memcpy(&m->s, blob, sizeof(Scalars));
    memcpy(m->z, (const char *)blob + sizeof(Scalars), 3 * (size_t)m->d->n_dof * sizeof(cplx));
    m->c_ok = m->s0_ok = 0;
}
