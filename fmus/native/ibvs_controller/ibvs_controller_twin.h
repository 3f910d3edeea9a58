/* IbvsControllerC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_ibvs_controller.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_ibvs_controller.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. Each
 * wrapper wraps its version's step (and setup) functions itself. */
#ifndef IBVS_CONTROLLER_TWIN_VALUES
#define IBVS_CONTROLLER_TWIN_VALUES

#include <stdint.h>
#include "ibvs_controller_model.h"

/* Value references, as in modelDescription.xml (those of the Python IbvsController). */
enum {
    VR_Q_STAR = 0, VR_ALPHA_STAR = 3, VR_K = 4, VR_KE_TILDE = 22, VR_PREDICTOR_ENABLED = 40, VR_DELAY = 41,
    VR_LAMBDA_ESTIMATE = 42, VR_VELOCITY_DELAYED = 43, VR_MASS = 44, VR_G = 45,
    VR_Q = 46, VR_FEATURES_VALID = 49, VR_ALPHA = 50, VR_V = 51, VR_ETA = 54, VR_PSI_DOT = 57,
    VR_T = 58, VR_PHI_D = 59, VR_THETA_D = 60, VR_PSI_D_OUT = 61, VR_U = 62, VR_MODE = 65, VR_Z = 66
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    IbvsModel model;
    IbvsInputs first_sample; /* the sample at initialization, which the first step starts the host's grid from */
    int has_grid;            /* 0: no step yet (the model is on the provisional grid) */
    double grid_step;
    int step_failed;         /* the last twin_step was refused (logged); fmi2DoStep reports fmi2Error */
} Values;

#elif !defined(IBVS_CONTROLLER_TWIN_HOOKS)
#define IBVS_CONTROLLER_TWIN_HOOKS

#define PARAMETER(name, vr, rows, cols, type, tunable) \
    {name, vr, rows, cols, type, TWIN_PARAMETER, tunable, 0, 0, 0, 0.0, 0.0, NULL}
#define POSITIVE(name, vr) {name, vr, 0, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, 1, 0.0, 0.0, NULL}

static const TwinVariable VARIABLES[] = {
    PARAMETER("q_star", VR_Q_STAR, 3, 0, TWIN_REAL, 0),
    PARAMETER("alpha_star", VR_ALPHA_STAR, 0, 0, TWIN_REAL, 0),
    PARAMETER("K", VR_K, 3, 6, TWIN_REAL, 0),
    PARAMETER("Ke_tilde", VR_KE_TILDE, 3, 6, TWIN_REAL, 0),
    PARAMETER("predictor_enabled", VR_PREDICTOR_ENABLED, 0, 0, TWIN_BOOLEAN, 1),
    {"delay", VR_DELAY, 0, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, 0, 0.0, 0.0, NULL},
    POSITIVE("lambda_estimate", VR_LAMBDA_ESTIMATE),
    PARAMETER("velocity_delayed", VR_VELOCITY_DELAYED, 0, 0, TWIN_BOOLEAN, 0),
    POSITIVE("mass", VR_MASS),
    POSITIVE("g", VR_G),
    TWIN_PORT("q", VR_Q, 3, TWIN_INPUT), TWIN_PORT("features_valid", VR_FEATURES_VALID, 0, TWIN_INPUT),
    TWIN_PORT("alpha", VR_ALPHA, 0, TWIN_INPUT), TWIN_PORT("v", VR_V, 3, TWIN_INPUT),
    TWIN_PORT("eta", VR_ETA, 3, TWIN_INPUT),
    TWIN_PORT("psi_dot", VR_PSI_DOT, 0, TWIN_INPUT),
    TWIN_PORT("T", VR_T, 0, TWIN_OUTPUT), TWIN_PORT("phi_d", VR_PHI_D, 0, TWIN_OUTPUT),
    TWIN_PORT("theta_d", VR_THETA_D, 0, TWIN_OUTPUT), TWIN_PORT("psi_d_out", VR_PSI_D_OUT, 0, TWIN_OUTPUT),
    TWIN_PORT("u", VR_U, 3, TWIN_OUTPUT), TWIN_PORT("mode", VR_MODE, 0, TWIN_OUTPUT),
    TWIN_PORT("z", VR_Z, 6, TWIN_OUTPUT),
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    /* Section 4.5.2: q* = [-0.1, 0, 1] and alpha* of the Camera's default target, K = [2I, -I] in the coordinates
     * (4.46)-(4.47), the printed K~_e, lambda^ = 1.05 (the upper bound), D = 0.2 s */
    static const double KE_TILDE[3][6] = {{0.5876, 0, 0, -0.8201, 0, 0}, {0, 0.5876, 0, 0, -0.8201, 0},
                                          {0, 0, 0.6026, 0, 0, -0.8468}};
    double *r = t->reals;
    r[VR_Q_STAR] = -0.1, r[VR_Q_STAR + 1] = 0.0, r[VR_Q_STAR + 2] = 1.0;
    r[VR_ALPHA_STAR] = 0.884095943322389;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) { /* np.hstack([2.0 * I3, -1.0 * I3]): the zeros of the second half are -0.0 */
            r[VR_K + 6 * i + j] = 2.0 * (i == j ? 1.0 : 0.0);
            r[VR_K + 6 * i + 3 + j] = -1.0 * (i == j ? 1.0 : 0.0);
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 6; j++) r[VR_KE_TILDE + 6 * i + j] = KE_TILDE[i][j];
    t->bools[VR_PREDICTOR_ENABLED] = fmi2True;
    r[VR_DELAY] = 0.2;
    r[VR_LAMBDA_ESTIMATE] = 1.05;
    r[VR_MASS] = 1.6;
    r[VR_G] = 9.8;
    r[VR_FEATURES_VALID] = 1.0;
}

