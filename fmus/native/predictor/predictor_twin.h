/* PredictorC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_predictor.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_predictor.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. Each
 * wrapper wraps its version's step (and setup) functions itself. */
#ifndef PREDICTOR_TWIN_VALUES
#define PREDICTOR_TWIN_VALUES

#include <stdint.h>
#include "predictor_model.h"

/* Value references, as in modelDescription.xml (those of the Python Predictor). */
enum {
    VR_FORM = 0, VR_ENABLED = 1, VR_COORDINATES = 2, VR_CONTROL_SOURCE = 3, VR_DELAY = 4, VR_DELAY_ESTIMATE = 5,
    VR_LAMBDA_ESTIMATE = 6, VR_MASS = 7, VR_G = 8, VR_KE = 9, VR_KE_TILDE = 45, VR_K = 63,
    VR_P_D = 81, VR_V_D = 84, VR_PSI = 87, VR_PSI_DOT = 88, VR_P_DES = 89, VR_V_DES = 92, VR_A_D = 95, VR_U = 98,
    VR_P_PRED = 101, VR_V_PRED = 104, VR_U_CORRECTION = 107, VR_Z = 110, VR_PREDICTION_ERROR = 116
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    MotionPredictor model;
    MotionSample first_sample; /* the inputs in Initialization Mode, which the model on the host's grid starts from */
    int has_grid;              /* the first step has set the grid */
    double grid_step;
} Values;

#elif !defined(PREDICTOR_TWIN_HOOKS)
#define PREDICTOR_TWIN_HOOKS

#define STRING(name, vr, names) {name, vr, 0, 0, TWIN_STRING, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, names}
#define POSITIVE(name, vr) {name, vr, 0, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, 1, 0.0, 0.0, NULL}
#define NONNEGATIVE(name, vr) {name, vr, 0, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, 0, 0.0, 0.0, NULL}
#define MATRIX(name, vr, rows) {name, vr, rows, 6, TWIN_REAL, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL}

static const TwinVariable VARIABLES[] = {
    STRING("form", VR_FORM, PREDICTOR_FORM_NAMES),
    {"enabled", VR_ENABLED, 0, 0, TWIN_BOOLEAN, TWIN_PARAMETER, 1, 0, 0, 0, 0.0, 0.0, NULL},
    STRING("coordinates", VR_COORDINATES, PREDICTOR_FMU_COORDINATE_NAMES),
    STRING("control_source", VR_CONTROL_SOURCE, PREDICTOR_SOURCE_NAMES),
    NONNEGATIVE("delay", VR_DELAY),
    NONNEGATIVE("delay_estimate", VR_DELAY_ESTIMATE),
    POSITIVE("lambda_estimate", VR_LAMBDA_ESTIMATE),
    POSITIVE("mass", VR_MASS),
    POSITIVE("g", VR_G),
    MATRIX("Ke", VR_KE, 6), MATRIX("Ke_tilde", VR_KE_TILDE, 3), MATRIX("K", VR_K, 3),
    TWIN_PORT("p_D", VR_P_D, 3, TWIN_INPUT), TWIN_PORT("v_D", VR_V_D, 3, TWIN_INPUT),
    TWIN_PORT("psi", VR_PSI, 0, TWIN_INPUT),
    TWIN_PORT("psi_dot", VR_PSI_DOT, 0, TWIN_INPUT), TWIN_PORT("p_d", VR_P_DES, 3, TWIN_INPUT),
    TWIN_PORT("v_d", VR_V_DES, 3, TWIN_INPUT), TWIN_PORT("a_d", VR_A_D, 3, TWIN_INPUT),
    TWIN_PORT("u", VR_U, 3, TWIN_INPUT),
    TWIN_PORT("p_pred", VR_P_PRED, 3, TWIN_OUTPUT), TWIN_PORT("v_pred", VR_V_PRED, 3, TWIN_OUTPUT),
    TWIN_PORT("u_correction", VR_U_CORRECTION, 3, TWIN_OUTPUT), TWIN_PORT("z", VR_Z, 6, TWIN_OUTPUT),
    TWIN_PORT("prediction_error", VR_PREDICTION_ERROR, 6, TWIN_OUTPUT),
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    /* K_e and K~_e printed in Section 4.5.1 (LMI (4.19) in (4.43); LMIs (4.38) in (4.44)); K = -[2I, 3I] */
    static const double KE[6][6] = {{-1.11, 0, 0, -0.25, 0, 0}, {0, -1.11, 0, 0, -0.25, 0}, {0, 0, -1.13, 0, 0, -0.26},
                                    {0.18, 0, 0, -1.53, 0, 0}, {0, 0.18, 0, 0, -1.53, 0}, {0, 0, 0.18, 0, 0, -1.62}};
    static const double KE_TILDE[3][6] = {{-0.6275, 0, 0, -0.7797, 0, 0}, {0, -0.6275, 0, 0, -0.7797, 0},
                                          {0, 0, -0.6416, 0, 0, -0.8009}};
    strcpy(t->strings[VR_FORM], "known_delay");
    t->bools[VR_ENABLED] = fmi2True;
    strcpy(t->strings[VR_COORDINATES], "pv");
    strcpy(t->strings[VR_CONTROL_SOURCE], "applied");
    t->reals[VR_DELAY] = 0.2;
    t->reals[VR_DELAY_ESTIMATE] = 0.18;
    t->reals[VR_LAMBDA_ESTIMATE] = 1.0;
    t->reals[VR_MASS] = 1.6;
    t->reals[VR_G] = 9.8;
    memcpy(t->reals + VR_KE, KE, sizeof KE);
    memcpy(t->reals + VR_KE_TILDE, KE_TILDE, sizeof KE_TILDE);
    for (int i = 0; i < 3; i++) /* np.hstack([-2.0 * I, -3.0 * I]): the zeros are -0.0 */
        for (int j = 0; j < 3; j++) {
            t->reals[VR_K + 6 * i + j] = -2.0 * (i == j ? 1.0 : 0.0);
            t->reals[VR_K + 6 * i + 3 + j] = -3.0 * (i == j ? 1.0 : 0.0);
        }
}

