/* model_drive.c: the torque-driven rotor, exactly the scheme of rotorsim/drive/stepper.py
 * (docs/torque-drive.md).  The spin speed W, its angle phi and acceleration alpha are states;
 * with the drive's net torque T(W, t) = motor - load - drag W + the input torque, the unbalance
 * me at phase beta on the z DOF d (mc = me e^{j beta}, u = mc e^{j phi}) and J = inertia:
 *
 *   M z'' + (C - j W G) z' + (K - (j/2) alpha G) z = F_w + (W^2 - j alpha) u e_d
 *   J alpha = T(W, t) - Im(z''_d conj(u)) + (1/2) Im(z^H G z'') - g Re(u)
 *
 * Newmark average acceleration on (z, phi) together, one Newton step in alpha from the
 * prediction alpha_1 = alpha_k.  From z, v, a and W, phi, alpha at t_k, step h, q = h^2/4:
 *   z* = z + h v + q a,  v* = v + h/2 a,  W* = W + h/2 alpha,  phi* = phi + h W + q alpha
 *   W^p = W* + h/2 alpha,  phi^p = phi* + q alpha
 *   S = M + h/2 (C - j W^p G) + q (K - (j/2) alpha G)      (the prescribed-speed step's)
 *   S [a^p, a_alpha] = [f - (C - j W^p G) v* - (K - (j/2) alpha G) z*,
 *                       j G (z* / 2 + h/2 v* + 3/8 h^2 a) + u (h W^p - j + j q (W^p^2 - j alpha)) e_d]
 * (one band LU, two back-substitutions), then the spin line, linear in a = a^p + delta a_alpha,
 * with T linearised in W (dT/dW h/2) gives delta:
 *   s0 = J alpha - T(W^p) + Im(conj(u) a^p_d) - (1/2) Im(gz^H a^p) + g Re(u),   gz = G z*
 *   s1 = J - dT/dW h/2 + Im(conj(u) a_alpha,d) - (1/2) Im(gz^H a_alpha) - q Re(conj(u) a^p_d)
 *        - q g Im(u)
 *   delta = -s0 / s1,  a_1 = a^p + delta a_alpha,  alpha_1 = alpha + delta
 *   z_1 = z* + q a_1,  v_1 = v* + h/2 a_1,  W_1 = W* + h/2 alpha_1,  phi_1 = phi* + q alpha_1
 * The start (h = 0) is linear in (a, alpha) and solved exactly: M [a0, a1] = [f - C v - K z +
 * j W G v, (j/2) G z - j u e_d], alpha = (T - Im(conj(u) a0_d) + (1/2) Im(gz^H a0) - g Re(u)) /
 * (J + Im(conj(u) a1_d) - (1/2) Im(gz^H a1)), a = a0 + alpha a1.  It is taken when the FMU leaves
 * initialization and again whenever the torque input or a port's force differs from the one a and
 * alpha were computed for (a jump of the input: the ports' rule, model_ports.c).  The ports' forces
 * (a magnetic bearing's, through the master) add to f on their nodes, following their derivatives
 * within a communication step; they are radial and put no torque on the spin.  The supply ramp's
 * time is the time since the experiment's start.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "drive_curve.h"
#include "model_private.h"

/* The drive's curve (drive_curve.h) with the parameters' current numbers. */
static DriveCurve curve_of(const Model *m) {
    const RotorParams *p = &m->s.p;
    const RotorDrive *r = m->d->drive;
    DriveCurve k = {r->curve, p->curve[0], p->curve[1], p->curve[2], r->n_points, r->speed, r->pieces};
    return k;
}

static void motor(const Model *m, double W, double s, double *T, double *dT) {
    const DriveCurve k = curve_of(m);
    drive_curve_torque(&k, W, s, T, dT);
}

static double supply(const RotorParams *p, double t) { return drive_supply(p->ramp, p->start_supply, t); }

/* The net torque on the spin at W and time t (since the start), and its slope. */
static void net_torque(const Model *m, double W, double t, double *T, double *dT) {
    const RotorParams *p = &m->s.p;
    motor(m, W, supply(p, t), T, dT);
    *T += m->s.torque - p->load_torque - p->drag * W;
    *dT -= p->drag;
}

double drive_motor_torque(const Model *m) {
    double T, dT;
    motor(m, m->s.speed, supply(&m->s.p, m->s.time - m->s.origin), &T, &dT);
    return T;
}

/* u = me e^{j (phi + phase)}; *dof: the unbalance's z DOF. */
static cplx unbalance_at(const Model *m, double phi, int *dof) {
    const RotorParams *p = &m->s.p;
    *dof = m->d->node_dof[p->unbalance_node];
    const cplx u = {p->unbalance_me * cos(phi + p->unbalance_phase), p->unbalance_me * sin(phi + p->unbalance_phase)};
    return u;
}

double drive_unbalance_torque(const Model *m) {
    int dof;
    const cplx u = unbalance_at(m, m->s.angle, &dof);
    const cplx a = m->a[dof];
    return -(u.re * a.im - u.im * a.re);              /* -Im(conj(u) a_d) */
}

