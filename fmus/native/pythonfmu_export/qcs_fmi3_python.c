/* FMI 3.0 co-simulation binary of this project's pythonfmu FMUs (Linux), beside the FMI 2.0 one
 * (qcs_fmi2_python.c).  It drives the same Python slave object (pythonfmu's Fmi2Slave: set_real, do_step,
 * get_real, ...) through the same embedding (qcs_python_embed.h: the interpreter found without a matching Python
 * on the host, never finalised), so one slave class serves both FMI versions and their values are bit-identical
 * (docs/explanation/fmi3-python.md says why this and not pythonfmu3).
 *
 * The FMU's FMI 3 model description is generated from its FMI 2 one (orchestrator/fmi/fmi3_description.py): an
 * array sits at the FMI 2 value reference of its first element, its elements at the consecutive ones, and the
 * independent variable "time" after the last.  So each fmi3Get/Set of a Float64, Int32, Boolean or String
 * variable is the FMI 2 call on the value references of its elements; the table of the variables (their value
 * references, sizes and types) is read from the model description once per instance.
 *
 * Co-Simulation only, without Event Mode and without early return (hasEventMode and mightReturnEarlyFromDoStep
 * are false): an instantiation that asks for either is refused with a message.
 */
#define _GNU_SOURCE /* dladdr, before any system header */
#include "fmi3Functions.h"

#define QCS_BINARY_NAME "qcs_fmi3_python"
#define QCS_HOST_FIELDS                                                                    \
    fmi3InstanceEnvironment environment;                                                   \
    fmi3LogMessageCallback log_message;                                                    \
    double time;           /* of the independent variable: the start time, then each step's end */ \
    size_t n_table;        /* variables are described for value references below this */  \
    unsigned *elements_of; /* by value reference: the variable's number of elements, 0: none */ \
    signed char *type_of;  /* by value reference: see fmi3_layout in qcs_python_embed.h */ \
    fmi3ValueReference time_vr;                                                            \
    QcsVr *expanded;       /* the FMI 2 value references of the last call's elements */    \
    size_t expanded_cap;
#include "qcs_python_embed.h"

enum { TYPE_FLOAT64 = 0, TYPE_INT32 = 1, TYPE_BOOLEAN = 2, TYPE_STRING = 3, TYPE_TIME = -1 };
static const char *const TYPE_NAMES[] = {"Float64", "Int32", "Boolean", "String"};

static int host_emit(const Slave *s, int status, const char *category, const char *text)
{
    if (!s->log_message) return 0;
    s->log_message(s->environment, (fmi3Status)status, category, text); /* not a format, unlike FMI 2's */
    return 1;
}

static void free_host_fields(Slave *s)
{
    free(s->elements_of), free(s->type_of), free(s->expanded);
    s->elements_of = NULL, s->type_of = NULL, s->expanded = NULL;
}

/* The variable table from the model description (fmi3_layout); 0 after logging why. */
static int read_layout(Slave *s)
{
    int gil = p_PyGILState_Ensure();
    PyObject *res = p_PyUnicode_DecodeFSDefault(s->resources);
    PyObject *flat = res ? p_PyObject_CallFunctionObjArgs(g_fmi3_layout, res, NULL) : NULL;
    decref(res);
    Py_ssize_t n = flat ? p_PyList_Size(flat) : -1;
    long max_vr = -1;
    for (Py_ssize_t i = 0; i + 2 < n; i += 3) {
        long vr = p_PyLong_AsLong(p_PyList_GetItem(flat, i)), count = p_PyLong_AsLong(p_PyList_GetItem(flat, i + 1));
        if (vr < 0 || count < 0 || vr > 0x7fffffffL - count) {
            if (!p_PyErr_Occurred()) p_PyErr_SetString(g_value_error, "a value reference or size out of range");
            break;
        }
        if (vr + count - 1 > max_vr) max_vr = vr + (count ? count : 1) - 1;
    }
    int ok = flat && !p_PyErr_Occurred();
    if (ok) {
        s->n_table = (size_t)(max_vr + 1);
        s->elements_of = calloc(s->n_table + 1, sizeof *s->elements_of);
        s->type_of = calloc(s->n_table + 1, sizeof *s->type_of);
        ok = s->elements_of && s->type_of;
        for (Py_ssize_t i = 0; ok && i + 2 < n; i += 3) {
            long vr = p_PyLong_AsLong(p_PyList_GetItem(flat, i));
            s->elements_of[vr] = (unsigned)p_PyLong_AsLong(p_PyList_GetItem(flat, i + 1));
            s->type_of[vr] = (signed char)p_PyLong_AsLong(p_PyList_GetItem(flat, i + 2));
            if (s->type_of[vr] == TYPE_TIME) s->time_vr = (fmi3ValueReference)vr;
        }
    }
    if (!ok) {
        s->instantiating = 1;
        if (p_PyErr_Occurred()) python_failed(s, s->instantiate);
        else slave_log(s, QCS_FATAL, "", "out of memory for the table of variables");
        s->instantiating = 0;
    }
    decref(flat);
    p_PyGILState_Release(gil);
    return ok;
}

