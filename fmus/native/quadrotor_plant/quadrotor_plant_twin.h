/* QuadrotorPlantC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_quadrotor_plant.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_quadrotor_plant.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. */
#ifndef QUADROTOR_PLANT_TWIN_VALUES
#define QUADROTOR_PLANT_TWIN_VALUES

#include <stddef.h>
#include <stdint.h>
#include "quadrotor_plant_model.h"

/* Value references, as in modelDescription.xml (those of the Python QuadrotorPlant). */
enum {
    VR_MASS = 0, VR_J = 1, VR_G = 4, VR_ARM_LENGTH = 5, VR_ROTOR_INERTIA = 6, VR_THRUST_COEFFICIENT = 7,
    VR_TORQUE_RATIO = 8, VR_INPUT_MODE = 9, VR_ROTOR_INERTIA_TORQUES = 10, VR_DRAG_COEFFICIENT = 11,
    VR_MOTOR_TIME_CONSTANT = 12, VR_ROTOR_SPEED_MIN = 13, VR_ROTOR_SPEED_MAX = 14, VR_IDEAL_ATTITUDE = 15,
    VR_GROUND_CONTACT = 16, VR_GROUND_Z = 17, VR_GROUND_FRICTION = 18, VR_MAX_SUBSTEP = 19, VR_P0 = 20, VR_V0 = 23,
    VR_ETA0 = 26, VR_OMEGA0 = 29,
    VR_T = 32, VR_TAU = 33, VR_ROTOR_SPEED_CMD = 36, VR_ETA_CMD = 40, VR_FORCE = 43, VR_WIND_VELOCITY = 46,
    VR_WIND_RATE = 49,
    VR_P = 52, VR_V = 55, VR_ETA = 58, VR_OMEGA = 61, VR_ETA_DOT = 64, VR_ROTOR_SPEED = 67, VR_LANDED = 71
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    QpModel model;
} Values;

#elif !defined(QUADROTOR_PLANT_TWIN_HOOKS)
#define QUADROTOR_PLANT_TWIN_HOOKS

#define PARAMETER(name, vr, rows, type) {name, vr, rows, 0, type, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL}
#define PORT(name, vr, rows, type, causality) {name, vr, rows, 0, type, causality, 0, 0, 0, 0, 0.0, 0.0, NULL}

static const TwinVariable VARIABLES[] = {
    PARAMETER("mass", VR_MASS, 0, TWIN_REAL), PARAMETER("J", VR_J, 3, TWIN_REAL), PARAMETER("g", VR_G, 0, TWIN_REAL),
    PARAMETER("arm_length", VR_ARM_LENGTH, 0, TWIN_REAL), PARAMETER("rotor_inertia", VR_ROTOR_INERTIA, 0, TWIN_REAL),
    PARAMETER("thrust_coefficient", VR_THRUST_COEFFICIENT, 0, TWIN_REAL),
    PARAMETER("torque_ratio", VR_TORQUE_RATIO, 0, TWIN_REAL), PARAMETER("input_mode", VR_INPUT_MODE, 0, TWIN_STRING),
    PARAMETER("rotor_inertia_torques", VR_ROTOR_INERTIA_TORQUES, 0, TWIN_BOOLEAN),
    PARAMETER("drag_coefficient", VR_DRAG_COEFFICIENT, 0, TWIN_REAL),
    PARAMETER("motor_time_constant", VR_MOTOR_TIME_CONSTANT, 0, TWIN_REAL),
    PARAMETER("rotor_speed_min", VR_ROTOR_SPEED_MIN, 0, TWIN_REAL),
    PARAMETER("rotor_speed_max", VR_ROTOR_SPEED_MAX, 0, TWIN_REAL),
    PARAMETER("ideal_attitude", VR_IDEAL_ATTITUDE, 0, TWIN_BOOLEAN),
    PARAMETER("ground_contact", VR_GROUND_CONTACT, 0, TWIN_BOOLEAN), PARAMETER("ground_z", VR_GROUND_Z, 0, TWIN_REAL),
    PARAMETER("ground_friction", VR_GROUND_FRICTION, 0, TWIN_REAL),
    PARAMETER("max_substep", VR_MAX_SUBSTEP, 0, TWIN_REAL), PARAMETER("p0", VR_P0, 3, TWIN_REAL),
    PARAMETER("v0", VR_V0, 3, TWIN_REAL), PARAMETER("eta0", VR_ETA0, 3, TWIN_REAL),
    PARAMETER("omega0", VR_OMEGA0, 3, TWIN_REAL),
    PORT("T", VR_T, 0, TWIN_REAL, TWIN_INPUT), PORT("tau", VR_TAU, 3, TWIN_REAL, TWIN_INPUT),
    PORT("rotor_speed_cmd", VR_ROTOR_SPEED_CMD, 4, TWIN_REAL, TWIN_INPUT),
    PORT("eta_cmd", VR_ETA_CMD, 3, TWIN_REAL, TWIN_INPUT), PORT("force", VR_FORCE, 3, TWIN_REAL, TWIN_INPUT),
    PORT("wind_velocity", VR_WIND_VELOCITY, 3, TWIN_REAL, TWIN_INPUT),
    PORT("wind_rate", VR_WIND_RATE, 3, TWIN_REAL, TWIN_INPUT),
    PORT("p", VR_P, 3, TWIN_REAL, TWIN_OUTPUT), PORT("v", VR_V, 3, TWIN_REAL, TWIN_OUTPUT),
    PORT("eta", VR_ETA, 3, TWIN_REAL, TWIN_OUTPUT), PORT("omega", VR_OMEGA, 3, TWIN_REAL, TWIN_OUTPUT),
    PORT("eta_dot", VR_ETA_DOT, 3, TWIN_REAL, TWIN_OUTPUT), PORT("rotor_speed", VR_ROTOR_SPEED, 4, TWIN_REAL, TWIN_OUTPUT),
    PORT("landed", VR_LANDED, 0, TWIN_BOOLEAN, TWIN_OUTPUT),
};

