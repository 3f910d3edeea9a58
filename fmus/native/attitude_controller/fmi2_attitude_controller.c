/* AttitudeControllerC: the FMI 2.0 co-simulation wrapper of attitude_controller_model.c, the inner loop of
 * fmus/components/attitude_controller_fmu.py (model math in fmus/models/attitude_pid.py) as a native FMU, for a
 * real-time target: the same variables (names, value references, causality, variability, start values, units,
 * bounds), the same parameter checks with the same one-line messages (prefixed "AttitudeControllerC: "), FMU
 * state get/set/serialize (qcs_fmi2_twin.h). The step sequence is the Python shell's: fmi2DoStep integrates over
 * the step with the inputs held, then evaluates tau on the same inputs; outputs are computed in Initialization
 * Mode from the inputs set so far. */
#include <stdint.h>

#include "attitude_controller_model.h"

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{3b8f6d52-9c1e-4a7b-b0d4-6e2a91c5f873}"
#define MODEL "AttitudeControllerC"
#define N_VR 37
#define TWIN_STATE_MAGIC 0x43544151u /* "QATC" */
#include "qcs_fmi2_twin.h"

/* Value references, as in modelDescription.xml (those of the Python AttitudeController). */
enum {
    VR_TORQUE_MODE = 0, VR_J = 1, VR_KP = 4, VR_KI = 7, VR_KD = 10, VR_INTEGRAL_LIMIT = 13, VR_TORQUE_LIMIT = 16,
    VR_ETA = 19, VR_OMEGA = 22, VR_ETA_D = 25, VR_ETA_D_DOT = 28, VR_ETA_D_DDOT = 31, VR_TAU = 34
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    AttitudeModel model;
} Values;

#define TWIN_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#include "qcs_fmi2_twin.h"

/* J > 0, the gains and limits >= 0 */
#define BOUNDED(name, vr, exclusive) {name, vr, 3, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, exclusive, 0.0, 0.0, NULL}
#define PORT(name, vr, causality) {name, vr, 3, 0, TWIN_REAL, causality, 0, 0, 0, 0, 0.0, 0.0, NULL}

static const TwinVariable VARIABLES[] = {
    {"torque_mode", VR_TORQUE_MODE, 0, 0, TWIN_STRING, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, ATTITUDE_MODE_NAMES},
    BOUNDED("J", VR_J, 1), BOUNDED("kp", VR_KP, 0), BOUNDED("ki", VR_KI, 0), BOUNDED("kd", VR_KD, 0),
    BOUNDED("integral_limit", VR_INTEGRAL_LIMIT, 0), BOUNDED("torque_limit", VR_TORQUE_LIMIT, 0),
    PORT("eta", VR_ETA, TWIN_INPUT), PORT("omega", VR_OMEGA, TWIN_INPUT), PORT("eta_d", VR_ETA_D, TWIN_INPUT),
    PORT("eta_d_dot", VR_ETA_D_DOT, TWIN_INPUT), PORT("eta_d_ddot", VR_ETA_D_DDOT, TWIN_INPUT),
    PORT("tau", VR_TAU, TWIN_OUTPUT),
};

static const TwinVariable *twin_variables(size_t *count) {
    *count = sizeof VARIABLES / sizeof VARIABLES[0];
    return VARIABLES;
}

static void twin_defaults(TwinValues *t) {
    static const fmi2Real J[3] = {0.03, 0.03, 0.05};
    strcpy(t->strings[VR_TORQUE_MODE], "pd_feedforward");
    for (int i = 0; i < 3; i++) {
        t->reals[VR_J + i] = J[i];
        t->reals[VR_KP + i] = 4.0;
        t->reals[VR_KD + i] = 1.2;
    }
}

/* eta, omega, eta_d, eta_d_dot, eta_d_ddot: consecutive value references, in the order of AttitudeInputs */
_Static_assert(sizeof(AttitudeInputs) == (VR_TAU - VR_ETA) * sizeof(double), "AttitudeInputs are the inputs");
static void inputs_now(const TwinValues *t, AttitudeInputs *x) { memcpy(x, t->reals + VR_ETA, sizeof *x); }

/* AttitudeController.initialize: the model afresh from the (checked) parameters, tau from the current inputs. */
static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    const double *r = v->t.reals;
    const int mode = twin_index_of(ATTITUDE_MODE_NAMES, ATTITUDE_N_MODES, v->t.strings[VR_TORQUE_MODE]);
    if (mode < 0) { /* not reached: the table allows the model's names only */
        snprintf(error, size, "torque_mode %s is not a mode of the model", v->t.strings[VR_TORQUE_MODE]);
        return 0;
    }
    attitude_build(&v->model, (AttitudeMode)mode, r + VR_J, r + VR_KP, r + VR_KI, r + VR_KD, r + VR_INTEGRAL_LIMIT,
                   r + VR_TORQUE_LIMIT);
    AttitudeInputs x;
    inputs_now(&v->t, &x);
    attitude_torque(&v->model, &x, v->t.reals + VR_TAU);
    return 1;
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    (void)current_time;
    AttitudeInputs x; /* the same inputs for the integral over the step and tau at its end */
    inputs_now(&inst->v.t, &x);
    attitude_advance(&inst->v.model, step_size, &x);
    attitude_torque(&inst->v.model, &x, inst->v.t.reals + VR_TAU);
}

static void twin_log_warnings(Instance *inst) { (void)inst; }

static int twin_state_valid(const Values *v) { return (unsigned)v->model.mode < ATTITUDE_N_MODES; }
