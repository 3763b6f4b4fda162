/* fmi2_api.c: the FMI 2.0 co-simulation interface: call order, argument
 * checks, logging, FMU states.  The physics is behind model.h.
 *
 * States (FMI 2.0.4, section 4.2.4): instantiated, initializationMode,
 * stepComplete, terminated, error.  fmi2DoStep runs synchronously and returns
 * fmi2OK or fmi2Error, so stepInProgress, stepFailed and stepCanceled never
 * occur.  Every fmi2Error is logged (category logStatusError, whatever the
 * logging settings: an importer must always see why a call failed) and puts
 * the instance in the error state, from which fmi2SetFMUstate (back to a
 * saved state), fmi2Reset or fmi2FreeInstance continue; setter calls check
 * all values before changing any.  Messages reach the logger as a "%s"
 * argument, never as the format string.
 */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "model.h"
#include "resource.h"

enum { INST = 1, INIT = 2, STEP = 4, TERM = 8, ERR = 16 };
#define ANY (INST | INIT | STEP | TERM | ERR)

typedef enum {
    F_SetDebugLogging, F_SetupExperiment, F_EnterInitializationMode, F_ExitInitializationMode,
    F_Terminate, F_Reset, F_GetReal, F_GetInteger, F_GetBoolean, F_GetString, F_SetReal,
    F_SetInteger, F_SetBoolean, F_SetString, F_GetFMUstate, F_SetFMUstate, F_FreeFMUstate,
    F_SerializedFMUstateSize, F_SerializeFMUstate, F_DeSerializeFMUstate, F_GetDirectionalDerivative,
    F_SetRealInputDerivatives, F_GetRealOutputDerivatives, F_DoStep, F_CancelStep, F_GetStatus,
    F_GetRealStatus, F_GetIntegerStatus, F_GetBooleanStatus, F_GetStringStatus, F_COUNT
} Call;

/* Which states allow each call. */
static const struct { const char *name; unsigned states; } CALLS[F_COUNT] = {
    [F_SetDebugLogging] = {"fmi2SetDebugLogging", ANY},
    [F_SetupExperiment] = {"fmi2SetupExperiment", INST},
    [F_EnterInitializationMode] = {"fmi2EnterInitializationMode", INST},
    [F_ExitInitializationMode] = {"fmi2ExitInitializationMode", INIT},
    [F_Terminate] = {"fmi2Terminate", STEP},
    [F_Reset] = {"fmi2Reset", ANY},
    [F_GetReal] = {"fmi2GetReal", INIT | STEP | TERM | ERR},
    [F_GetInteger] = {"fmi2GetInteger", INIT | STEP | TERM | ERR},
    [F_GetBoolean] = {"fmi2GetBoolean", INIT | STEP | TERM | ERR},
    [F_GetString] = {"fmi2GetString", INIT | STEP | TERM | ERR},
    [F_SetReal] = {"fmi2SetReal", INST | INIT | STEP},
    [F_SetInteger] = {"fmi2SetInteger", INST | INIT | STEP},
    [F_SetBoolean] = {"fmi2SetBoolean", INST | INIT | STEP},
    [F_SetString] = {"fmi2SetString", INST | INIT | STEP},
    [F_GetFMUstate] = {"fmi2GetFMUstate", ANY},
    [F_SetFMUstate] = {"fmi2SetFMUstate", ANY},
    [F_FreeFMUstate] = {"fmi2FreeFMUstate", ANY},
    [F_SerializedFMUstateSize] = {"fmi2SerializedFMUstateSize", ANY},
    [F_SerializeFMUstate] = {"fmi2SerializeFMUstate", ANY},
    [F_DeSerializeFMUstate] = {"fmi2DeSerializeFMUstate", ANY},
    [F_GetDirectionalDerivative] = {"fmi2GetDirectionalDerivative", INIT | STEP | TERM | ERR},
    [F_SetRealInputDerivatives] = {"fmi2SetRealInputDerivatives", INST | INIT | STEP},
    [F_GetRealOutputDerivatives] = {"fmi2GetRealOutputDerivatives", STEP | TERM | ERR},
    [F_DoStep] = {"fmi2DoStep", STEP},
    [F_CancelStep] = {"fmi2CancelStep", 0},  /* only in stepInProgress, which never occurs */
    [F_GetStatus] = {"fmi2GetStatus", STEP | TERM},
    [F_GetRealStatus] = {"fmi2GetRealStatus", STEP | TERM},
    [F_GetIntegerStatus] = {"fmi2GetIntegerStatus", STEP | TERM},
    [F_GetBooleanStatus] = {"fmi2GetBooleanStatus", STEP | TERM},
    [F_GetStringStatus] = {"fmi2GetStringStatus", STEP | TERM},
};

