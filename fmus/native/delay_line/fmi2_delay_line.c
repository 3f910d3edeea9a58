/* DelayLine: the FMI 2.0 co-simulation wrapper of delay_line_model.c, which delays up to 16 Real signals by
 * `delay` seconds, exactly on its step grid (see there, modelDescription.xml and the README, section "The
 * FMUs"). The first fmi2DoStep fixes the grid; in Initialization Mode too y is computed from the current u.
 * fmi3_delay_line.c is the FMI 3.0 wrapper of the same model.
 *
 * Written for this project against the FMI 2.0 headers; compiled by orchestrator/build.py.
 */
#include <stdint.h>

#define MODEL "DelayLine"
#include "qcs_fmi2_common.h"
#include "delay_line_model.h"

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define DELAY_LINE_GUID "{5f0c2a8e-7d1b-4c3e-9a61-d1e7a0b4c916}"

/* Value references, as in modelDescription.xml: unique across types, so no host can confuse them. */
#define VR_N 1
#define VR_HOLD_FIRST_SAMPLE 2
#define VR_DELAY 3
#define VR_INITIAL 100 /* initial[i] is VR_INITIAL + i, i = 1..16 */
#define VR_U 200       /* u[i] */
#define VR_Y 300       /* y[i] */

typedef DelayLineValues Values;

typedef struct {
    Values v;
    DelayLineSamples line;
    fmi2CallbackFunctions callbacks;
    char *instance_name;
    fmi2Boolean logging_on;
} Instance;

#include "delay_line_fmu.h"

/* ------------------------------------------------------------------------------------------- instance */
QCS_FMI2_INSTANCE_FUNCTIONS(DELAY_LINE_GUID, init_instance, free_samples)

QCS_FMI2_SETUP_AND_TERMINATE()

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2EnterInitializationMode", IN(INSTANTIATED))) return fmi2Error;
    inst->v.phase = INITIALIZATION;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2ExitInitializationMode", IN(INITIALIZATION))) return fmi2Error;
    inst->v.phase = STEPPING;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    Instance *inst = c;
    if (!inst) return fmi2Error;
    reset_instance(inst);
    return fmi2OK;
}

/* ------------------------------------------------------------------------------------------- values */
static int element(fmi2ValueReference vr, fmi2ValueReference base) {
    return vr > base && vr <= base + DELAY_LINE_MAX_WIDTH ? (int)(vr - base - 1) : -1;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetReal", ANY_PHASE)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        int i;
        if (vr[j] == VR_DELAY) value[j] = inst->v.delay;
        else if ((i = element(vr[j], VR_INITIAL)) >= 0) value[j] = inst->v.initial[i];
        else if ((i = element(vr[j], VR_U)) >= 0) value[j] = inst->v.u[i];
        else if ((i = element(vr[j], VR_Y)) >= 0) value[j] = delay_line_output(&inst->v, i);
        else {
            log_error(inst, "DelayLine: fmi2GetReal: no Real variable has value reference %u", vr[j]);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetReal", BEFORE_STEPPING | IN(STEPPING))) return fmi2Error;
    char error[256];
    /* Check everything first: a refused call changes nothing. */
    for (size_t j = 0; j < nvr; j++) {
        if (element(vr[j], VR_U) >= 0) continue;
        if (vr[j] != VR_DELAY && element(vr[j], VR_INITIAL) < 0) {
            log_error(inst, "DelayLine: fmi2SetReal: no Real input or parameter has value reference %u", vr[j]);
            return fmi2Error;
        }
        if (inst->v.phase == STEPPING) {
            log_error(inst, "DelayLine: the parameters delay and initial[] are fixed after initialization");
            return fmi2Error;
        }
        if (vr[j] == VR_DELAY && !delay_line_check_delay(value[j], error, sizeof error)) {
            refused(inst, error);
            return fmi2Error;
        }
    }
    for (size_t j = 0; j < nvr; j++) {
        int i;
        if ((i = element(vr[j], VR_U)) >= 0) inst->v.u[i] = value[j];
        else if ((i = element(vr[j], VR_INITIAL)) >= 0) inst->v.initial[i] = value[j];
        else inst->v.delay = value[j];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetInteger", ANY_PHASE)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_N) {
            log_error(inst, "DelayLine: fmi2GetInteger: no Integer variable has value reference %u", vr[j]);
            return fmi2Error;
        }
        value[j] = inst->v.n;
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetInteger (parameter n)", BEFORE_STEPPING)) return fmi2Error;
    char error[256];
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_N) {
            log_error(inst, "DelayLine: fmi2SetInteger: no Integer parameter has value reference %u", vr[j]);
            return fmi2Error;
        }
        if (!delay_line_check_width(value[j], error, sizeof error)) {
            refused(inst, error);
            return fmi2Error;
        }
    }
    for (size_t j = 0; j < nvr; j++) inst->v.n = value[j];
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetBoolean", ANY_PHASE)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_HOLD_FIRST_SAMPLE) {
            log_error(inst, "DelayLine: fmi2GetBoolean: no Boolean variable has value reference %u", vr[j]);
            return fmi2Error;
        }
        value[j] = inst->v.hold_first_sample ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetBoolean (parameter hold_first_sample)", BEFORE_STEPPING))
        return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_HOLD_FIRST_SAMPLE) {
            log_error(inst, "DelayLine: fmi2SetBoolean: no Boolean parameter has value reference %u", vr[j]);
            return fmi2Error;
        }
    }
    for (size_t j = 0; j < nvr; j++) inst->v.hold_first_sample = value[j] ? 1 : 0;
    return fmi2OK;
}

QCS_FMI2_NO_VARIABLES(String)

/* ------------------------------------------------------------------------------------------- stepping */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2DoStep", IN(STEPPING))) return fmi2Error;
    char error[512];
    if (!delay_line_step(&inst->v, &inst->line, MEMORY(inst), currentCommunicationPoint, communicationStepSize,
                         "fmi2DoStep", error, sizeof error)) {
        refused(inst, error);
        return fmi2Error;
    }
    return fmi2OK;
}

QCS_FMI2_NO_DERIVATIVES()

QCS_FMI2_STATUS_FUNCTIONS(QCS_NEVER) /* a delay line never asks to stop */

/* ------------------------------------------------------------------------------------------- FMU state */
QCS_FMI2_STATE_FUNCTIONS(get_state, set_state, free_state, delay_line_serialized_size, serialize_state,
                          deserialize_state)
