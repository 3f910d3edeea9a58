/* Counter: a native FMI 2.0 co-simulation test FMU with Integer and Boolean variables that asks to terminate.
 *
 * At every fmi2DoStep while `enable` is true, count += increment. When count reaches (or passes) stop_at > 0,
 * that fmi2DoStep returns fmi2Discard and fmi2GetBooleanStatus(fmi2Terminated) is true, as the Reference FMU
 * Stair does; fmi2GetRealStatus(fmi2LastSuccessfulTime) is the end of that step, where the outputs are valid.
 * Outputs: count, odd (count is odd) and time (the communication point after the last step, the start time
 * before it), valid in Initialization Mode too.
 */
/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define COUNTER_GUID "{0b6e3c52-94a1-4f0d-8d27-3c5be2f61a77}"
#define MODEL "Counter"
#include "qcs_fmi2_common.h" /* fmus/native/common: the FMI functions our native FMUs share */

#define VR_STOP_AT 1
#define VR_INCREMENT 2
#define VR_ENABLE 3
#define VR_COUNT 4
#define VR_ODD 5
#define VR_TIME 6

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


static void set_defaults(Values *v) {
    memset(v, 0, sizeof *v);
    v->increment = 1;
    v->enable = fmi2True;
    v->phase = INSTANTIATED;
}

static void init_instance(Instance *inst) { set_defaults(&inst->v); }

QCS_FMI2_INSTANCE_FUNCTIONS(COUNTER_GUID, init_instance, QCS_NOTHING)

QCS_FMI2_SETUP_AND_TERMINATE()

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

fmi2Status fmi2Reset(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    set_defaults(&inst->v);
    return fmi2OK;
}

static fmi2Status unknown(Instance *inst, const char *function, fmi2ValueReference vr) {
    log_error(inst, "Counter: %s: no such variable (value reference %u)", function, vr);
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
                log_error(inst, "Counter: parameter stop_at is fixed after initialization");
                return fmi2Error;
            }
            if (value[j] < 0) {
                log_error(inst, "Counter: parameter stop_at = %d: must be >= 0 (0: never)",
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
        log_error(inst, "Counter: fmi2DoStep after count reached stop_at = %d (the FMU asked to "
                    "terminate at t = %g)", (int)inst->v.stop_at, inst->v.time);
        return fmi2Error;
    }
    if (inst->v.enable) inst->v.count += inst->v.increment;
    inst->v.time = currentCommunicationPoint + communicationStepSize;
    if (inst->v.stop_at > 0 && inst->v.count >= inst->v.stop_at) {
        inst->v.asked_to_terminate = fmi2True;
        log_message(inst, fmi2OK, "logEvents",
                    "Counter: count = %d reached stop_at = %d at t = %g: asking to terminate", (int)inst->v.count,
                    (int)inst->v.stop_at, inst->v.time);
        return fmi2Discard;
    }
    return fmi2OK;
}

QCS_FMI2_NO_DERIVATIVES()

#define ASKED_TO_TERMINATE(inst) ((inst)->v.asked_to_terminate)
QCS_FMI2_STATUS_FUNCTIONS(ASKED_TO_TERMINATE)

/* The state is the plain Values struct. */
QCS_FMI2_VALUES_STATE()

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
