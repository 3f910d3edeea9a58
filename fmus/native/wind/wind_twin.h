/* WindC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_wind.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_wind.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. Each
 * wrapper wraps its version's step (and setup) functions itself. */
#ifndef WIND_TWIN_VALUES
#define WIND_TWIN_VALUES

#include <stdint.h>
#include "wind_model.h"

/* Value references, as in modelDescription.xml (those of the Python Wind). */
enum {
    VR_MODEL = 0, VR_W20 = 1, VR_V = 2, VR_HEIGHT = 3, VR_L_U = 4, VR_L_V = 5, VR_L_W = 6, VR_SIGMA_U = 7,
    VR_SIGMA_V = 8, VR_SIGMA_W = 9, VR_NORMALIZE_VARIANCE = 10, VR_HEADING = 11, VR_MEAN_WIND = 12, VR_SPAN = 15,
    VR_GUST_AMPLITUDE = 16, VR_GUST_START = 19, VR_GUST_DURATION = 20, VR_GUST_SHAPE = 21, VR_SEED = 22,
    VR_GUST_VELOCITY = 23, VR_RATE_DISTURBANCE = 26, VR_UVW = 29, VR_ENABLED = 32
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    WindModel model;
    int has_stop;     /* fmi2SetupExperiment's stop time, for the warning of a run too short */
    double stop_time;
    int log_pending;  /* the model was built: its scales and warnings are still to be logged */
    int step_failed;  /* the last fmi2DoStep was refused (logged) */
} Values;

#elif !defined(WIND_TWIN_HOOKS)
#define WIND_TWIN_HOOKS

#define REAL(name, vr, rows) {name, vr, rows, 0, TWIN_REAL, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL}
#define NONNEGATIVE(name, vr, exclusive) {name, vr, 0, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, exclusive, 0.0, 0.0, NULL}
#define OUTPUT(name, vr) {name, vr, 3, 0, TWIN_REAL, TWIN_OUTPUT, 0, 0, 0, 0, 0.0, 0.0, NULL}

static const TwinVariable VARIABLES[] = {
    {"model", VR_MODEL, 0, 0, TWIN_STRING, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, WIND_MODEL_NAMES},
    NONNEGATIVE("W20", VR_W20, 0),
    NONNEGATIVE("V", VR_V, 1),
    REAL("height", VR_HEIGHT, 0),
    NONNEGATIVE("L_u", VR_L_U, 0), NONNEGATIVE("L_v", VR_L_V, 0), NONNEGATIVE("L_w", VR_L_W, 0),
    NONNEGATIVE("sigma_u", VR_SIGMA_U, 0), NONNEGATIVE("sigma_v", VR_SIGMA_V, 0), NONNEGATIVE("sigma_w", VR_SIGMA_W, 0),
    {"normalize_variance", VR_NORMALIZE_VARIANCE, 0, 0, TWIN_BOOLEAN, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL},
    REAL("heading", VR_HEADING, 0),
    REAL("mean_wind", VR_MEAN_WIND, 3),
    NONNEGATIVE("span", VR_SPAN, 1),
    REAL("gust_amplitude", VR_GUST_AMPLITUDE, 3),
    REAL("gust_start", VR_GUST_START, 0),
    NONNEGATIVE("gust_duration", VR_GUST_DURATION, 1),
    {"gust_shape", VR_GUST_SHAPE, 0, 0, TWIN_STRING, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, WIND_GUST_SHAPE_NAMES},
    {"seed", VR_SEED, 0, 0, TWIN_INTEGER, TWIN_PARAMETER, 0, 1, 0, 0, 0.0, 0.0, NULL},
    OUTPUT("gust_velocity", VR_GUST_VELOCITY),
    OUTPUT("rate_disturbance", VR_RATE_DISTURBANCE),
    OUTPUT("uvw", VR_UVW),
    {"enabled", VR_ENABLED, 0, 0, TWIN_BOOLEAN, TWIN_PARAMETER, 1, 0, 0, 0, 0.0, 0.0, NULL},
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    strcpy(t->strings[VR_MODEL], "von_karman");
    strcpy(t->strings[VR_GUST_SHAPE], "rise_hold");
    t->reals[VR_W20] = 3.0;
    t->reals[VR_V] = 0.05;
    t->reals[VR_HEIGHT] = 1.2;
    t->reals[VR_SPAN] = 0.5;
    t->reals[VR_GUST_START] = 1.0;
    t->reals[VR_GUST_DURATION] = 1.0;
    t->bools[VR_ENABLED] = fmi2True;
}

