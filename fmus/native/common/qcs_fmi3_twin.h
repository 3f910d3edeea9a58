/* The FMI 3.0 co-simulation side of a native twin, on the TwinVariable table and the model hooks of
 * qcs_fmi2_twin.h (see there): the same variables, the same parameter checks and messages, the same model
 * source; a TwinVariable with rows (and cols) is one FMI 3 array variable (value reference vr, its elements in
 * row-major order), its Real type Float64, its Integer type Int32.
 *
 * Use as qcs_fmi2_twin.h: #define MODEL, TWIN_GUID (the instantiation token), N_VR, TWIN_STATE_MAGIC; include
 * this header; define Values; #define TWIN3_DEFINE_FUNCTIONS (and TWIN_NO_TUNABLE_PARAMETERS or
 * TWIN_STEP_CAN_FAIL as there) and include this header again; then define the table and the hooks. The
 * differences from FMI 2: a get or set names whole variables (nValues is the sum of their sizes); the FMU
 * state is the same Values behind the same header; a tunable parameter set in Step Mode is checked and retuned as
 * in FMI 2 (a refusal keeps the previous values). Model Exchange and Scheduled Execution are not implemented, and
 * only Float64, Int32, Boolean and String variables exist.
 */
#ifndef QCS_FMI3_TWIN_H
#define QCS_FMI3_TWIN_H

#include <stdbool.h>

#include "qcs_fmi2_twin.h" /* the table, the values, the parameter checks (the FMI 2 part stays unexpanded) */
#include "fmi3Functions.h"

/* fmi3DoStep's parameters and their names, for a twin that wraps the header's fmi3DoStep under another name
 * (its own fmi3DoStep calls it: wind, predictor, ibvs_controller) */
#define QCS_TWIN3_DO_STEP_PARAMETERS                                                                          \
    fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,         \
        fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,                      \
        fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime
#define QCS_TWIN3_DO_STEP_ARGUMENTS                                                                           \
    instance, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint,           \
        eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime

#endif /* QCS_FMI3_TWIN_H */

#if defined(TWIN3_DEFINE_FUNCTIONS) && !defined(QCS_FMI3_TWIN_FUNCTIONS)
#define QCS_FMI3_TWIN_FUNCTIONS

/* The instance: qcs_log's FMI 2 callbacks (their logger forwards to logMessage, so that the hooks log as in
 * FMI 2), the FMI 3 environment and logger, and the access bits of the value references. */
typedef struct {
    QCS_TWIN_INSTANCE_FIELDS
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback logger;
} Instance;

#include "qcs_fmi2_twin.h" /* the hooks' declarations and the rules both FMI versions share */

/* qcs_log's message to logMessage: FMI 3 passes it as it is (no format), so the '%' escaped for FMI 2 is one. */
static void twin3_forward_log(fmi2ComponentEnvironment environment, fmi2String instance_name, fmi2Status status,
                              fmi2String category, fmi2String message, ...) {
    (void)instance_name;
    const Instance *inst = environment;
    if (!inst->logger) return;
    char text[1024];
    size_t j = 0;
    for (const char *p = message; *p && j + 1 < sizeof text; p++) {
        text[j++] = *p;
        if (p[0] == '%' && p[1] == '%') p++;
    }
    text[j] = '\0';
    inst->logger(inst->environment, (fmi3Status)status, category, text);
}

/* The independent variable FMI 3 wants declared, at the value reference after the table's (read-only). */
static const TwinVariable TWIN3_TIME = {"time", N_VR, 0, 0, TWIN_REAL, TWIN_OUTPUT, 0, 0, 0, 0, 0.0, 0.0, NULL};

/* The table entry whose (array) variable has value reference vr (or the time), or NULL. */
static const TwinVariable *twin3_variable(fmi3ValueReference vr) {
    if (vr == (fmi3ValueReference)N_VR) return &TWIN3_TIME;
    int element = 0;
    const TwinVariable *var = twin_variable(vr, &element);
    return var && element == 0 ? var : NULL;
}