/* y = A x for a real band matrix A (row band storage) and complex x. */
static void band_product(const Model *m, const double *A, const cplx *x, cplx *y) {
    const int n = m->d->n_dof, kd = m->d->kd, bw = 2 * kd + 1;
    for (int i = 0; i < n; i++) {
        const int lo = i - kd > 0 ? i - kd : 0, hi = i + kd < n - 1 ? i + kd : n - 1;
        const double *g = A + i * bw + kd - i;
        double re = 0, im = 0;
        for (int j = lo; j <= hi; j++) {
            re += g[j] * x[j].re;
            im += g[j] * x[j].im;
        }
        y[i].re = re;
        y[i].im = im;
    }
}

/* Im(conj(u) b_d) - (1/2) Im(gz^H b), the lateral motion's share of J alpha for the acceleration b, of b = rhs
 * and of b = rhs2 in one pass. */
static void spin_terms(const Model *m, cplx u, int dof, double *of_rhs, double *of_rhs2) {
    double im = 0, im2 = 0;
    for (int i = 0; i < m->d->n_dof; i++) {
        const cplx g = m->gz[i], b = m->rhs[i], b2 = m->rhs2[i];
        im += g.re * b.im - g.im * b.re;
        im2 += g.re * b2.im - g.im * b2.re;
    }
    *of_rhs = (u.re * m->rhs[dof].im - u.im * m->rhs[dof].re) - 0.5 * im;
    *of_rhs2 = (u.re * m->rhs2[dof].im - u.im * m->rhs2[dof].re) - 0.5 * im2;
}

/* The step's right-hand sides in one pass over the bands, from G z*, G v* and G a (zs, vs, a):
 *   rhs  = f - C v* - K z* + j G (wp v* + al/2 z*),   the residual at the prediction, f = the unbalance
 *          u (wp^2 - j al) on its DOF and the weight (a torque-driven rotor carries no other force);
 *   rhs2 = j G (z* / 2 + h/2 v* + 3/8 h^2 a),            its alpha-derivative's G part;
 *   gz   = G z*. */
static void driven_rhs(Model *m, double wp, double al, double h, cplx u, int dof) {
    const RotorData *d = m->d;
    const int n = d->n_dof, kd = d->kd, bw = 2 * kd + 1;
    const double hh = h / 2, c3 = 0.375 * h * h;
    for (int i = 0; i < n; i++) {
        const int lo = i - kd > 0 ? i - kd : 0, hi = i + kd < n - 1 ? i + kd : n - 1;
        const double *c = m->C + i * bw + kd - i, *k = d->K + i * bw + kd - i, *g = d->G + i * bw + kd - i;
        double re = 0, im = 0, gzr = 0, gzi = 0, gvr = 0, gvi = 0, gar = 0, gai = 0;
        for (int j = lo; j <= hi; j++) {
            const cplx zs = m->zs[j], vs = m->vs[j], a = m->a[j];
            re += c[j] * vs.re + k[j] * zs.re;
            im += c[j] * vs.im + k[j] * zs.im;
            gzr += g[j] * zs.re;
            gzi += g[j] * zs.im;
            gvr += g[j] * vs.re;
            gvi += g[j] * vs.im;
            gar += g[j] * a.re;
            gai += g[j] * a.im;
        }
        const double wr = wp * gvr + 0.5 * al * gzr, wi = wp * gvi + 0.5 * al * gzi;
        m->rhs[i].re = -re - wi;
        m->rhs[i].im = -im + wr;
        m->rhs2[i].re = -(0.5 * gzi + hh * gvi + c3 * gai);
        m->rhs2[i].im = 0.5 * gzr + hh * gvr + c3 * gar;
        m->gz[i].re = gzr;
        m->gz[i].im = gzi;
    }
    const cplx force = {wp * wp, -al};
    const cplx f = cmul(u, force);
    m->rhs[dof].re += f.re;
    m->rhs[dof].im += f.im;
    const double g = m->s.p.gravity;
    if (g != 0)
        for (int i = 0; i < n; i++) m->rhs[i].im -= g * d->weight[i];
}

/* Factor S = real_part - j sigma G and solve it for rhs and rhs2. */
static int solve_two(Model *m, const double *real_part, double sigma) {
    const RotorData *d = m->d;
    if (step_factor(m, real_part, sigma)) return -1;
    band_solve(m->S, m->rpiv, d->n_dof, d->kd, m->rhs);
    band_solve(m->S, m->rpiv, d->n_dof, d->kd, m->rhs2);
    return 0;
}