static const char *state_name(unsigned s) {
    switch (s) {
    case INST: return "instantiated";
    case INIT: return "initializationMode";
    case STEP: return "stepComplete";
    case TERM: return "terminated";
    default: return "error";
    }
}

enum { LOG_ERROR = 1, LOG_DISCARD = 2, LOG_CALLS = 4 };
static const char *const CATEGORIES[] = {"logStatusError", "logStatusDiscard", "logCalls"};
#define N_CATEGORIES 3

#define INSTANCE_MAGIC 0x524f544fu
#define STATE_MAGIC "RSFMUST1"

typedef struct Saved {
    struct Saved *next;
    size_t size;                 /* bytes of data */
    unsigned char data[];        /* StateHeader, then the model's blob */
} Saved;

typedef struct {
    char magic[8];
    uint64_t size;
    int32_t state, stop_defined;
    double start_time, stop_time;
} StateHeader;

typedef struct {
    unsigned magic;
    unsigned state;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    char *name;
    unsigned log_enabled;        /* debug categories switched on (LOG_CALLS) */
    double start_time, stop_time;
    int stop_defined;
    Model *model;
    Saved *saved;
    char msg[1024];
} Instance;

/* ---- logging ---------------------------------------------------------------- */

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

static void emit(fmi2CallbackLogger logger, fmi2ComponentEnvironment env, const char *name, fmi2Status status,
                 const char *category, const char *fmt, va_list ap) {
    char buf[1400];
    vsnprintf(buf, sizeof buf, fmt, ap);
    logger(env, name, status, category, "%s", buf);
}

static void log_to(Instance *I, fmi2Status status, const char *category, const char *fmt, ...) PRINTF_LIKE(4, 5);
static void log_to(Instance *I, fmi2Status status, const char *category, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    emit(I->logger, I->env, I->name, status, category, fmt, ap);
    va_end(ap);
}

static void log_raw(const fmi2CallbackFunctions *f, const char *name, const char *fmt, ...) PRINTF_LIKE(3, 4);
static void log_raw(const fmi2CallbackFunctions *f, const char *name, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    emit(f->logger, f->componentEnvironment, name ? name : "", fmi2Error, "logStatusError", fmt, ap);
    va_end(ap);
}

/* ---- the call frame: check the state, keep the status, log -------------------- */

#define BEGIN(F)                                                           \
    const Call call_ = F;                                                  \
    Instance *I = (Instance *)c;                                           \
    fmi2Status status = fmi2OK;                                            \
    if (!I || I->magic != INSTANCE_MAGIC) return fmi2Error;                \
    if (!(CALLS[call_].states & I->state)) {                               \
        FAIL("Illegal call sequence. The instance is in the %s state.",    \
             state_name(I->state));                                        \
    }

#define END()                                                                   \
    end_:                                                                       \
    if (status == fmi2Error) I->state = ERR;                                    \
    else if (I->log_enabled & LOG_CALLS)                                        \
        log_to(I, status, "logCalls", "%s -> %s", CALLS[call_].name,            \
               status == fmi2OK ? "fmi2OK" : "fmi2Discard");                    \
    return status;

#define FAIL(...)                                                               \
    do {                                                                        \
        char what_[1200];                                                       \
        snprintf(what_, sizeof what_, __VA_ARGS__);                             \
        log_to(I, fmi2Error, "logStatusError", "%s: %s", CALLS[call_].name, what_); \
        status = fmi2Error;                                                     \
        goto end_;                                                              \
    } while (0)

