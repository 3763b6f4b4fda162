/* amb_model.c: the magnetic-bearing controller behind model.h (the FMI layer
 * fmi2_*.c is the rotor FMU's, unchanged).  A PD controller with the
 * actuator's negative stiffness, isotropic:
 *
 *   fx = -(kp - ks) (x + lead vx) - kd vx,   fy likewise
 *
 * computed from the current inputs whenever an output is read (direct
 * feedthrough; modelDescription declares it).  A step only advances the time.
 * `lead` (s, default 0) extrapolates the displacement it receives over a known
 * transfer delay: a numerical compensation of a co-simulation master's delay
 * (docs/cosim.md, section 6), not a part of a real controller.  The defaults of
 * kp, kd, ks, lead and the GUID come from resources/amb.txt (written by
 * rotorsim/cosim/amb_fmu.py, which specifies it; version 1 had no lead):
 *
 *   rotorsim-amb 2
 *   guid <36 characters>
 *   kp <N/m>
 *   kd <N s/m>
 *   ks <N/m>
 *   lead <s>
 *
 * with '.' as the decimal point whatever the host's locale (read_number).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "text_number.h"

#define AMB_RESOURCE_FILE "amb.txt"
enum { AMB_X, AMB_Y, AMB_VX, AMB_VY, AMB_FX, AMB_FY, AMB_KP, AMB_KD, AMB_KS, AMB_LEAD, AMB_N };
static const char *const NAMES[AMB_N] = {"x", "y", "vx", "vy", "fx", "fy", "kp", "kd", "ks", "lead"};
#define AMB_PARAMETERS (AMB_N - AMB_KP)

typedef struct {
    double v[AMB_N]; /* inputs, (unused) outputs, parameters, by value reference */
    double time;
} AmbState;

struct Model {
    char guid[64];
    double defaults[AMB_PARAMETERS];
    AmbState s;
};

/* kp, kd, ks, lead finite and >= 0, and kp > ks (kp - ks is the bearing's stiffness; rotorsim.model.Support's
 * rule), in a resource, a saved state and at fmi2ExitInitializationMode. */
static int check_gains(const double *g, char *msg, size_t len) {
    for (int i = 0; i < AMB_PARAMETERS; i++)
        if (!isfinite(g[i]) || g[i] < 0) {
            snprintf(msg, len, "Expected %s >= 0 but was %g", NAMES[AMB_KP + i], g[i]);
            return -1;
        }
    if (!(g[0] > g[2])) {
        snprintf(msg, len, "Expected kp > ks (kp - ks is the bearing's stiffness) but kp = %.17g, ks = %.17g",
                 g[0], g[2]);
        return -1;
    }
    return 0;
}

static int read_resource(const char *path, Model *m, char *msg, size_t len) {
    FILE *f = fopen(path, "r");
    if (!f) { snprintf(msg, len, "cannot open the resource file '%s'", path); return -1; }
    int version = 0;
    char gains[AMB_PARAMETERS][64];
    const int n = fscanf(f, "rotorsim-amb %d guid %63s kp %63s kd %63s ks %63s", &version, m->guid, gains[0],
                         gains[1], gains[2]);
    const int lead = n == 5 && version == 2 ? fscanf(f, " lead %63s", gains[3]) : 0;
    fclose(f);
    if (n != 5 || (version != 1 && version != 2) || (version == 2 && lead != 1)) {
        snprintf(msg, len, "resource file '%s': expected 'rotorsim-amb 2', guid, kp, kd, ks, lead (read %d fields)",
                 path, n + (lead > 0 ? lead : 0));
        return -1;
    }
    if (version == 1) snprintf(gains[3], sizeof gains[3], "0");   /* version 1: no lead */
    for (int i = 0; i < AMB_PARAMETERS; i++)
        if (read_number(gains[i], &m->defaults[i])) {
            snprintf(msg, len, "resource file '%s': %s: expected a number like 1.5e6, got '%s'", path,
                     NAMES[AMB_KP + i], gains[i]);
            return -1;
        }
    char why[200];
    if (check_gains(m->defaults, why, sizeof why)) { snprintf(msg, len, "resource file '%s': %s", path, why); return -1; }
    return 0;
}

int model_new(const char *resource_dir, Model **out, char *msg, size_t len) {
    *out = NULL;
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", resource_dir, AMB_RESOURCE_FILE);
    Model *m = calloc(1, sizeof *m);
    if (!m) { snprintf(msg, len, "out of memory"); return -1; }
    if (read_resource(path, m, msg, len)) { free(m); return -1; }
    model_reset(m);
    *out = m;
    return 0;
}

