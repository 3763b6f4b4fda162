/* motor_model.c: a drive behind model.h (the FMI layer fmi2_*.c is the rotor FMU's, unchanged): the
 * torque-speed curve of rotorsim/drive/curves.py at the input speed and the FMU's time,
 *
 *   torque = motor(W, s(t)) - load_torque - drag W,   s(t) = start_supply + (1 - start_supply) t / ramp
 *                                                             (1 from t = ramp on, and without a ramp;
 *                                                             t the time since the experiment's start)
 *   dc:        motor = stall_torque (s - W / no_load_speed)
 *   induction: motor = 2 Tb x xb / (x^2 + xb^2),  x = s synchronous_speed - W,  xb = breakdown_slip synchronous_speed
 *   table:     motor = s PCHIP(W), W clamped to the table (its end values held beyond it)
 *   (drive_curve.c, shared with the torque-driven rotor FMU)
 *
 * computed from the current input whenever an output is read (direct feedthrough; modelDescription
 * declares it).  A step only advances the time.  resources/motor.txt (written by
 * rotorsim/cosim/motor_fmu.py, which specifies it) holds the GUID, the curve's type and the parameters'
 * defaults; a table's PCHIP pieces (scipy's, evaluated by Horner's rule as scipy does) follow:
 *
 *   rotorsim-motor 1
 *   guid <36 characters>
 *   type dc|induction|table
 *   <name> <value>          (load_torque, drag, ramp, start_supply, then the type's own numbers)
 *   points <n>              (table only: n lines "x c0 c1 c2 c3", the last one "x_end 0 0 0 T_end")
 *
 * with '.' as the decimal point whatever the host's locale (text_number.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "drive_curve.h"
#include "model.h"
#include "text_number.h"

#define MOTOR_RESOURCE_FILE "motor.txt"
enum { M_SPEED, M_TORQUE, M_MOTOR_TORQUE, M_SUPPLY, M_LOAD, M_DRAG, M_RAMP, M_START, M_STALL, M_NO_LOAD,
       M_BREAKDOWN, M_SYNCHRONOUS, M_SLIP, M_N };
static const char *const NAMES[M_N] = {"speed", "torque", "motor_torque", "supply", "load_torque", "drag",
                                       "ramp", "start_supply", "stall_torque", "no_load_speed",
                                       "breakdown_torque", "synchronous_speed", "breakdown_slip"};
static const char *const TYPES[] = {"", "dc", "table", "induction"};   /* by drive_curve.h's DRIVE_* code */
#define MAX_POINTS 100000

typedef struct {
    double v[M_N]; /* the input, (unused) outputs and parameters, by value reference */
    double time;
    double start;  /* the experiment's start time: the supply ramp counts from it (as the rotor FMU's) */
} MotorState;

struct Model {
    char guid[64];
    int type;
    double defaults[M_N];
    int points;
    double *speed, *pieces; /* the table's speeds (points) and PCHIP pieces (4 per interval; drive_curve.h) */
    MotorState s;
};

/* Whether value reference vr is a parameter of this drive's type. */
static int is_parameter(const Model *m, unsigned vr) {
    if (vr >= M_LOAD && vr <= M_START) return 1;
    if (m->type == DRIVE_DC) return vr == M_STALL || vr == M_NO_LOAD;
    if (m->type == DRIVE_INDUCTION) return vr == M_BREAKDOWN || vr == M_SYNCHRONOUS || vr == M_SLIP;
    return 0;
}

static int known(const Model *m, unsigned vr) { return vr <= M_SUPPLY || (vr < M_N && is_parameter(m, vr)); }

/* The parameters' rules (rotorsim.drive.curves): load, drag, ramp >= 0, 0 <= start_supply <= 1, the curve's
 * numbers > 0 and breakdown_slip < 1; in a resource, a saved state and at fmi2ExitInitializationMode. */
