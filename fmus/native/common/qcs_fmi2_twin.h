/* The FMI 2.0 side of a native twin of a pythonfmu component (fmus/shell): the variables from a table, and the
 * shell's rules on them, with its messages (prefixed with the twin's MODEL name):
 *   - parameters are checked in declaration order before initializing (allowed strings, min/max, exclusive min,
 *     a NaN "must be a number"), then the model is built (its own refusal is one line);
 *   - outputs are valid in Initialization Mode: a read after a set builds the model afresh on the current values;
 *   - in Step Mode a fixed parameter is refused, a tunable one is checked and given to the model's retune, and a
 *     refusal puts the previous values back;
 *   - the FMU state is the Values struct (plain values), serialized with a header.
 * The python repr of numbers and strings in the messages is Python's (CPython's float repr and str repr).
 * qcs_fmi3_twin.h is the FMI 3.0 side on the same table and hooks (the section "the hooks and the shared rules").
 *
 * Use: #define MODEL (the twin's name), TWIN_GUID, N_VR (value references 0..N_VR-1), TWIN_STATE_MAGIC; include
 * this header; define Values (plain values: `TwinValues t`, the variables by value reference; `Phase phase` and
 * `fmi2Real time` as qcs_fmi2_common.h wants them; then the model's own state); #define TWIN_DEFINE_FUNCTIONS and include this header again: it defines
 * Instance and the FMI functions, which call what the FMU defines then:
 *   twin_variables(&count)   the TwinVariable table, in the Python FMU's declaration order (TWIN_TABLE)
 *   twin_defaults(t)         the start values of the model description
 *   twin_initialize(inst, error, size)   build the model from the (checked) parameters, compute the outputs
 *   twin_retune(inst, changed, error, size)   tunable parameters changed in Step Mode (bit i: table entry i)
 *   twin_step(inst, t, h)    one fmi2DoStep
 *                            (or, with TWIN_STEP_CAN_FAIL defined before the second include, instead:
 *   twin_try_step(inst, t, h, error, size)  one fmi2DoStep: 1, or 0 with the reason in error, logged as the
 *                            shell logs a failed step, "do_step at t=... failed: <reason>", and fmi2Error)
 *   twin_log_warnings(inst)  the warnings of the model that stands (after initialization and retune)
 *   twin_state_valid(v)      deserialized Values are of this model
 * (initialize and retune return 1, or 0 with the one-line reason in error). An FMU without tunable parameters
 * defines TWIN_NO_TUNABLE_PARAMETERS before the second include instead of twin_retune.
 */
#ifndef QCS_FMI2_TWIN_H
#define QCS_FMI2_TWIN_H

#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "qcs_fmi2_common.h"
#include "qcs_python_text.h"

#define TWIN_MAX_STRING 63

typedef enum { TWIN_REAL, TWIN_INTEGER, TWIN_BOOLEAN, TWIN_STRING } TwinType;
typedef enum { TWIN_PARAMETER, TWIN_INPUT, TWIN_OUTPUT } TwinCausality;
static const char *const TWIN_TYPE_NAMES[] = {"Real", "Integer", "Boolean", "String"};

/* One declared variable: a scalar (rows = cols = 0), a vector name[1..rows] (cols = 0) or a matrix
 * name[1..rows, 1..cols], with consecutive value references from vr. */
typedef struct {
    const char *name;
    int vr, rows, cols;
    TwinType type;
    TwinCausality causality;
    int tunable;
    int has_min, has_max, exclusive_min;
    double min, max;
    const char *const *allowed; /* NULL-terminated, for a String parameter */
} TwinVariable;

#define TWIN_ELEMENTS(var) ((var)->rows == 0 ? 1 : (var)->rows * ((var)->cols == 0 ? 1 : (var)->cols))

typedef struct {
    fmi2Real reals[N_VR];
    fmi2Integer ints[N_VR];
    fmi2Boolean bools[N_VR];
    char strings[N_VR][TWIN_MAX_STRING + 1];
    int outputs_stale; /* in Initialization Mode: something was set since the outputs were computed */
} TwinValues;

/* ------------------------------------------------------------------------- the table */
/* The FMU's variables in declaration order (defined by the FMU). */
static const TwinVariable *twin_variables(size_t *count);

