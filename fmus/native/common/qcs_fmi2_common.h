/* What the native FMI 2.0 co-simulation FMUs of this project have in common (fmus/native/<name>/ and the tests'
 * Counter): the phases of an instance, the logger, the phase check, and the FMI functions that are the same in
 * each of them. The FMU build copies this header into every native FMU's sources/ and compiles with it on the
 * include path, so an FMU's sources still compile on their own.
 *
 * Use: #define MODEL "Name" (the prefix of every message), #include "qcs_fmi2_common.h", define the FMU's Values
 * (with `Phase phase` and `fmi2Real time`, the communication point after the last step) and its Instance (with
 * `Values v`, `fmi2CallbackFunctions callbacks`, `char *instance_name`, `fmi2Boolean logging_on`), then expand
 * QCS_FMI2_INSTANCE_FUNCTIONS, QCS_FMI2_NO_DERIVATIVES and QCS_FMI2_STATUS_FUNCTIONS once each. The native twins
 * of pythonfmu components build on these through qcs_fmi2_twin.h (their variables, access rules and FMU state).
 */
#ifndef QCS_FMI2_COMMON_H
#define QCS_FMI2_COMMON_H

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "qcs_libm.h"

#ifndef MODEL
#error "define MODEL (the FMU's name, a string) before including qcs_fmi2_common.h"
#endif

typedef enum { INSTANTIATED, INITIALIZATION, STEPPING, TERMINATED } Phase;

static const char *const PHASE_NAMES[] __attribute__((unused)) = {"Instantiated", "Initialization Mode", "Step Mode", "Terminated"};

#define IN(phase) (1u << (phase))
#define ANY_PHASE (IN(INSTANTIATED) | IN(INITIALIZATION) | IN(STEPPING) | IN(TERMINATED))
#define BEFORE_STEPPING (IN(INSTANTIATED) | IN(INITIALIZATION))

__attribute__((format(printf, 6, 7), unused))
static void qcs_log(const fmi2CallbackFunctions *callbacks, const char *instance_name, fmi2Boolean logging_on,
                    fmi2Status status, const char *category, const char *format, ...) {
    if (!callbacks->logger) return;
    if (status == fmi2OK && !logging_on) return;
    char message[1024];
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
    callbacks->logger(callbacks->componentEnvironment, instance_name, status, category, escaped);
}

#define log_message(inst, status, category, ...)                                                                 \
    qcs_log(&((const Instance *)(inst))->callbacks, ((const Instance *)(inst))->instance_name,                     \
            ((const Instance *)(inst))->logging_on, status, category, __VA_ARGS__)
#define log_error(inst, ...) log_message(inst, fmi2Error, "logStatusError", __VA_ARGS__)

__attribute__((unused)) static int qcs_phase_allowed(const fmi2CallbackFunctions *callbacks, const char *instance_name,
                             fmi2Boolean logging_on, Phase phase, const char *function, unsigned mask) {
    if (mask & (1u << phase)) return 1;
    qcs_log(callbacks, instance_name, logging_on, fmi2Error, "logStatusError", MODEL ": %s is not allowed in %s",
            function, PHASE_NAMES[phase]);
    return 0;
}

/* 1 when `function` may be called in the instance's phase (a bit of `mask`), else 0 and an error logged. */
#define phase_allowed(inst, function, mask)                                                                      \
    qcs_phase_allowed(&(inst)->callbacks, (inst)->instance_name, (inst)->logging_on, (inst)->v.phase, function, mask)

/* fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate (Co-Simulation only, the math library found, the GUID
 * checked, the instance name copied, then INIT(inst) sets the FMU's own fields: a function or macro of an
 * Instance *), fmi2FreeInstance (RELEASE(inst) first) and fmi2SetDebugLogging; and the math functions of an FMU
 * built without libm (qcs_libm.h). */