/* The access of an FMI 3 get or set: every value reference a variable of `type` the call may touch, their
 * values nValues in all; else 0 and the refusal logged (nothing is changed). */
static int twin3_check_access(Instance *inst, const char *function, TwinType type, const fmi3ValueReference vr[],
                              size_t nvr, size_t n_values, int setting, uint64_t *changed) {
    size_t count;
    const TwinVariable *table = twin_variables(&count);
    size_t total = 0;
    for (size_t j = 0; j < nvr; j++) {
        const TwinVariable *var = twin3_variable(vr[j]);
        if (!var) {
            log_error(inst, MODEL ": %s: value reference %u is not a variable of this FMU", function, vr[j]);
            return 0;
        }
        if (var->type != type) {
            log_error(inst, MODEL ": %s: %s (value reference %u) is not of type %s", function, var->name, vr[j],
                      type == TWIN_REAL ? "Float64" : type == TWIN_INTEGER ? "Int32" : TWIN_TYPE_NAMES[type]);
            return 0;
        }
        total += (size_t)TWIN_ELEMENTS(var);
        if (!setting) continue;
        if (var->causality == TWIN_OUTPUT) {
            log_error(inst, MODEL ": %s: %s (value reference %u) cannot be set (an output or a constant)", function,
                      var->name, vr[j]);
            return 0;
        }
        if (var->causality == TWIN_PARAMETER && inst->v.phase >= STEPPING) {
            if (!var->tunable) {
                log_error(inst, MODEL ": %s: %s (value reference %u) is a fixed parameter: it can only be set before "
                          "fmi3ExitInitializationMode", function, var->name, vr[j]);
                return 0;
            }
            *changed |= (uint64_t)1 << (var - table); /* retuned after the set (twin3_retune_or_restore) */
        }
    }
    if (total != n_values) {
        log_error(inst, MODEL ": %s: nValues = %zu, but the value references hold %zu values", function, n_values,
                  total);
        return 0;
    }
    return 1;
}

/* After a set in Step Mode that changed tunable parameters: the FMI 2 side's rule (qcs_fmi2_twin.h's
 * twin_retune_or_restore, which is compiled with the FMI 2 functions only): the changed parameters checked
 * sorted by name, then the model's retune; a refusal restores the Values `before` the set. */
static int twin3_retune_or_restore(Instance *inst, const Values *before, uint64_t changed, const char *function) {
    char error[768];
    size_t count;
    const TwinVariable *table = twin_variables(&count);
    int ok = 1;
    for (uint64_t left = changed; ok && left;) {
        size_t first = 64;
        for (size_t i = 0; i < count; i++)
            if ((left >> i) & 1u && (first == 64 || strcmp(table[i].name, table[first].name) < 0)) first = i;
        left &= ~((uint64_t)1 << first);
        ok = twin_check_parameter(&inst->v.t, &table[first], error, sizeof error);
    }
    if (ok) ok = twin_retune(inst, changed, error, sizeof error);
    if (!ok) {
        inst->v = *before;
        log_error(inst, MODEL ": %s (%s in Step Mode; the previous value is kept)", twin_one_line(error), function);
        return 0;
    }
    twin_log_warnings(inst);
    return 1;
}