/* twin_variables of the FMU's table, an array of TwinVariable (expanded once, after it) */
#define TWIN_TABLE(table)                                      \
    static const TwinVariable *twin_variables(size_t *count) { \
        *count = sizeof table / sizeof table[0];               \
        return table;                                          \
    }

/* A table entry: a Real input or output, a scalar (rows 0) or a vector name[1..rows] */
#define TWIN_PORT(name, vr, rows, causality) {name, vr, rows, 0, TWIN_REAL, causality, 0, 0, 0, 0, 0.0, 0.0, NULL}

/* The table entry of a value reference (NULL: none) and, in *element, its 0-based element index. */
static const TwinVariable *twin_variable(fmi2ValueReference vr, int *element) {
    size_t count;
    const TwinVariable *table = twin_variables(&count);
    for (size_t i = 0; i < count; i++) {
        const TwinVariable *var = &table[i];
        if (vr >= (fmi2ValueReference)var->vr && vr < (fmi2ValueReference)(var->vr + TWIN_ELEMENTS(var))) {
            if (element) *element = (int)(vr - (fmi2ValueReference)var->vr);
            return var;
        }
    }
    return NULL;
}

/* The structured name of element `element` of var: name, name[i] or name[i,j] (1-based). */
static const char *twin_element_name(const TwinVariable *var, int element, char *out, size_t size) {
    if (var->rows == 0) snprintf(out, size, "%s", var->name);
    else if (var->cols == 0) snprintf(out, size, "%s[%d]", var->name, element + 1);
    else snprintf(out, size, "%s[%d,%d]", var->name, element / var->cols + 1, element % var->cols + 1);
    return out;
}

/* The index of `name` among names[0..count-1], or -1: a String parameter's value as the model's enumeration. */
__attribute__((unused)) static int twin_index_of(const char *const *names, int count, const char *name) {
    for (int i = 0; i < count; i++)
        if (strcmp(names[i], name) == 0) return i;
    return -1;
}

/* "allowed values are a, b, c" */
static void twin_allowed_text(const TwinVariable *var, char *out, size_t size) {
    size_t j = (size_t)snprintf(out, size, "allowed values are ");
    for (const char *const *a = var->allowed; *a && j < size; a++)
        j += (size_t)snprintf(out + j, size - j, "%s%s", a == var->allowed ? "" : ", ", *a);
}

/* FmuShell._check_parameter of one parameter: 1, or 0 with the message in error. */
static int twin_check_parameter(const TwinValues *t, const TwinVariable *var, char *error, size_t size) {
    char name[64], text[2 * TWIN_MAX_STRING + 16], bound[64];
    if (var->type == TWIN_STRING) {
        if (!var->allowed) return 1;
        for (const char *const *a = var->allowed; *a; a++)
            if (strcmp(t->strings[var->vr], *a) == 0) return 1;
        char allowed[512];
        twin_allowed_text(var, allowed, sizeof allowed);
        py_str_repr(t->strings[var->vr], text, sizeof text);
        snprintf(error, size, "parameter %s = %s: %s", var->name, text, allowed);
        return 0;
    }
    if (!var->has_min && !var->has_max) return 1;
    for (int e = 0; e < TWIN_ELEMENTS(var); e++) {
        const int vr = var->vr + e;
        const double x = var->type == TWIN_REAL ? t->reals[vr] : (double)t->ints[vr];
        const char *requirement = NULL;
        char requirement_text[96];
        if (var->type == TWIN_REAL && isnan(x)) requirement = "must be a number";
        else if (var->has_min && var->exclusive_min && !(x > var->min)) {
            py_format_value(var->min, bound, sizeof bound);
            snprintf(requirement_text, sizeof requirement_text, "must be > %s", bound);
            requirement = requirement_text;
        } else if (var->has_min && !(x >= var->min)) {
            py_format_value(var->min, bound, sizeof bound);
            snprintf(requirement_text, sizeof requirement_text, "must be >= %s", bound);
            requirement = requirement_text;
        } else if (var->has_max && !(x <= var->max)) {
            py_format_value(var->max, bound, sizeof bound);
            snprintf(requirement_text, sizeof requirement_text, "must be <= %s", bound);
            requirement = requirement_text;
        }
        if (requirement) {
            if (var->type == TWIN_REAL) py_format_value(x, text, sizeof text);
            else snprintf(text, sizeof text, "%d", (int)t->ints[vr]);
            snprintf(error, size, "parameter %s = %s: %s", twin_element_name(var, e, name, sizeof name), text,
                     requirement);
            return 0;
        }
    }
    return 1;
}