int drive_start(Model *m) {
    const int n = m->d->n_dof;
    const RotorParams *p = &m->s.p;
    const double W = m->s.speed;
    step_damping(m);                                  /* a start read before the first step has no C yet */
    for (int i = 0; i < n; i++) {
        m->zs[i] = m->z[i];
        m->vs[i] = m->v[i];
        m->w[i].re = W * m->v[i].re;
        m->w[i].im = W * m->v[i].im;
    }
    step_rhs(m, W, 0.0, m->s.angle);                 /* f - C v - K z + j W G v, f with W^2 u */
    port_forces_add(m, 0.0);
    band_product(m, m->d->G, m->z, m->gz);
    for (int i = 0; i < n; i++) {                     /* (j/2) G z */
        m->rhs2[i].re = -0.5 * m->gz[i].im;
        m->rhs2[i].im = 0.5 * m->gz[i].re;
    }
    int dof;
    const cplx u = unbalance_at(m, m->s.angle, &dof);
    m->rhs2[dof].re += u.im;                          /* - j u */
    m->rhs2[dof].im -= u.re;
    if (solve_two(m, m->d->M, 0.0)) return -1;
    double T, dT, of_rhs, of_rhs2;
    net_torque(m, W, m->s.time - m->s.origin, &T, &dT);
    spin_terms(m, u, dof, &of_rhs, &of_rhs2);
    const double alpha = (T - of_rhs - p->gravity * u.re) / (p->inertia + of_rhs2);
    for (int i = 0; i < n; i++) {
        m->a[i].re = m->rhs[i].re + alpha * m->rhs2[i].re;
        m->a[i].im = m->rhs[i].im + alpha * m->rhs2[i].im;
    }
    m->s.accel = alpha;
    m->s.a_torque = m->s.torque;
    ports_mark(m);
    m->s.started = 1;
    return 0;
}

/* One step of h ending at t1 (since the start), tau after the communication step's start. */
static int driven_step(Model *m, double h, double t1, double tau) {
    const int n = m->d->n_dof;
    const RotorParams *p = &m->s.p;
    const double q = h * h / 4, hh = h / 2, al = m->s.accel;
    const double ws = m->s.speed + hh * al, ps = m->s.angle + h * m->s.speed + q * al;
    const double wp = ws + hh * al, pp = ps + q * al;
    for (int i = 0; i < n; i++) {
        const cplx z = m->z[i], v = m->v[i], a = m->a[i];
        m->zs[i].re = z.re + h * v.re + q * a.re;
        m->zs[i].im = z.im + h * v.im + q * a.im;
        m->vs[i].re = v.re + hh * a.re;
        m->vs[i].im = v.im + hh * a.im;
    }
    int dof;
    const cplx u = unbalance_at(m, pp, &dof);
    driven_rhs(m, wp, al, h, u, dof);
    port_forces_add(m, tau);
    const cplx force = {wp * wp, -al};                 /* the unbalance force per u, and its alpha-derivative */
    const cplx dforce = {h * wp - 0.25 * h * h * force.im, -1.0 + 0.25 * h * h * force.re};
    const cplx du = cmul(u, dforce);
    m->rhs2[dof].re += du.re;
    m->rhs2[dof].im += du.im;
    if (solve_two(m, m->S0, hh * wp + h * h / 8 * al)) return -1;
    double T, dT, of_rhs, of_rhs2;
    net_torque(m, wp, t1, &T, &dT);
    spin_terms(m, u, dof, &of_rhs, &of_rhs2);
    const cplx ad = m->rhs[dof];
    const double s0 = p->inertia * al - T + of_rhs + p->gravity * u.re;
    double s1 = p->inertia - dT * hh + of_rhs2 - q * (u.re * ad.re + u.im * ad.im);
    if (p->gravity != 0) s1 -= q * p->gravity * u.im;
    const double delta = -s0 / s1;
    for (int i = 0; i < n; i++) {
        cplx a1 = {m->rhs[i].re + delta * m->rhs2[i].re, m->rhs[i].im + delta * m->rhs2[i].im};
        m->z[i].re = m->zs[i].re + q * a1.re;
        m->z[i].im = m->zs[i].im + q * a1.im;
        m->v[i].re = m->vs[i].re + hh * a1.re;
        m->v[i].im = m->vs[i].im + hh * a1.im;
        m->a[i] = a1;
    }
    const double alpha = al + delta;
    m->s.angle = ps + q * alpha;
    m->s.speed = ws + hh * alpha;
    m->s.accel = alpha;
    return 0;
}

static int finite_state(const Model *m) {
    return lateral_finite(m) && isfinite(m->s.angle) && isfinite(m->s.speed) && isfinite(m->s.accel);
}

int drive_advance(Model *m, double tc, double H, long steps, double h, char *msg, size_t len) {
    if ((!m->s.started || m->s.torque != m->s.a_torque || ports_changed(m)) && drive_start(m)) {
        snprintf(msg, len, "the mass matrix is singular (zero pivot)");
        return -1;
    }
    for (long k = 1; k <= steps; k++) {
        const double tau = k == steps ? H : (double)k * h, t1 = tc + tau;
        if (driven_step(m, h, t1 - m->s.origin, tau)) {
            snprintf(msg, len, "singular step matrix (zero pivot) at t = %.17g", t1);
            return -1;
        }
    }
    ports_end_step(m, H);
    ports_mark(m);                    /* a1 is the equation's at the step's end */
    m->s.time = tc + H;
    if (!finite_state(m)) {
        snprintf(msg, len, "the torque-driven state is no longer finite at t = %.17g", m->s.time);
        return -1;
    }
    return 0;
}