/* The get and set functions of one type on the TwinValues array of its storage. */
#define QCS_TWIN3_GET_SET(TYPE, CODE, ASSIGN_GET, ASSIGN_SET, GET_TIME)                                        \
    fmi3Status fmi3Get##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,              \
                             fmi3##TYPE values[], size_t n_values) {                                         \
        Instance *inst = instance;                                                                           \
        if (!inst || !phase_allowed(inst, "fmi3Get" #TYPE, ANY_PHASE)) return fmi3Error;                     \
        TwinValues *t = &inst->v.t;                                                                          \
        if (!twin3_check_access(inst, "fmi3Get" #TYPE, CODE, vr, nvr, n_values, 0, NULL)) return fmi3Error;   \
        if (inst->v.phase == INITIALIZATION && t->outputs_stale && !twin_initialize_outputs(inst, t))        \
            return fmi3Error;                                                                                \
        size_t k = 0;                                                                                        \
        for (size_t j = 0; j < nvr; j++) {                                                                   \
            const TwinVariable *var = twin3_variable(vr[j]);                                                 \
            if (var == &TWIN3_TIME) {                                                                        \
                GET_TIME;                                                                                    \
                continue;                                                                                    \
            }                                                                                                \
            for (int e = 0; e < TWIN_ELEMENTS(var); e++, k++) ASSIGN_GET;                                    \
        }                                                                                                    \
        return fmi3OK;                                                                                       \
    }                                                                                                        \
                                                                                                             \
    fmi3Status fmi3Set##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,              \
                             const fmi3##TYPE values[], size_t n_values) {                                   \
        Instance *inst = instance;                                                                           \
        if (!inst || !phase_allowed(inst, "fmi3Set" #TYPE, BEFORE_STEPPING | IN(STEPPING))) return fmi3Error; \
        TwinValues *t = &inst->v.t;                                                                          \
        uint64_t changed = 0;                                                                                \
        if (!twin3_check_access(inst, "fmi3Set" #TYPE, CODE, vr, nvr, n_values, 1, &changed))                \
            return fmi3Error;                                                                                \
        if (CODE == TWIN_STRING)                                                                             \
            for (size_t k = 0; k < n_values; k++)                                                            \
                if (!values[k] || strlen((const char *)(uintptr_t)values[k]) > TWIN_MAX_STRING) {            \
                    log_error(inst, MODEL ": fmi3SetString: value %zu: %s", k,                               \
                              values[k] ? "a string of more than 63 bytes" : "a null pointer");              \
                    return fmi3Error;                                                                        \
                }                                                                                            \
        Values *before = NULL;                                                                               \
        if (changed) {                                                                                       \
            before = malloc(sizeof(Values));                                                                 \
            if (!before) return fmi3Error;                                                                   \
            *before = inst->v;                                                                               \
        }                                                                                                    \
        size_t k = 0;                                                                                        \
        for (size_t j = 0; j < nvr; j++) {                                                                   \
            const TwinVariable *var = twin3_variable(vr[j]);                                                 \
            for (int e = 0; e < TWIN_ELEMENTS(var); e++, k++) ASSIGN_SET;                                    \
        }                                                                                                    \
        t->outputs_stale = 1;                                                                                \
        fmi3Status status = fmi3OK;                                                                          \
        if (changed) {                                                                                       \
            if (!twin3_retune_or_restore(inst, before, changed, "fmi3Set" #TYPE)) status = fmi3Error;         \
            free(before);                                                                                    \
        }                                                                                                    \
        return status;                                                                                       \
    }

/* The functions of a type this twin has no variables of: an empty call is fine, any value reference refused. */
#define QCS_TWIN3_NO_VARIABLES(TYPE, CONST)                                                                   \
    fmi3Status fmi3Get##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,              \
                             fmi3##TYPE values[], size_t n_values) {                                         \
        (void)values, (void)n_values;                                                                        \
        if (!instance) return fmi3Error;                                                                     \
        if (nvr == 0) return fmi3OK;                                                                         \
        log_error((Instance *)instance, MODEL ": fmi3Get" #TYPE ": this FMU has no " #TYPE " variables (value " \
                  "reference %u)", vr[0]);                                                                   \
        return fmi3Error;                                                                                    \
    }                                                                                                        \
    fmi3Status fmi3Set##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,              \
                             CONST fmi3##TYPE values[], size_t n_values) {                                   \
        (void)values, (void)n_values;                                                                        \
        if (!instance) return fmi3Error;                                                                     \
        if (nvr == 0) return fmi3OK;                                                                         \
        log_error((Instance *)instance, MODEL ": fmi3Set" #TYPE ": this FMU has no " #TYPE " variables (value " \
                  "reference %u)", vr[0]);                                                                   \
        return fmi3Error;                                                                                    \
    }

/* A function of an interface or capability this FMU does not implement (its model description says so). */
static fmi3Status twin3_not_implemented(fmi3Instance instance, const char *function, const char *why) {
    if (instance) log_error((Instance *)instance, MODEL ": %s: %s", function, why);
    return fmi3Error;
}

static void twin3_init_instance(Instance *inst) {
    memset(&inst->v, 0, sizeof inst->v);
    twin_defaults(&inst->v.t);
    twin_build_access(inst);
    inst->v.t.outputs_stale = 1;
    inst->v.phase = INSTANTIATED;
}

QCS_LIBM_FUNCTIONS

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    (void)nCategories, (void)categories;
    if (!instance) return fmi3Error;
    ((Instance *)instance)->logging_on = loggingOn;
    return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)resourcePath, (void)visible, (void)earlyReturnAllowed, (void)requiredIntermediateVariables;
    (void)nRequiredIntermediateVariables, (void)intermediateUpdate;
    Instance *inst = calloc(1, sizeof(Instance));
    if (!inst) return NULL;
    const char *name = instanceName ? instanceName : "";
    inst->instance_name = malloc(strlen(name) + 1);
    if (!inst->instance_name) {
        free(inst);
        return NULL;
    }
    strcpy(inst->instance_name, name);
    inst->callbacks.logger = twin3_forward_log;
    inst->callbacks.allocateMemory = calloc;
    inst->callbacks.freeMemory = free;
    inst->callbacks.componentEnvironment = inst;
    inst->logging_on = loggingOn;
    inst->environment = instanceEnvironment;
    inst->logger = logMessage;
    const char *problem = qcs_libm_unresolved() ? "a math function is neither in libm.so.6 nor in the process: "
                                                  "link the FMU with -lm"
                          : !instantiationToken || strcmp(instantiationToken, TWIN_GUID) != 0
                              ? "the instantiationToken does not match this binary's " TWIN_GUID
                          : eventModeUsed ? "Event Mode is not implemented (hasEventMode is false)" : NULL;
    if (problem) {
        log_error(inst, MODEL ": fmi3InstantiateCoSimulation: %s", problem);
        free(inst->instance_name);
        free(inst);
        return NULL;
    }
    twin3_init_instance(inst);
    return inst;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError", MODEL ": only Co-Simulation is implemented");
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage,
                                               fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    return fmi3InstantiateModelExchange(instanceName, instantiationToken, resourcePath, visible, loggingOn,
                                        instanceEnvironment, logMessage);
}

void fmi3FreeInstance(fmi3Instance instance) {
    Instance *inst = instance;
    if (!inst) return;
    free(inst->instance_name);
    free(inst);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3EnterInitializationMode", IN(INSTANTIATED))) return fmi3Error;
    inst->v.time = startTime;
    inst->v.phase = INITIALIZATION;
    inst->v.t.outputs_stale = 1;
    return fmi3OK;
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3ExitInitializationMode", IN(INITIALIZATION))) return fmi3Error;
    if (inst->v.t.outputs_stale && !twin_initialize_outputs(inst, &inst->v.t)) return fmi3Error;
    twin_log_warnings(inst);
    inst->v.phase = STEPPING; /* a co-simulation FMU without Event Mode enters Step Mode here */
    return fmi3OK;
}

fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    return twin3_not_implemented(instance, "fmi3EnterStepMode", "Event Mode is not implemented (hasEventMode is "
                                 "false): fmi3ExitInitializationMode enters Step Mode");
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    return twin3_not_implemented(instance, "fmi3EnterEventMode", "Event Mode is not implemented (hasEventMode is "
                                 "false)");
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3Terminate", IN(STEPPING) | IN(INITIALIZATION))) return fmi3Error;
    inst->v.phase = TERMINATED;
    return fmi3OK;
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    Instance *inst = instance;
    if (!inst) return fmi3Error;
    twin3_init_instance(inst);
    return fmi3OK;
}

/* (only a Float64 get can name the time: it is of that type and cannot be set) */
QCS_TWIN3_GET_SET(Float64, TWIN_REAL, values[k] = t->reals[var->vr + e], t->reals[var->vr + e] = values[k],
                  values[k++] = inst->v.time)
QCS_TWIN3_GET_SET(Int32, TWIN_INTEGER, values[k] = t->ints[var->vr + e], t->ints[var->vr + e] = values[k], (void)0)
QCS_TWIN3_GET_SET(Boolean, TWIN_BOOLEAN, values[k] = t->bools[var->vr + e] != fmi2False,
                  t->bools[var->vr + e] = values[k] ? fmi2True : fmi2False, (void)0)
QCS_TWIN3_GET_SET(String, TWIN_STRING, values[k] = t->strings[var->vr + e], strcpy(t->strings[var->vr + e], values[k]),
                  (void)0)
QCS_TWIN3_NO_VARIABLES(Float32, const)
QCS_TWIN3_NO_VARIABLES(Int8, const)
QCS_TWIN3_NO_VARIABLES(UInt8, const)
QCS_TWIN3_NO_VARIABLES(Int16, const)
QCS_TWIN3_NO_VARIABLES(UInt16, const)
QCS_TWIN3_NO_VARIABLES(UInt32, const)
QCS_TWIN3_NO_VARIABLES(Int64, const)
QCS_TWIN3_NO_VARIABLES(UInt64, const)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues) {
    (void)vr, (void)valueSizes, (void)values, (void)nValues;
    return nvr == 0 && instance ? fmi3OK : twin3_not_implemented(instance, "fmi3GetBinary", "no Binary variables");
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    (void)vr, (void)valueSizes, (void)values, (void)nValues;
    return nvr == 0 && instance ? fmi3OK : twin3_not_implemented(instance, "fmi3SetBinary", "no Binary variables");
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[]) {
    (void)vr, (void)values;
    return nvr == 0 && instance ? fmi3OK : twin3_not_implemented(instance, "fmi3GetClock", "no clocks");
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[]) {
    (void)vr, (void)values;
    return nvr == 0 && instance ? fmi3OK : twin3_not_implemented(instance, "fmi3SetClock", "no clocks");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3DoStep", IN(STEPPING))) return fmi3Error;
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    const int ok = twin_do_step(inst, currentCommunicationPoint, communicationStepSize);
    if (ok) inst->v.time = currentCommunicationPoint + communicationStepSize;
    if (lastSuccessfulTime) *lastSuccessfulTime = inst->v.time;
    return ok ? fmi3OK : fmi3Error;
}

/* The FMU state: the Values, serialized behind the header FMI 2 writes. */
typedef struct { uint32_t magic, values_size; } Twin3StateHeader;

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    Instance *inst = instance;
    if (!inst || !FMUState) return fmi3Error;
    Values *state = *FMUState ? *FMUState : malloc(sizeof(Values));
    if (!state) return twin3_not_implemented(instance, "fmi3GetFMUState", "cannot allocate an FMU state");
    *state = inst->v;
    *FMUState = state;
    return fmi3OK;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    Instance *inst = instance;
    if (!inst || !FMUState) return twin3_not_implemented(instance, "fmi3SetFMUState", "a null state");
    inst->v = *(const Values *)FMUState;
    return fmi3OK;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState) {
    if (!instance || !FMUState) return fmi3Error;
    free(*FMUState);
    *FMUState = NULL;
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size) {
    if (!instance || !FMUState || !size) return fmi3Error;
    *size = sizeof(Twin3StateHeader) + sizeof(Values);
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    Instance *inst = instance;
    if (!inst || !FMUState) return fmi3Error;
    if (size < sizeof(Twin3StateHeader) + sizeof(Values)) {
        log_error(inst, MODEL ": fmi3SerializeFMUState: %zu bytes given, the state needs %zu", size,
                  sizeof(Twin3StateHeader) + sizeof(Values));
        return fmi3Error;
    }
    const Twin3StateHeader header = {TWIN_STATE_MAGIC, (uint32_t)sizeof(Values)};
    memcpy(serializedState, &header, sizeof header);
    memcpy(serializedState + sizeof header, FMUState, sizeof(Values));
    return fmi3OK;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState) {
    Instance *inst = instance;
    if (!inst || !FMUState) return fmi3Error;
    Twin3StateHeader header;
    Values *v = NULL;
    int valid = size == sizeof header + sizeof(Values);
    if (valid) {
        memcpy(&header, serializedState, sizeof header);
        v = malloc(sizeof(Values));
        if (!v) return fmi3Error;
        memcpy(v, serializedState + sizeof header, sizeof(Values));
        valid = header.magic == TWIN_STATE_MAGIC && header.values_size == sizeof(Values) &&
                (unsigned)v->phase <= TERMINATED && twin_state_valid(v);
        for (int i = 0; valid && i < N_VR; i++) valid = memchr(v->t.strings[i], '\0', sizeof v->t.strings[i]) != NULL;
    }
    if (!valid) {
        free(v);
        log_error(inst, MODEL ": fmi3DeserializeFMUState: %zu bytes are not a state of this binary (it writes %zu)",
                  size, sizeof(Twin3StateHeader) + sizeof(Values));
        return fmi3Error;
    }
    if (*FMUState) {
        *(Values *)*FMUState = *v;
        free(v);
    } else {
        *FMUState = v;
    }
    return fmi3OK;
}

/* ------------------------------------------------------------------------- what a twin does not provide */
#define QCS_TWIN3_NOT_IMPLEMENTED(NAME, WHY, PARAMETERS, ...)                                                   \
    fmi3Status NAME PARAMETERS {                                                                             \
        __VA_ARGS__;                                                                                         \
        return twin3_not_implemented(instance, #NAME, WHY);                                                  \
    }

QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetNumberOfVariableDependencies, "no variable dependencies are provided",
                          (fmi3Instance instance, fmi3ValueReference valueReference, size_t *nDependencies),
                          (void)valueReference, (void)nDependencies)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetVariableDependencies, "no variable dependencies are provided",
                          (fmi3Instance instance, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
                           fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
                           fmi3DependencyKind dependencyKinds[], size_t nDependencies),
                          (void)dependent, (void)elementIndicesOfDependent, (void)independents,
                          (void)elementIndicesOfIndependents, (void)dependencyKinds, (void)nDependencies)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetDirectionalDerivative, "no directional derivatives",
                          (fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                           const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                           fmi3Float64 sensitivity[], size_t nSensitivity),
                          (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed,
                          (void)sensitivity, (void)nSensitivity)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetAdjointDerivative, "no adjoint derivatives",
                          (fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                           const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
                           fmi3Float64 sensitivity[], size_t nSensitivity),
                          (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed,
                          (void)sensitivity, (void)nSensitivity)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3EnterConfigurationMode, "no structural parameters", (fmi3Instance instance), (void)0)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3ExitConfigurationMode, "no structural parameters", (fmi3Instance instance), (void)0)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetIntervalDecimal, "no clocks",
                          (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 intervals[],
                           fmi3IntervalQualifier qualifiers[]),
                          (void)vr, (void)nvr, (void)intervals, (void)qualifiers)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetIntervalFraction, "no clocks",
                          (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
                           fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[]),
                          (void)vr, (void)nvr, (void)counters, (void)resolutions, (void)qualifiers)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetShiftDecimal, "no clocks",
                          (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 shifts[]),
                          (void)vr, (void)nvr, (void)shifts)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetShiftFraction, "no clocks",
                          (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
                           fmi3UInt64 resolutions[]),
                          (void)vr, (void)nvr, (void)counters, (void)resolutions)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3SetIntervalDecimal, "no clocks",
                          (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                           const fmi3Float64 intervals[]),
                          (void)vr, (void)nvr, (void)intervals)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3SetIntervalFraction, "no clocks",
                          (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                           const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]),
                          (void)vr, (void)nvr, (void)counters, (void)resolutions)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3SetShiftDecimal, "no clocks",
                          (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                           const fmi3Float64 shifts[]),
                          (void)vr, (void)nvr, (void)shifts)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3SetShiftFraction, "no clocks",
                          (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                           const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]),
                          (void)vr, (void)nvr, (void)counters, (void)resolutions)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3EvaluateDiscreteStates, "no Event Mode", (fmi3Instance instance), (void)0)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3UpdateDiscreteStates, "no Event Mode",
                          (fmi3Instance instance, fmi3Boolean *discreteStatesNeedUpdate,
                           fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsOfContinuousStatesChanged,
                           fmi3Boolean *valuesOfContinuousStatesChanged, fmi3Boolean *nextEventTimeDefined,
                           fmi3Float64 *nextEventTime),
                          (void)discreteStatesNeedUpdate, (void)terminateSimulation,
                          (void)nominalsOfContinuousStatesChanged, (void)valuesOfContinuousStatesChanged,
                          (void)nextEventTimeDefined, (void)nextEventTime)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetOutputDerivatives, "no output derivatives (maxOutputDerivativeOrder is 0)",
                          (fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 orders[],
                           fmi3Float64 values[], size_t nValues),
                          (void)vr, (void)nvr, (void)orders, (void)values, (void)nValues)

