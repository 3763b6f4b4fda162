/* fmi2_states.c: FMU states: fmi2GetFMUstate, fmi2SetFMUstate,
 * fmi2FreeFMUstate and their serialization.  A saved state is the instance's
 * FMI state and experiment (StateHeader) followed by the model's blob
 * (model.h); the serialized form is those same bytes, checked on the way in. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_frame.h"

#define STATE_MAGIC "RSFMUST3"  /* 3: the spin state and the drive's parameters; 2: six values per port */

struct Saved {
    struct Saved *next;
    size_t size;                 /* bytes of data */
    unsigned char data[];        /* StateHeader, then the model's blob */
};

typedef struct {
    char magic[8];
    uint64_t size;
    int32_t state, stop_defined;
    double start_time, stop_time;
} StateHeader;

void saved_states_free(Saved *list) {
    for (Saved *s = list, *next; s; s = next) { next = s->next; free(s); }
}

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
