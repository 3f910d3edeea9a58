/* DelayLine as an FMI 3.0 co-simulation FMU (issue 22): the FMI 3 wrapper of delay_line_model.c, beside the FMI
 * 2 one (fmi2_delay_line.c), on qcs_fmi3_common.h. initial, u and y are Float64 arrays of 16 (the model
 * description is generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py, each array at the
 * value reference of its first FMI 2 element); n is an Int32, hold_first_sample a Boolean; the time is declared
 * at value reference 317. Not a source of the FMI 2 FMU (orchestrator/fmi/build.py leaves fmi3_*.c out of it).
 */
#include <stdint.h>

#define MODEL "DelayLine"
#include "qcs_fmi3_common.h"
#include "delay_line_model.h"

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define DELAY_LINE_GUID "{5f0c2a8e-7d1b-4c3e-9a61-d1e7a0b4c916}"

/* Value references of the generated model description (the arrays at their first FMI 2 element's). */
#define VR_N 1
#define VR_HOLD_FIRST_SAMPLE 2
#define VR_DELAY 3
#define VR_INITIAL 101
#define VR_U 201
#define VR_Y 301
#define VR_TIME 317

typedef DelayLineValues Values;

typedef struct {
    Values v;
    DelayLineSamples line;
    QCS_FMI3_INSTANCE_FIELDS
} Instance;

#include "delay_line_fmu.h"

/* ------------------------------------------------------------------------------------------- instance */
QCS_FMI3_INSTANCE_FUNCTIONS(DELAY_LINE_GUID, init_instance, free_samples)

QCS_FMI3_INITIALIZATION_MODE(QCS_NOTHING, QCS_FMI3_READY)

QCS_FMI3_TERMINATE_AND_RESET(reset_instance)

/* ------------------------------------------------------------------------------------------- values */
/* The number of Float64 values at value reference vr (0: none there). */
static size_t float64_count(fmi3ValueReference vr) {
    if (vr == VR_DELAY || vr == VR_TIME) return 1;
    return vr == VR_INITIAL || vr == VR_U || vr == VR_Y ? DELAY_LINE_MAX_WIDTH : 0;
}

/* Every value reference a Float64 variable, nValues their sizes, and for a set (`values` not NULL) one it may
 * set now to a valid value: else 0 and the refusal logged, nothing changed. */
static int float64_access(Instance *inst, const char *function, const fmi3ValueReference vr[], size_t nvr,
                          size_t n_values, const fmi3Float64 *values) {
    char error[256];
    size_t total = 0;
    for (size_t j = 0; j < nvr; j++) {
        const size_t count = float64_count(vr[j]);
        if (!count || (values && (vr[j] == VR_Y || vr[j] == VR_TIME))) {
            log_error(inst, MODEL ": %s: no Float64 %s has value reference %u", function,
                      values ? "input or parameter" : "variable", vr[j]);
            return 0;
        }
        total += count;
    }
    if (!qcs3_count_matches(inst, function, n_values, total)) return 0;
    if (!values) return 1;
    for (size_t j = 0, k = 0; j < nvr; k += float64_count(vr[j]), j++) {
        if (vr[j] == VR_U) continue;
        if (inst->v.phase == STEPPING) {
            log_error(inst, MODEL ": the parameters delay and initial are fixed after initialization");
            return 0;
        }
        if (vr[j] == VR_DELAY && !delay_line_check_delay(values[k], error, sizeof error)) {
            log_error(inst, MODEL ": %s", error);
            return 0;
        }
    }
    return 1;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3GetFloat64", ANY_PHASE)) return fmi3Error;
    if (!float64_access(inst, "fmi3GetFloat64", vr, nvr, nValues, NULL)) return fmi3Error;
    size_t k = 0;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] == VR_DELAY) values[k++] = inst->v.delay;
        else if (vr[j] == VR_TIME) values[k++] = inst->v.time;
        else
            for (int i = 0; i < DELAY_LINE_MAX_WIDTH; i++)
                values[k++] = vr[j] == VR_INITIAL ? inst->v.initial[i]
                              : vr[j] == VR_U     ? inst->v.u[i]
                                                  : delay_line_output(&inst->v, i);
    }
    return fmi3OK;
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3SetFloat64", BEFORE_STEPPING | IN(STEPPING))) return fmi3Error;
    if (!float64_access(inst, "fmi3SetFloat64", vr, nvr, nValues, values)) return fmi3Error;
    size_t k = 0;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] == VR_DELAY) inst->v.delay = values[k++];
        else
            for (int i = 0; i < DELAY_LINE_MAX_WIDTH; i++)
                (vr[j] == VR_INITIAL ? inst->v.initial : inst->v.u)[i] = values[k++];
    }
    return fmi3OK;
}

