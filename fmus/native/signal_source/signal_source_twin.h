/* SignalSourceC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_signal_source.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_signal_source.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. */
#ifndef SIGNAL_SOURCE_TWIN_VALUES
#define SIGNAL_SOURCE_TWIN_VALUES

#include <stdint.h>
#include "signal_source_model.h"

/* Value references, as in modelDescription.xml (those of the Python SignalSource). */
enum { VR_SHAPE = 0, VR_AMPLITUDE = 1, VR_OFFSET = 2, VR_START_TIME = 3, VR_FREQUENCY = 4, VR_PHASE = 5, VR_Y = 6 };

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    SignalSourceModel model;
} Values;

#elif !defined(SIGNAL_SOURCE_TWIN_HOOKS)
#define SIGNAL_SOURCE_TWIN_HOOKS

#define REAL(name, vr) {name, vr, 0, 0, TWIN_REAL, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL}

static const char *const SHAPES[N_SHAPES + 1] = {"constant", "step", "ramp", "sine", "square", NULL};

static const TwinVariable VARIABLES[] = {
    {"shape", VR_SHAPE, 0, 0, TWIN_STRING, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, SHAPES},
    REAL("amplitude", VR_AMPLITUDE),
    REAL("offset", VR_OFFSET),
    REAL("start_time", VR_START_TIME),
    {"frequency", VR_FREQUENCY, 0, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, 0, 0.0, 0.0, NULL},
    REAL("phase", VR_PHASE),
    {"y", VR_Y, 0, 0, TWIN_REAL, TWIN_OUTPUT, 0, 0, 0, 0, 0.0, 0.0, NULL},
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    strcpy(t->strings[VR_SHAPE], "step");
    t->reals[VR_AMPLITUDE] = 1.0;
    t->reals[VR_FREQUENCY] = 1.0;
}

/* SignalSource.initialize (the table's check of shape came first) */
static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    const fmi2Real *r = v->t.reals;
    const int shape = twin_index_of(SHAPE_NAMES, N_SHAPES, v->t.strings[VR_SHAPE]);
    if (shape < 0) {
        snprintf(error, size, "shape %s is allowed but not a shape of signal_source_model.c", v->t.strings[VR_SHAPE]);
        return 0;
    }
    if (!signal_source_init(&v->model, (Shape)shape, r[VR_AMPLITUDE], r[VR_OFFSET], r[VR_START_TIME], r[VR_FREQUENCY],
                            r[VR_PHASE], error, size))
        return 0;
    v->t.reals[VR_Y] = signal_source_value(&v->model, 0.0);
    return 1;
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    inst->v.t.reals[VR_Y] = signal_source_value(&inst->v.model, current_time + step_size);
}

static void twin_log_warnings(Instance *inst) { (void)inst; }

static int twin_state_valid(const Values *v) { return (unsigned)v->model.shape < N_SHAPES; }

#endif