#define DISCARD(...)                                                            \
    do {                                                                        \
        char what_[1200];                                                       \
        snprintf(what_, sizeof what_, __VA_ARGS__);                             \
        log_to(I, fmi2Discard, "logStatusDiscard", "%s: %s", CALLS[call_].name, what_); \
        status = fmi2Discard;                                                   \
        goto end_;                                                              \
    } while (0)

#define NOT_NULL(p)                                                             \
    do {                                                                        \
        if (!(p)) FAIL("Argument %s must not be NULL.", #p);                    \
    } while (0)

#define ARRAYS(nvr, ...)                                                        \
    do {                                                                        \
        if ((nvr) == 0) goto end_;                                              \
        const void *arrays_[] = {__VA_ARGS__};                                  \
        for (size_t k_ = 0; k_ < sizeof arrays_ / sizeof arrays_[0]; k_++)      \
            if (!arrays_[k_]) FAIL("Argument arrays must not be NULL when nvr = %zu.", (size_t)(nvr)); \
    } while (0)

/* ---- class functions and life cycle ------------------------------------------ */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

static int uri_to_path(const char *uri, char *out, size_t len) {
    const char *p = uri;
    if (strncmp(p, "file://", 7) == 0) {
        p += 7;
        if (strncmp(p, "localhost/", 10) == 0) p += 9;
    } else if (strncmp(p, "file:", 5) == 0) {
        p += 5;
    }
    if (*p != '/') return -1;
    size_t n = 0;
    for (; *p; p++) {
        int ch = (unsigned char)*p;
        if (ch == '%') {
            unsigned v;
            if (!p[1] || !p[2] || sscanf(p + 1, "%2x", &v) != 1 || v == 0) return -1;
            ch = (int)v;
            p += 2;
        }
        if (n + 1 >= len) return -1;
        out[n++] = (char)ch;
    }
    while (n > 1 && out[n - 1] == '/') n--;
    out[n] = '\0';
    return 0;
}

static char *copy_string(const char *s) {
    const size_t n = strlen(s) + 1;
    char *r = malloc(n);
    if (r) memcpy(r, s, n);
    return r;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible;
    if (!functions || !functions->logger) return NULL;
    const char *f = "fmi2Instantiate";
    if (!instanceName) { log_raw(functions, "", "%s: Argument instanceName must not be NULL.", f); return NULL; }
    if (fmuType != fmi2CoSimulation) {
        log_raw(functions, instanceName, "%s: Expected fmuType = fmi2CoSimulation (%d) but was %d: "
                "this FMU supports co-simulation only.", f, (int)fmi2CoSimulation, (int)fmuType);
        return NULL;
    }
    if (!fmuGUID) { log_raw(functions, instanceName, "%s: Argument fmuGUID must not be NULL.", f); return NULL; }
    if (!fmuResourceLocation) {
        log_raw(functions, instanceName, "%s: Argument fmuResourceLocation must not be NULL.", f);
        return NULL;
    }
    char path[4096], msg[1024];
    if (uri_to_path(fmuResourceLocation, path, sizeof path - sizeof ROTOR_RESOURCE_FILE - 1)) {
        log_raw(functions, instanceName, "%s: fmuResourceLocation '%.3000s' is not a file URI (file:///...).", f,
                fmuResourceLocation);
        return NULL;
    }
    strcat(path, "/" ROTOR_RESOURCE_FILE);
    Model *model = NULL;
    if (model_new(path, &model, msg, sizeof msg)) { log_raw(functions, instanceName, "%s: %s", f, msg); return NULL; }
    if (strcmp(fmuGUID, model_guid(model)) != 0) {
        log_raw(functions, instanceName, "%s: Expected fmuGUID = '%s' but was '%.200s'.", f, model_guid(model),
                fmuGUID);
        model_free(model);
        return NULL;
    }
    Instance *I = calloc(1, sizeof *I);
    char *name = copy_string(instanceName);
    if (!I || !name) {
        free(I); free(name); model_free(model);
        log_raw(functions, instanceName, "%s: out of memory.", f);
        return NULL;
    }
    I->magic = INSTANCE_MAGIC;
    I->state = INST;
    I->logger = functions->logger;
    I->env = functions->componentEnvironment;
    I->name = name;
    I->log_enabled = loggingOn ? LOG_CALLS : 0;
    I->model = model;
    return I;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *I = (Instance *)c;
    if (!I || I->magic != INSTANCE_MAGIC) return;
    for (Saved *s = I->saved, *next; s; s = next) { next = s->next; free(s); }
    model_free(I->model);
    free(I->name);
    I->magic = 0;
    free(I);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    BEGIN(F_SetDebugLogging)
    unsigned bits = 0;
    if (nCategories == 0) bits = LOG_ERROR | LOG_DISCARD | LOG_CALLS;
    else NOT_NULL(categories);
    for (size_t i = 0; i < nCategories; i++) {
        if (!categories[i]) FAIL("categories[%zu] must not be NULL.", i);
        int k = 0;
        while (k < N_CATEGORIES && strcmp(categories[i], CATEGORIES[k]) != 0) k++;
        if (k == N_CATEGORIES)
            FAIL("unknown log category '%.200s' (categories: logStatusError, logStatusDiscard, logCalls).",
                 categories[i]);
        bits |= 1u << k;
    }
    I->log_enabled = loggingOn ? (I->log_enabled | bits) : (I->log_enabled & ~bits);
    END()
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined;
    (void)tolerance;
    BEGIN(F_SetupExperiment)
    if (!isfinite(startTime)) FAIL("Expected a finite startTime but was %g.", startTime);
    if (stopTimeDefined && !(isfinite(stopTime) && stopTime >= startTime))
        FAIL("Expected stopTime >= startTime = %.17g but was %.17g.", startTime, stopTime);
    I->start_time = startTime;
    I->stop_defined = stopTimeDefined ? 1 : 0;
    I->stop_time = stopTimeDefined ? stopTime : 0.0;
    model_set_time(I->model, startTime);
    END()
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    BEGIN(F_EnterInitializationMode)
    I->state = INIT;
    END()
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    BEGIN(F_ExitInitializationMode)
    I->state = STEP;
    END()
}

fmi2Status fmi2Terminate(fmi2Component c) {
    BEGIN(F_Terminate)
    I->state = TERM;
    END()
}

fmi2Status fmi2Reset(fmi2Component c) {
    BEGIN(F_Reset)
    model_reset(I->model);
    I->start_time = I->stop_time = 0.0;
    I->stop_defined = 0;
    I->state = INST;
    END()
}

/* ---- variables ---------------------------------------------------------------- */

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    BEGIN(F_GetReal)
    ARRAYS(nvr, vr, value);
    for (size_t i = 0; i < nvr; i++)
        if (model_get_real(I->model, vr[i], &value[i], I->msg, sizeof I->msg)) FAIL("%s.", I->msg);
    END()
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    BEGIN(F_SetReal)
    ARRAYS(nvr, vr, value);
    const int settable = (I->state & (INST | INIT)) != 0;
    for (size_t i = 0; i < nvr; i++)
        if (model_check_real(I->model, vr[i], value[i], settable, I->msg, sizeof I->msg)) FAIL("%s.", I->msg);
    for (size_t i = 0; i < nvr; i++) model_set_real(I->model, vr[i], value[i]);
    END()
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    BEGIN(F_GetInteger)
    ARRAYS(nvr, vr, value);
    for (size_t i = 0; i < nvr; i++)
        if (model_get_integer(I->model, vr[i], &value[i], I->msg, sizeof I->msg)) FAIL("%s.", I->msg);
    END()
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    BEGIN(F_SetInteger)
    ARRAYS(nvr, vr, value);
    const int settable = (I->state & (INST | INIT)) != 0;
    for (size_t i = 0; i < nvr; i++)
        if (model_check_integer(I->model, vr[i], value[i], settable, I->msg, sizeof I->msg)) FAIL("%s.", I->msg);
    for (size_t i = 0; i < nvr; i++) model_set_integer(I->model, vr[i], value[i]);
    END()
}