/* One scalar parameter of its own type (n an Int32, hold_first_sample a Boolean): 1 when the call names only
 * it, one value each, else 0 and the refusal logged. */
static int scalar_access(Instance *inst, const char *function, const char *type, fmi3ValueReference expected,
                         const fmi3ValueReference vr[], size_t nvr, size_t n_values) {
    for (size_t j = 0; j < nvr; j++)
        if (vr[j] != expected) {
            log_error(inst, MODEL ": %s: no %s variable has value reference %u", function, type, vr[j]);
            return 0;
        }
    return qcs3_count_matches(inst, function, n_values, nvr);
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 values[],
                        size_t nValues) {
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3GetInt32", ANY_PHASE)) return fmi3Error;
    if (!scalar_access(inst, "fmi3GetInt32", "Int32", VR_N, vr, nvr, nValues)) return fmi3Error;
    for (size_t j = 0; j < nvr; j++) values[j] = inst->v.n;
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 values[],
                        size_t nValues) {
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3SetInt32 (parameter n)", BEFORE_STEPPING)) return fmi3Error;
    if (!scalar_access(inst, "fmi3SetInt32", "Int32", VR_N, vr, nvr, nValues)) return fmi3Error;
    char error[256];
    for (size_t j = 0; j < nvr; j++)
        if (!delay_line_check_width(values[j], error, sizeof error)) {
            refused(inst, error);
            return fmi3Error;
        }
    for (size_t j = 0; j < nvr; j++) inst->v.n = values[j];
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Boolean values[],
                          size_t nValues) {
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3GetBoolean", ANY_PHASE)) return fmi3Error;
    if (!scalar_access(inst, "fmi3GetBoolean", "Boolean", VR_HOLD_FIRST_SAMPLE, vr, nvr, nValues)) return fmi3Error;
    for (size_t j = 0; j < nvr; j++) values[j] = inst->v.hold_first_sample ? fmi3True : fmi3False;
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Boolean values[], size_t nValues) {
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3SetBoolean (parameter hold_first_sample)", BEFORE_STEPPING))
        return fmi3Error;
    if (!scalar_access(inst, "fmi3SetBoolean", "Boolean", VR_HOLD_FIRST_SAMPLE, vr, nvr, nValues)) return fmi3Error;
    for (size_t j = 0; j < nvr; j++) inst->v.hold_first_sample = values[j] ? 1 : 0;
    return fmi3OK;
}

QCS_FMI3_NO_OTHER_NUMERIC_VARIABLES()
QCS_FMI3_NO_VARIABLES(String)

/* ------------------------------------------------------------------------------------------- stepping */
static int step(Instance *inst, double current_time, double step_size) {
    char error[512];
    return delay_line_step(&inst->v, &inst->line, MEMORY(inst), current_time, step_size, "fmi3DoStep", error,
                           sizeof error) || refused(inst, error);
}

QCS_FMI3_DO_STEP(step)

/* ------------------------------------------------------------------------------------------- FMU state */
QCS_FMI3_STATE_FUNCTIONS(get_state, set_state, free_state, delay_line_serialized_size, serialize_state,
                          deserialize_state)

QCS_FMI3_NOT_IMPLEMENTED_FUNCTIONS()
