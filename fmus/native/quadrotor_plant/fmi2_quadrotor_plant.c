/* QuadrotorPlantC: the FMI 2.0 co-simulation wrapper of quadrotor_plant_model.c, the native twin of the pythonfmu
 * QuadrotorPlant (fmus/components/quadrotor_plant_fmu.py).
 *
 * The variables are those of modelDescription.xml (the Python FMU's: names, value references, causality,
 * variability, start values). The FMU behaves as the Python shell does: parameters are set freely before
 * fmi2ExitInitializationMode and refused after it (none is tunable); a read in Initialization Mode initializes
 * the model from the parameters set so far, so outputs are valid there; fmi2ExitInitializationMode refuses bad
 * parameters with the Python FMU's one-line message, prefixed "QuadrotorPlantC: ", and the instance stays usable;
 * fmi2DoStep steps the model with the inputs held and publishes the outputs. The FMU state is the Values struct.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "quadrotor_plant_model.h"

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define PLANT_GUID "{2ffe37be-009c-43b9-ad79-7890366bdc6a}"
#define MODEL "QuadrotorPlantC"
#include "qcs_fmi2_common.h"

/* Value references, as in modelDescription.xml (those of the Python QuadrotorPlant). */
enum {
    VR_MASS = 0, VR_J = 1, VR_G = 4, VR_ARM_LENGTH = 5, VR_ROTOR_INERTIA = 6, VR_THRUST_COEFFICIENT = 7,
    VR_TORQUE_RATIO = 8, VR_INPUT_MODE = 9, VR_ROTOR_INERTIA_TORQUES = 10, VR_DRAG_COEFFICIENT = 11,
    VR_MOTOR_TIME_CONSTANT = 12, VR_ROTOR_SPEED_MIN = 13, VR_ROTOR_SPEED_MAX = 14, VR_IDEAL_ATTITUDE = 15,
    VR_GROUND_CONTACT = 16, VR_GROUND_Z = 17, VR_GROUND_FRICTION = 18, VR_MAX_SUBSTEP = 19, VR_P0 = 20, VR_V0 = 23,
    VR_ETA0 = 26, VR_OMEGA0 = 29,
    VR_T = 32, VR_TAU = 33, VR_ROTOR_SPEED_CMD = 36, VR_ETA_CMD = 40, VR_FORCE = 43, VR_WIND_VELOCITY = 46,
    VR_WIND_RATE = 49,
    VR_P = 52, VR_V = 55, VR_ETA = 58, VR_OMEGA = 61, VR_ETA_DOT = 64, VR_ROTOR_SPEED = 67, VR_LANDED = 71,
    N_VARIABLES = 72
};

typedef enum { REAL, BOOLEAN, STRING } Type;
static const char *const TYPE_NAMES[] = {"Real", "Boolean", "String"};

/* Everything an FMU state holds; plain values, so a state is a memcpy. */
typedef struct {
    QpParameters parameters;
    QpInputs inputs;
    QpOutputs outputs;
    QpModel model;
    int outputs_stale; /* in Initialization Mode: something was set since the outputs were computed */
    Phase phase;
    fmi2Real time;
} Values;

QCS_FMI2_INSTANCE_TYPE()

#define STATE_MAGIC 0x50514351u /* "QCQP" */
static void set_defaults(Values *v) {
    memset(v, 0, sizeof *v);
    qp_default_parameters(&v->parameters);
    v->outputs_stale = 1;
    v->phase = INSTANTIATED;
}

