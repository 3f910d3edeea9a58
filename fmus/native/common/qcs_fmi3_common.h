/* What the native FMI 3.0 co-simulation FMUs of this project have in common (the twins through qcs_fmi3_twin.h,
 * and DelayLine): the FMI 2 phases, logger and phase check of qcs_fmi2_common.h (an FMI 3 instance keeps FMI 2
 * callbacks whose logger forwards to logMessage, so that code shared with the FMI 2 wrapper logs the same
 * messages), instantiation (Co-Simulation only), the modes, the step, the FMU state functions on the FMU's own
 * hooks, and every function of an interface or capability these FMUs do not implement (their model descriptions
 * say so): Model Exchange, Scheduled Execution, Event Mode, clocks, Binary variables, derivatives, dependencies,
 * Configuration Mode.
 *
 * Use: #define MODEL "Name", #include "qcs_fmi3_common.h", define Values (with `Phase phase` and `fmi2Real time`)
 * and an Instance holding `Values v` and QCS_FMI3_INSTANCE_FIELDS, then expand QCS_FMI3_INSTANCE_FUNCTIONS,
 * QCS_FMI3_INITIALIZATION_MODE, QCS_FMI3_TERMINATE_AND_RESET, QCS_FMI3_DO_STEP, QCS_FMI3_STATE_FUNCTIONS and
 * QCS_FMI3_NOT_IMPLEMENTED_FUNCTIONS once each, and QCS_FMI3_NO_VARIABLES for each variable type the FMU has
 * none of (QCS_FMI3_NO_OTHER_NUMERIC_VARIABLES: all but Float64 and Int32).
 */
#ifndef QCS_FMI3_COMMON_H
#define QCS_FMI3_COMMON_H

#include <stdbool.h>
#include <stdlib.h>

#include "qcs_fmi2_common.h"
#include "fmi3Functions.h"

/* What an FMI 3 Instance holds besides its Values: qcs_log's FMI 2 callbacks, the FMI 3 environment and logger. */
#define QCS_FMI3_INSTANCE_FIELDS      \
    fmi2CallbackFunctions callbacks;  \
    char *instance_name;              \
    fmi2Boolean logging_on;           \
    fmi3InstanceEnvironment environment; \
    fmi3LogMessageCallback logger;

/* fmi3DoStep's parameters and their names, for an FMU that wraps a header's fmi3DoStep under another name */
#define QCS_TWIN3_DO_STEP_PARAMETERS                                                                          \
    fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,         \
        fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,                      \
        fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime
#define QCS_TWIN3_DO_STEP_ARGUMENTS                                                                           \
    instance, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint,           \
        eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime

/* qcs_log's message to logMessage (static functions, expanded once with the instance functions): FMI 3 passes
 * it as it is (no format), so the '%' escaped for FMI 2 is one; and the refusal of a function this FMU does not
 * implement; the check of a get or set call's nValues. */
#define QCS_FMI3_LOG_FUNCTIONS                                                                                \
    static void qcs3_forward_log(fmi2ComponentEnvironment environment, fmi2String instance_name,             \
                                 fmi2Status status, fmi2String category, fmi2String message, ...) {          \
        (void)instance_name;                                                                                  \
        const Instance *inst = environment;                                                                   \
        if (!inst->logger) return;                                                                            \
        char text[1024];                                                                                      \
        size_t j = 0;                                                                                         \
        for (const char *p = message; *p && j + 1 < sizeof text; p++) {                                       \
            text[j++] = *p;                                                                                   \
            if (p[0] == '%' && p[1] == '%') p++;                                                              \
        }                                                                                                     \
        text[j] = '\0';                                                                                       \
        inst->logger(inst->environment, (fmi3Status)status, category, text);                                  \
    }                                                                                                         \
                                                                                                              \
    static fmi3Status qcs3_not_implemented(fmi3Instance instance, const char *function, const char *why) {  \
        if (instance) log_error((Instance *)instance, MODEL ": %s: %s", function, why);                      \
        return fmi3Error;                                                                                     \
    } \
                                                                                                              \
    /* 1 when a get or set call's nValues is the `held` values its value references name, else 0 (logged) */ \
    static int qcs3_count_matches(Instance *inst, const char *function, size_t n_values, size_t held) {       \
        if (n_values == held) return 1;                                                                       \
        log_error(inst, MODEL ": %s: nValues = %zu, but the value references hold %zu values", function,      \
                  n_values, held);                                                                            \
        return 0;                                                                                             \
    }