#define NO_VARIABLES(F, kind, T)                                                                   \
    fmi2Status fmi2##F(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, T value[]) {    \
        BEGIN(F_##F)                                                                               \
        ARRAYS(nvr, vr, value);                                                                    \
        FAIL("unknown " kind " value reference %u (this FMU has no " kind " variables).", vr[0]);  \
        END()                                                                                      \
    }

NO_VARIABLES(GetBoolean, "Boolean", fmi2Boolean)
NO_VARIABLES(SetBoolean, "Boolean", const fmi2Boolean)
NO_VARIABLES(GetString, "String", fmi2String)
NO_VARIABLES(SetString, "String", const fmi2String)

/* ---- FMU states ------------------------------------------------------------------ */

static Saved *find_saved(Instance *I, const void *s) {
    for (Saved *p = I->saved; p; p = p->next)
        if (p == s) return p;
    return NULL;
}

static size_t state_bytes(const Instance *I) { return sizeof(StateHeader) + model_state_size(I->model); }

static void save_into(Instance *I, Saved *s) {
    StateHeader h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, STATE_MAGIC, 8);
    h.size = s->size;
    h.state = (int32_t)I->state;
    h.stop_defined = I->stop_defined;
    h.start_time = I->start_time;
    h.stop_time = I->stop_time;
    memcpy(s->data, &h, sizeof h);
    model_state_save(I->model, s->data + sizeof h);
}

