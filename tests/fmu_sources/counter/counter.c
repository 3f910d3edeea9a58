/* Counter: a native FMI 2.0 co-simulation test FMU with Integer and Boolean variables that asks to terminate.
 *
 * At every fmi2DoStep while `enable` is true, count += increment. When count reaches (or passes) stop_at > 0,
 * that fmi2DoStep returns fmi2Discard and fmi2GetBooleanStatus(fmi2Terminated) is true, as the Reference FMU
 * Stair does; fmi2GetRealStatus(fmi2LastSuccessfulTime) is the end of that step, where the outputs are valid.
 * Outputs: count, odd (count is odd) and time (the communication point after the last step, the start time
 * before it), valid in Initialization Mode too.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define COUNTER_GUID "{0b6e3c52-94a1-4f0d-8d27-3c5be2f61a77}"

#define VR_STOP_AT 1
#define VR_INCREMENT 2
#define VR_ENABLE 3
#define VR_COUNT 4
#define VR_ODD 5
#define VR_TIME 6

typedef enum { INSTANTIATED, INITIALIZATION, STEPPING, TERMINATED } Phase;

typedef struct {
    fmi2Integer stop_at;
    fmi2Integer increment;
    fmi2Boolean enable;
    fmi2Integer count;
    fmi2Real time;
    fmi2Boolean asked_to_terminate;
    Phase phase;
} Values;

typedef struct {
    Values v;
    fmi2CallbackFunctions callbacks;
    char *instance_name;
    fmi2Boolean logging_on;
} Instance;

__attribute__((format(printf, 3, 4)))
static void log_message(const Instance *inst, fmi2Status status, const char *format, ...) {
    if (!inst->callbacks.logger) return;
    if (status == fmi2OK && !inst->logging_on) return;
    char message[512];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    /* The message goes as the format itself, '%' escaped: hosts in Python (fmpy) cannot read variadic
     * arguments, and a printf-style host prints the escaped format as the message. */
    char escaped[2 * sizeof message];
    size_t j = 0;
    for (const char *p = message; *p; p++) {
        if (*p == '%') escaped[j++] = '%';
        escaped[j++] = *p;
    }
    escaped[j] = '\0';
    inst->callbacks.logger(inst->callbacks.componentEnvironment, inst->instance_name, status,
                           status == fmi2OK ? "logEvents" : "logStatusError", escaped);
}

static void set_defaults(Values *v) {
    memset(v, 0, sizeof *v);
    v->increment = 1;
    v->enable = fmi2True;
    v->phase = INSTANTIATED;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)fmuResourceLocation;
    (void)visible;
    if (!functions || !functions->allocateMemory || !functions->freeMemory) return NULL;
    if (fmuType != fmi2CoSimulation || !fmuGUID || strcmp(fmuGUID, COUNTER_GUID) != 0) return NULL;
    Instance *inst = functions->allocateMemory(1, sizeof(Instance));
    if (!inst) return NULL;
    const char *name = instanceName ? instanceName : "";
    inst->instance_name = functions->allocateMemory(strlen(name) + 1, 1);
    if (!inst->instance_name) {
        functions->freeMemory(inst);
        return NULL;
    }
    strcpy(inst->instance_name, name);
    inst->callbacks = *functions;
    inst->logging_on = loggingOn;
    set_defaults(&inst->v);
    return inst;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return;
    inst->callbacks.freeMemory(inst->instance_name);
    inst->callbacks.freeMemory(inst);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    (void)nCategories;
    (void)categories;
    if (!c) return fmi2Error;
    ((Instance *)c)->logging_on = loggingOn;
    return fmi2OK;
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined;
    (void)tolerance;
    (void)stopTimeDefined;
    (void)stopTime;
    Instance *inst = c;
    if (!inst || inst->v.phase != INSTANTIATED) return fmi2Error;
    inst->v.time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *inst = c;
    if (!inst || inst->v.phase != INSTANTIATED) return fmi2Error;
    inst->v.phase = INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *inst = c;
    if (!inst || inst->v.phase != INITIALIZATION) return fmi2Error;
    inst->v.phase = STEPPING;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    inst->v.phase = TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    set_defaults(&inst->v);
    return fmi2OK;
}