/* fmi3GetVersion, fmi3SetDebugLogging, fmi3InstantiateCoSimulation (the instance's FMI 2 callbacks forward to
 * logMessage; the math library found, the instantiation token checked, Event Mode refused; then INIT(inst)),
 * the refused Model Exchange and Scheduled Execution instantiations, fmi3FreeInstance (RELEASE(inst) first); and
 * the math functions of an FMU built without libm (qcs_libm.h). */
#define QCS_FMI3_INSTANCE_FUNCTIONS(GUID, INIT, RELEASE)                                                        \
    QCS_LIBM_FUNCTIONS                                                                                          \
    QCS_FMI3_LOG_FUNCTIONS                                                                                      \
                                                                                                                \
    const char *fmi3GetVersion(void) { return fmi3Version; }                                                   \
                                                                                                                \
    fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,           \
                                   const fmi3String categories[]) {                                             \
        (void)nCategories, (void)categories;                                                                    \
        if (!instance) return fmi3Error;                                                                        \
        ((Instance *)instance)->logging_on = loggingOn;                                                         \
        return fmi3OK;                                                                                          \
    }                                                                                                           \
                                                                                                                \
    fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,           \
                                             fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn, \
                                             fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,         \
                                             const fmi3ValueReference requiredIntermediateVariables[],          \
                                             size_t nRequiredIntermediateVariables,                             \
                                             fmi3InstanceEnvironment instanceEnvironment,                       \
                                             fmi3LogMessageCallback logMessage,                                 \
                                             fmi3IntermediateUpdateCallback intermediateUpdate) {               \
        (void)resourcePath, (void)visible, (void)earlyReturnAllowed, (void)requiredIntermediateVariables;       \
        (void)nRequiredIntermediateVariables, (void)intermediateUpdate;                                         \
        Instance *inst = calloc(1, sizeof(Instance));                                                           \
        if (!inst) return NULL;                                                                                 \
        const char *name = instanceName ? instanceName : "";                                                    \
        inst->instance_name = malloc(strlen(name) + 1);                                                         \
        if (!inst->instance_name) {                                                                             \
            free(inst);                                                                                         \
            return NULL;                                                                                        \
        }                                                                                                       \
        strcpy(inst->instance_name, name);                                                                      \
        inst->callbacks.logger = qcs3_forward_log;                                                              \
        inst->callbacks.allocateMemory = calloc;                                                                \
        inst->callbacks.freeMemory = free;                                                                      \
        inst->callbacks.componentEnvironment = inst;                                                            \
        inst->logging_on = loggingOn;                                                                           \
        inst->environment = instanceEnvironment;                                                                \
        inst->logger = logMessage;                                                                              \
        const char *problem = qcs_libm_unresolved() ? "a math function is neither in libm.so.6 nor in the "     \
                                                      "process: link the FMU with -lm"                          \
                              : !instantiationToken || strcmp(instantiationToken, GUID) != 0                   \
                                  ? "the instantiationToken does not match this binary's " GUID               \
                              : eventModeUsed ? "Event Mode is not implemented (hasEventMode is false)" : NULL; \
        if (problem) {                                                                                          \
            log_error(inst, MODEL ": fmi3InstantiateCoSimulation: %s", problem);                                \
            free(inst->instance_name);                                                                          \
            free(inst);                                                                                         \
            return NULL;                                                                                        \
        }                                                                                                       \
        INIT(inst);                                                                                             \
        return inst;                                                                                            \
    }                                                                                                           \
                                                                                                                \
    fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,          \
                                              fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn, \
                                              fmi3InstanceEnvironment instanceEnvironment,                      \
                                              fmi3LogMessageCallback logMessage) {                              \
        (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;       \
        if (logMessage)                                                                                         \
            logMessage(instanceEnvironment, fmi3Error, "logStatusError", MODEL ": only Co-Simulation is implemented"); \
        return NULL;                                                                                            \
    }                                                                                                           \
                                                                                                                \
    fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,     \
                                                   fmi3String resourcePath, fmi3Boolean visible,                \
                                                   fmi3Boolean loggingOn,                                       \
                                                   fmi3InstanceEnvironment instanceEnvironment,                 \
                                                   fmi3LogMessageCallback logMessage,                           \
                                                   fmi3ClockUpdateCallback clockUpdate,                         \
                                                   fmi3LockPreemptionCallback lockPreemption,                   \
                                                   fmi3UnlockPreemptionCallback unlockPreemption) {             \
        (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;                                        \
        return fmi3InstantiateModelExchange(instanceName, instantiationToken, resourcePath, visible, loggingOn,  \
                                            instanceEnvironment, logMessage);                                   \
    }                                                                                                           \
                                                                                                                \
    void fmi3FreeInstance(fmi3Instance instance) {                                                             \
        Instance *inst = instance;                                                                              \
        if (!inst) return;                                                                                      \
        RELEASE(inst);                                                                                          \
        free(inst->instance_name);                                                                              \
        free(inst);                                                                                             \
    }

/* fmi3EnterInitializationMode (the start time becomes v.time; then ENTERED(inst)) and
 * fmi3ExitInitializationMode (EXIT(inst): 1, or 0 refused, logged), which enters Step Mode, as a co-simulation
 * FMU without Event Mode does. */
#define QCS_FMI3_INITIALIZATION_MODE(ENTERED, EXIT)                                                             \
    fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,               \
                                           fmi3Float64 tolerance, fmi3Float64 startTime,                       \
                                           fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {                \
        (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;                        \
        Instance *inst = instance;                                                                             \
        if (!inst || !phase_allowed(inst, "fmi3EnterInitializationMode", IN(INSTANTIATED))) return fmi3Error;  \
        inst->v.time = startTime;                                                                              \
        inst->v.phase = INITIALIZATION;                                                                        \
        ENTERED(inst);                                                                                         \
        return fmi3OK;                                                                                         \
    }                                                                                                          \
                                                                                                               \
    fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {                                            \
        Instance *inst = instance;                                                                             \
        if (!inst || !phase_allowed(inst, "fmi3ExitInitializationMode", IN(INITIALIZATION))) return fmi3Error; \
        if (!EXIT(inst)) return fmi3Error;                                                                     \
        inst->v.phase = STEPPING;                                                                              \
        return fmi3OK;                                                                                         \
    }

/* EXIT of an FMU with nothing to compute when it leaves Initialization Mode */
#define QCS_FMI3_READY(inst) ((void)(inst), 1)

/* fmi3Terminate, fmi3Reset (RESET(inst) makes the instance as instantiated), and the refusal of
 * fmi3EnterStepMode (a co-simulation FMU without Event Mode enters Step Mode at fmi3ExitInitializationMode). */
#define QCS_FMI3_TERMINATE_AND_RESET(RESET)                                                                     \
    fmi3Status fmi3Terminate(fmi3Instance instance) {                                                          \
        Instance *inst = instance;                                                                              \
        if (!inst || !phase_allowed(inst, "fmi3Terminate", IN(STEPPING) | IN(INITIALIZATION))) return fmi3Error; \
        inst->v.phase = TERMINATED;                                                                             \
        return fmi3OK;                                                                                          \
    }                                                                                                           \
                                                                                                                \
    fmi3Status fmi3Reset(fmi3Instance instance) {                                                              \
        if (!instance) return fmi3Error;                                                                        \
        RESET((Instance *)instance);                                                                            \
        return fmi3OK;                                                                                          \
    }                                                                                                           \
                                                                                                                \
    fmi3Status fmi3EnterStepMode(fmi3Instance instance) {                                                      \
        return qcs3_not_implemented(instance, "fmi3EnterStepMode", "Event Mode is not implemented (hasEventMode " \
                                    "is false): fmi3ExitInitializationMode enters Step Mode");                  \
    }

/* The functions of a type this FMU has no variables of: an empty call is fine, any value reference refused. */
#define QCS_FMI3_NO_VARIABLES(TYPE)                                                                             \
    fmi3Status fmi3Get##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                             fmi3##TYPE values[], size_t n_values) {                                           \
        (void)values, (void)n_values;                                                                          \
        if (!instance) return fmi3Error;                                                                       \
        if (nvr == 0) return fmi3OK;                                                                           \
        log_error((Instance *)instance, MODEL ": fmi3Get" #TYPE ": this FMU has no " #TYPE " variables (value "   \
                  "reference %u)", vr[0]);                                                                     \
        return fmi3Error;                                                                                      \
    }                                                                                                          \
    fmi3Status fmi3Set##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                             const fmi3##TYPE values[], size_t n_values) {                                     \
        (void)values, (void)n_values;                                                                          \
        if (!instance) return fmi3Error;                                                                       \
        if (nvr == 0) return fmi3OK;                                                                           \
        log_error((Instance *)instance, MODEL ": fmi3Set" #TYPE ": this FMU has no " #TYPE " variables (value "   \
                  "reference %u)", vr[0]);                                                                     \
        return fmi3Error;                                                                                      \
    }