/* The saved state to write into: *FMUstate itself (one of ours) or a new one. */
static Saved *target_state(Instance *I, fmi2FMUstate *FMUstate) {
    if (*FMUstate) return find_saved(I, *FMUstate);
    const size_t n = state_bytes(I);
    Saved *s = calloc(1, sizeof(Saved) + n);
    if (!s) return NULL;
    s->size = n;
    s->next = I->saved;
    I->saved = s;
    *FMUstate = s;
    return s;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    BEGIN(F_GetFMUstate)
    NOT_NULL(FMUstate);
    const int fresh = *FMUstate == NULL;
    Saved *s = target_state(I, FMUstate);
    if (!s) FAIL("%s", fresh ? "out of memory." : "*FMUstate is not NULL and not a state of this instance.");
    save_into(I, s);
    END()
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    BEGIN(F_SetFMUstate)
    NOT_NULL(FMUstate);
    Saved *s = find_saved(I, FMUstate);
    if (!s) FAIL("FMUstate is not a state of this instance (freed, or from another instance).");
    StateHeader h;
    memcpy(&h, s->data, sizeof h);
    I->state = (unsigned)h.state;
    I->stop_defined = h.stop_defined;
    I->start_time = h.start_time;
    I->stop_time = h.stop_time;
    model_state_restore(I->model, s->data + sizeof h);
    END()
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    BEGIN(F_FreeFMUstate)
    NOT_NULL(FMUstate);
    if (!*FMUstate) goto end_;
    Saved **p = &I->saved;
    while (*p && *p != *FMUstate) p = &(*p)->next;
    if (!*p) FAIL("*FMUstate is not a state of this instance (freed already, or from another instance).");
    Saved *s = *p;
    *p = s->next;
    free(s);
    *FMUstate = NULL;
    END()
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    BEGIN(F_SerializedFMUstateSize)
    NOT_NULL(size);
    Saved *s = find_saved(I, FMUstate);
    if (!s) FAIL("FMUstate is not a state of this instance.");
    *size = s->size;
    END()
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    BEGIN(F_SerializeFMUstate)
    NOT_NULL(serializedState);
    Saved *s = find_saved(I, FMUstate);
    if (!s) FAIL("FMUstate is not a state of this instance.");
    if (size != s->size) FAIL("Expected size = %zu but was %zu.", s->size, size);
    memcpy(serializedState, s->data, size);
    END()
}

