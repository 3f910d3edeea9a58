/* SignalSourceC: the FMI 2.0 co-simulation wrapper of signal_source_model.c, the native twin of the pythonfmu
 * SignalSource (fmus/components/signal_source_fmu.py): the same variables (modelDescription.xml), the same
 * parameter checks with the same messages (prefixed "SignalSourceC: "), the same values bit for bit, FMU state
 * get/set/serialize. As in the Python shell, the output after a step ending at t is y(t), and y(0) from
 * initialization on (whatever the experiment's start time). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "signal_source_model.h"

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define SIGNAL_SOURCE_GUID "{4debb9c9-d849-4a2d-a5db-edee91e5ee68}"
#define MODEL "SignalSourceC"
#include "qcs_fmi2_common.h"
#include "qcs_python_text.h"

/* Value references, as in modelDescription.xml (those of the Python SignalSource). */
#define VR_SHAPE 0
#define VR_AMPLITUDE 1
#define VR_OFFSET 2
#define VR_START_TIME 3
#define VR_FREQUENCY 4
#define VR_PHASE 5
#define VR_Y 6
#define N_REALS (VR_Y + 1) /* reals[vr] for vr 1..6; reals[0] unused (the String) */

#define MAX_SHAPE_LENGTH 127

/* Everything an FMU state holds; plain values, so a state is a copy. */
typedef struct {
    fmi2Real reals[N_REALS];
    char shape[MAX_SHAPE_LENGTH + 1];
    SignalSourceModel model; /* built at initialization */
    int outputs_stale;       /* in Initialization Mode: something was set since the outputs were computed */
    Phase phase;
    fmi2Real time;
} Values;

QCS_FMI2_INSTANCE_TYPE()

#define STATE_MAGIC 0x53535351u /* "QSSS" */
static const char *const REAL_NAMES[N_REALS] = {"shape", "amplitude", "offset", "start_time", "frequency", "phase",
                                                "y"};

static void set_defaults(Values *v) {
    memset(v, 0, sizeof *v);
    strcpy(v->shape, "step");
    v->reals[VR_AMPLITUDE] = 1.0;
    v->reals[VR_FREQUENCY] = 1.0;
    v->outputs_stale = 1;
    v->phase = INSTANTIATED;
}

/* SignalSource.initialize after FmuShell.check_parameters in declaration order: shape (allowed strings),
 * frequency (>= 0); amplitude, offset, start_time and phase have no bounds. */
static int initialize_outputs(Instance *inst) {
    Values *v = &inst->v;
    const fmi2Real *r = v->reals;
    int shape = -1;
    for (int s = 0; s < N_SHAPES; s++)
        if (strcmp(v->shape, SHAPE_NAMES[s]) == 0) shape = s;
    char value[300], why[400];
    if (shape < 0) {
        py_str_repr(v->shape, value, sizeof value);
        log_error(inst, MODEL ": parameter shape = %s: allowed values are %s, %s, %s, %s, %s", value, SHAPE_NAMES[0],
                  SHAPE_NAMES[1], SHAPE_NAMES[2], SHAPE_NAMES[3], SHAPE_NAMES[4]);
        return 0;
    }
    const double frequency = r[VR_FREQUENCY];
    if (isnan(frequency) || !(frequency >= 0.0)) {
        py_format_value(frequency, value, sizeof value);
        log_error(inst, MODEL ": parameter frequency = %s: must be %s", value, isnan(frequency) ? "a number" : ">= 0");
        return 0;
    }
    if (!signal_source_init(&v->model, (Shape)shape, r[VR_AMPLITUDE], r[VR_OFFSET], r[VR_START_TIME], frequency,
                            r[VR_PHASE], why, sizeof why)) {
        log_error(inst, MODEL ": %s", why);
        return 0;
    }
    v->reals[VR_Y] = signal_source_value(&v->model, 0.0);
    v->outputs_stale = 0;
    return 1;
}

QCS_FMI2_OUTPUTS_READY()

/* ------------------------------------------------------------------------- instance */
QCS_FMI2_INITIALIZATION_MODE(SIGNAL_SOURCE_GUID, QCS_NOTHING)

/* ------------------------------------------------------------------------- values */
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetReal", ANY_PHASE)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++)
        if (vr[j] < VR_AMPLITUDE || vr[j] > VR_Y) {
            log_error(inst, MODEL ": fmi2GetReal: no Real variable has value reference %u", vr[j]);
            return fmi2Error;
        }
    if (!outputs_ready(inst)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) value[j] = inst->v.reals[vr[j]];
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetReal", BEFORE_STEPPING | IN(STEPPING))) return fmi2Error;
    /* Check everything first: a refused call changes nothing. */
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] < VR_AMPLITUDE || vr[j] >= VR_Y) {
            log_error(inst, MODEL ": fmi2SetReal: %s", vr[j] == VR_Y ? "the output y cannot be set"
                      : "no Real parameter has this value reference");
            return fmi2Error;
        }
        if (inst->v.phase == STEPPING) {
            log_error(inst, MODEL ": parameter %s is fixed after initialization", REAL_NAMES[vr[j]]);
            return fmi2Error;
        }
    }
    for (size_t j = 0; j < nvr; j++) inst->v.reals[vr[j]] = value[j];
    inst->v.outputs_stale = 1;
    return fmi2OK;
}

QCS_FMI2_NO_VARIABLES(Integer)

QCS_FMI2_NO_VARIABLES(Boolean)

QCS_FMI2_ONE_STRING_PARAMETER(VR_SHAPE, shape, "shape", MAX_SHAPE_LENGTH, SHAPE_NAMES, N_SHAPES)

/* ------------------------------------------------------------------------- stepping */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2DoStep", IN(STEPPING))) return fmi2Error;
    inst->v.reals[VR_Y] = signal_source_value(&inst->v.model, currentCommunicationPoint + communicationStepSize);
    inst->v.time = currentCommunicationPoint + communicationStepSize;
    return fmi2OK;
}

QCS_FMI2_NO_DERIVATIVES()

QCS_FMI2_STATUS_FUNCTIONS(QCS_NEVER)

/* ------------------------------------------------------------------------- FMU state */
/* A state this binary wrote: its phase known, its model of a size the arrays hold (0 before initialization). */
static int plausible(const Values *v) {
    return (unsigned)v->phase <= TERMINATED && (unsigned)v->model.shape < N_SHAPES &&
           memchr(v->shape, '\0', sizeof v->shape) != NULL;
}

QCS_FMI2_SERIALIZED_VALUES(STATE_MAGIC, plausible)