#define QCS_FMI2_INSTANCE_FUNCTIONS(GUID, INIT, RELEASE)                                                          \
    QCS_LIBM_FUNCTIONS                                                                                            \
                                                                                                                  \
    const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }                                          \
                                                                                                                  \
    const char *fmi2GetVersion(void) { return fmi2Version; }                                                      \
                                                                                                                  \
    fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,                  \
                                  fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,         \
                                  fmi2Boolean visible, fmi2Boolean loggingOn) {                                   \
        (void)fmuResourceLocation;                                                                                \
        (void)visible;                                                                                            \
        if (!functions || !functions->allocateMemory || !functions->freeMemory) return NULL;                      \
        const char *shown = instanceName ? instanceName : "?";                                                    \
        if (fmuType != fmi2CoSimulation) {                                                                        \
            qcs_log(functions, shown, loggingOn, fmi2Error, "logStatusError",                                     \
                    MODEL ": only Co-Simulation is implemented (fmuType = %d)", (int)fmuType);                    \
            return NULL;                                                                                          \
        }                                                                                                         \
        if (qcs_libm_unresolved()) {                                                                              \
            qcs_log(functions, shown, loggingOn, fmi2Error, "logStatusError",                                     \
                    MODEL ": the math function %s is neither in libm.so.6 nor in the process: link the FMU with "  \
                    "-lm (sources/buildDescription.xml, Library m)", qcs_libm_unresolved());                      \
            return NULL;                                                                                          \
        }                                                                                                         \
        if (!fmuGUID || strcmp(fmuGUID, GUID) != 0) {                                                             \
            qcs_log(functions, shown, loggingOn, fmi2Error, "logStatusError",                                     \
                    MODEL ": fmuGUID %s does not match this binary's %s", fmuGUID ? fmuGUID : "(null)", GUID);    \
            return NULL;                                                                                          \
        }                                                                                                         \
        Instance *inst = functions->allocateMemory(1, sizeof(Instance));                                          \
        if (!inst) return NULL;                                                                                   \
        const char *name = instanceName ? instanceName : "";                                                      \
        inst->instance_name = functions->allocateMemory(strlen(name) + 1, 1);                                     \
        if (!inst->instance_name) {                                                                               \
            functions->freeMemory(inst);                                                                          \
            return NULL;                                                                                          \
        }                                                                                                         \
        strcpy(inst->instance_name, name);                                                                        \
        inst->callbacks = *functions;                                                                             \
        inst->logging_on = loggingOn;                                                                             \
        INIT(inst);                                                                                               \
        return inst;                                                                                              \
    }                                                                                                             \
                                                                                                                  \
    void fmi2FreeInstance(fmi2Component c) {                                                                      \
        Instance *inst = c;                                                                                       \
        if (!inst) return;                                                                                        \
        RELEASE(inst);                                                                                            \
        inst->callbacks.freeMemory(inst->instance_name);                                                          \
        inst->callbacks.freeMemory(inst);                                                                         \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,                    \
                                   const fmi2String categories[]) {                                               \
        (void)nCategories;                                                                                        \
        (void)categories;                                                                                         \
        if (!c) return fmi2Error;                                                                                 \
        ((Instance *)c)->logging_on = loggingOn;                                                                  \
        return fmi2OK;                                                                                            \
    }

/* fmi2GetTYPE and fmi2SetTYPE of an FMU without variables of that type (Integer, Boolean or String): an empty
 * call is fine, any value reference an error. */