/* What a get or set of a value reference may do without a refusal or a retune: its type (bits 0-1), and
 * whether it is declared, an input (set in any phase that allows a set) or a parameter (set before Step Mode;
 * in Step Mode a set is a refusal or a retune). The hot calls test these bits; everything else takes the full
 * check, which writes the refusal. */
enum { TWIN_ACCESS_TYPE = 3, TWIN_ACCESS_DECLARED = 4, TWIN_ACCESS_INPUT = 8, TWIN_ACCESS_PARAMETER = 16 };

/* What an Instance holds in either FMI version: the Values, qcs_log's callbacks, the access bits. */
#define QCS_TWIN_INSTANCE_FIELDS      \
    Values v;                         \
    fmi2CallbackFunctions callbacks;  \
    char *instance_name;              \
    fmi2Boolean logging_on;           \
    uint8_t access[N_VR];

#endif /* QCS_FMI2_TWIN_H */

/* ------------------------------------------------------------------------- the FMI 2 instance */
#if defined(TWIN_DEFINE_FUNCTIONS) && !defined(QCS_FMI2_TWIN_INSTANCE)
#define QCS_FMI2_TWIN_INSTANCE

/* The instance: the FMU's Values and the access bits of its value references (the table's, not state). */
typedef struct {
    QCS_TWIN_INSTANCE_FIELDS
} Instance;
#define TWIN_NO_STATE_MEMORY "cannot allocate an FMU state"
#define TWIN_NULL_STATE " with a null state"

#endif

/* ------------------------------------------------------------------------- the hooks and the shared rules */
/* both FMI versions', after their Instance (qcs_fmi2_twin.h's for FMI 2, qcs_fmi3_twin.h's for FMI 3) */
#if (defined(TWIN_DEFINE_FUNCTIONS) || defined(TWIN3_DEFINE_FUNCTIONS)) && !defined(QCS_TWIN_RULES)
#define QCS_TWIN_RULES

static void twin_defaults(TwinValues *t); /* the start values of the model description */
static int twin_initialize(Instance *inst, char *error, size_t size);
#ifdef TWIN_NO_TUNABLE_PARAMETERS
/* Not reached: twin_check_access refuses a fixed parameter in Step Mode before a retune. */
__attribute__((unused)) static int twin_retune(Instance *inst, uint64_t changed, char *error, size_t size) {
    (void)inst, (void)changed;
    snprintf(error, size, "no parameter of this FMU is tunable");
    return 0;
}
#else
static int twin_retune(Instance *inst, uint64_t changed, char *error, size_t size);
#endif
#ifdef TWIN_STEP_CAN_FAIL
static int twin_try_step(Instance *inst, double current_time, double step_size, char *error, size_t size);
#else
static void twin_step(Instance *inst, double current_time, double step_size);
#endif
static void twin_log_warnings(Instance *inst);
static int twin_state_valid(const Values *v); /* the model part of deserialized bytes is one this binary wrote */

/* FmuShell.do_step: the step taken, or refused (fmi2Error) with the shell's message; the instance stays usable. */
static int twin_do_step(Instance *inst, double current_time, double step_size) {
#ifdef TWIN_STEP_CAN_FAIL
    char error[768];
    if (!twin_try_step(inst, current_time, step_size, error, sizeof error)) {
        log_error(inst, MODEL ": do_step at t=%.9g failed: %s", current_time, error);
        return 0;
    }
#else
    twin_step(inst, current_time, step_size);
#endif
    return 1;
}

/* FmuShell._short_message: a refusal is one line, every run of white space one space. */
static const char *twin_one_line(char *text) {
    size_t j = 0;
    for (const char *p = text; *p;) {
        if (isspace((unsigned char)*p)) {
            while (isspace((unsigned char)*p)) p++;
            if (j > 0 && *p) text[j++] = ' ';
        } else {
            text[j++] = *p++;
        }
    }
    text[j] = '\0';
    return text;
}

