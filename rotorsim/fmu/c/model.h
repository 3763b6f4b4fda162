/* model.h: the model behind the FMI layer: variables by value reference,
 * one co-simulation step, and its state as a flat blob.  Knows nothing of FMI
 * call order; every function that can fail returns 0 or -1 with a message.
 * Two models implement it: the rotor (model.c, model_variables.c,
 * model_step.c, model_buffer.c; its value references below) and the magnetic-bearing
 * controller (amb_model.c, its own value references). */
#ifndef ROTORSIM_MODEL_H
#define ROTORSIM_MODEL_H

#include "internal.h"

#include <stddef.h>

/* Value references (mirrored in rotorsim/fmu/variables.py; a test checks it). */
#define VR_SPEED 0
#define VR_ANGLE 1
#define VR_INTERNAL_STEP 2
#define VR_UNBALANCE_ME 3
#define VR_UNBALANCE_PHASE 4
#define VR_BACKWARD_AMPLITUDE 5
#define VR_BACKWARD_PHASE 6
#define VR_RATIO_AMPLITUDE 7
#define VR_RATIO_N 8
#define VR_RATIO_PHASE 9
#define VR_DAMPING_ALPHA 10
#define VR_DAMPING_BETA 11
#define VR_GRAVITY 12
#define VR_LAST_SCALAR_REAL 12
#define VR_UNBALANCE_NODE 13
#define VR_BACKWARD_NODE 14
#define VR_RATIO_NODE 15
#define VR_SAMPLE_EVERY 16
#define VR_SAMPLES_IN_BUFFER 17
/* A torque-driven FMU (resources/drive.bin; model_drive.c): speed becomes an output, and these exist. */
#define VR_DRIVE_CURVE 19
#define VR_TORQUE 20
#define VR_MOTOR_TORQUE 21
#define VR_UNBALANCE_TORQUE 22
#define VR_SPIN_ACCELERATION 23
/* The drive's Real parameters: the curve's numbers (dc: stall_torque, no_load_speed; induction:
 * breakdown_torque, synchronous_speed, breakdown_slip), then load_torque .. start_speed. */
#define VR_CURVE_A 30
#define VR_CURVE_B 31
#define VR_CURVE_C 32
#define VR_LOAD_TORQUE 33
#define VR_DRAG 34
#define VR_INERTIA 35
#define VR_RAMP 36
#define VR_START_SUPPLY 37
#define VR_START_SPEED 38
/* Outputs of observed node k: x at VR_OUTPUTS + 3k, y at + 1, amplitude at + 2. */
#define VR_OUTPUTS 100
/* Port k (model_ports.c): fx, fy, x, y, vx, vy at VR_PORTS + 6k + 0 .. 5. */
#define VR_PORTS 1000000000u
/* The output buffer (model_buffer.c): sample j holds angle, then x, y of each observed node, at
 * VR_BUFFER + j w + 0 .. 2 n_obs, w = 1 + 2 n_obs; a torque-driven rotor's also speed, spin acceleration, motor
 * torque and unbalance torque at + 2 n_obs + 1 .. 2 n_obs + 4, w = 5 + 2 n_obs. */
#define VR_BUFFER 2000000000u

/* An fmi2DoStep may take at most this many internal steps. */
#define MAX_INTERNAL_STEPS 10000000.0

typedef struct Model Model;

/* From the FMU's resources folder (a path, no trailing '/'). */
ROTORSIM_INTERNAL int model_new(const char *resource_dir, Model **out, char *msg, size_t len);
ROTORSIM_INTERNAL void model_free(Model *m);
ROTORSIM_INTERNAL const char *model_guid(const Model *m);
/* Parameters back to their defaults, the rotor at rest, t = 0, speed and angle 0. */
ROTORSIM_INTERNAL void model_reset(Model *m);

/* Variables.  Setting checks the value first and changes nothing on failure;
 * parameters are accepted only while `parameters_settable`. */
ROTORSIM_INTERNAL int model_get_real(const Model *m, unsigned vr, double *value, char *msg, size_t len);
ROTORSIM_INTERNAL int model_check_real(const Model *m, unsigned vr, double value, int parameters_settable, char *msg, size_t len);
ROTORSIM_INTERNAL void model_set_real(Model *m, unsigned vr, double value);
ROTORSIM_INTERNAL int model_get_integer(const Model *m, unsigned vr, int *value, char *msg, size_t len);
ROTORSIM_INTERNAL int model_check_integer(const Model *m, unsigned vr, int value, int parameters_settable, char *msg, size_t len);
ROTORSIM_INTERNAL void model_set_integer(Model *m, unsigned vr, int value);
/* Constraints between parameters (each value was checked alone when set), checked by
 * fmi2ExitInitializationMode, after which the parameters are fixed: the order the importer set them in
 * does not matter (fmpy's start values, for one, set one variable a call). */
ROTORSIM_INTERNAL int model_check_parameters(const Model *m, char *msg, size_t len);
/* d^order speed/dt^order: only order 1 of the speed input (and of the ports' forces). */
ROTORSIM_INTERNAL int model_check_input_derivative(const Model *m, unsigned vr, int order, double value, char *msg, size_t len);
ROTORSIM_INTERNAL void model_set_input_derivative(Model *m, unsigned vr, double value);

ROTORSIM_INTERNAL double model_time(const Model *m);
ROTORSIM_INTERNAL void model_set_time(Model *m, double t);
/* Advance from t_c (the caller checked it is model_time(m) within roundoff)
 * to t_c + H in ceil(H / internal_step) equal internal steps, the input speed
 * following speed + speed' (t - t_c); afterwards the time is t_c + H.  With
 * sample_every > 0 the rotor stops at every sample time within the step and
 * buffers the outputs there (model_buffer.c). */
ROTORSIM_INTERNAL int model_do_step(Model *m, double tc, double H, char *msg, size_t len);

/* The state as a flat blob (parameters, time, inputs, angle, spin speed and acceleration, z, v, a,
 * port inputs). */
ROTORSIM_INTERNAL size_t model_state_size(const Model *m);
ROTORSIM_INTERNAL void model_state_save(const Model *m, void *blob);
ROTORSIM_INTERNAL int model_state_check(const Model *m, const void *blob, char *msg, size_t len);
ROTORSIM_INTERNAL void model_state_restore(Model *m, const void *blob);

#endif