/* The FMI 2 value references of the elements of the variables vr[] (of type ``type``) into s->expanded; their
 * number, which must be n_values; -1 after logging why. */
static long expand(Slave *s, const char *fn, int type, const fmi3ValueReference vr[], size_t nvr, size_t n_values)
{
    size_t total = 0;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] >= s->n_table || !s->elements_of[vr[i]] || s->type_of[vr[i]] != type) {
            const char *what = vr[i] < s->n_table && s->elements_of[vr[i]] ?
                (s->type_of[vr[i]] == TYPE_TIME ? "the independent variable time" :
                 s->type_of[vr[i]] >= 0 ? TYPE_NAMES[(int)s->type_of[vr[i]]] : "of a type this FMU does not use")
                : "no variable";
            slave_logf(s, QCS_ERROR, "%s: value reference %u is %s, not a %s variable", fn, vr[i], what,
                       TYPE_NAMES[type]);
            return -1;
        }
        total += s->elements_of[vr[i]];
    }
    if (total != n_values) {
        slave_logf(s, QCS_ERROR, "%s: %zu values for variables of %zu elements", fn, n_values, total);
        return -1;
    }
    if (total > s->expanded_cap) {
        QcsVr *grown = realloc(s->expanded, total * sizeof *grown);
        if (!grown) {
            slave_logf(s, QCS_ERROR, "%s: out of memory for %zu value references", fn, total);
            return -1;
        }
        s->expanded = grown, s->expanded_cap = total;
    }
    size_t k = 0;
    for (size_t i = 0; i < nvr; i++)
        for (unsigned e = 0; e < s->elements_of[vr[i]]; e++) s->expanded[k++] = vr[i] + e;
    return (long)total;
}

static int has_time(const Slave *s, const fmi3ValueReference vr[], size_t nvr)
{
    for (size_t i = 0; i < nvr; i++)
        if (vr[i] < s->n_table && s->elements_of[vr[i]] && s->type_of[vr[i]] == TYPE_TIME) return 1;
    return 0;
}

/* ------------------------------------------------------------------------------------ instantiation */

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate)
{
    (void)instantiationToken, (void)requiredIntermediateVariables, (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    Slave *s = new_slave("fmi3InstantiateCoSimulation", instanceName ? instanceName : "", resourcePath, visible,
                         loggingOn);
    if (!s) return NULL;
    s->environment = instanceEnvironment;
    s->log_message = logMessage;
    if (eventModeUsed || earlyReturnAllowed) {
        report_start_failure(s, QCS_ERROR, eventModeUsed ?
            "eventModeUsed = true: this FMU has no Event Mode (hasEventMode=\"false\"); instantiate it with "
            "eventModeUsed = false" :
            "earlyReturnAllowed = true: this FMU never returns early from fmi3DoStep "
            "(mightReturnEarlyFromDoStep=\"false\"); instantiate it with earlyReturnAllowed = false");
        free_slave(s);
        return NULL;
    }
    if (!start_slave(s)) {
        free_slave(s);
        return NULL;
    }
    if (!read_layout(s)) {
        free_host_fields(s);
        release_slave(s);
        return NULL;
    }
    return s;
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, NULL, "this FMU supports Co-Simulation only, not Model Exchange");
    (void)instanceName;
    return NULL;
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, NULL,
                   "this FMU supports Co-Simulation only, not Scheduled Execution");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    Slave *s = instance;
    if (!s) return;
    free_host_fields(s);
    release_slave(s);
}

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    return instance ? (fmi3Status)set_debug_logging(instance, loggingOn, nCategories, categories) : fmi3Error;
}