/* FmuShell._initialize_outputs: the parameters checked in declaration order, then the model built. */
static int twin_initialize_outputs(Instance *inst, TwinValues *t) {
    char error[768];
    size_t count;
    const TwinVariable *table = twin_variables(&count);
    for (size_t i = 0; i < count; i++)
        if (table[i].causality == TWIN_PARAMETER && !twin_check_parameter(t, &table[i], error, sizeof error)) {
            log_error(inst, MODEL ": %s", twin_one_line(error));
            return 0;
        }
    if (!twin_initialize(inst, error, sizeof error)) {
        log_error(inst, MODEL ": %s", twin_one_line(error));
        return 0;
    }
    t->outputs_stale = 0;
    return 1;
}

static void twin_build_access(Instance *inst) {
    size_t count;
    const TwinVariable *table = twin_variables(&count);
    memset(inst->access, 0, sizeof inst->access);
    for (size_t i = 0; i < count; i++) {
        const TwinVariable *var = &table[i];
        const uint8_t bits = (uint8_t)(TWIN_ACCESS_DECLARED | var->type |
                                       (var->causality == TWIN_INPUT ? TWIN_ACCESS_INPUT : 0) |
                                       (var->causality == TWIN_PARAMETER ? TWIN_ACCESS_PARAMETER : 0));
        for (int e = 0; e < TWIN_ELEMENTS(var) && var->vr + e < N_VR; e++) inst->access[var->vr + e] = bits;
    }
}

/* A fresh instance (instantiation and reset): the start values, the access bits, in Instantiated. */
static void twin_init_instance(Instance *inst) {
    memset(&inst->v, 0, sizeof inst->v);
    twin_defaults(&inst->v.t);
    twin_build_access(inst);
    inst->v.t.outputs_stale = 1;
    inst->v.phase = INSTANTIATED;
}

/* fmiNExitInitializationMode: the outputs computed if a set left them stale, the model's warnings, Step Mode. */
static int twin_exit_initialization(Instance *inst) {
    if (inst->v.t.outputs_stale && !twin_initialize_outputs(inst, &inst->v.t)) return 0;
    twin_log_warnings(inst);
    inst->v.phase = STEPPING; /* (an FMI 3 co-simulation FMU without Event Mode enters Step Mode here) */
    return 1;
}

/* After a set in Step Mode that changed tunable parameters: check them (by name), retune; a refusal restores
 * the Values `before` the set. */
