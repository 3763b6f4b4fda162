/* amb_model.c: the magnetic-bearing controller behind model.h (the FMI layer
 * fmi2_*.c is the rotor FMU's, unchanged).  A PD controller with the
 * actuator's negative stiffness, isotropic.  With sample_period T = 0 (the
 * default) it is continuous:
 *
 *   fx = -(kp - ks) (x + lead vx) - kd vx,   fy likewise
 *
 * computed from the current inputs whenever an output is read (direct
 * feedthrough; modelDescription declares it).  A step only advances the time.
 * `lead` (s, default 0) extrapolates the displacement it receives over a known
 * transfer delay: a numerical compensation of a co-simulation master's delay
 * (docs/cosim.md, section 6), not a part of a real controller.
 *
 * With T > 0 it is a digital controller.  The sample instants are
 * t_k = t0 + k T, k = 0, 1, ..., t0 the FMU's initial time (fmi2SetupExperiment's
 * startTime; 0 without that call).  At each it samples its inputs, computes
 * the command u_k = kp x(t_k) + kd vx(t_k), filters it with a first-order
 * low-pass of corner f_c = `lowpass` (Hz, default 0: none) in its discrete form
 *
 *   y_k = a y_(k-1) + (1 - a) u_k,   a = exp(-2 pi f_c T),   y_(-1) = u_0
 *
 * (so y_0 = u_0 exactly: the filter starts settled, a rotor at rest feels no
 * kick) and holds y_k (zero-order hold) until t_(k+1).  The actuator's negative
 * stiffness is physics and stays continuous, from the current inputs, with
 * `lead` compensating the master's delay on it only (the controller's delay is
 * physical, `lead` does not apply to it):
 *
 *   fx(t) = ks (x(t) + lead vx(t)) - y_k,   t_k <= t < t_(k+1),   fy likewise.
 *
 * An output read at time t uses t_k = the latest sample instant <= t, a time
 * within GRID_SNAP T (1e-9 T, as the rotor FMU's sample grid) of t_k counting
 * as t_k.  The inputs are what the master set at a communication point, so:
 *   - at a communication point t_c = t_k (the initial time among them) sample k
 *     uses the current inputs: until fmi2DoStep(t_c, H) takes it, an output
 *     read at t_c computes it from the inputs set now (feedthrough); the step
 *     then takes it with the inputs set when it is called;
 *   - fmi2DoStep(t_c, H) takes every sample instant in [t_c, t_c + H), a time
 *     within GRID_SNAP T of t_c + H counting as t_c + H (left to the next
 *     step).  An instant strictly inside the step (H does not divide T, or the
 *     step spans several samples) uses the inputs held over the step, the
 *     filter advancing once per instant with that same input; a master should
 *     use a communication step that divides T, so that every sample sees the
 *     inputs at its own instant.  A step over more than 10^6 instants advances
 *     the filter in closed form, y <- a^m y + (1 - a^m) u (equal within
 *     roundoff).  The FMU computes 1 - a as -expm1(-2 pi f_c T) (the same
 *     number within roundoff; see take_samples);
 *   - after the step an output read at t_c + H uses the latest sample at or
 *     before t_c + H: one the step took, or, if t_c + H is itself a sample
 *     instant, that sample computed from the inputs set at that point.
 * The samples' state (y, the index of the next sample, t0) is part of the FMU
 * state.  lowpass > 0 requires T > 0 and lowpass < 1/(2 T) (Nyquist), checked
 * with the other parameters.
 *
 * The defaults of kp, kd, ks, lead, sample_period, lowpass and the GUID come
 * from resources/amb.txt (written by rotorsim/cosim/amb_fmu.py, which
 * specifies it; version 1 had no lead, version 2 no sample_period and lowpass,
 * both read with those 0):
 *
 *   rotorsim-amb 3
 *   guid <36 characters>
 *   kp <N/m>
 *   kd <N s/m>
 *   ks <N/m>
 *   lead <s>
 *   sample_period <s>
 *   lowpass <Hz>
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
enum {
    AMB_X, AMB_Y, AMB_VX, AMB_VY, AMB_FX, AMB_FY, AMB_KP, AMB_KD, AMB_KS, AMB_LEAD, AMB_T, AMB_FC, AMB_N
};
static const char *const NAMES[AMB_N] = {"x", "y", "vx", "vy", "fx", "fy", "kp", "kd", "ks", "lead",
                                         "sample_period", "lowpass"};
#define AMB_PARAMETERS (AMB_N - AMB_KP)
/* A time within GRID_SNAP T of a sample instant is on it (the rotor FMU's model_private.h: 1e-9). */
#define AMB_GRID_SNAP 1e-9
/* Sample indices stay below this (exact integers in a double, with room for the snap). */
#define AMB_MAX_INDEX 1e15
/* A step over more sample instants than this advances the filter in closed form. */
#define AMB_LOOP_SAMPLES 1e6
#define AMB_TWO_PI 6.283185307179586

