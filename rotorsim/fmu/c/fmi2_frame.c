/* fmi2_frame.c: the call frame's data and logging (see fmi2_frame.h): the
 * table of which states allow each call, state names, and the helpers that
 * pass every message to the importer's logger as a "%s" argument. */
#include "fmi2_frame.h"

#include <stdarg.h>

const CallRule frame_calls[F_COUNT] = {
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

const char *frame_state_name(unsigned s) {
    switch (s) {
    case INST: return "instantiated";
    case INIT: return "initializationMode";
    case STEP: return "stepComplete";
    case TERM: return "terminated";
    default: return "error";
    }
}

static void emit(fmi2CallbackLogger logger, fmi2ComponentEnvironment env, const char *name, fmi2Status status,
                 const char *category, const char *fmt, va_list ap) {
    char buf[1400];
    vsnprintf(buf, sizeof buf, fmt, ap);
    logger(env, name, status, category, "%s", buf);
}

void frame_log(Instance *I, fmi2Status status, const char *category, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    emit(I->logger, I->env, I->name, status, category, fmt, ap);
    va_end(ap);
}

void frame_log_raw(const fmi2CallbackFunctions *f, const char *name, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    emit(f->logger, f->componentEnvironment, name ? name : "", fmi2Error, "logStatusError", fmt, ap);
    va_end(ap);
}