static int twin_retune_or_restore(Instance *inst, const Values *before, uint64_t changed, const char *function) {
    const TwinValues *t = &inst->v.t;
    char error[768];
    int ok = 1;
    /* the shell checks the changed parameters sorted by name */
    size_t count;
    const TwinVariable *table = twin_variables(&count);
    uint64_t left = changed;
    while (ok && left) {
        size_t first = 64;
        for (size_t i = 0; i < count; i++)
            if ((left >> i) & 1u && (first == 64 || strcmp(table[i].name, table[first].name) < 0)) first = i;
        left &= ~((uint64_t)1 << first);
        ok = twin_check_parameter(t, &table[first], error, sizeof error);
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

/* The serialized FMU state: this header, then the Values (plain values), read back only by the same binary. */
typedef struct { uint32_t magic, values_size; } TwinStateHeader;
#define TWIN_SERIALIZED_SIZE (sizeof(TwinStateHeader) + sizeof(Values))

/* The state's bytes into `bytes` (`size` of them; 0 and the refusal logged when too few). */
static int twin_serialize_state(Instance *inst, const Values *state, uint8_t *bytes, size_t size,
                                const char *function) {
    if (size < TWIN_SERIALIZED_SIZE) {
        log_error(inst, MODEL ": %s: %zu bytes given, the state needs %zu", function, size, TWIN_SERIALIZED_SIZE);
        return 0;
    }
    const TwinStateHeader header = {TWIN_STATE_MAGIC, (uint32_t)sizeof(Values)};
    memcpy(bytes, &header, sizeof header);
    memcpy(bytes + sizeof header, state, sizeof(Values));
    return 1;
}

/* The state functions' hooks (QCS_FMI2_STATE_FUNCTIONS, QCS_FMI3_STATE_FUNCTIONS): a copy of the Values. The
 * refusals' texts are each FMI version's own (TWIN_NO_STATE_MEMORY, TWIN_NULL_STATE, defined with its Instance). */
static int twin_get_state(Instance *inst, void **state) {
    Values *into = *state ? *state : inst->callbacks.allocateMemory(1, sizeof(Values));
    if (!into) {
        log_error(inst, MODEL ": " TWIN_NO_STATE_MEMORY);
        return 0;
    }
    *into = inst->v;
    *state = into;
    return 1;
}

static int twin_set_state(Instance *inst, const Values *state, const char *function) {
    if (!state) {
        log_error(inst, MODEL ": %s" TWIN_NULL_STATE, function);
        return 0;
    }
    inst->v = *state;
    return 1;
}

static void twin_free_state(Instance *inst, void **state) {
    if (*state) inst->callbacks.freeMemory(*state);
    *state = NULL;
}

static size_t twin_serialized_size(const Values *state) {
    (void)state;
    return TWIN_SERIALIZED_SIZE;
}

/* The state `size` bytes hold, into *state (allocated when NULL): 1, or 0 with the refusal logged when they
 * are not a state this binary wrote. */
static int twin_deserialize_state(Instance *inst, const uint8_t *bytes, size_t size, void **state,
                                  const char *function) {
    TwinStateHeader header;
    Values *v = NULL;
    int valid = size == TWIN_SERIALIZED_SIZE;
    if (valid) {
        memcpy(&header, bytes, sizeof header);
        v = inst->callbacks.allocateMemory(1, sizeof(Values));
        if (!v) return 0;
        memcpy(v, bytes + sizeof header, sizeof(Values));
        valid = header.magic == TWIN_STATE_MAGIC && header.values_size == sizeof(Values) &&
                (unsigned)v->phase <= TERMINATED && twin_state_valid(v);
        for (int i = 0; valid && i < N_VR; i++) valid = memchr(v->t.strings[i], '\0', sizeof v->t.strings[i]) != NULL;
    }
    if (!valid) {
        if (v) inst->callbacks.freeMemory(v);
        log_error(inst, MODEL ": %s: %zu bytes are not a state of this binary (it writes %zu)", function, size,
                  TWIN_SERIALIZED_SIZE);
        return 0;
    }
    if (*state) {
        *(Values *)*state = *v;
        inst->callbacks.freeMemory(v);
    } else {
        *state = v;
    }
    return 1;
}

#endif

/* ------------------------------------------------------------------------- the FMI 2 functions */
#if defined(TWIN_DEFINE_FUNCTIONS) && !defined(QCS_FMI2_TWIN_FUNCTIONS)
#define QCS_FMI2_TWIN_FUNCTIONS

/* The access of an FMI get or set call: 1 when every value reference names a variable of `type` that the call
 * may touch, else 0 and the refusal logged (nothing is changed). */
static int twin_check_access(Instance *inst, const char *function, TwinType type,
                             const fmi2ValueReference vr[], size_t nvr, int setting, uint64_t *changed) {
    char name[64];
    size_t count;
    const TwinVariable *table = twin_variables(&count);
    for (size_t j = 0; j < nvr; j++) {
        int element = 0;
        const TwinVariable *var = twin_variable(vr[j], &element);
        if (!var) {
            log_error(inst, MODEL ": %s: value reference %u is not a variable of this FMU (value references are "
                      "0..%d)", function, vr[j], N_VR - 1);
            return 0;
        }
        if (var->type != type) {
            log_error(inst, MODEL ": %s: %s (value reference %u) is not of type %s", function,
                      twin_element_name(var, element, name, sizeof name), vr[j], TWIN_TYPE_NAMES[type]);
            return 0;
        }
        if (!setting) continue;
        if (var->causality == TWIN_OUTPUT) {
            log_error(inst, MODEL ": %s: %s (value reference %u) cannot be set (an output or a constant)", function,
                      twin_element_name(var, element, name, sizeof name), vr[j]);
            return 0;
        }
        if (var->causality == TWIN_PARAMETER && inst->v.phase >= STEPPING) {
            if (!var->tunable) {
                /* the tunable parameters, sorted by name, as the shell lists them */
                const char *names[64];
                size_t n = 0;
                for (size_t i = 0; i < count && n < 64; i++)
                    if (table[i].tunable) {
                        size_t k = n++;
                        while (k > 0 && strcmp(names[k - 1], table[i].name) > 0) {
                            names[k] = names[k - 1];
                            k--;
                        }
                        names[k] = table[i].name;
                    }
                char list[512];
                size_t used = 0;
                list[0] = '\0';
                for (size_t i = 0; i < n && used < sizeof list; i++)
                    used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", names[i]);
                log_error(inst, MODEL ": %s: %s (value reference %u) is a fixed parameter: it can only be set before "
                          "fmi2ExitInitializationMode (tunable parameters of this FMU: %s)", function,
                          twin_element_name(var, element, name, sizeof name), vr[j],
                          n ? list : "none");
                return 0;
            }
            *changed |= (uint64_t)1 << (var - table);
        }
    }
    return 1;
}

/* 1 when twin_check_access would let the call through without a refusal and without a tunable parameter
 * changed in Step Mode (so with nothing to log and nothing to retune); 0: take the full check. */
static inline int twin_plain_access(const Instance *inst, TwinType type, const fmi2ValueReference vr[], size_t nvr,
                                    int setting) {
    const unsigned wanted = TWIN_ACCESS_DECLARED | (unsigned)type;
    const unsigned settable = TWIN_ACCESS_INPUT | (inst->v.phase < STEPPING ? TWIN_ACCESS_PARAMETER : 0u);
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] >= (fmi2ValueReference)N_VR) return 0;
        const unsigned bits = inst->access[vr[j]];
        if ((bits & (TWIN_ACCESS_DECLARED | TWIN_ACCESS_TYPE)) != wanted) return 0;
        if (setting && !(bits & settable)) return 0;
    }
    return 1;
}