static int index_of(const char *const *names, const char *name) {
    for (int i = 0; names[i]; i++)
        if (strcmp(names[i], name) == 0) return i;
    return -1;
}

/* Wind._update_outputs: the wind, or zero while switched off */
static void update_outputs(Values *v) {
    double *r = v->t.reals;
    if (v->t.bools[VR_ENABLED]) {
        wind_air_velocity(&v->model, r + VR_GUST_VELOCITY);
        memcpy(r + VR_RATE_DISTURBANCE, v->model.rates, sizeof v->model.rates);
        memcpy(r + VR_UVW, v->model.uvw, sizeof v->model.uvw);
    } else {
        for (int i = 0; i < 3; i++) r[VR_GUST_VELOCITY + i] = r[VR_RATE_DISTURBANCE + i] = r[VR_UVW + i] = 0.0;
    }
}

/* Wind.initialize */
static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    const TwinValues *t = &v->t;
    const double *r = t->reals;
    WindParameters p;
    memset(&p, 0, sizeof p);
    p.model = (WindKind)index_of(WIND_MODEL_NAMES, t->strings[VR_MODEL]);
    p.gust_shape = (WindGustShape)index_of(WIND_GUST_SHAPE_NAMES, t->strings[VR_GUST_SHAPE]);
    p.W20 = r[VR_W20], p.V = r[VR_V], p.height = r[VR_HEIGHT], p.heading = r[VR_HEADING], p.span = r[VR_SPAN];
    for (int i = 0; i < 3; i++) {
        p.L[i] = r[VR_L_U + i];
        p.sigma[i] = r[VR_SIGMA_U + i];
        p.mean_wind[i] = r[VR_MEAN_WIND + i];
        p.gust_amplitude[i] = r[VR_GUST_AMPLITUDE + i];
    }
    p.gust_start = r[VR_GUST_START], p.gust_duration = r[VR_GUST_DURATION];
    p.normalize_variance = t->bools[VR_NORMALIZE_VARIANCE] != fmi2False;
    p.seed = (uint64_t)t->ints[VR_SEED];
    WindModel model;
    if (!wind_build(&model, &p, error, size)) return 0;
    wind_start(&model, v->time); /* the start time */
    v->model = model;
    v->log_pending = 1;
    update_outputs(v);
    return 1;
}

/* enabled is read at every step: nothing to rebuild */
static int twin_retune(Instance *inst, uint64_t changed, char *error, size_t size) {
    (void)inst, (void)changed, (void)error, (void)size;
    return 1;
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    Values *v = &inst->v;
    char why[256];
    if (!wind_step(&v->model, current_time, step_size, why, sizeof why)) {
        log_error(inst, MODEL ": do_step at t=%.9g failed: %s", current_time, why);
        v->step_failed = 1;
        return;
    }
    update_outputs(v);
}

/* Wind.initialize's log of the model that stands, once (a retune logs nothing) */
static void twin_log_warnings(Instance *inst) {
    Values *v = &inst->v;
    if (!v->log_pending) return;
    v->log_pending = 0;
    const WindModel *m = &v->model;
    if (m->turbulent) {
        const double *s = m->scales;
        log_message(inst, fmi2OK, "logAll", MODEL ": %s, L_u = %.6g m, L_v = %.6g m, L_w = %.6g m, sigma_u = %.6g, "
                    "sigma_v = %.6g, sigma_w = %.6g m/s, correlation time L/V = %.6g s", WIND_MODEL_NAMES[m->kind],
                    s[0], s[1], s[2], s[3], s[4], s[5], wind_correlation_time(m));
    }
    char messages[2][WIND_MESSAGE];
    /* the time of a model that has just stood is still the start time */
    const int n = wind_warnings(m, v->has_stop, v->stop_time - v->time, messages, 2);
    for (int i = 0; i < n; i++) log_message(inst, fmi2Warning, "logStatusWarning", MODEL ": %s", messages[i]);
}

static int twin_state_valid(const Values *v) {
    const WindModel *m = &v->model;
    if ((unsigned)m->kind >= WIND_N_MODELS || (unsigned)m->shape >= WIND_N_SHAPES || m->n < 0 ||
        m->n > WIND_MAX_STATES || m->n_groups < 0 || m->n_groups > WIND_MAX_STATES)
        return 0;
    for (int g = 0; g < m->n_groups; g++) {
        if (m->group_size[g] < 0 || m->group_size[g] > WIND_MAX_GROUP) return 0;
        for (int i = 0; i < m->group_size[g]; i++)
            if (m->groups[g][i] < 0 || m->groups[g][i] >= m->n) return 0;
    }
    return 1;
}

#endif