/* ------------------------------------------------------------------------------------------ modes */

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    Slave *s = instance;
    if (!s) return fmi3Error;
    int status = setup_experiment(s, __func__, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
    if (status > QCS_WARNING) return (fmi3Status)status;
    s->time = startTime;
    return (fmi3Status)call_slave(s, __func__, n_enter_init);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    return instance ? (fmi3Status)call_slave(instance, __func__, n_exit_init) : fmi3Error;
}

fmi3Status fmi3Terminate(fmi3Instance instance)
{
    return instance ? (fmi3Status)call_slave(instance, __func__, n_terminate) : fmi3Error;
}

fmi3Status fmi3Reset(fmi3Instance instance)
{
    Slave *s = instance;
    if (!s) return fmi3Error;
    s->time = 0.0;
    return (fmi3Status)reset_slave(s, __func__);
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    Slave *s = instance;
    if (!s) return fmi3Error;
    int status = do_step(s, __func__, currentCommunicationPoint, communicationStepSize);
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    /* pythonfmu: a do_step that returns False asks to stop (FMI 2: fmi2Discard, fmi2Terminated) */
    if (terminateSimulation) *terminateSimulation = status == QCS_DISCARD ? fmi3True : fmi3False;
    if (status <= QCS_DISCARD) s->time = s->last_successful_time;
    if (lastSuccessfulTime) *lastSuccessfulTime = s->time;
    return (fmi3Status)status;
}

/* ------------------------------------------------------------------------------- variable access */

QCS_SETTER(booleans, fmi3Boolean, 2, n_set_boolean, MAKE_BOOLEAN)
QCS_GETTER(booleans, fmi3Boolean, 2, n_get_boolean, value[i] = p_PyObject_IsTrue(item) > 0)

/* fmi3Get/Set<FMI_TYPE> on get_/set_<ours> of the elements; the time can be read as a Float64 */
#define ACCESS(FMI_TYPE, CODE, ours, CTYPE)                                                \
    fmi3Status fmi3Get##FMI_TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                                 CTYPE values[], size_t nValues)                           \
    {                                                                                      \
        Slave *s = instance;                                                               \
        if (!s) return fmi3Error;                                                          \
        if (CODE == TYPE_FLOAT64 && has_time(s, vr, nvr)) return get_with_time(s, vr, nvr, (void *)values, nValues); \
        long n = expand(s, __func__, CODE, vr, nvr, nValues);                              \
        return n < 0 ? fmi3Error : (fmi3Status)get_##ours(s, __func__, s->expanded, (size_t)n, values); \
    }                                                                                      \
    fmi3Status fmi3Set##FMI_TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                                 const CTYPE values[], size_t nValues)                     \
    {                                                                                      \
        Slave *s = instance;                                                               \
        if (!s) return fmi3Error;                                                          \
        long n = expand(s, __func__, CODE, vr, nvr, nValues);                              \
        return n < 0 ? fmi3Error : (fmi3Status)set_##ours(s, __func__, s->expanded, (size_t)n, values); \
    }

static fmi3Status get_with_time(Slave *s, const fmi3ValueReference vr[], size_t nvr, double values[],
                                size_t nValues);
ACCESS(Float64, TYPE_FLOAT64, reals, fmi3Float64)
ACCESS(Int32, TYPE_INT32, integers, fmi3Int32)
ACCESS(Boolean, TYPE_BOOLEAN, booleans, fmi3Boolean)
ACCESS(String, TYPE_STRING, strings, fmi3String)

/* A fmi3GetFloat64 that names the time among other variables: one variable at a time. */
static fmi3Status get_with_time(Slave *s, const fmi3ValueReference vr[], size_t nvr, double values[],
                                size_t nValues)
{
    size_t k = 0;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] == s->time_vr) {
            if (k >= nValues) break;
            values[k++] = s->time;
            continue;
        }
        size_t n = vr[i] < s->n_table ? s->elements_of[vr[i]] : 0;
        if (k + n > nValues) break;
        fmi3Status status = fmi3GetFloat64(s, &vr[i], 1, values + k, n);
        if (status > fmi3Warning) return status;
        k += n;
    }
    if (k != nValues) {
        slave_logf(s, QCS_ERROR, "fmi3GetFloat64: %zu values for variables of a different number of elements",
                   nValues);
        return fmi3Error;
    }
    return fmi3OK;
}