/* ------------------------------------------------------------------------- variables */
/* The storage of a Real variable, or NULL. */
static double *real_of(Values *v, fmi2ValueReference vr) {
    QpParameters *p = &v->parameters;
    QpInputs *in = &v->inputs;
    QpOutputs *out = &v->outputs;
    static const int SCALARS[] = {VR_MASS, VR_G, VR_ARM_LENGTH, VR_ROTOR_INERTIA, VR_THRUST_COEFFICIENT,
                                  VR_TORQUE_RATIO, VR_DRAG_COEFFICIENT, VR_MOTOR_TIME_CONSTANT, VR_ROTOR_SPEED_MIN,
                                  VR_ROTOR_SPEED_MAX, VR_GROUND_Z, VR_GROUND_FRICTION, VR_MAX_SUBSTEP, VR_T};
    double *const scalars[] = {&p->mass, &p->g, &p->arm_length, &p->rotor_inertia, &p->thrust_coefficient,
                               &p->torque_ratio, &p->drag_coefficient, &p->motor_time_constant, &p->rotor_speed_min,
                               &p->rotor_speed_max, &p->ground_z, &p->ground_friction, &p->max_substep, &in->T};
    for (size_t k = 0; k < sizeof SCALARS / sizeof SCALARS[0]; k++)
        if (vr == (fmi2ValueReference)SCALARS[k]) return scalars[k];
    const struct { int vr, size; double *base; } VECTORS[] = {
        {VR_J, 3, p->J}, {VR_P0, 3, p->p0}, {VR_V0, 3, p->v0}, {VR_ETA0, 3, p->eta0}, {VR_OMEGA0, 3, p->omega0},
        {VR_TAU, 3, in->tau}, {VR_ROTOR_SPEED_CMD, 4, in->rotor_speed_cmd}, {VR_ETA_CMD, 3, in->eta_cmd},
        {VR_FORCE, 3, in->force}, {VR_WIND_VELOCITY, 3, in->wind_velocity}, {VR_WIND_RATE, 3, in->wind_rate},
        {VR_P, 3, out->p}, {VR_V, 3, out->v}, {VR_ETA, 3, out->eta}, {VR_OMEGA, 3, out->omega},
        {VR_ETA_DOT, 3, out->eta_dot}, {VR_ROTOR_SPEED, 4, out->rotor_speed}};
    for (size_t k = 0; k < sizeof VECTORS / sizeof VECTORS[0]; k++)
        if (vr >= (fmi2ValueReference)VECTORS[k].vr && vr < (fmi2ValueReference)(VECTORS[k].vr + VECTORS[k].size))
            return VECTORS[k].base + (vr - VECTORS[k].vr);
    return NULL;
}

static int *boolean_of(Values *v, fmi2ValueReference vr) {
    switch (vr) {
    case VR_ROTOR_INERTIA_TORQUES: return &v->parameters.rotor_inertia_torques;
    case VR_IDEAL_ATTITUDE: return &v->parameters.ideal_attitude;
    case VR_GROUND_CONTACT: return &v->parameters.ground_contact;
    case VR_LANDED: return &v->outputs.landed;
    default: return NULL;
    }
}

static Type type_of(fmi2ValueReference vr) {
    if (vr == VR_INPUT_MODE) return STRING;
    if (vr == VR_ROTOR_INERTIA_TORQUES || vr == VR_IDEAL_ATTITUDE || vr == VR_GROUND_CONTACT || vr == VR_LANDED)
        return BOOLEAN;
    return REAL;
}