/* The numeric types these FMUs have no variables of (Float64 and Int32 are the wrappers'). */
#define QCS_FMI3_NO_OTHER_NUMERIC_VARIABLES() \
    QCS_FMI3_NO_VARIABLES(Float32)            \
    QCS_FMI3_NO_VARIABLES(Int8)               \
    QCS_FMI3_NO_VARIABLES(UInt8)              \
    QCS_FMI3_NO_VARIABLES(Int16)              \
    QCS_FMI3_NO_VARIABLES(UInt16)             \
    QCS_FMI3_NO_VARIABLES(UInt32)             \
    QCS_FMI3_NO_VARIABLES(Int64)              \
    QCS_FMI3_NO_VARIABLES(UInt64)

/* fmi3DoStep of an FMU that steps synchronously, never early, without events: STEP(inst, t, h) takes the step
 * (1), or refuses it (0, logged); the lastSuccessfulTime is v.time, the communication point after the last step. */
#define QCS_FMI3_DO_STEP(STEP)                                                                                  \
    fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,                       \
                          fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,     \
                          fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,                  \
                          fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime) {                         \
        (void)noSetFMUStatePriorToCurrentPoint;                                                                \
        Instance *inst = instance;                                                                             \
        if (!inst || !phase_allowed(inst, "fmi3DoStep", IN(STEPPING))) return fmi3Error;                       \
        if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;                                             \
        if (terminateSimulation) *terminateSimulation = fmi3False;                                             \
        if (earlyReturn) *earlyReturn = fmi3False;                                                             \
        const int ok = STEP(inst, currentCommunicationPoint, communicationStepSize);                          \
        if (lastSuccessfulTime) *lastSuccessfulTime = inst->v.time;                                            \
        return ok ? fmi3OK : fmi3Error;                                                                        \
    }