static int check_serialized(Instance *I, const unsigned char *bytes, size_t size) {
    const size_t n = state_bytes(I);
    if (size != n) { snprintf(I->msg, sizeof I->msg, "Expected size = %zu but was %zu", n, size); return -1; }
    StateHeader h;
    memcpy(&h, bytes, sizeof h);
    const int state_ok = h.state == INST || h.state == INIT || h.state == STEP || h.state == TERM || h.state == ERR;
    if (memcmp(h.magic, STATE_MAGIC, 8) != 0 || h.size != n || !state_ok || (h.stop_defined & ~1) ||
        !isfinite(h.start_time) || !isfinite(h.stop_time)) {
        snprintf(I->msg, sizeof I->msg, "not a serialized state of this FMU (bad header)");
        return -1;
    }
    return model_state_check(I->model, bytes + sizeof h, I->msg, sizeof I->msg);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    BEGIN(F_DeSerializeFMUstate)
    NOT_NULL(serializedState);
    NOT_NULL(FMUstate);
    if (*FMUstate && !find_saved(I, *FMUstate)) FAIL("*FMUstate is not NULL and not a state of this instance.");
    if (check_serialized(I, (const unsigned char *)serializedState, size)) FAIL("%s.", I->msg);
    Saved *s = target_state(I, FMUstate);
    if (!s) FAIL("out of memory.");
    memcpy(s->data, serializedState, size);
    END()
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    (void)vUnknown_ref; (void)nUnknown; (void)vKnown_ref; (void)nKnown; (void)dvKnown; (void)dvUnknown;
    BEGIN(F_GetDirectionalDerivative)
    FAIL("not provided (providesDirectionalDerivative = false).");
    END()
}

/* ---- co-simulation ------------------------------------------------------------------ */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    BEGIN(F_SetRealInputDerivatives)
    ARRAYS(nvr, vr, order, value);
    for (size_t i = 0; i < nvr; i++)
        if (model_check_input_derivative(I->model, vr[i], order[i], value[i], I->msg, sizeof I->msg))
            FAIL("%s.", I->msg);
    for (size_t i = 0; i < nvr; i++) model_set_input_derivative(I->model, vr[i], value[i]);
    END()
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr; (void)nvr; (void)order; (void)value;
    BEGIN(F_GetRealOutputDerivatives)
    FAIL("not provided (maxOutputDerivativeOrder = 0).");
    END()
}

static int close_to(double a, double b) { return fabs(a - b) <= 1e-12 * fmax(1.0, fmax(fabs(a), fabs(b))); }

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    BEGIN(F_DoStep)
    const double tc = currentCommunicationPoint, H = communicationStepSize, t = model_time(I->model);
    if (!(H > 0 && isfinite(H))) FAIL("Expected communicationStepSize > 0 but was %g.", H);
    if (!isfinite(tc) || !close_to(tc, t))
        FAIL("Expected currentCommunicationPoint = %.17g but was %.17g.", t, tc);
    if (I->stop_defined && tc + H > I->stop_time && !close_to(tc + H, I->stop_time))
        FAIL("At currentCommunicationPoint = %.17g a step of %.17g was requested but the stop time is %.17g.", tc, H,
             I->stop_time);
    if (model_do_step(I->model, tc, H, I->msg, sizeof I->msg)) FAIL("%s.", I->msg);
    END()
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    BEGIN(F_CancelStep)
    END()
}

static int known_kind(fmi2StatusKind s) {
    return s == fmi2DoStepStatus || s == fmi2PendingStatus || s == fmi2LastSuccessfulTime || s == fmi2Terminated;
}

#define STATUS_QUERY(F, T)                                                                      \
    fmi2Status fmi2##F(fmi2Component c, const fmi2StatusKind s, T *value) {                     \
        BEGIN(F_##F)                                                                            \
        NOT_NULL(value);                                                                        \
        if (!known_kind(s)) FAIL("unknown fmi2StatusKind %d.", (int)s);                         \
        STATUS_ANSWER                                                                           \
        DISCARD("status kind %d is not available: fmi2DoStep never returns fmi2Pending or fmi2Discard.", (int)s); \
        END()                                                                                   \
    }

#define STATUS_ANSWER
STATUS_QUERY(GetStatus, fmi2Status)
STATUS_QUERY(GetIntegerStatus, fmi2Integer)
STATUS_QUERY(GetBooleanStatus, fmi2Boolean)
STATUS_QUERY(GetStringStatus, fmi2String)
#undef STATUS_ANSWER
#define STATUS_ANSWER                                                                           \
    if (s == fmi2LastSuccessfulTime) {                                                          \
        *value = model_time(I->model);                                                          \
        goto end_;                                                                              \
    }
STATUS_QUERY(GetRealStatus, fmi2Real)