/* The variable's name as the model description gives it. */
static const char *variable_name(fmi2ValueReference vr, char *out, size_t size) {
    static const struct { int vr; const char *name; } NAMES[] = {
        {VR_MASS, "mass"}, {VR_J, "J"}, {VR_G, "g"}, {VR_ARM_LENGTH, "arm_length"},
        {VR_ROTOR_INERTIA, "rotor_inertia"}, {VR_THRUST_COEFFICIENT, "thrust_coefficient"},
        {VR_TORQUE_RATIO, "torque_ratio"}, {VR_INPUT_MODE, "input_mode"},
        {VR_ROTOR_INERTIA_TORQUES, "rotor_inertia_torques"}, {VR_DRAG_COEFFICIENT, "drag_coefficient"},
        {VR_MOTOR_TIME_CONSTANT, "motor_time_constant"}, {VR_ROTOR_SPEED_MIN, "rotor_speed_min"},
        {VR_ROTOR_SPEED_MAX, "rotor_speed_max"}, {VR_IDEAL_ATTITUDE, "ideal_attitude"},
        {VR_GROUND_CONTACT, "ground_contact"}, {VR_GROUND_Z, "ground_z"}, {VR_GROUND_FRICTION, "ground_friction"},
        {VR_MAX_SUBSTEP, "max_substep"}, {VR_P0, "p0"}, {VR_V0, "v0"}, {VR_ETA0, "eta0"}, {VR_OMEGA0, "omega0"},
        {VR_T, "T"}, {VR_TAU, "tau"}, {VR_ROTOR_SPEED_CMD, "rotor_speed_cmd"}, {VR_ETA_CMD, "eta_cmd"},
        {VR_FORCE, "force"}, {VR_WIND_VELOCITY, "wind_velocity"}, {VR_WIND_RATE, "wind_rate"}, {VR_P, "p"},
        {VR_V, "v"}, {VR_ETA, "eta"}, {VR_OMEGA, "omega"}, {VR_ETA_DOT, "eta_dot"},
        {VR_ROTOR_SPEED, "rotor_speed"}, {VR_LANDED, "landed"}, {N_VARIABLES, NULL}};
    for (size_t k = 0; NAMES[k].name; k++) {
        const int next = NAMES[k + 1].vr;
        if (vr >= (fmi2ValueReference)NAMES[k].vr && vr < (fmi2ValueReference)next) {
            if (next - NAMES[k].vr == 1) return NAMES[k].name;
            snprintf(out, size, "%s[%u]", NAMES[k].name, vr - NAMES[k].vr + 1);
            return out;
        }
    }
    return "?";
}

/* The shell's refusal of a value reference (VariableAccessError): logged, fmi2Error. */
static fmi2Status refuse(Instance *inst, const char *function, fmi2ValueReference vr, const char *problem) {
    char name[48];
    if (vr < N_VARIABLES)
        log_error(inst, MODEL ": %s: %s (value reference %u) %s", function, variable_name(vr, name, sizeof name),
                  vr, problem);
    else
        log_error(inst, MODEL ": %s: value reference %u %s", function, vr, problem);
    return fmi2Error;
}

/* Every reference names a variable of `type` that the call may read or write, or a refusal is logged (before
 * anything is changed: a refused call changes nothing). */
static int check_references(Instance *inst, const char *function, const fmi2ValueReference vr[], size_t nvr,
                            Type type, int setting) {
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] >= N_VARIABLES) {
            char problem[96];
            snprintf(problem, sizeof problem, "is not a variable of this FMU (value references are 0..%d)",
                     N_VARIABLES - 1);
            refuse(inst, function, vr[j], problem);
            return 0;
        }
        if (type_of(vr[j]) != type) {
            char problem[64];
            snprintf(problem, sizeof problem, "is not of type %s", TYPE_NAMES[type]);
            refuse(inst, function, vr[j], problem);
            return 0;
        }
        if (!setting) continue;
        if (vr[j] >= VR_P) {
            refuse(inst, function, vr[j], "cannot be set (an output or a constant)");
            return 0;
        }
        if (vr[j] < VR_T && inst->v.phase == STEPPING) {
            refuse(inst, function, vr[j], "is a fixed parameter: it can only be set before "
                   "fmi2ExitInitializationMode (tunable parameters of this FMU: none)");
            return 0;
        }
    }
    return 1;
}

/* ------------------------------------------------------------------------- initialization */
/* QuadrotorPlant.initialize: the model afresh from the parameters, its outputs published. */
static int initialize_outputs(Instance *inst) {
    Values *v = &inst->v;
    char message[QP_MESSAGE_SIZE];
    if (!qp_initialize(&v->model, &v->parameters, message, sizeof message) ||
        !qp_outputs(&v->model, &v->outputs, message, sizeof message)) {
        log_error(inst, MODEL ": %s", message);
        return 0;
    }
    v->outputs_stale = 0;
    return 1;
}

QCS_FMI2_OUTPUTS_READY()