/* The FMU state functions on the FMU's own, which return 1 or 0 (the refusal logged): GET(inst, void **state)
 * (into *state, allocated when NULL), SET(inst, const void *state, function), FREE(inst, void **state) (then
 * NULL), SIZE(const void *state) (its serialized bytes), SERIALIZE(inst, const void *state, uint8_t *bytes,
 * size_t size, function), DESERIALIZE(inst, const uint8_t *bytes, size_t size, void **state, function). */
#define QCS_FMI3_STATE_FUNCTIONS(GET, SET, FREE, SIZE, SERIALIZE, DESERIALIZE)                                  \
    fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {                               \
        return instance && FMUState && GET(instance, FMUState) ? fmi3OK : fmi3Error;                           \
    }                                                                                                          \
    fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {                                \
        return instance && SET(instance, FMUState, "fmi3SetFMUState") ? fmi3OK : fmi3Error;                    \
    }                                                                                                          \
    fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {                              \
        if (!instance || !FMUState) return fmi3Error;                                                          \
        FREE(instance, FMUState);                                                                              \
        return fmi3OK;                                                                                         \
    }                                                                                                          \
    fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {       \
        if (!instance || !FMUState || !size) return fmi3Error;                                                 \
        *size = SIZE(FMUState);                                                                                \
        return fmi3OK;                                                                                         \
    }                                                                                                          \
    fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[], \
                                     size_t size) {                                                            \
        return instance && FMUState && SERIALIZE(instance, FMUState, serializedState, size,                    \
                                                 "fmi3SerializeFMUState") ? fmi3OK : fmi3Error;                \
    }                                                                                                          \
    fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,   \
                                       fmi3FMUState *FMUState) {                                               \
        return instance && FMUState && DESERIALIZE(instance, serializedState, size, FMUState,                  \
                                                   "fmi3DeserializeFMUState") ? fmi3OK : fmi3Error;            \
    }