void model_free(Model *m) { free(m); }
const char *model_guid(const Model *m) { return m->guid; }

void model_reset(Model *m) {
    memset(&m->s, 0, sizeof m->s);
    memcpy(&m->s.v[AMB_KP], m->defaults, sizeof m->defaults);
}

static double force(const Model *m, int axis) {
    const double *v = m->s.v;
    return -(v[AMB_KP] - v[AMB_KS]) * (v[AMB_X + axis] + v[AMB_LEAD] * v[AMB_VX + axis]) - v[AMB_KD] * v[AMB_VX + axis];
}

int model_get_real(const Model *m, unsigned vr, double *value, char *msg, size_t len) {
    if (vr >= AMB_N) {
        snprintf(msg, len, "unknown Real value reference %u (Real variables: 0-%d)", vr, AMB_N - 1);
        return -1;
    }
    *value = vr == AMB_FX ? force(m, 0) : vr == AMB_FY ? force(m, 1) : m->s.v[vr];
    return 0;
}

int model_check_real(const Model *m, unsigned vr, double value, int parameters_settable, char *msg, size_t len) {
    (void)m;
    if (vr >= AMB_N) {
        snprintf(msg, len, "unknown Real value reference %u (Real variables: 0-%d)", vr, AMB_N - 1);
        return -1;
    }
    if (vr == AMB_FX || vr == AMB_FY) {
        snprintf(msg, len, "value reference %u (%s) is an output; outputs cannot be set", vr, NAMES[vr]);
        return -1;
    }
    if (!isfinite(value)) { snprintf(msg, len, "%s must be finite, got %g", NAMES[vr], value); return -1; }
    if (vr >= AMB_KP && !parameters_settable) {
        snprintf(msg, len, "%s is a fixed parameter: it can be set only before fmi2ExitInitializationMode",
                 NAMES[vr]);
        return -1;
    }
    if (vr >= AMB_KP && value < 0) { snprintf(msg, len, "Expected %s >= 0 but was %g", NAMES[vr], value); return -1; }
    return 0;
}

void model_set_real(Model *m, unsigned vr, double value) { m->s.v[vr] = value; }

int model_check_parameters(const Model *m, char *msg, size_t len) { return check_gains(&m->s.v[AMB_KP], msg, len); }

int model_get_integer(const Model *m, unsigned vr, int *value, char *msg, size_t len) {
    (void)m; (void)value;
    snprintf(msg, len, "unknown Integer value reference %u (this FMU has no Integer variables)", vr);
    return -1;
}

int model_check_integer(const Model *m, unsigned vr, int value, int parameters_settable, char *msg, size_t len) {
    (void)parameters_settable;
    return model_get_integer(m, vr, &value, msg, len);
}

void model_set_integer(Model *m, unsigned vr, int value) { (void)m; (void)vr; (void)value; }

int model_check_input_derivative(const Model *m, unsigned vr, int order, double value, char *msg, size_t len) {
    (void)m; (void)order; (void)value;
    snprintf(msg, len, "value reference %u: this controller has no use for input derivatives "
             "(canInterpolateInputs = false)", vr);
    return -1;
}

void model_set_input_derivative(Model *m, unsigned vr, double value) { (void)m; (void)vr; (void)value; }

double model_time(const Model *m) { return m->s.time; }
void model_set_time(Model *m, double t) { m->s.time = t; }

int model_do_step(Model *m, double tc, double H, char *msg, size_t len) {
    (void)msg; (void)len;
    m->s.time = tc + H;
    return 0;
}

size_t model_state_size(const Model *m) { (void)m; return sizeof(AmbState); }
void model_state_save(const Model *m, void *blob) { memcpy(blob, &m->s, sizeof m->s); }

int model_state_check(const Model *m, const void *blob, char *msg, size_t len) {
    (void)m;
    AmbState s;
    memcpy(&s, blob, sizeof s);
    for (int i = 0; i < AMB_N; i++)
        if (!isfinite(s.v[i])) { snprintf(msg, len, "the state holds a non-finite %s", NAMES[i]); return -1; }
    if (!isfinite(s.time)) { snprintf(msg, len, "the state holds a non-finite time"); return -1; }
    return check_gains(&s.v[AMB_KP], msg, len);
}

void model_state_restore(Model *m, const void *blob) { memcpy(&m->s, blob, sizeof m->s); }