/* IbvsController._build on the grid `step` */
static int build(const TwinValues *t, double step, IbvsModel *model, char *error, size_t size) {
    const double *r = t->reals;
    IbvsParameters c;
    memset(&c, 0, sizeof c);
    memcpy(c.q_star, r + VR_Q_STAR, sizeof c.q_star);
    c.alpha_star = r[VR_ALPHA_STAR];
    memcpy(c.K, r + VR_K, sizeof c.K);
    memcpy(c.Ke_tilde, r + VR_KE_TILDE, sizeof c.Ke_tilde);
    c.delay = r[VR_DELAY];
    c.lambda_estimate = r[VR_LAMBDA_ESTIMATE];
    c.predictor_enabled = t->bools[VR_PREDICTOR_ENABLED] != fmi2False;
    c.velocity_delayed = t->bools[VR_VELOCITY_DELAYED] != fmi2False;
    c.mass = r[VR_MASS], c.g = r[VR_G];
    return ibvs_build(model, &c, step, error, size);
}

/* IbvsController._sample */
static void sample(const TwinValues *t, IbvsInputs *s) {
    const double *r = t->reals;
    memcpy(s->q, r + VR_Q, sizeof s->q);
    s->valid = r[VR_FEATURES_VALID] >= 0.5;
    s->alpha = r[VR_ALPHA];
    memcpy(s->v, r + VR_V, sizeof s->v);
    s->psi = r[VR_ETA + 2];
    s->psi_dot = r[VR_PSI_DOT];
}

static void write(TwinValues *t, const IbvsOutput *out) {
    double *r = t->reals;
    r[VR_T] = out->T, r[VR_PHI_D] = out->phi_d, r[VR_THETA_D] = out->theta_d, r[VR_PSI_D_OUT] = out->psi_d;
    memcpy(r + VR_U, out->u, sizeof out->u);
    r[VR_MODE] = (double)out->mode;
    memcpy(r + VR_Z, out->z, sizeof out->z);
}

static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    const double delay = v->t.reals[VR_DELAY];
    IbvsOutput out;
    v->has_grid = 0;
    sample(&v->t, &v->first_sample);
    if (!build(&v->t, delay > 0.0 ? delay : 1.0, &v->model, error, size)) return 0; /* the provisional grid */
    ibvs_start(&v->model, &v->first_sample, &out);
    write(&v->t, &out);
    return 1;
}

static int twin_retune(Instance *inst, uint64_t changed, char *error, size_t size) {
    (void)changed, (void)error, (void)size;
    inst->v.model.enabled = inst->v.t.bools[VR_PREDICTOR_ENABLED] != fmi2False; /* z runs either way */
    return 1;
}

/* check_constant_step and follow_host_grid: 1, or 0 with the shell's message in error */
static int follow_host_grid(Values *v, double step, char *error, size_t size) {
    char h[40], first[40], why[512];
    py_float_repr(step, h, sizeof h);
    if (v->has_grid) {
        if (fabs(step - v->grid_step) > 1e-9 * v->grid_step) {
            py_float_repr(v->grid_step, first, sizeof first);
            snprintf(error, size, "do_step with step size %s s, but the first step was %s s: this FMU keeps its "
                     "history on the grid of its first step, so every step must have that size", h, first);
            return 0;
        }
        return 1;
    }
    if (!(step > 0.0 && isfinite(step))) {
        snprintf(error, size, "do_step with step size %s s: the step must be positive", h);
        return 0;
    }
    /* ibvs_build checks everything before it writes: a refusal leaves the provisional model as it was */
    if (!build(&v->t, step, &v->model, why, sizeof why)) {
        snprintf(error, size, "%s; the step is the host's (first do_step)", why);
        return 0;
    }
    IbvsOutput unused;
    ibvs_start(&v->model, &v->first_sample, &unused);
    v->has_grid = 1;
    v->grid_step = step;
    return 1;
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    Values *v = &inst->v;
    char error[640];
    IbvsInputs s;
    IbvsOutput out;
    v->step_failed = 0;
    if (!follow_host_grid(v, step_size, error, sizeof error)) {
        log_error(inst, MODEL ": %s (do_step at t=%.9g)", error, current_time);
        v->step_failed = 1;
        return;
    }
    sample(&v->t, &s);
    if (!ibvs_step(&v->model, &s, &out, error, sizeof error)) {
        log_error(inst, MODEL ": do_step at t=%.9g failed: %s", current_time, error);
        v->step_failed = 1;
        return;
    }
    write(&v->t, &out);
}

static void twin_log_warnings(Instance *inst) { (void)inst; }

static int twin_state_valid(const Values *v) {
    const IbvsModel *m = &v->model;
    return m->d >= 0 && m->d <= IBVS_MAX_DELAY_STEPS && m->d == m->core.d && m->newest >= 0 &&
           m->newest <= m->d && m->core.newest >= 0 && m->core.newest <= m->d &&
           (m->mode == IBVS_MODE_SERVOING || m->mode == IBVS_MODE_LOST);
}

#endif