static fmi2Status unknown(Instance *inst, const char *function, fmi2ValueReference vr) {
    log_message(inst, fmi2Error, "Counter: %s: no such variable (value reference %u)", function, vr);
    return fmi2Error;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_TIME) return unknown(inst, "fmi2GetReal", vr[j]);
        value[j] = inst->v.time;
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    (void)value;
    if (!c) return fmi2Error;
    return nvr ? unknown(c, "fmi2SetReal", vr[0]) : fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        switch (vr[j]) {
        case VR_STOP_AT: value[j] = inst->v.stop_at; break;
        case VR_INCREMENT: value[j] = inst->v.increment; break;
        case VR_COUNT: value[j] = inst->v.count; break;
        default: return unknown(inst, "fmi2GetInteger", vr[j]);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] == VR_INCREMENT) {
            inst->v.increment = value[j];
        } else if (vr[j] == VR_STOP_AT) {
            if (inst->v.phase != INSTANTIATED && inst->v.phase != INITIALIZATION) {
                log_message(inst, fmi2Error, "Counter: parameter stop_at is fixed after initialization");
                return fmi2Error;
            }
            if (value[j] < 0) {
                log_message(inst, fmi2Error, "Counter: parameter stop_at = %d: must be >= 0 (0: never)",
                            (int)value[j]);
                return fmi2Error;
            }
            inst->v.stop_at = value[j];
        } else {
            return unknown(inst, "fmi2SetInteger", vr[j]);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        switch (vr[j]) {
        case VR_ENABLE: value[j] = inst->v.enable; break;
        case VR_ODD: value[j] = (inst->v.count % 2 != 0) ? fmi2True : fmi2False; break;
        default: return unknown(inst, "fmi2GetBoolean", vr[j]);
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_ENABLE) return unknown(inst, "fmi2SetBoolean", vr[j]);
        inst->v.enable = value[j] ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    (void)value;
    if (!c) return fmi2Error;
    return nvr ? unknown(c, "fmi2GetString", vr[0]) : fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    (void)value;
    if (!c) return fmi2Error;
    return nvr ? unknown(c, "fmi2SetString", vr[0]) : fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = c;
    if (!inst || inst->v.phase != STEPPING) return fmi2Error;
    if (inst->v.asked_to_terminate) {
        log_message(inst, fmi2Error, "Counter: fmi2DoStep after count reached stop_at = %d (the FMU asked to "
                    "terminate at t = %g)", (int)inst->v.stop_at, inst->v.time);
        return fmi2Error;
    }
    if (inst->v.enable) inst->v.count += inst->v.increment;
    inst->v.time = currentCommunicationPoint + communicationStepSize;
    if (inst->v.stop_at > 0 && inst->v.count >= inst->v.stop_at) {
        inst->v.asked_to_terminate = fmi2True;
        log_message(inst, fmi2OK, "Counter: count = %d reached stop_at = %d at t = %g: asking to terminate",
                    (int)inst->v.count, (int)inst->v.stop_at, inst->v.time);
        return fmi2Discard;
    }
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    (void)c;
    return fmi2Error;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)c, (void)vr, (void)nvr, (void)order, (void)value;
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)c, (void)vr, (void)nvr, (void)order, (void)value;
    return fmi2Error;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    (void)c, (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    return fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)s, (void)value;
    return c ? fmi2Discard : fmi2Error;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    if (!c) return fmi2Error;
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = ((Instance *)c)->v.time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s, (void)value;
    return c ? fmi2Discard : fmi2Error;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    if (!c) return fmi2Error;
    if (s != fmi2Terminated) return fmi2Discard;
    *value = ((Instance *)c)->v.asked_to_terminate;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s, (void)value;
    return c ? fmi2Discard : fmi2Error;
}

/* The state is the plain Values struct. */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *inst = c;
    if (!inst || !FMUstate) return fmi2Error;
    if (!*FMUstate) *FMUstate = inst->callbacks.allocateMemory(1, sizeof(Values));
    if (!*FMUstate) return fmi2Error;
    memcpy(*FMUstate, &inst->v, sizeof(Values));
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    Instance *inst = c;
    if (!inst || !FMUstate) return fmi2Error;
    memcpy(&inst->v, FMUstate, sizeof(Values));
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *inst = c;
    if (!inst || !FMUstate) return fmi2Error;
    if (*FMUstate) inst->callbacks.freeMemory(*FMUstate);
    *FMUstate = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    (void)c, (void)FMUstate, (void)size;
    return fmi2Error; /* canSerializeFMUstate is false */
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size) {
    (void)c, (void)FMUstate, (void)serializedState, (void)size;
    return fmi2Error;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    (void)c, (void)serializedState, (void)size, (void)FMUstate;
    return fmi2Error;
}
