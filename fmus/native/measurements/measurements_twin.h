/* MeasurementsC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_measurements.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_measurements.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. */
#ifndef MEASUREMENTS_TWIN_VALUES
#define MEASUREMENTS_TWIN_VALUES

#include <stdint.h>
#include "measurements_model.h"

/* Value references, as in modelDescription.xml (those of the Python Measurements). */
enum {
    VR_VICON_RATE = 0, VR_POSITION_NOISE = 1, VR_TAU = 4, VR_V0 = 5, VR_AHRS_RATE = 8, VR_ETA_NOISE = 9,
    VR_OMEGA_NOISE = 12, VR_ETA_BIAS = 15, VR_OMEGA_BIAS = 18, VR_ETA_WALK = 21, VR_OMEGA_WALK = 24, VR_NOISE = 27,
    VR_SEED = 28, VR_P = 29, VR_ETA = 32, VR_OMEGA = 35,
    VR_P_MEAS = 38, VR_V_MEAS = 41, VR_ETA_MEAS = 44, VR_OMEGA_MEAS = 47, VR_PSI_DOT_MEAS = 50
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    MeasurementsModel model;
} Values;

#elif !defined(MEASUREMENTS_TWIN_HOOKS)
#define MEASUREMENTS_TWIN_HOOKS

/* a parameter of `rows` elements (0: a scalar), each >= 0 when nonnegative */
#define PARAMETER(name, vr, rows, nonnegative) \
    {name, vr, rows, 0, TWIN_REAL, TWIN_PARAMETER, 0, nonnegative, 0, 0, 0.0, 0.0, NULL}

static const TwinVariable VARIABLES[] = {
    {"vicon_rate", VR_VICON_RATE, 0, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, 1, 0.0, 0.0, NULL},
    PARAMETER("position_noise", VR_POSITION_NOISE, 3, 1),
    PARAMETER("velocity_filter_time_constant", VR_TAU, 0, 1),
    PARAMETER("v0", VR_V0, 3, 0),
    PARAMETER("ahrs_rate", VR_AHRS_RATE, 0, 1),
    PARAMETER("eta_noise", VR_ETA_NOISE, 3, 1),
    PARAMETER("omega_noise", VR_OMEGA_NOISE, 3, 1),
    PARAMETER("eta_bias", VR_ETA_BIAS, 3, 0),
    PARAMETER("omega_bias", VR_OMEGA_BIAS, 3, 0),
    PARAMETER("eta_bias_random_walk", VR_ETA_WALK, 3, 1),
    PARAMETER("omega_bias_random_walk", VR_OMEGA_WALK, 3, 1),
    {"noise", VR_NOISE, 0, 0, TWIN_BOOLEAN, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL},
    {"seed", VR_SEED, 0, 0, TWIN_INTEGER, TWIN_PARAMETER, 0, 1, 0, 0, 0.0, 0.0, NULL},
    TWIN_PORT("p", VR_P, 3, TWIN_INPUT), TWIN_PORT("eta", VR_ETA, 3, TWIN_INPUT),
    TWIN_PORT("omega", VR_OMEGA, 3, TWIN_INPUT),
    TWIN_PORT("p_meas", VR_P_MEAS, 3, TWIN_OUTPUT), TWIN_PORT("v_meas", VR_V_MEAS, 3, TWIN_OUTPUT),
    TWIN_PORT("eta_meas", VR_ETA_MEAS, 3, TWIN_OUTPUT), TWIN_PORT("omega_meas", VR_OMEGA_MEAS, 3, TWIN_OUTPUT),
    TWIN_PORT("psi_dot_meas", VR_PSI_DOT_MEAS, 0, TWIN_OUTPUT),
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    double *r = t->reals;
    r[VR_VICON_RATE] = 100.0;
    r[VR_TAU] = 0.02;
    for (int i = 0; i < 3; i++) {
        r[VR_POSITION_NOISE + i] = 1e-3;
        r[VR_ETA_NOISE + i] = 0.5 * (M_PI / 180.0); /* math.radians(0.5) */
        r[VR_OMEGA_NOISE + i] = 0.01;
    }
    t->bools[VR_NOISE] = fmi2True;
}

