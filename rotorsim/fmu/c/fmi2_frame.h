/* fmi2_frame.h: the call frame every FMI function runs in (internal to the FMI
 * layer): the instance, the table of which states allow each call, and the
 * BEGIN/END/FAIL macros that check the state, keep the status and log.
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
#ifndef ROTORSIM_FMI2_FRAME_H
#define ROTORSIM_FMI2_FRAME_H

#include <stddef.h>
#include <stdio.h>

#include "fmi2Functions.h"
#include "internal.h"
#include "model.h"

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

/* Which states allow each call (fmi2_frame.c). */
typedef struct { const char *name; unsigned states; } CallRule;
ROTORSIM_INTERNAL extern const CallRule frame_calls[F_COUNT];

/* Debug log categories, as bits of Instance.log_enabled. */
enum { LOG_ERROR = 1, LOG_DISCARD = 2, LOG_CALLS = 4 };

#define INSTANCE_MAGIC 0x524f544fu

/* Saved FMU states of an instance, a list (fmi2_states.c). */
typedef struct Saved Saved;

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

/* Frees every state of a list of saved states. */
ROTORSIM_INTERNAL void saved_states_free(Saved *list);

/* ---- logging ---------------------------------------------------------------- */

#if defined(__GNUC__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

ROTORSIM_INTERNAL const char *frame_state_name(unsigned state);
/* To the instance's logger. */
ROTORSIM_INTERNAL void frame_log(Instance *I, fmi2Status status, const char *category, const char *fmt, ...)
    PRINTF_LIKE(4, 5);
/* An fmi2Error before there is an instance (fmi2Instantiate). */
ROTORSIM_INTERNAL void frame_log_raw(const fmi2CallbackFunctions *f, const char *name, const char *fmt, ...)
    PRINTF_LIKE(3, 4);

/* ---- the call frame: check the state, keep the status, log -------------------- */

#define BEGIN(F)                                                           \
    const Call call_ = F;                                                  \
    Instance *I = (Instance *)c;                                           \
    fmi2Status status = fmi2OK;                                            \
    if (!I || I->magic != INSTANCE_MAGIC) return fmi2Error;                \
    if (!(frame_calls[call_].states & I->state)) {                         \
        FAIL("Illegal call sequence. The instance is in the %s state.",    \
             frame_state_name(I->state));                                  \
    }

#define END()                                                                   \
    end_:                                                                       \
    if (status == fmi2Error) I->state = ERR;                                    \
    else if (I->log_enabled & LOG_CALLS)                                        \
        frame_log(I, status, "logCalls", "%s -> %s", frame_calls[call_].name,   \
                  status == fmi2OK ? "fmi2OK" : "fmi2Discard");                 \
    return status;

#define FAIL(...)                                                               \
    do {                                                                        \
        char what_[1200];                                                       \
        snprintf(what_, sizeof what_, __VA_ARGS__);                             \
        frame_log(I, fmi2Error, "logStatusError", "%s: %s", frame_calls[call_].name, what_); \
        status = fmi2Error;                                                     \
        goto end_;                                                              \
    } while (0)

#define DISCARD(...)                                                            \
    do {                                                                        \
        char what_[1200];                                                       \
        snprintf(what_, sizeof what_, __VA_ARGS__);                             \
        frame_log(I, fmi2Discard, "logStatusDiscard", "%s: %s", frame_calls[call_].name, what_); \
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

#endif
