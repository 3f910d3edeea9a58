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

#include "qcs_fmi2_twin.h" /* the table, the values, the parameter checks (the FMI 2 part stays unexpanded) */
#include "qcs_fmi3_common.h"

#endif /* QCS_FMI3_TWIN_H */

#if defined(TWIN3_DEFINE_FUNCTIONS) && !defined(QCS_FMI3_TWIN_FUNCTIONS)
#define QCS_FMI3_TWIN_FUNCTIONS

/* The instance: the Values, the access bits of the value references, and what every FMI 3 instance holds
 * (qcs_log's FMI 2 callbacks forward to logMessage, so that the hooks log as in FMI 2). */
typedef struct {
    Values v;
    uint8_t access[N_VR];
    QCS_FMI3_INSTANCE_FIELDS
} Instance;
#define TWIN_NO_STATE_MEMORY "fmi3GetFMUState: cannot allocate an FMU state"
#define TWIN_NULL_STATE ": a null state"

#include "qcs_fmi2_twin.h" /* the hooks' declarations and the rules both FMI versions share */

QCS_FMI3_INSTANCE_FUNCTIONS(TWIN_GUID, twin_init_instance, QCS_NOTHING)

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
            *changed |= (uint64_t)1 << (var - table); /* retuned after the set (twin_retune_or_restore) */
        }
    }
    return qcs3_count_matches(inst, function, n_values, total);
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
            before = inst->callbacks.allocateMemory(1, sizeof(Values));                                      \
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
            if (!twin_retune_or_restore(inst, before, changed, "fmi3Set" #TYPE)) status = fmi3Error;          \
            inst->callbacks.freeMemory(before);                                                              \
        }                                                                                                    \
        return status;                                                                                       \
    }

/* Initialization Mode: a read computes the outputs afresh (twin_initialize_outputs) until it is left. */
#define TWIN3_OUTPUTS_STALE(inst) ((inst)->v.t.outputs_stale = 1)
QCS_FMI3_INITIALIZATION_MODE(TWIN3_OUTPUTS_STALE, twin_exit_initialization)

QCS_FMI3_TERMINATE_AND_RESET(twin_init_instance)

/* (only a Float64 get can name the time: it is of that type and cannot be set) */
QCS_TWIN3_GET_SET(Float64, TWIN_REAL, values[k] = t->reals[var->vr + e], t->reals[var->vr + e] = values[k],
                  values[k++] = inst->v.time)
QCS_TWIN3_GET_SET(Int32, TWIN_INTEGER, values[k] = t->ints[var->vr + e], t->ints[var->vr + e] = values[k], (void)0)
QCS_TWIN3_GET_SET(Boolean, TWIN_BOOLEAN, values[k] = t->bools[var->vr + e] != fmi2False,
                  t->bools[var->vr + e] = values[k] ? fmi2True : fmi2False, (void)0)
QCS_TWIN3_GET_SET(String, TWIN_STRING, values[k] = t->strings[var->vr + e], strcpy(t->strings[var->vr + e], values[k]),
                  (void)0)
QCS_FMI3_NO_OTHER_NUMERIC_VARIABLES()

/* One step: the model's, then the time. */
static int twin3_step(Instance *inst, double current_time, double step_size) {
    if (!twin_do_step(inst, current_time, step_size)) return 0;
    inst->v.time = current_time + step_size;
    return 1;
}

QCS_FMI3_DO_STEP(twin3_step)

/* The FMU state: the Values, serialized as FMI 2 serializes them (twin_serialize_state). */
QCS_FMI3_STATE_FUNCTIONS(twin_get_state, twin_set_state, twin_free_state, twin_serialized_size,
                         twin_serialize_state, twin_deserialize_state)

QCS_FMI3_NOT_IMPLEMENTED_FUNCTIONS()

#endif /* TWIN3_DEFINE_FUNCTIONS */