/* The types no variable of these FMUs has: an empty call is fine, a value reference refused. */
static fmi3Status no_variables(Slave *s, const char *fn, const char *type, const fmi3ValueReference vr[],
                               size_t nvr)
{
    if (!s) return fmi3Error;
    if (nvr == 0) return fmi3OK;
    slave_logf(s, QCS_ERROR, "%s: this FMU has no %s variables (value reference %u)", fn, type, vr[0]);
    return fmi3Error;
}

#define NO_VARIABLES(TYPE)                                                                 \
    fmi3Status fmi3Get##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                             fmi3##TYPE values[], size_t nValues)                          \
    {                                                                                      \
        (void)values, (void)nValues;                                                       \
        return no_variables(instance, __func__, #TYPE, vr, nvr);                           \
    }                                                                                      \
    fmi3Status fmi3Set##TYPE(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, \
                             const fmi3##TYPE values[], size_t nValues)                    \
    {                                                                                      \
        (void)values, (void)nValues;                                                       \
        return no_variables(instance, __func__, #TYPE, vr, nvr);                           \
    }
NO_VARIABLES(Float32)
NO_VARIABLES(Int8)
NO_VARIABLES(UInt8)
NO_VARIABLES(Int16)
NO_VARIABLES(UInt16)
NO_VARIABLES(UInt32)
NO_VARIABLES(Int64)
NO_VARIABLES(UInt64)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues)
{
    (void)valueSizes, (void)values, (void)nValues;
    return no_variables(instance, __func__, "Binary", vr, nvr);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues)
{
    (void)valueSizes, (void)values, (void)nValues;
    return no_variables(instance, __func__, "Binary", vr, nvr);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[])
{
    (void)values;
    return no_variables(instance, __func__, "Clock", vr, nvr);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[])
{
    (void)values;
    return no_variables(instance, __func__, "Clock", vr, nvr);
}

/* ------------------------------------------------------------------------------------- FMU state */

fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    return instance && FMUState ? (fmi3Status)get_state(instance, __func__, FMUState) : fmi3Error;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState)
{
    return instance ? (fmi3Status)set_state(instance, __func__, FMUState) : fmi3Error;
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *FMUState)
{
    (void)instance;
    return (fmi3Status)free_state(FMUState);
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t *size)
{
    return instance ? (fmi3Status)serialized_state_size(instance, __func__, FMUState, size) : fmi3Error;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size)
{
    return instance ? (fmi3Status)serialize_state(instance, __func__, FMUState, (char *)serializedState, size)
                    : fmi3Error;
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState *FMUState)
{
    return instance ? (fmi3Status)deserialize_state(instance, __func__, (const char *)serializedState, size,
                                                    FMUState)
                    : fmi3Error;
}

/* ------------------------------------------------------------- what the model description rules out */

static fmi3Status refuse(fmi3Instance instance, const char *fn, const char *why)
{
    if (instance) slave_logf(instance, QCS_ERROR, "%s: %s", fn, why);
    return fmi3Error;
}