TWIN_TABLE(VARIABLES)

/* Where the Real variables live in the model's structs: `count` doubles from value reference vr on. */
typedef struct { int vr, count; size_t offset; } Field;
static const Field PARAMETER_REALS[] = {
    {VR_MASS, 1, offsetof(QpParameters, mass)}, {VR_J, 3, offsetof(QpParameters, J)},
    {VR_G, 1, offsetof(QpParameters, g)}, {VR_ARM_LENGTH, 1, offsetof(QpParameters, arm_length)},
    {VR_ROTOR_INERTIA, 1, offsetof(QpParameters, rotor_inertia)},
    {VR_THRUST_COEFFICIENT, 1, offsetof(QpParameters, thrust_coefficient)},
    {VR_TORQUE_RATIO, 1, offsetof(QpParameters, torque_ratio)},
    {VR_DRAG_COEFFICIENT, 1, offsetof(QpParameters, drag_coefficient)},
    {VR_MOTOR_TIME_CONSTANT, 1, offsetof(QpParameters, motor_time_constant)},
    {VR_ROTOR_SPEED_MIN, 1, offsetof(QpParameters, rotor_speed_min)},
    {VR_ROTOR_SPEED_MAX, 1, offsetof(QpParameters, rotor_speed_max)},
    {VR_GROUND_Z, 1, offsetof(QpParameters, ground_z)},
    {VR_GROUND_FRICTION, 1, offsetof(QpParameters, ground_friction)},
    {VR_MAX_SUBSTEP, 1, offsetof(QpParameters, max_substep)}, {VR_P0, 3, offsetof(QpParameters, p0)},
    {VR_V0, 3, offsetof(QpParameters, v0)}, {VR_ETA0, 3, offsetof(QpParameters, eta0)},
    {VR_OMEGA0, 3, offsetof(QpParameters, omega0)}};
/* The inputs and the Real outputs are the doubles of QpInputs and QpOutputs, in value reference order: a step
 * copies each block at once. */