/* The get and set functions of one type, on the TwinValues array `field` (a set in Step Mode of a tunable
 * parameter copies the whole Values first, to restore them on a refusal). */
#define QCS_TWIN_GET_SET(TYPE, CODE, ASSIGN_GET, ASSIGN_SET)                                                   \
    fmi2Status fmi2Get##TYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2##TYPE value[]) { \
        Instance *inst = c;                                                                                  \
        if (!inst || !phase_allowed(inst, "fmi2Get" #TYPE, ANY_PHASE)) return fmi2Error;                     \
        TwinValues *t = &inst->v.t;                                                                          \
        if (!twin_plain_access(inst, CODE, vr, nvr, 0) &&                                                   \
            !twin_check_access(inst, "fmi2Get" #TYPE, CODE, vr, nvr, 0, NULL))                               \
            return fmi2Error;                                                                                \
        if (inst->v.phase == INITIALIZATION && t->outputs_stale && !twin_initialize_outputs(inst, t)) return fmi2Error; \
        for (size_t j = 0; j < nvr; j++) ASSIGN_GET;                                                        \
        return fmi2OK;                                                                                       \
    }                                                                                                        \
                                                                                                             \
    fmi2Status fmi2Set##TYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,                     \
                             const fmi2##TYPE value[]) {                                                     \
        Instance *inst = c;                                                                                  \
        if (!inst || !phase_allowed(inst, "fmi2Set" #TYPE, BEFORE_STEPPING | IN(STEPPING))) return fmi2Error; \
        TwinValues *t = &inst->v.t;                                                                          \
        uint64_t changed = 0;                                                                                \
        if (!twin_plain_access(inst, CODE, vr, nvr, 1) &&                                                   \
            !twin_check_access(inst, "fmi2Set" #TYPE, CODE, vr, nvr, 1, &changed))                           \
            return fmi2Error;                                                                                \
        if (CODE == TWIN_STRING)                                                                             \
            for (size_t j = 0; j < nvr; j++)                                                                 \
                if (!value[j] || strlen((const char *)(uintptr_t)value[j]) > TWIN_MAX_STRING) {              \
                    log_error(inst, MODEL ": fmi2SetString: value reference %u: %s", vr[j],                 \
                              value[j] ? "a string of more than 63 bytes" : "a null pointer");               \
                    return fmi2Error;                                                                        \
                }                                                                                            \
        Values *before = NULL;                                                                               \
        if (changed) {                                                                                       \
            before = inst->callbacks.allocateMemory(1, sizeof(Values));                                      \
            if (!before) return fmi2Error;                                                                   \
            *before = inst->v;                                                                               \
        }                                                                                                    \
        for (size_t j = 0; j < nvr; j++) ASSIGN_SET;                                                        \
        t->outputs_stale = 1;                                                                                \
        fmi2Status status = fmi2OK;                                                                          \
        if (changed) {                                                                                       \
            if (!twin_retune_or_restore(inst, before, changed, "fmi2Set" #TYPE)) status = fmi2Error;          \
            inst->callbacks.freeMemory(before);                                                              \
        }                                                                                                    \
        return status;                                                                                       \
    }

#define QCS_FMI2_TWIN_FUNCTIONS_EXPANSION()                                                                             \
    QCS_FMI2_INSTANCE_FUNCTIONS(TWIN_GUID, twin_init_instance, QCS_NOTHING)                                  \
                                                                                                             \
    QCS_FMI2_SETUP_AND_TERMINATE()                                                                           \
                                                                                                             \
    fmi2Status fmi2EnterInitializationMode(fmi2Component c) {                                                \
        Instance *inst = c;                                                                                  \
        if (!inst || !phase_allowed(inst, "fmi2EnterInitializationMode", IN(INSTANTIATED))) return fmi2Error; \
        inst->v.phase = INITIALIZATION;                                                                    \
        inst->v.t.outputs_stale = 1;                                                                         \
        return fmi2OK;                                                                                       \
    }                                                                                                        \
                                                                                                             \
    fmi2Status fmi2ExitInitializationMode(fmi2Component c) {                                                 \
        Instance *inst = c;                                                                                  \
        if (!inst || !phase_allowed(inst, "fmi2ExitInitializationMode", IN(INITIALIZATION))) return fmi2Error; \
        return twin_exit_initialization(inst) ? fmi2OK : fmi2Error;                                          \
    }                                                                                                        \
                                                                                                             \
    fmi2Status fmi2Reset(fmi2Component c) {                                                                  \
        Instance *inst = c;                                                                                  \
        if (!inst) return fmi2Error;                                                                         \
        twin_init_instance(inst);                                                                            \
        return fmi2OK;                                                                                       \
    }                                                                                                        \
                                                                                                             \
    QCS_TWIN_GET_SET(Real, TWIN_REAL, value[j] = t->reals[vr[j]], t->reals[vr[j]] = value[j])               \
    QCS_TWIN_GET_SET(Integer, TWIN_INTEGER, value[j] = t->ints[vr[j]], t->ints[vr[j]] = value[j])           \
    QCS_TWIN_GET_SET(Boolean, TWIN_BOOLEAN, value[j] = t->bools[vr[j]], t->bools[vr[j]] = value[j] != fmi2False) \
    QCS_TWIN_GET_SET(String, TWIN_STRING, value[j] = t->strings[vr[j]], strcpy(t->strings[vr[j]], value[j]))  \
                                                                                                             \
    fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize, \
                          fmi2Boolean noSetFMUStatePriorToCurrentPoint) {                                    \
        (void)noSetFMUStatePriorToCurrentPoint;                                                              \
        Instance *inst = c;                                                                                  \
        if (!inst || !phase_allowed(inst, "fmi2DoStep", IN(STEPPING))) return fmi2Error;                     \
        if (!twin_do_step(inst, currentCommunicationPoint, communicationStepSize)) return fmi2Error;         \
        inst->v.time = currentCommunicationPoint + communicationStepSize;                                  \
        return fmi2OK;                                                                                       \
    }                                                                                                        \
                                                                                                             \
    QCS_FMI2_NO_DERIVATIVES()                                                                                \
    QCS_TWIN_STATUS_AND_STATE()

/* The status functions and the FMU state (the Values struct; serialized behind a header). */
#define QCS_TWIN_STATUS_AND_STATE()                                                                           \
    QCS_FMI2_STATUS_FUNCTIONS(QCS_NEVER) /* a twin never asks to stop */                                      \
    QCS_FMI2_STATE_FUNCTIONS(twin_get_state, twin_set_state, twin_free_state, twin_serialized_size,          \
                             twin_serialize_state, twin_deserialize_state)

QCS_FMI2_TWIN_FUNCTIONS_EXPANSION()

#endif /* the FMI 2 functions */