/* One line each: the parameters are unused (this file is compiled without -Wunused-parameter). */
#define REFUSE(NAME, WHY, PARAMETERS) \
    fmi3Status NAME PARAMETERS { return refuse(instance, #NAME, WHY); }
#define NO_EVENT_MODE "this FMU has no Event Mode (hasEventMode=\"false\")"
#define NO_CLOCKS "this FMU has no clocks"
#define CS_ONLY "this FMU supports Co-Simulation only"

REFUSE(fmi3EnterEventMode, NO_EVENT_MODE, (fmi3Instance instance))
REFUSE(fmi3EnterStepMode, NO_EVENT_MODE, (fmi3Instance instance))
REFUSE(fmi3EvaluateDiscreteStates, NO_EVENT_MODE, (fmi3Instance instance))
REFUSE(fmi3UpdateDiscreteStates, NO_EVENT_MODE, (fmi3Instance instance, fmi3Boolean *a, fmi3Boolean *b,
       fmi3Boolean *c, fmi3Boolean *d, fmi3Boolean *e, fmi3Float64 *f))
REFUSE(fmi3EnterConfigurationMode, "this FMU has no structural parameters", (fmi3Instance instance))
REFUSE(fmi3ExitConfigurationMode, "this FMU has no structural parameters", (fmi3Instance instance))
REFUSE(fmi3GetNumberOfVariableDependencies, "it provides no variable dependencies",
       (fmi3Instance instance, fmi3ValueReference a, size_t *b))
REFUSE(fmi3GetVariableDependencies, "it provides no variable dependencies",
       (fmi3Instance instance, fmi3ValueReference a, size_t b[], fmi3ValueReference c[], size_t d[],
        fmi3DependencyKind e[], size_t f))
REFUSE(fmi3GetDirectionalDerivative, "it provides no directional derivatives",
       (fmi3Instance instance, const fmi3ValueReference a[], size_t b, const fmi3ValueReference c[], size_t d,
        const fmi3Float64 e[], size_t f, fmi3Float64 g[], size_t h))
REFUSE(fmi3GetAdjointDerivative, "it provides no adjoint derivatives",
       (fmi3Instance instance, const fmi3ValueReference a[], size_t b, const fmi3ValueReference c[], size_t d,
        const fmi3Float64 e[], size_t f, fmi3Float64 g[], size_t h))
REFUSE(fmi3GetOutputDerivatives, "it provides no output derivatives (maxOutputDerivativeOrder=\"0\")",
       (fmi3Instance instance, const fmi3ValueReference a[], size_t b, const fmi3Int32 c[], fmi3Float64 d[],
        size_t e))
REFUSE(fmi3GetIntervalDecimal, NO_CLOCKS,
       (fmi3Instance instance, const fmi3ValueReference a[], size_t b, fmi3Float64 c[], fmi3IntervalQualifier d[]))
REFUSE(fmi3GetIntervalFraction, NO_CLOCKS, (fmi3Instance instance, const fmi3ValueReference a[], size_t b,
       fmi3UInt64 c[], fmi3UInt64 d[], fmi3IntervalQualifier e[]))
REFUSE(fmi3GetShiftDecimal, NO_CLOCKS, (fmi3Instance instance, const fmi3ValueReference a[], size_t b,
       fmi3Float64 c[]))
REFUSE(fmi3GetShiftFraction, NO_CLOCKS, (fmi3Instance instance, const fmi3ValueReference a[], size_t b,
       fmi3UInt64 c[], fmi3UInt64 d[]))
REFUSE(fmi3SetIntervalDecimal, NO_CLOCKS, (fmi3Instance instance, const fmi3ValueReference a[], size_t b,
       const fmi3Float64 c[]))
REFUSE(fmi3SetIntervalFraction, NO_CLOCKS, (fmi3Instance instance, const fmi3ValueReference a[], size_t b,
       const fmi3UInt64 c[], const fmi3UInt64 d[]))
REFUSE(fmi3SetShiftDecimal, NO_CLOCKS, (fmi3Instance instance, const fmi3ValueReference a[], size_t b,
       const fmi3Float64 c[]))
REFUSE(fmi3SetShiftFraction, NO_CLOCKS, (fmi3Instance instance, const fmi3ValueReference a[], size_t b,
       const fmi3UInt64 c[], const fmi3UInt64 d[]))
REFUSE(fmi3ActivateModelPartition, CS_ONLY, (fmi3Instance instance, fmi3ValueReference a, fmi3Float64 b))
REFUSE(fmi3EnterContinuousTimeMode, CS_ONLY, (fmi3Instance instance))
REFUSE(fmi3CompletedIntegratorStep, CS_ONLY, (fmi3Instance instance, fmi3Boolean a, fmi3Boolean *b,
       fmi3Boolean *c))
REFUSE(fmi3SetTime, CS_ONLY, (fmi3Instance instance, fmi3Float64 a))
REFUSE(fmi3SetContinuousStates, CS_ONLY, (fmi3Instance instance, const fmi3Float64 a[], size_t b))
REFUSE(fmi3GetContinuousStateDerivatives, CS_ONLY, (fmi3Instance instance, fmi3Float64 a[], size_t b))
REFUSE(fmi3GetEventIndicators, CS_ONLY, (fmi3Instance instance, fmi3Float64 a[], size_t b))
REFUSE(fmi3GetContinuousStates, CS_ONLY, (fmi3Instance instance, fmi3Float64 a[], size_t b))
REFUSE(fmi3GetNominalsOfContinuousStates, CS_ONLY, (fmi3Instance instance, fmi3Float64 a[], size_t b))
REFUSE(fmi3GetNumberOfEventIndicators, CS_ONLY, (fmi3Instance instance, size_t *a))
REFUSE(fmi3GetNumberOfContinuousStates, CS_ONLY, (fmi3Instance instance, size_t *a))