#define AT(type, field, first, vr) \
    _Static_assert(offsetof(type, field) == ((vr) - (first)) * sizeof(double), #field " at its value reference")
AT(QpInputs, T, VR_T, VR_T);
AT(QpInputs, tau, VR_T, VR_TAU);
AT(QpInputs, rotor_speed_cmd, VR_T, VR_ROTOR_SPEED_CMD);
AT(QpInputs, eta_cmd, VR_T, VR_ETA_CMD);
AT(QpInputs, force, VR_T, VR_FORCE);
AT(QpInputs, wind_velocity, VR_T, VR_WIND_VELOCITY);
AT(QpInputs, wind_rate, VR_T, VR_WIND_RATE);
_Static_assert(sizeof(QpInputs) == (VR_P - VR_T) * sizeof(double), "QpInputs are the inputs");
AT(QpOutputs, p, VR_P, VR_P);
AT(QpOutputs, v, VR_P, VR_V);
AT(QpOutputs, eta, VR_P, VR_ETA);
AT(QpOutputs, omega, VR_P, VR_OMEGA);
AT(QpOutputs, eta_dot, VR_P, VR_ETA_DOT);
AT(QpOutputs, rotor_speed, VR_P, VR_ROTOR_SPEED);
AT(QpOutputs, landed, VR_P, VR_LANDED); /* the Real outputs end before landed */
#define N_FIELDS(fields) (sizeof fields / sizeof fields[0])

/* Copies between the variables and a struct: to_struct 1 copies reals[vr..] into it, 0 out of it. */
static void copy_fields(const Field *fields, size_t n, double *reals, void *base, int to_struct) {
    for (size_t k = 0; k < n; k++) {
        double *field = (double *)((char *)base + fields[k].offset);
        const size_t bytes = (size_t)fields[k].count * sizeof(double);
        if (to_struct) memcpy(field, reals + fields[k].vr, bytes);
        else memcpy(reals + fields[k].vr, field, bytes);
    }
}

static const struct { int vr; size_t offset; } PARAMETER_BOOLEANS[] = {
    {VR_ROTOR_INERTIA_TORQUES, offsetof(QpParameters, rotor_inertia_torques)},
    {VR_IDEAL_ATTITUDE, offsetof(QpParameters, ideal_attitude)},
    {VR_GROUND_CONTACT, offsetof(QpParameters, ground_contact)}};

static void twin_defaults(TwinValues *t) {
    QpParameters p;
    qp_default_parameters(&p);
    copy_fields(PARAMETER_REALS, N_FIELDS(PARAMETER_REALS), t->reals, &p, 0);
    for (size_t k = 0; k < N_FIELDS(PARAMETER_BOOLEANS); k++)
        t->bools[PARAMETER_BOOLEANS[k].vr] = *(int *)((char *)&p + PARAMETER_BOOLEANS[k].offset) ? fmi2True : fmi2False;
    memcpy(t->strings[VR_INPUT_MODE], p.input_mode, TWIN_MAX_STRING); /* the default mode fits */
    t->strings[VR_INPUT_MODE][TWIN_MAX_STRING] = '\0';
}

static void parameters_now(TwinValues *t, QpParameters *p) {
    memset(p, 0, sizeof *p);
    copy_fields(PARAMETER_REALS, N_FIELDS(PARAMETER_REALS), t->reals, p, 1);
    for (size_t k = 0; k < N_FIELDS(PARAMETER_BOOLEANS); k++)
        *(int *)((char *)p + PARAMETER_BOOLEANS[k].offset) = t->bools[PARAMETER_BOOLEANS[k].vr] != fmi2False;
    strcpy(p->input_mode, t->strings[VR_INPUT_MODE]); /* TWIN_MAX_STRING < QP_MAX_MODE_LENGTH */
}

/* QuadrotorPlantModel.outputs published as the FMU's outputs */
static int publish(Values *v, char *error, size_t size) {
    QpOutputs out;
    if (!qp_outputs(&v->model, &out, error, size)) return 0;
    memcpy(v->t.reals + VR_P, &out, offsetof(QpOutputs, landed));
    v->t.bools[VR_LANDED] = out.landed ? fmi2True : fmi2False;
    return 1;
}

/* QuadrotorPlant.initialize: the model afresh from the parameters, its outputs published. */
static int twin_initialize(Instance *inst, char *error, size_t size) {
    QpParameters p;
    parameters_now(&inst->v.t, &p);
    return qp_initialize(&inst->v.model, &p, error, size) && publish(&inst->v, error, size);
}

static int twin_try_step(Instance *inst, double current_time, double step_size, char *error, size_t size) {
    (void)current_time;
    QpInputs in;
    memcpy(&in, inst->v.t.reals + VR_T, sizeof in);
    return qp_step(&inst->v.model, step_size, &in, error, size) && publish(&inst->v, error, size);
}

/* QuadrotorPlant's warning on the parameters that stand (tau_r without a motor model). */
static void twin_log_warnings(Instance *inst) {
    QpParameters p;
    char warning[QP_MESSAGE_SIZE];
    parameters_now(&inst->v.t, &p);
    if (qp_rotor_torque_warning(&p, warning, sizeof warning))
        log_message(inst, fmi2Warning, "logStatusWarning", MODEL ": %s", warning);
}

static int twin_state_valid(const Values *v) { return (unsigned)v->model.input_mode < QP_N_INPUT_MODES; }

#endif