static int check_parameters(const Model *m, const double *v, char *msg, size_t len) {
    for (unsigned vr = M_LOAD; vr < M_N; vr++) {
        if (!is_parameter(m, vr)) continue;
        const int positive = vr >= M_STALL;
        if (!isfinite(v[vr]) || v[vr] < 0 || (positive && v[vr] == 0)) {
            snprintf(msg, len, "Expected %s %s 0 but was %g", NAMES[vr], positive ? ">" : ">=", v[vr]);
            return -1;
        }
    }
    if (v[M_START] > 1) {
        snprintf(msg, len, "Expected start_supply <= 1 (a fraction of the full supply) but was %g", v[M_START]);
        return -1;
    }
    if (m->type == DRIVE_INDUCTION && !(v[M_SLIP] < 1)) {
        snprintf(msg, len, "Expected breakdown_slip < 1 but was %g", v[M_SLIP]);
        return -1;
    }
    return 0;
}

static int read_pieces(FILE *f, Model *m, const char *path, char *msg, size_t len) {
    if (fscanf(f, " points %d", &m->points) != 1 || m->points < 2 || m->points > MAX_POINTS) {
        snprintf(msg, len, "resource file '%s': expected 'points <n>' (2 .. %d) after the parameters", path,
                 MAX_POINTS);
        return -1;
    }
    m->speed = calloc((size_t)m->points, sizeof(double));
    m->pieces = calloc((size_t)(m->points - 1) * 4, sizeof(double));
    if (!m->speed || !m->pieces) { snprintf(msg, len, "out of memory"); return -1; }
    for (int i = 0; i < m->points; i++)
        for (int k = 0; k < 5; k++) {   /* "x c0 c1 c2 c3"; the last line's pieces (the end value) are not kept */
            char token[64];
            double value;
            if (fscanf(f, " %63s", token) != 1 || read_number(token, &value)) {
                snprintf(msg, len, "resource file '%s': table point %d: expected 5 numbers", path, i + 1);
                return -1;
            }
            if (k == 0) m->speed[i] = value;
            else if (i < m->points - 1) m->pieces[4 * i + k - 1] = value;
        }
    for (int i = 1; i < m->points; i++)
        if (!(m->speed[i] > m->speed[i - 1])) {
            snprintf(msg, len, "resource file '%s': table speeds must increase (point %d)", path, i + 1);
            return -1;
        }
    return 0;
}

static int read_resource(const char *path, Model *m, char *msg, size_t len) {
    FILE *f = fopen(path, "r");
    if (!f) { snprintf(msg, len, "cannot open the resource file '%s'", path); return -1; }
    int version = 0, status = 0;
    char type[16];
    if (fscanf(f, "rotorsim-motor %d guid %63s type %15s", &version, m->guid, type) != 3 || version != 1) {
        snprintf(msg, len, "resource file '%s': expected 'rotorsim-motor 1', guid, type", path);
        fclose(f);
        return -1;
    }
    m->type = -1;
    for (int k = DRIVE_DC; k <= DRIVE_INDUCTION; k++)
        if (strcmp(type, TYPES[k]) == 0) m->type = k;
    if (m->type < 0) {
        snprintf(msg, len, "resource file '%s': unknown drive type '%s' (dc, induction or table)", path, type);
        fclose(f);
        return -1;
    }
    for (unsigned vr = M_LOAD; vr < M_N && !status; vr++) {
        if (!is_parameter(m, vr)) continue;
        char name[32], token[64];
        if (fscanf(f, " %31s %63s", name, token) != 2 || strcmp(name, NAMES[vr]) != 0 ||
            read_number(token, &m->defaults[vr])) {
            snprintf(msg, len, "resource file '%s': expected '%s <number>'", path, NAMES[vr]);
            status = -1;
        }
    }
    if (!status && m->type == DRIVE_TABLE) status = read_pieces(f, m, path, msg, len);
    fclose(f);
    if (status) return -1;
    char why[200];
    if (check_parameters(m, m->defaults, why, sizeof why)) {
        snprintf(msg, len, "resource file '%s': %s", path, why);
        return -1;
    }
    return 0;
}

int model_new(const char *resource_dir, Model **out, char *msg, size_t len) {
    *out = NULL;
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", resource_dir, MOTOR_RESOURCE_FILE);
    Model *m = calloc(1, sizeof *m);
    if (!m) { snprintf(msg, len, "out of memory"); return -1; }
    if (read_resource(path, m, msg, len)) { model_free(m); return -1; }
    model_reset(m);
    *out = m;
    return 0;
}