#define QCS_FMI2_NO_VARIABLES(TYPE)                                                                               \
    fmi2Status fmi2Get##TYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2##TYPE value[]) {    \
        (void)value;                                                                                              \
        if (!c) return fmi2Error;                                                                                 \
        if (nvr == 0) return fmi2OK;                                                                              \
        log_error(c, MODEL ": has no " #TYPE " variables (value reference %u)", vr[0]);                          \
        return fmi2Error;                                                                                         \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2Set##TYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,                         \
                             const fmi2##TYPE value[]) {                                                          \
        (void)value;                                                                                              \
        if (!c) return fmi2Error;                                                                                 \
        if (nvr == 0) return fmi2OK;                                                                              \
        log_error(c, MODEL ": has no " #TYPE " variables (value reference %u)", vr[0]);                          \
        return fmi2Error;                                                                                         \
    }

/* fmi2SetupExperiment (the start time becomes v.time; tolerance and stop time are not used: the FMU steps
 * exactly) and fmi2Terminate. */
#define QCS_FMI2_SETUP_AND_TERMINATE()                                                                            \
    fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,            \
                                   fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {          \
        (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;                           \
        Instance *inst = c;                                                                                       \
        if (!inst || !phase_allowed(inst, "fmi2SetupExperiment", IN(INSTANTIATED))) return fmi2Error;            \
        inst->v.time = startTime;                                                                                 \
        return fmi2OK;                                                                                            \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2Terminate(fmi2Component c) {                                                                   \
        Instance *inst = c;                                                                                       \
        if (!inst || !phase_allowed(inst, "fmi2Terminate", IN(STEPPING) | IN(INITIALIZATION))) return fmi2Error; \
        inst->v.phase = TERMINATED;                                                                               \
        return fmi2OK;                                                                                            \
    }

/* fmi2GetFMUstate, fmi2SetFMUstate and fmi2FreeFMUstate of an FMU whose whole state is its Values struct (plain
 * values: a state is a copy). */
#define QCS_FMI2_VALUES_STATE()                                                                                   \
    fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {                                        \
        Instance *inst = c;                                                                                       \
        if (!inst || !FMUstate) return fmi2Error;                                                                 \
        Values *state = *FMUstate;                                                                                \
        if (!state) {                                                                                             \
            state = inst->callbacks.allocateMemory(1, sizeof(Values));                                            \
            if (!state) {                                                                                         \
                log_error(inst, MODEL ": cannot allocate an FMU state");                                          \
                return fmi2Error;                                                                                 \
            }                                                                                                     \
        }                                                                                                         \
        *state = inst->v;                                                                                         \
        *FMUstate = state;                                                                                        \
        return fmi2OK;                                                                                            \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {                                          \
        Instance *inst = c;                                                                                       \
        if (!inst) return fmi2Error;                                                                              \
        if (!FMUstate) {                                                                                          \
            log_error(inst, MODEL ": fmi2SetFMUstate with a null state");                                         \
            return fmi2Error;                                                                                     \
        }                                                                                                         \
        inst->v = *(const Values *)FMUstate;                                                                      \
        return fmi2OK;                                                                                            \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {                                       \
        Instance *inst = c;                                                                                       \
        if (!inst || !FMUstate) return fmi2Error;                                                                 \
        if (*FMUstate) inst->callbacks.freeMemory(*FMUstate);                                                     \
        *FMUstate = NULL;                                                                                         \
        return fmi2OK;                                                                                            \
    }

/* The FMU state functions on the FMU's own, as QCS_FMI3_STATE_FUNCTIONS in qcs_fmi3_common.h (the FMI 2
 * names of the functions). */
#define QCS_FMI2_STATE_FUNCTIONS(GET, SET, FREE, SIZE, SERIALIZE, DESERIALIZE)                                  \
    fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {                                     \
        return c && FMUstate && GET(c, FMUstate) ? fmi2OK : fmi2Error;                                         \
    }                                                                                                          \
    fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {                                      \
        return c && SET(c, FMUstate, "fmi2SetFMUstate") ? fmi2OK : fmi2Error;                                  \
    }                                                                                                          \
    fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {                                    \
        if (!c || !FMUstate) return fmi2Error;                                                                 \
        FREE(c, FMUstate);                                                                                     \
        return fmi2OK;                                                                                         \
    }                                                                                                          \
    fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {             \
        if (!c || !FMUstate || !size) return fmi2Error;                                                        \
        *size = SIZE(FMUstate);                                                                                \
        return fmi2OK;                                                                                         \
    }                                                                                                          \
    fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],       \
                                     size_t size) {                                                            \
        return c && FMUstate && SERIALIZE(c, FMUstate, (uint8_t *)serializedState, size,                       \
                                          "fmi2SerializeFMUstate") ? fmi2OK : fmi2Error;                       \
    }                                                                                                          \
    fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,         \
                                       fmi2FMUstate *FMUstate) {                                               \
        return c && FMUstate && DESERIALIZE(c, (const uint8_t *)serializedState, size, FMUstate,               \
                                            "fmi2DeSerializeFMUstate") ? fmi2OK : fmi2Error;                   \
    }

/* INIT or RELEASE with nothing to do */
#define QCS_NOTHING(inst) ((void)(inst))

/* fmi2CancelStep and the derivative functions: these FMUs step synchronously (fmi2DoStep never returns
 * fmi2Pending), cannot interpolate inputs and provide no derivatives, as their model descriptions declare. */
#define QCS_FMI2_NO_DERIVATIVES()                                                                                 \
    fmi2Status fmi2CancelStep(fmi2Component c) {                                                                  \
        if (!c) return fmi2Error;                                                                                 \
        log_error(c, MODEL ": fmi2CancelStep: fmi2DoStep never returns fmi2Pending");                 \
        return fmi2Error;                                                                                         \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,            \
                                           const fmi2Integer order[], const fmi2Real value[]) {                   \
        (void)vr, (void)nvr, (void)order, (void)value;                                                            \
        if (!c) return fmi2Error;                                                                                 \
        log_error(c, MODEL ": cannot interpolate inputs (canInterpolateInputs is false)");            \
        return fmi2Error;                                                                                         \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,           \
                                            const fmi2Integer order[], fmi2Real value[]) {                        \
        (void)vr, (void)nvr, (void)order, (void)value;                                                            \
        if (!c) return fmi2Error;                                                                                 \
        log_error(c, MODEL ": provides no output derivatives (maxOutputDerivativeOrder is 0)");       \
        return fmi2Error;                                                                                         \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],             \
                                            size_t nUnknown, const fmi2ValueReference vKnown_ref[],               \
                                            size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {      \
        (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;       \
        if (!c) return fmi2Error;                                                                                 \
        log_error(c, MODEL ": provides no directional derivatives");                                  \
        return fmi2Error;                                                                                         \
    }

/* The status functions: fmi2LastSuccessfulTime is v.time, fmi2Terminated is TERMINATED(inst) (an expression of
 * an Instance *; fmi2False for an FMU that never asks to stop); nothing else is reported (fmi2DoStep never
 * returns fmi2Pending). */
#define QCS_FMI2_STATUS_FUNCTIONS(TERMINATED)                                                                     \
    fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {                        \
        (void)s, (void)value;                                                                                     \
        return c ? fmi2Discard : fmi2Error;                                                                       \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {                      \
        if (!c) return fmi2Error;                                                                                 \
        if (s != fmi2LastSuccessfulTime) return fmi2Discard;                                                      \
        *value = ((Instance *)c)->v.time;                                                                         \
        return fmi2OK;                                                                                            \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {                \
        (void)s, (void)value;                                                                                     \
        return c ? fmi2Discard : fmi2Error;                                                                       \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {                \
        if (!c) return fmi2Error;                                                                                 \
        if (s != fmi2Terminated) return fmi2Discard;                                                              \
        *value = TERMINATED((Instance *)c);                                                                       \
        return fmi2OK;                                                                                            \
    }                                                                                                             \
                                                                                                                  \
    fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {                  \
        (void)s, (void)value;                                                                                     \
        return c ? fmi2Discard : fmi2Error;                                                                       \
    }

/* TERMINATED of an FMU that never asks to stop */
#define QCS_NEVER(inst) ((void)(inst), fmi2False)

/* The Instance of the FMU's Values. */
#define QCS_FMI2_INSTANCE_TYPE()                                                                                  \
    typedef struct {                                                                                              \
        Values v;                                                                                                 \
        fmi2CallbackFunctions callbacks;                                                                          \
        char *instance_name;                                                                                      \
        fmi2Boolean logging_on;                                                                                   \
    } Instance;

#endif