/* Model Exchange and Scheduled Execution (their instantiation already refused) */
#define QCS_TWIN3_NO_ME "only Co-Simulation is implemented"
QCS_TWIN3_NOT_IMPLEMENTED(fmi3ActivateModelPartition, QCS_TWIN3_NO_ME,
                          (fmi3Instance instance, fmi3ValueReference clockReference, fmi3Float64 activationTime),
                          (void)clockReference, (void)activationTime)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3EnterContinuousTimeMode, QCS_TWIN3_NO_ME, (fmi3Instance instance), (void)0)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3CompletedIntegratorStep, QCS_TWIN3_NO_ME,
                          (fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                           fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation),
                          (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3SetTime, QCS_TWIN3_NO_ME, (fmi3Instance instance, fmi3Float64 time), (void)time)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3SetContinuousStates, QCS_TWIN3_NO_ME,
                          (fmi3Instance instance, const fmi3Float64 continuousStates[], size_t nContinuousStates),
                          (void)continuousStates, (void)nContinuousStates)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetContinuousStateDerivatives, QCS_TWIN3_NO_ME,
                          (fmi3Instance instance, fmi3Float64 derivatives[], size_t nContinuousStates),
                          (void)derivatives, (void)nContinuousStates)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetEventIndicators, QCS_TWIN3_NO_ME,
                          (fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators),
                          (void)eventIndicators, (void)nEventIndicators)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetContinuousStates, QCS_TWIN3_NO_ME,
                          (fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates),
                          (void)continuousStates, (void)nContinuousStates)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetNominalsOfContinuousStates, QCS_TWIN3_NO_ME,
                          (fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates),
                          (void)nominals, (void)nContinuousStates)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetNumberOfEventIndicators, QCS_TWIN3_NO_ME,
                          (fmi3Instance instance, size_t *nEventIndicators), (void)nEventIndicators)
QCS_TWIN3_NOT_IMPLEMENTED(fmi3GetNumberOfContinuousStates, QCS_TWIN3_NO_ME,
                          (fmi3Instance instance, size_t *nContinuousStates), (void)nContinuousStates)

#endif /* TWIN3_DEFINE_FUNCTIONS */
