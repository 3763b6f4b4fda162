/* model_step.c: the rotor's run-up physics, exactly the scheme of rotorsim/transient.py.
 *
 *   M z'' + (C - j W G) z' + (K - j/2 W' G) z = f(t),   C = alpha M + beta K + Cs
 *
 * Newmark average acceleration, internal step h, t_{k+1} = t_c + (k+1) h:
 *   z* = z + h v + h^2/4 a,   v* = v + h/2 a
 *   S  = M + h/2 (C - j W G) + h^2/4 (K - j/2 W' G)
 *   S a1 = f - (C - j W G) v* - (K - j/2 W' G) z*
 *   z1 = z* + h^2/4 a1,        v1 = v* + h/2 a1
 * with W = W(t_{k+1}), W' and the spin angle phi(t_{k+1}) exact for the input
 * W(t) = W_c + W'_c (t - t_c) within the communication step.  The
 * acceleration entering a step is the equation's own at its inputs:
 *   M a = f - (C - j W G) v - (K - j/2 W' G) z
 * computed at the first step and again whenever the speed input or its
 * derivative, or a port's force, differs from the values a was computed for (a
 * jump of the input between communication points, a new slope at a breakpoint):
 * Newmark's a satisfies the equation at the end of each step, so otherwise it is kept.
 * Forces (complex, on the z of a node):
 *   unbalance  me (W^2 - j W') e^{j (phi + phase)}
 *   backward   F  e^{-j (phi + phase)}
 *   ratio      F  e^{j (phi / n + phase)}
 *   gravity    -j g (M t) on every DOF, t the rigid translation (rotorsim/static.py)
 *   ports      fx + j fy at each port's node (model_ports.c)
 * A rotor with bearings takes the same steps in real interleaved coordinates
 * (model_bearings.c: two hooks, in step_rhs and solve).  A torque-driven rotor
 * (a drive in the resources) takes the steps of model_drive.c instead, on the same
 * matrices and right-hand side.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model_private.h"

void step_damping(Model *m) {
    const RotorData *d = m->d;
    const size_t band = (size_t)d->n_dof * (size_t)(2 * d->kd + 1);
    const double alpha = m->s.p.alpha, beta = m->s.p.beta;
    if (!m->c_ok || m->c_alpha != alpha || m->c_beta != beta) {
        for (size_t k = 0; k < band; k++) m->C[k] = (alpha * d->M[k] + beta * d->K[k]) + d->Cs[k];
        m->c_alpha = alpha; m->c_beta = beta; m->c_ok = 1; m->s0_ok = 0;
    }
}

void step_matrices(Model *m, double h) {
    const RotorData *d = m->d;
    const size_t band = (size_t)d->n_dof * (size_t)(2 * d->kd + 1);
    step_damping(m);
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
    if (p->gravity != 0)
        for (int i = 0; i < m->d->n_dof; i++) m->rhs[i].im -= p->gravity * m->d->weight[i];
}

/* rhs = f - C vs - K zs + j G w */
void step_rhs(Model *m, double W, double dW, double phi) {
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
    if (d->n_bearings) bearings_rhs(m, W);
}

/* S = real_part - j sigma G, factored in place (band LU with its pivots rpiv). */
int step_factor(Model *m, const double *real_part, double sigma) {
    const RotorData *d = m->d;
    const size_t band = (size_t)d->n_dof * (size_t)(2 * d->kd + 1);
    for (size_t k = 0; k < band; k++) {
        m->S[k].re = real_part[k];
        m->S[k].im = -sigma * d->G[k];
    }
    return band_lu(m->S, m->rpiv, d->n_dof, d->kd) ? -1 : 0;
}

static int solve(Model *m, const double *real_part, double sigma, double hc, double hk) {
    const RotorData *d = m->d;
    if (d->n_bearings) return bearings_solve(m, real_part, sigma, hc, hk);
    if (step_factor(m, real_part, sigma)) return -1;
    band_solve(m->S, m->rpiv, d->n_dof, d->kd, m->rhs);
    return 0;
}

/* a = M^-1 (f - (C - j W G) v - (K - j/2 W' G) z) at the current inputs. */
static int consistent_acceleration(Model *m) {
    const int n = m->d->n_dof;
    const double W = m->s.speed, dW = m->s.speed_der;
    for (int i = 0; i < n; i++) {
        m->zs[i] = m->z[i];
        m->vs[i] = m->v[i];
        m->w[i].re = W * m->v[i].re + 0.5 * dW * m->z[i].re;
        m->w[i].im = W * m->v[i].im + 0.5 * dW * m->z[i].im;
    }
    step_rhs(m, W, dW, m->s.angle);
    port_forces_add(m, 0.0);
    if (solve(m, m->d->M, 0.0, 0.0, 0.0)) return -1;
    memcpy(m->a, m->rhs, (size_t)n * sizeof(cplx));
    ports_mark(m);
    m->s.a_speed = W;
    m->s.a_speed_der = dW;
    m->s.started = 1;
    return 0;
}

static int inputs_changed(const Model *m) {
    return !m->s.started || m->s.speed != m->s.a_speed || m->s.speed_der != m->s.a_speed_der || ports_changed(m);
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
    step_rhs(m, W, dW, phi);
    port_forces_add(m, tau);
    if (solve(m, m->S0, hh * W + h * h / 8 * dW, hh, q)) return -1;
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

int lateral_finite(const Model *m) {
    for (int i = 0; i < 3 * m->d->n_dof; i++)
        if (!isfinite(m->z[i].re) || !isfinite(m->z[i].im)) return 0;
    return 1;
}

int model_advance(Model *m, double tc, double H, char *msg, size_t len) {
    const double ratio = H / m->s.p.internal_step;
    if (!(ratio <= MAX_INTERNAL_STEPS)) {
        snprintf(msg, len, "communicationStepSize = %g would take %g internal steps of internal_step = %g; "
                 "at most %g are allowed per fmi2DoStep", H, ratio, m->s.p.internal_step, MAX_INTERNAL_STEPS);
        return -1;
    }
    long steps = (long)ceil(ratio - GRID_SNAP);
    if (steps < 1) steps = 1;
    const double h = H / (double)steps;
    step_matrices(m, h);
    if (m->d->drive) return drive_advance(m, tc, H, steps, h, msg, len);
    if (inputs_changed(m) && consistent_acceleration(m)) {
        snprintf(msg, len, "the mass matrix is singular (zero pivot)");
        return -1;
    }
    for (long k = 1; k <= steps; k++) {
        if (newmark(m, h, k == steps ? H : (double)k * h)) {
            snprintf(msg, len, "singular step matrix (zero pivot) at t = %.17g", tc + (double)k * h);
            return -1;
        }
    }
    m->s.angle += m->s.speed * H + 0.5 * m->s.speed_der * H * H;
    m->s.speed += m->s.speed_der * H;
    ports_end_step(m, H);
    ports_mark(m);                    /* Newmark's a1 is the equation's at the step's end */
    m->s.a_speed = m->s.speed;
    m->s.a_speed_der = m->s.speed_der;
    m->s.time = tc + H;
    if (!lateral_finite(m) || !isfinite(m->s.angle) || !isfinite(m->s.speed)) {
        snprintf(msg, len, "the state is no longer finite at t = %.17g (inputs too large?)", m->s.time);
        return -1;
    }
    return 0;
}
