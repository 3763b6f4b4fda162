/* model_private.h: the Model's layout, shared by the files behind model.h
 * (model.c: life cycle and state blob; model_variables.c: get/set by value
 * reference; model_step.c: the Newmark step; model_buffer.c: fmi2DoStep's step and
 * the output buffer; model_ports.c: the ports;
 * model_bearings.c: the real interleaved step of a rotor with bearings;
 * model_drive.c: the torque-driven step) and by nothing else. */
#ifndef ROTORSIM_MODEL_PRIVATE_H
#define ROTORSIM_MODEL_PRIVATE_H

#include "band.h"
#include "internal.h"
#include "model.h"
#include "resource.h"

/* The part of the state that is not z, v, a: saved and restored as it is.
 * `started`: a holds the acceleration the equation of motion gives at the
 * inputs (a_speed, a_speed_der); an input that differs makes it recomputed.
 * Torque-driven (d->drive): speed, angle and accel (the spin acceleration) are
 * the spin's state, torque the external torque input and a_torque the one a and
 * accel were computed for. */
typedef struct {
    RotorParams p;
    double time, speed, speed_der, angle;
    double a_speed, a_speed_der;
    double accel, torque, a_torque;
    double origin;                      /* the sample grid's first point: the experiment's start time */
    int started, n_dof, n_buffered;     /* n_buffered: samples in the buffer after the last step */
} Scalars;

struct Model {
    RotorData *d;
    Scalars s;
    cplx *z, *v, *a;                    /* state */
    cplx *S, *rpiv, *rhs, *zs, *vs, *w; /* work */
    cplx *rhs2, *gz;                    /* work of the torque-driven step: d rhs / d accel, G z* */
    double *C, *S0;                     /* C for (c_alpha, c_beta), S0 = M + h/2 C + h^2/4 K for s0_h */
    double *port_in;                    /* state: PORT_STRIDE values per port (model_ports.c) */
    double *buf;                        /* state: the output buffer, d->buffer rows of 1 + 2 n_obs (NaN: empty) */
    double *Sr, *blk;                   /* with bearings: real band + pivots; blocks at the step's speed */
    double c_alpha, c_beta, s0_h;
    int c_ok, s0_ok;
};

/* A breakpoint or step end within GRID_SNAP of a step (a sample interval) of a grid point is on it
 * (rotorsim/simulation.py's SNAP). */
#define GRID_SNAP 1e-9

/* The step of model_do_step without the buffer: from tc to tc + H in ceil(H / internal_step) equal
 * internal steps (model_step.c). */
ROTORSIM_INTERNAL int model_advance(Model *m, double tc, double H, char *msg, size_t len);
/* The step's matrices: C for the current damping (step_damping), and S0 = M + h/2 C + h^2/4 K for h
 * with it (step_matrices); rhs = f(W, W', phi) - C vs - K zs + j G w at the work vectors zs, vs, w
 * (model_step.c). */
ROTORSIM_INTERNAL void step_damping(Model *m);
ROTORSIM_INTERNAL void step_matrices(Model *m, double h);
ROTORSIM_INTERNAL void step_rhs(Model *m, double W, double dW, double phi);
/* S = real_part - j sigma G (band storage), factored in place into m->S, m->rpiv: 0, or -1 at a zero pivot. */
ROTORSIM_INTERNAL int step_factor(Model *m, const double *real_part, double sigma);
/* Whether z, v and a (one block of 3 n_dof) are all finite. */
ROTORSIM_INTERNAL int lateral_finite(const Model *m);

/* The torque-driven rotor (model_drive.c), used only when d->drive: the steps of model_advance
 * (`steps` internal steps of h from tc to tc + H), the start (a and accel from the equations at
 * h = 0, at the current state and inputs), and the outputs at the current state. */
ROTORSIM_INTERNAL int drive_advance(Model *m, double tc, double H, long steps, double h, char *msg, size_t len);
ROTORSIM_INTERNAL int drive_start(Model *m);
ROTORSIM_INTERNAL double drive_motor_torque(const Model *m);
ROTORSIM_INTERNAL double drive_unbalance_torque(const Model *m);

/* Empty the output buffer (every value NaN, no samples). */
ROTORSIM_INTERNAL void buffer_clear(Model *m);
/* Values per buffered sample: the angle, then x, y of each observed node; a torque-driven rotor's rows end with
 * its speed, spin acceleration, motor torque and unbalance torque (DRIVE_BUFFER_COLUMNS). */
#define DRIVE_BUFFER_COLUMNS 4
#define BUFFER_ROW(d) (1 + 2 * (size_t)(d)->n_obs + ((d)->drive ? DRIVE_BUFFER_COLUMNS : 0))

/* 0, or -1 with a message when a parameter of p is out of range for d
 * (the checks of model_check_real and model_check_integer). */
ROTORSIM_INTERNAL int model_check_params(const RotorData *d, const RotorParams *p, char *msg, size_t len);

/* Ports (model_ports.c).  port_of: the port of a value reference (-1: none) and its part. */
ROTORSIM_INTERNAL int port_of(const Model *m, unsigned vr, int *part);
ROTORSIM_INTERNAL int port_is_input(const Model *m, unsigned vr);
ROTORSIM_INTERNAL double port_get(const Model *m, unsigned vr);
ROTORSIM_INTERNAL int port_check(const Model *m, unsigned vr, double value, char *msg, size_t len);
ROTORSIM_INTERNAL void port_set(Model *m, unsigned vr, double value);
ROTORSIM_INTERNAL void port_set_derivative(Model *m, unsigned vr, double value);
/* rhs += the port forces at t_c + tau; at the end of a step of H the inputs advance by H. */
ROTORSIM_INTERNAL void port_forces_add(Model *m, double tau);
ROTORSIM_INTERNAL void ports_end_step(Model *m, double H);
ROTORSIM_INTERNAL int ports_finite(const double *port_in, int n_ports);
/* Per port: fx, fy, dfx/dt, dfy/dt, and the fx, fy the acceleration a was computed for. */
#define PORT_STRIDE 6
/* Whether a port force differs from the one a was computed for (a jump between communication points:
 * a is recomputed, as for a speed jump); ports_mark records the forces a now holds. */
ROTORSIM_INTERNAL int ports_changed(const Model *m);
ROTORSIM_INTERNAL void ports_mark(Model *m);

/* Bearings (model_bearings.c), used only when d->n_bearings > 0.  bearings_rhs: evaluates the
 * blocks at W and subtracts C_B vs + K_B zs from rhs; bearings_solve: solves the real step matrix
 * (real_part x I + sigma G x J + hc C_B + hk K_B) in place of the complex one (0, or -1: zero pivot). */
ROTORSIM_INTERNAL void bearings_rhs(Model *m, double W);
ROTORSIM_INTERNAL int bearings_solve(Model *m, const double *real_part, double sigma, double hc, double hk);

#endif