static int index_of(const char *const *names, const char *name) {
    for (int i = 0; names[i]; i++)
        if (strcmp(names[i], name) == 0) return i;
    return -1;
}

/* Predictor._build on the grid `step` */
static int build(const TwinValues *t, double step, MotionPredictor *model, char *error, size_t size) {
    MotionPredictorParameters q;
    const double *r = t->reals;
    q.form = (PredictorForm)index_of(PREDICTOR_FORM_NAMES, t->strings[VR_FORM]);
    q.coordinates = (PredictorCoordinates)index_of(PREDICTOR_FMU_COORDINATE_NAMES, t->strings[VR_COORDINATES]);
    q.control_source = (PredictorControlSource)index_of(PREDICTOR_SOURCE_NAMES, t->strings[VR_CONTROL_SOURCE]);
    q.delay = r[VR_DELAY], q.delay_estimate = r[VR_DELAY_ESTIMATE], q.lambda_estimate = r[VR_LAMBDA_ESTIMATE];
    q.mass = r[VR_MASS], q.g = r[VR_G], q.step = step;
    q.enabled = t->bools[VR_ENABLED] != fmi2False;
    memcpy(q.Ke, r + VR_KE, sizeof q.Ke);
    memcpy(q.Ke_tilde, r + VR_KE_TILDE, sizeof q.Ke_tilde);
    memcpy(q.K, r + VR_K, sizeof q.K);
    return motion_predictor_build(model, &q, error, size);
}

static void sample_now(const TwinValues *t, MotionSample *s) {
    const double *r = t->reals;
    memcpy(s->p_D, r + VR_P_D, sizeof s->p_D);
    memcpy(s->v_D, r + VR_V_D, sizeof s->v_D);
    s->psi = r[VR_PSI];
    memcpy(s->p_d, r + VR_P_DES, sizeof s->p_d);
    memcpy(s->v_d, r + VR_V_DES, sizeof s->v_d);
}

static void write_outputs(TwinValues *t, const MotionOutput *out) {
    double *r = t->reals;
    memcpy(r + VR_P_PRED, out->p_pred, sizeof out->p_pred);
    memcpy(r + VR_V_PRED, out->v_pred, sizeof out->v_pred);
    memcpy(r + VR_U_CORRECTION, out->u_correction, sizeof out->u_correction);
    memcpy(r + VR_Z, out->z, sizeof out->z);
    memcpy(r + VR_PREDICTION_ERROR, out->prediction_error, sizeof out->prediction_error);
}

