/* AttitudeControllerC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_attitude_controller.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_attitude_controller.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. */
#ifndef ATTITUDE_CONTROLLER_TWIN_VALUES
#define ATTITUDE_CONTROLLER_TWIN_VALUES

#include <stdint.h>
#include "attitude_controller_model.h"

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

#elif !defined(ATTITUDE_CONTROLLER_TWIN_HOOKS)
#define ATTITUDE_CONTROLLER_TWIN_HOOKS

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

TWIN_TABLE(VARIABLES)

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

#endif