/* Measurements._update_outputs: the outputs of the sensors that sampled */
static void update_outputs(Values *v, int vicon, int ahrs) {
    const MeasurementsModel *m = &v->model;
    double *r = v->t.reals;
    if (vicon) {
        memcpy(r + VR_P_MEAS, m->p_meas, sizeof m->p_meas);
        memcpy(r + VR_V_MEAS, m->v_meas, sizeof m->v_meas);
    }
    if (ahrs) {
        memcpy(r + VR_ETA_MEAS, m->eta_meas, sizeof m->eta_meas);
        memcpy(r + VR_OMEGA_MEAS, m->omega_meas, sizeof m->omega_meas);
        r[VR_PSI_DOT_MEAS] = m->psi_dot_meas;
    }
}

static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    const double *r = v->t.reals;
    MeasurementsParameters q;
    q.vicon_rate = r[VR_VICON_RATE];
    q.velocity_filter_time_constant = r[VR_TAU];
    q.ahrs_rate = r[VR_AHRS_RATE];
    memcpy(q.position_noise, r + VR_POSITION_NOISE, sizeof q.position_noise);
    memcpy(q.v0, r + VR_V0, sizeof q.v0);
    memcpy(q.eta_noise, r + VR_ETA_NOISE, sizeof q.eta_noise);
    memcpy(q.omega_noise, r + VR_OMEGA_NOISE, sizeof q.omega_noise);
    memcpy(q.eta_bias, r + VR_ETA_BIAS, sizeof q.eta_bias);
    memcpy(q.omega_bias, r + VR_OMEGA_BIAS, sizeof q.omega_bias);
    memcpy(q.eta_bias_random_walk, r + VR_ETA_WALK, sizeof q.eta_bias_random_walk);
    memcpy(q.omega_bias_random_walk, r + VR_OMEGA_WALK, sizeof q.omega_bias_random_walk);
    q.noise = v->t.bools[VR_NOISE] != fmi2False;
    q.seed = v->t.ints[VR_SEED];
    MeasurementsModel model;
    if (!measurements_build(&model, &q, error, size)) return 0;
    v->model = model;
    measurements_start(&v->model, v->time, r + VR_P, r + VR_ETA, r + VR_OMEGA); /* v->time: the start time */
    update_outputs(v, 1, 1);
    return 1;
}

/* no parameter of Measurements is tunable: the shell refuses every set of one in Step Mode before this */
static int twin_retune(Instance *inst, uint64_t changed, char *error, size_t size) {
    (void)inst, (void)changed;
    snprintf(error, size, "no parameter of this FMU is tunable");
    return 0;
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    Values *v = &inst->v;
    const double *r = v->t.reals;
    char messages[2][MEASUREMENTS_MESSAGE];
    const int n = measurements_step(&v->model, current_time + step_size, step_size, r + VR_P, r + VR_ETA,
                                    r + VR_OMEGA, messages);
    for (int i = 0; i < n; i++) log_message(inst, fmi2Warning, "logStatusWarning", MODEL ": %s", messages[i]);
    update_outputs(v, v->model.sampled_vicon, v->model.sampled_ahrs); /* between samples the outputs hold */
}

static void twin_log_warnings(Instance *inst) {
    char messages[1][MEASUREMENTS_MESSAGE];
    const int n = measurements_warnings(&inst->v.model, messages, 1);
    for (int i = 0; i < n; i++) log_message(inst, fmi2Warning, "logStatusWarning", MODEL ": %s", messages[i]);
}

static int twin_state_valid(const Values *v) { return measurements_valid(&v->model); }

#endif