/* QuadrotorPlant's warning on the parameters that stand (tau_r without a motor model). */
static void log_warnings(Instance *inst) {
    char warning[QP_MESSAGE_SIZE];
    if (qp_rotor_torque_warning(&inst->v.parameters, warning, sizeof warning))
        log_message(inst, fmi2Warning, "logStatusWarning", MODEL ": %s", warning);
}

QCS_FMI2_INITIALIZATION_MODE(PLANT_GUID, log_warnings)

/* ------------------------------------------------------------------------- values */
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetReal", ANY_PHASE)) return fmi2Error;
    if (!check_references(inst, "fmi2GetReal", vr, nvr, REAL, 0) || !outputs_ready(inst)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) value[j] = *real_of(&inst->v, vr[j]);
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetReal", BEFORE_STEPPING | IN(STEPPING))) return fmi2Error;
    if (!check_references(inst, "fmi2SetReal", vr, nvr, REAL, 1)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) *real_of(&inst->v, vr[j]) = value[j];
    inst->v.outputs_stale = 1;
    return fmi2OK;
}

QCS_FMI2_NO_VARIABLES(Integer)

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetBoolean", ANY_PHASE)) return fmi2Error;
    if (!check_references(inst, "fmi2GetBoolean", vr, nvr, BOOLEAN, 0) || !outputs_ready(inst)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) value[j] = *boolean_of(&inst->v, vr[j]) ? fmi2True : fmi2False;
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetBoolean", BEFORE_STEPPING | IN(STEPPING))) return fmi2Error;
    if (!check_references(inst, "fmi2SetBoolean", vr, nvr, BOOLEAN, 1)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) *boolean_of(&inst->v, vr[j]) = value[j] ? 1 : 0;
    inst->v.outputs_stale = 1;
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetString", ANY_PHASE)) return fmi2Error;
    if (!check_references(inst, "fmi2GetString", vr, nvr, STRING, 0) || !outputs_ready(inst)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) value[j] = inst->v.parameters.input_mode;
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetString", BEFORE_STEPPING | IN(STEPPING))) return fmi2Error;
    if (!check_references(inst, "fmi2SetString", vr, nvr, STRING, 1)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++)
        if (!value[j] || strlen(value[j]) > QP_MAX_MODE_LENGTH) {
            log_error(inst, MODEL ": parameter input_mode: allowed values are %s, %s (got %s)", QP_INPUT_MODE_NAMES[0],
                      QP_INPUT_MODE_NAMES[1], value[j] ? "a longer string" : "a null pointer");
            return fmi2Error;
        }
    for (size_t j = 0; j < nvr; j++) strcpy(inst->v.parameters.input_mode, value[j]);
    inst->v.outputs_stale = 1;
    return fmi2OK;
}

/* ------------------------------------------------------------------------- stepping */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2DoStep", IN(STEPPING))) return fmi2Error;
    Values *v = &inst->v;
    char message[QP_MESSAGE_SIZE];
    if (!qp_step(&v->model, communicationStepSize, &v->inputs, message, sizeof message) ||
        !qp_outputs(&v->model, &v->outputs, message, sizeof message)) {
        log_error(inst, MODEL ": do_step at t=%.9g failed: %s", currentCommunicationPoint, message);
        return fmi2Error;
    }
    v->time = currentCommunicationPoint + communicationStepSize;
    return fmi2OK;
}

QCS_FMI2_NO_DERIVATIVES()

QCS_FMI2_STATUS_FUNCTIONS(QCS_NEVER) /* the plant never asks to stop */

/* ------------------------------------------------------------------------- FMU state */

/* A state this binary wrote: its phase and input mode known, its input_mode text terminated. */
static int plausible(const Values *v) {
    return (unsigned)v->phase <= TERMINATED && (unsigned)v->model.input_mode < QP_N_INPUT_MODES &&
           memchr(v->parameters.input_mode, '\0', sizeof v->parameters.input_mode) != NULL;
}

QCS_FMI2_SERIALIZED_VALUES(STATE_MAGIC, plausible)