typedef struct {
    double v[AMB_N]; /* inputs, (unused) outputs, parameters, by value reference */
    double time;
    double origin;   /* t0, the first sample instant */
    double next;     /* the index of the next sample to take (0: none taken yet), an integer */
    double y[2];     /* the filtered command y_(next - 1), x and y (meaningless while next = 0) */
} AmbState;

struct Model {
    char guid[64];
    double defaults[AMB_PARAMETERS];
    AmbState s;
};

/* kp, kd, ks, lead, sample_period, lowpass finite and >= 0, kp > ks (kp - ks is the bearing's stiffness;
 * rotorsim.model.Support's rule), lowpass > 0 only with sample_period > 0 and below the Nyquist frequency
 * 1/(2 sample_period), in a resource, a saved state and at fmi2ExitInitializationMode. */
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
    const double T = g[AMB_T - AMB_KP], fc = g[AMB_FC - AMB_KP];
    if (fc > 0 && !(T > 0)) {
        snprintf(msg, len, "Expected sample_period > 0 with lowpass = %.17g Hz (the low-pass filters the sampled "
                 "command; the continuous controller, sample_period = 0, has none) but sample_period = 0", fc);
        return -1;
    }
    if (fc > 0 && fc >= 1.0 / (2.0 * T)) {
        snprintf(msg, len, "Expected lowpass < the Nyquist frequency 1/(2 sample_period) = %.17g Hz but lowpass = "
                 "%.17g Hz with sample_period = %.17g s", 1.0 / (2.0 * T), fc, T);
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
    const int lead = n == 5 && (version == 2 || version == 3) ? fscanf(f, " lead %63s", gains[3]) : 0;
    const int digital = n == 5 && version == 3 && lead == 1
                            ? fscanf(f, " sample_period %63s lowpass %63s", gains[4], gains[5]) : 0;
    fclose(f);
    if (n != 5 || version < 1 || version > 3 || (version >= 2 && lead != 1) || (version == 3 && digital != 2)) {
        snprintf(msg, len, "resource file '%s': expected 'rotorsim-amb 3', guid, kp, kd, ks, lead, sample_period, "
                 "lowpass (read %d fields)", path, n + (lead > 0 ? lead : 0) + (digital > 0 ? digital : 0));
        return -1;
    }
    if (version == 1) snprintf(gains[3], sizeof gains[3], "0");   /* version 1: no lead */
    if (version <= 2) {                                           /* versions 1, 2: continuous */
        snprintf(gains[4], sizeof gains[4], "0");
        snprintf(gains[5], sizeof gains[5], "0");
    }
    for (int i = 0; i < AMB_PARAMETERS; i++)
        if (read_number(gains[i], &m->defaults[i])) {
            snprintf(msg, len, "resource file '%s': %s: expected a number like 1.5e6, got '%s'", path,
                     NAMES[AMB_KP + i], gains[i]);
            return -1;
        }
    char why[300];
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

/* The index of the latest sample instant at or before t (within the snap). */
static double latest_sample(const AmbState *s, double t) {
    return floor((t - s->origin) / s->v[AMB_T] + AMB_GRID_SNAP);
}

/* Takes `count` samples from index s->next on, each of the current inputs, into y (x, y).  a = exp(-w) with
 * w = 2 pi f_c T, and a^m, by expm1, not exp or pow: glibc 2.29 gave exp and pow new symbol versions
 * (exp@GLIBC_2.29), which would make the library refuse to load on an older glibc (see model_variables.c's
 * hypot); expm1 has kept its first.  1 - a = -expm1(-w) is also the accurate form for a close to 1. */
static void take_samples(const AmbState *s, double count, double y[2]) {
    const double *v = s->v;
    const double w = AMB_TWO_PI * v[AMB_FC] * v[AMB_T];
    const double b = v[AMB_FC] > 0 ? -expm1(-w) : 1.0, a = 1.0 - b;   /* lowpass 0: none, y_k = u_k */
    for (int axis = 0; axis < 2; axis++) {
        const double u = v[AMB_KP] * v[AMB_X + axis] + v[AMB_KD] * v[AMB_VX + axis];
        double c = count;
        y[axis] = s->y[axis];
        if (c <= 0) continue;
        if (s->next == 0) { y[axis] = u; c -= 1; }                   /* y_(-1) = u_0: y_0 = u_0 */
        if (c > AMB_LOOP_SAMPLES) {                                  /* y <- a^c y + (1 - a^c) u */
            const double q = v[AMB_FC] > 0 ? -expm1(-c * w) : 1.0;
            y[axis] = (1.0 - q) * y[axis] + q * u;
        } else {
            for (double j = 0; j < c; j++) y[axis] = a * y[axis] + b * u;
        }
    }
}

static double force(const Model *m, int axis) {
    const AmbState *s = &m->s;
    const double *v = s->v;
    const double z = v[AMB_X + axis] + v[AMB_LEAD] * v[AMB_VX + axis];
    if (!(v[AMB_T] > 0)) return -(v[AMB_KP] - v[AMB_KS]) * z - v[AMB_KD] * v[AMB_VX + axis];
    double y[2];
    /* The latest sample at or before now; not taken yet (it is at now): from the current inputs. */
    const double pending = latest_sample(s, s->time) - s->next + 1;
    take_samples(s, pending > 0 ? pending : 0, y);
    return v[AMB_KS] * z - y[axis];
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

/* Integers and input derivatives: model_real_only.c. */

double model_time(const Model *m) { return m->s.time; }
void model_set_time(Model *m, double t) { m->s.time = m->s.origin = t; }

/* With T > 0: takes the samples at the instants in [tc, tc + H), an instant within the snap of tc + H left
 * to the next step (the samples' indices next .. ceil((tc + H - t0)/T - snap) - 1). */
int model_do_step(Model *m, double tc, double H, char *msg, size_t len) {
    AmbState *s = &m->s;
    const double T = s->v[AMB_T], end = tc + H;
    if (T > 0) {
        const double stop = ceil((end - s->origin) / T - AMB_GRID_SNAP);
        if (!(fabs(stop) < AMB_MAX_INDEX)) {
            snprintf(msg, len, "the step from t = %.17g to %.17g is too far from the first sample instant %.17g "
                     "for samples every sample_period = %.17g s", tc, end, s->origin, T);
            return -1;
        }
        if (stop > s->next) {
            double y[2];
            take_samples(s, stop - s->next, y);
            s->y[0] = y[0];
            s->y[1] = y[1];
            s->next = stop;
        }
    }
    s->time = end;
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
    if (!isfinite(s.origin)) { snprintf(msg, len, "the state holds a non-finite first sample instant"); return -1; }
    if (!(s.next >= 0 && s.next < AMB_MAX_INDEX && s.next == floor(s.next))) {
        snprintf(msg, len, "the state holds a next sample index %g, not an integer in [0, 1e15)", s.next);
        return -1;
    }
    if (!isfinite(s.y[0]) || !isfinite(s.y[1])) {
        snprintf(msg, len, "the state holds a non-finite filtered command");
        return -1;
    }
    return check_gains(&s.v[AMB_KP], msg, len);
}

void model_state_restore(Model *m, const void *blob) { memcpy(&m->s, blob, sizeof m->s); }