void model_free(Model *m) {
    if (m) { free(m->speed); free(m->pieces); }
    free(m);
}

const char *model_guid(const Model *m) { return m->guid; }

void model_reset(Model *m) {
    memset(&m->s, 0, sizeof m->s);
    memcpy(m->s.v, m->defaults, sizeof m->defaults);
    m->s.v[M_SPEED] = 0;
}

static double supply(const Model *m) {
    const double *v = m->s.v;
    return drive_supply(v[M_RAMP], v[M_START], m->s.time - m->s.start);
}

static double motor(const Model *m) {
    const double *v = m->s.v;
    const DriveCurve k = {m->type, m->type == DRIVE_DC ? v[M_STALL] : v[M_BREAKDOWN],
                          m->type == DRIVE_DC ? v[M_NO_LOAD] : v[M_SYNCHRONOUS], v[M_SLIP], m->points, m->speed,
                          m->pieces};
    double T, dT;
    drive_curve_torque(&k, v[M_SPEED], supply(m), &T, &dT);
    return T;
}

int model_get_real(const Model *m, unsigned vr, double *value, char *msg, size_t len) {
    if (!known(m, vr)) {
        snprintf(msg, len, "unknown Real value reference %u for a %s drive", vr, TYPES[m->type]);
        return -1;
    }
    const double *v = m->s.v;
    switch (vr) {
    case M_TORQUE: *value = motor(m) - v[M_LOAD] - v[M_DRAG] * v[M_SPEED]; break;
    case M_MOTOR_TORQUE: *value = motor(m); break;
    case M_SUPPLY: *value = supply(m); break;
    default: *value = v[vr];
    }
    return 0;
}

int model_check_real(const Model *m, unsigned vr, double value, int parameters_settable, char *msg, size_t len) {
    if (!known(m, vr)) {
        snprintf(msg, len, "unknown Real value reference %u for a %s drive", vr, TYPES[m->type]);
        return -1;
    }
    if (vr >= M_TORQUE && vr <= M_SUPPLY) {
        snprintf(msg, len, "value reference %u (%s) is an output; outputs cannot be set", vr, NAMES[vr]);
        return -1;
    }
    if (!isfinite(value)) { snprintf(msg, len, "%s must be finite, got %g", NAMES[vr], value); return -1; }
    if (vr != M_SPEED && !parameters_settable) {
        snprintf(msg, len, "%s is a fixed parameter: it can be set only before fmi2ExitInitializationMode",
                 NAMES[vr]);
        return -1;
    }
    return 0;
}

void model_set_real(Model *m, unsigned vr, double value) { m->s.v[vr] = value; }

int model_check_parameters(const Model *m, char *msg, size_t len) { return check_parameters(m, m->s.v, msg, len); }

/* Integers and input derivatives: model_real_only.c. */

double model_time(const Model *m) { return m->s.time; }
/* Called by fmi2SetupExperiment only: the start time, from which the ramp counts. */
void model_set_time(Model *m, double t) { m->s.time = m->s.start = t; }

int model_do_step(Model *m, double tc, double H, char *msg, size_t len) {
    (void)msg; (void)len;
    m->s.time = tc + H;
    return 0;
}

size_t model_state_size(const Model *m) { (void)m; return sizeof(MotorState); }
void model_state_save(const Model *m, void *blob) { memcpy(blob, &m->s, sizeof m->s); }

int model_state_check(const Model *m, const void *blob, char *msg, size_t len) {
    MotorState s;
    memcpy(&s, blob, sizeof s);
    for (int i = 0; i < M_N; i++)
        if (!isfinite(s.v[i])) { snprintf(msg, len, "the state holds a non-finite %s", NAMES[i]); return -1; }
    if (!isfinite(s.time) || !isfinite(s.start)) { snprintf(msg, len, "the state holds a non-finite time"); return -1; }
    return check_parameters(m, s.v, msg, len);
}

void model_state_restore(Model *m, const void *blob) { memcpy(&m->s, blob, sizeof m->s); }
