/* FMI 2.0 co-simulation binary of this project's pythonfmu FMUs (Linux), replacing pythonfmu 0.7.0's
 * libpythonfmu-export.so.  It drives the same Python slave object with the same calls (pythonfmu's
 * Fmi2Slave: set_real, do_step, get_real, ...), so values are bit-identical; what differs is how the
 * interpreter is found, started and left:
 *
 * - In a Python host (fmpy, the orchestrator) the process's interpreter is used, as before.
 * - In any other host (libcosim, OMSimulator, Simulink, a bare C program) the library loads libpython
 *   itself (RTLD_GLOBAL, so numpy's extension modules resolve against it): the one recorded at build time
 *   in resources/qcs_python.txt, else the system's libpython3.X.  The Python home is the prefix that
 *   libpython belongs to, not whatever "python3" is first on PATH (with a pyenv libpython and Debian's
 *   /usr/bin/python3 on PATH, Python's own search picks /usr's standard library: "No module named 'math'").
 *   The build environment's site-packages recorded there are added, so numpy is found without PYTHONPATH.
 * - The interpreter is never finalised.  pythonfmu 0.7.0 finalises it at library unload from a static
 *   std::shared_ptr that is destroyed twice at exit (once by its C++ static destructor, once by an
 *   __attribute__((destructor)) that assigns nullptr to the already destroyed object), which writes into
 *   freed heap and aborts the host ("free(): corrupted unsorted chunks").  Finalising is not worth having
 *   anyway: numpy cannot be imported again after Py_Finalize in one process, so a host that unloads and
 *   reloads an FMU would break.  The OS reclaims the interpreter at exit; buffered Python stdout/stderr is
 *   flushed at every fmi2FreeInstance.
 *
 * No Python header and no link-time libpython: every C-API function is resolved at run time with dlsym
 * (stable-ABI functions only, reference counts through Py_IncRef/Py_DecRef), so one binary serves any
 * CPython 3.8+ and the library loads in a process that has no Python yet.
 *
 * All of that is qcs_python_embed.h, which the FMI 3.0 binary (qcs_fmi3_python.c) shares; this file is the
 * FMI 2.0 interface on it.
 */

#define _GNU_SOURCE /* dladdr, before any system header */
#include "fmi2Functions.h"

#define QCS_BINARY_NAME "qcs_fmi2_python"
#define QCS_HOST_FIELDS fmi2CallbackFunctions cb;
#include "qcs_python_embed.h"

/* The FMI logger takes a printf format: a message containing '%' is passed with '%' doubled. */
static void emit(const fmi2CallbackFunctions *cb, const char *instance, fmi2Status status, const char *category,
                 const char *text)
{
    if (!cb || !cb->logger) return;
    if (!strchr(text, '%')) {
        cb->logger(cb->componentEnvironment, instance, status, category, text);
        return;
    }
    size_t n = strlen(text);
    char *escaped = malloc(2 * n + 1);
    if (!escaped) return;
    char *o = escaped;
    for (const char *p = text; *p; p++) {
        if (*p == '%') *o++ = '%';
        *o++ = *p;
    }
    *o = '\0';
    cb->logger(cb->componentEnvironment, instance, status, category, escaped);
    free(escaped);
}

static int host_emit(const Slave *s, int status, const char *category, const char *text)
{
    if (!s->cb.logger) return 0;
    emit(&s->cb, s->name, (fmi2Status)status, category, text);
    return 1;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    (void)fmuGUID;
    const char *name = instanceName ? instanceName : "";
    if (fmuType != fmi2CoSimulation) {
        emit(functions, name, fmi2Error, NULL, "this FMU supports co-simulation only");
        return NULL;
    }
    if (!functions) return NULL;
    Slave *s = new_slave("fmi2Instantiate", name, fmuResourceLocation, visible, loggingOn);
    if (!s) return NULL;
    s->cb = *functions;
    if (!start_slave(s)) {
        free_slave(s);
        return NULL;
    }
    return s;
}

void fmi2FreeInstance(fmi2Component c) { release_slave(c); }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    return set_debug_logging(c, loggingOn, nCategories, categories);
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    return setup_experiment(c, __func__, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return call_slave(c, __func__, n_enter_init); }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return call_slave(c, __func__, n_exit_init); }
fmi2Status fmi2Terminate(fmi2Component c) { return call_slave(c, __func__, n_terminate); }
fmi2Status fmi2Reset(fmi2Component c) { return reset_slave(c, __func__); }

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    return do_step(c, __func__, currentCommunicationPoint, communicationStepSize);
}

QCS_SETTER(booleans, fmi2Boolean, 2, n_set_boolean, MAKE_BOOLEAN)
QCS_GETTER(booleans, fmi2Boolean, 2, n_get_boolean, value[i] = p_PyObject_IsTrue(item) > 0 ? fmi2True : fmi2False)

#define ACCESS(fmi_type, ours, ctype, cconst)                                              \
    fmi2Status fmi2Set##fmi_type(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const ctype value[]) \
    {                                                                                      \
        return set_##ours(c, __func__, vr, nvr, value);                                    \
    }                                                                                      \
    fmi2Status fmi2Get##fmi_type(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, cconst ctype value[]) \
    {                                                                                      \
        return get_##ours(c, __func__, vr, nvr, value);                                    \
    }
ACCESS(Real, reals, fmi2Real, )
ACCESS(Integer, integers, fmi2Integer, )
ACCESS(Boolean, booleans, fmi2Boolean, )
ACCESS(String, strings, fmi2String, )

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state) { return get_state(c, __func__, state); }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state) { return set_state(c, __func__, state); }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    (void)c;
    return free_state(state);
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size)
{
    return serialized_state_size(c, __func__, state, size);
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size)
{
    return serialize_state(c, __func__, state, bytes, size);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *state)
{
    return deserialize_state(c, __func__, serializedState, size, state);
}

/* ------------------------------------------------------------------------------- status inquiries */

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Real *value)
{
    Slave *s = c;
    if (kind == fmi2LastSuccessfulTime) {
        *value = s->last_successful_time;
        return fmi2OK;
    }
    slave_logf(s, fmi2Discard, "Invalid status inquiry for fmi2GetRealStatus");
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Boolean *value)
{
    Slave *s = c;
    if (kind == fmi2Terminated) {
        *value = s->wants_to_terminate ? fmi2True : fmi2False;
        return fmi2OK;
    }
    slave_logf(s, fmi2Discard, "FMI function not supported: fmi2GetBooleanStatus");
    return fmi2Discard;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Status *value)
{
    (void)kind, (void)value;
    slave_logf(c, fmi2Error, "FMI function not supported: fmi2GetStatus");
    return fmi2Error;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Integer *value)
{
    (void)kind, (void)value;
    slave_logf(c, fmi2Discard, "FMI function not supported: fmi2GetIntegerStatus");
    return fmi2Discard;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind kind, fmi2String *value)
{
    (void)kind, (void)value;
    slave_logf(c, fmi2Discard, "FMI function not supported: fmi2GetStringStatus");
    return fmi2Discard;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    slave_logf(c, fmi2Error, "FMI function not supported: fmi2CancelStep");
    return fmi2Error;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    slave_logf(c, fmi2Error, "FMI function not supported: fmi2GetDirectionalDerivative");
    return fmi2Error;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    slave_logf(c, fmi2Error, "FMI function not supported: fmi2SetRealInputDerivatives");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    slave_logf(c, fmi2Error, "FMI function not supported: fmi2GetRealOutputDerivatives");
    return fmi2Error;
}