static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    const int unknown_delay = strcmp(v->t.strings[VR_FORM], "unknown_delay") == 0;
    const double delay = v->t.reals[unknown_delay ? VR_DELAY_ESTIMATE : VR_DELAY];
    v->has_grid = 0;
    sample_now(&v->t, &v->first_sample);
    if (!build(&v->t, delay > 0.0 ? delay : 1.0, &v->model, error, size)) return 0; /* a provisional grid */
    MotionOutput out;
    motion_predictor_start(&v->model, &v->first_sample, &out);
    write_outputs(&v->t, &out);
    return 1;
}

static int twin_retune(Instance *inst, uint64_t changed, char *error, size_t size) {
    (void)changed, (void)error, (void)size;
    /* z, the histories and e = z - x do not depend on the mode: only what the outputs are made of changes */
    inst->v.model.enabled = inst->v.t.bools[VR_ENABLED] != fmi2False;
    return 1;
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    (void)current_time, (void)step_size; /* checked, and discretized for psi_dot, by fmi2DoStep */
    TwinValues *t = &inst->v.t;
    MotionSample s;
    MotionOutput out;
    motion_predictor_advance(&inst->v.model, t->reals[VR_PSI_DOT], t->reals + VR_U, t->reals + VR_A_D);
    sample_now(t, &s);
    motion_predictor_sample(&inst->v.model, &s, &out);
    write_outputs(t, &out);
}

static void twin_log_warnings(Instance *inst) { (void)inst; }

static int twin_state_valid(const Values *v) {
    const SyncPredictor *c = &v->model.core;
    const int lengths = c->d >= 0 && c->d <= PREDICTOR_MAX_DELAY_STEPS && c->history.length == c->d + 1 &&
                        v->model.reference.length == c->d + 1 && c->history.newest >= 0 &&
                        c->history.newest < c->history.length && v->model.reference.newest >= 0 &&
                        v->model.reference.newest < v->model.reference.length;
    return lengths && c->n == 6 && c->m == 3 && (unsigned)c->form < PREDICTOR_N_FORMS &&
           (unsigned)c->control_source < PREDICTOR_N_SOURCES && (unsigned)v->model.coordinates < COORDINATES_IMAGE;
}

/* follow_host_grid, then the discretization of the step: a refusal is logged as the Python shell logs it, and
 * leaves what the Python FMU leaves (the model on the host's grid once it is built). */
static int prepare_step(Instance *inst, double current_time, double step_size) {
    Values *v = &inst->v;
    char error[768], a[40], b[40];
    if (!v->has_grid) {
        if (!(step_size > 0.0 && isfinite(step_size))) {
            py_float_repr(step_size, a, sizeof a);
            log_error(inst, MODEL ": do_step with step size %s s: the step must be positive (do_step at t=%.9g)", a,
                      current_time);
            return 0;
        }
        MotionPredictor *model = inst->callbacks.allocateMemory(1, sizeof *model);
        if (!model) return 0;
        if (!build(&v->t, step_size, model, error, sizeof error)) {
            inst->callbacks.freeMemory(model);
            log_error(inst, MODEL ": %s; the step is the host's (first do_step) (do_step at t=%.9g)",
                      twin_one_line(error), current_time);
            return 0;
        }
        MotionOutput unused;
        motion_predictor_start(model, &v->first_sample, &unused);
        v->model = *model;
        inst->callbacks.freeMemory(model);
        v->has_grid = 1, v->grid_step = step_size;
    } else if (fabs(step_size - v->grid_step) > 1e-9 * v->grid_step) {
        py_float_repr(step_size, a, sizeof a), py_float_repr(v->grid_step, b, sizeof b);
        log_error(inst, MODEL ": do_step with step size %s s, but the first step was %s s: this FMU keeps its history "
                  "on the grid of its first step, so every step must have that size (do_step at t=%.9g)", a, b,
                  current_time);
        return 0;
    }
    if (!motion_predictor_prepare(&v->model, v->t.reals[VR_PSI_DOT], error, sizeof error)) {
        log_error(inst, MODEL ": do_step at t=%.9g failed: %s", current_time, error);
        return 0;
    }
    return 1;
}

#endif