/* A function of an interface or capability this FMU does not implement: refused, naming why. */
#define QCS_FMI3_NOT_IMPLEMENTED(NAME, WHY, PARAMETERS, ...)                                                   \
    fmi3Status NAME PARAMETERS {                                                                             \
        __VA_ARGS__;                                                                                         \
        return qcs3_not_implemented(instance, #NAME, WHY);                                                   \
    }

#define QCS_FMI3_NO_ME "only Co-Simulation is implemented"

/* Everything these FMUs do not implement (their model descriptions declare none of it). */
#define QCS_FMI3_NOT_IMPLEMENTED_FUNCTIONS()                                                                    \
    fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                             size_t valueSizes[], fmi3Binary values[], size_t nValues) {                       \
        (void)vr, (void)valueSizes, (void)values, (void)nValues;                                               \
        return nvr == 0 && instance ? fmi3OK : qcs3_not_implemented(instance, "fmi3GetBinary", "no Binary variables"); \
    }                                                                                                          \
    fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                             const size_t valueSizes[], const fmi3Binary values[], size_t nValues) {           \
        (void)vr, (void)valueSizes, (void)values, (void)nValues;                                               \
        return nvr == 0 && instance ? fmi3OK : qcs3_not_implemented(instance, "fmi3SetBinary", "no Binary variables"); \
    }                                                                                                          \
    fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                 \
                            fmi3Clock values[]) {                                                              \
        (void)vr, (void)values;                                                                                \
        return nvr == 0 && instance ? fmi3OK : qcs3_not_implemented(instance, "fmi3GetClock", "no clocks");    \
    }                                                                                                          \
    fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                 \
                            const fmi3Clock values[]) {                                                        \
        (void)vr, (void)values;                                                                                \
        return nvr == 0 && instance ? fmi3OK : qcs3_not_implemented(instance, "fmi3SetClock", "no clocks");    \
    }                                                                                                          \
    fmi3Status fmi3EnterEventMode(fmi3Instance instance) {                                                    \
        return qcs3_not_implemented(instance, "fmi3EnterEventMode", "Event Mode is not implemented "           \
                                    "(hasEventMode is false)");                                                \
    }                                                                                                          \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetNumberOfVariableDependencies, "no variable dependencies are provided",   \
                             (fmi3Instance instance, fmi3ValueReference valueReference, size_t *nDependencies), \
                             (void)valueReference, (void)nDependencies)                                        \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetVariableDependencies, "no variable dependencies are provided",           \
                             (fmi3Instance instance, fmi3ValueReference dependent,                             \
                              size_t elementIndicesOfDependent[], fmi3ValueReference independents[],           \
                              size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],     \
                              size_t nDependencies),                                                           \
                             (void)dependent, (void)elementIndicesOfDependent, (void)independents,             \
                             (void)elementIndicesOfIndependents, (void)dependencyKinds, (void)nDependencies)   \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetDirectionalDerivative, "no directional derivatives",                     \
                             (fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,    \
                              const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],     \
                              size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity),                   \
                             (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed,         \
                             (void)nSeed, (void)sensitivity, (void)nSensitivity)                               \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetAdjointDerivative, "no adjoint derivatives",                             \
                             (fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,    \
                              const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],     \
                              size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity),                   \
                             (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed,         \
                             (void)nSeed, (void)sensitivity, (void)nSensitivity)                               \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3EnterConfigurationMode, "no structural parameters", (fmi3Instance instance),  \
                             (void)0)                                                                          \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3ExitConfigurationMode, "no structural parameters", (fmi3Instance instance),   \
                             (void)0)                                                                          \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetIntervalDecimal, "no clocks",                                            \
                             (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                              fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]),                    \
                             (void)vr, (void)nvr, (void)intervals, (void)qualifiers)                           \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetIntervalFraction, "no clocks",                                           \
                             (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                              fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]), \
                             (void)vr, (void)nvr, (void)counters, (void)resolutions, (void)qualifiers)         \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetShiftDecimal, "no clocks",                                               \
                             (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                              fmi3Float64 shifts[]),                                                           \
                             (void)vr, (void)nvr, (void)shifts)                                                \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetShiftFraction, "no clocks",                                              \
                             (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                              fmi3UInt64 counters[], fmi3UInt64 resolutions[]),                                \
                             (void)vr, (void)nvr, (void)counters, (void)resolutions)                           \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3SetIntervalDecimal, "no clocks",                                            \
                             (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                              const fmi3Float64 intervals[]),                                                  \
                             (void)vr, (void)nvr, (void)intervals)                                             \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3SetIntervalFraction, "no clocks",                                           \
                             (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                              const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]),                    \
                             (void)vr, (void)nvr, (void)counters, (void)resolutions)                           \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3SetShiftDecimal, "no clocks",                                               \
                             (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                              const fmi3Float64 shifts[]),                                                     \
                             (void)vr, (void)nvr, (void)shifts)                                                \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3SetShiftFraction, "no clocks",                                              \
                             (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                              const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]),                    \
                             (void)vr, (void)nvr, (void)counters, (void)resolutions)                           \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3EvaluateDiscreteStates, "no Event Mode", (fmi3Instance instance), (void)0)    \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3UpdateDiscreteStates, "no Event Mode",                                      \
                             (fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,                    \
                              fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged, \
                              fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined, \
                              fmi3Float64 *nextEventTime),                                                     \
                             (void)discreteStatesNeedUpdate, (void)terminateSimulation,                        \
                             (void)nominalsOfContinuousStatesChanged, (void)valuesOfContinuousStatesChanged,   \
                             (void)nextEventTimeDefined, (void)nextEventTime)                                  \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetOutputDerivatives, "no output derivatives (maxOutputDerivativeOrder is 0)", \
                             (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,                \
                              const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues),                 \
                             (void)vr, (void)nvr, (void)orders, (void)values, (void)nValues)                   \
    /* Model Exchange and Scheduled Execution (their instantiation already refused) */                         \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3ActivateModelPartition, QCS_FMI3_NO_ME,                                     \
                             (fmi3Instance instance, fmi3ValueReference clockReference,                        \
                              fmi3Float64 activationTime),                                                     \
                             (void)clockReference, (void)activationTime)                                       \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3EnterContinuousTimeMode, QCS_FMI3_NO_ME, (fmi3Instance instance), (void)0)    \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3CompletedIntegratorStep, QCS_FMI3_NO_ME,                                    \
                             (fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,             \
                              fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation),                  \
                             (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode,                     \
                             (void)terminateSimulation)                                                        \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3SetTime, QCS_FMI3_NO_ME, (fmi3Instance instance, fmi3Float64 time), (void)time) \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3SetContinuousStates, QCS_FMI3_NO_ME,                                        \
                             (fmi3Instance instance, const fmi3Float64 continuousStates[],                     \
                              size_t nContinuousStates),                                                       \
                             (void)continuousStates, (void)nContinuousStates)                                  \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetContinuousStateDerivatives, QCS_FMI3_NO_ME,                              \
                             (fmi3Instance instance, fmi3Float64 derivatives[], size_t nContinuousStates),     \
                             (void)derivatives, (void)nContinuousStates)                                       \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetEventIndicators, QCS_FMI3_NO_ME,                                         \
                             (fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators),  \
                             (void)eventIndicators, (void)nEventIndicators)                                    \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetContinuousStates, QCS_FMI3_NO_ME,                                        \
                             (fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates), \
                             (void)continuousStates, (void)nContinuousStates)                                  \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetNominalsOfContinuousStates, QCS_FMI3_NO_ME,                              \
                             (fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates),        \
                             (void)nominals, (void)nContinuousStates)                                          \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetNumberOfEventIndicators, QCS_FMI3_NO_ME,                                 \
                             (fmi3Instance instance, size_t *nEventIndicators), (void)nEventIndicators)        \
    QCS_FMI3_NOT_IMPLEMENTED(fmi3GetNumberOfContinuousStates, QCS_FMI3_NO_ME,                                \
                             (fmi3Instance instance, size_t *nContinuousStates), (void)nContinuousStates)

#endif
