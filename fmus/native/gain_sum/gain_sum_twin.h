/* GainSumC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_gain_sum.c, on
 * qcs_fmi2_twin.h) and its FMI 3 one (fmi3_gain_sum.c, on qcs_fmi3_twin.h). Included twice by each: after the
 * first include of the twin header for Values, after the second for the table and the hooks. */
#ifndef GAIN_SUM_TWIN_VALUES
#define GAIN_SUM_TWIN_VALUES

#include <stdint.h>

#include "gain_sum_model.h"

/* Value references, as in modelDescription.xml (those of the Python GainSum); K[i,j] is VR_K + 8 (i-1) + (j-1).
 * In FMI 3 the arrays K, c, u and y are one variable each, at the value reference of their first element. */
enum { VR_NU = 0, VR_NY = 1, VR_K = 2, VR_C = 66, VR_U = 74, VR_Y = 82 };

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    GainSumModel model;
} Values;

#elif !defined(GAIN_SUM_TWIN_HOOKS)
#define GAIN_SUM_TWIN_HOOKS

#define SIZE(name, vr, max) {name, vr, 0, 0, TWIN_INTEGER, TWIN_PARAMETER, 0, 1, 1, 0, 1.0, max, NULL}

static const TwinVariable VARIABLES[] = {
    SIZE("nu", VR_NU, GAIN_SUM_NU_MAX),
    SIZE("ny", VR_NY, GAIN_SUM_NY_MAX),
    {"K", VR_K, GAIN_SUM_NY_MAX, GAIN_SUM_NU_MAX, TWIN_REAL, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL},
    {"c", VR_C, GAIN_SUM_NY_MAX, 0, TWIN_REAL, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL},
    {"u", VR_U, GAIN_SUM_NU_MAX, 0, TWIN_REAL, TWIN_INPUT, 0, 0, 0, 0, 0.0, 0.0, NULL},
    {"y", VR_Y, GAIN_SUM_NY_MAX, 0, TWIN_REAL, TWIN_OUTPUT, 0, 0, 0, 0, 0.0, 0.0, NULL},
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    t->ints[VR_NU] = 1;
    t->ints[VR_NY] = 1;
}

static void update_outputs(Values *v) { gain_sum_output(&v->model, v->t.reals + VR_U, v->t.reals + VR_Y); }

/* GainSum.initialize (nu, ny checked against 1..8 by the table) */
static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    const fmi2Real *r = v->t.reals;
    if (!gain_sum_init(&v->model, v->t.ints[VR_NU], v->t.ints[VR_NY], r + VR_K, r + VR_C, error, size)) return 0;
    update_outputs(v);
    return 1;
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    (void)current_time, (void)step_size;
    update_outputs(&inst->v);
}

static void twin_log_warnings(Instance *inst) { (void)inst; }

/* its model of a size the arrays hold (0 before initialization) */
static int twin_state_valid(const Values *v) {
    return v->model.nu >= 0 && v->model.nu <= GAIN_SUM_NU_MAX && v->model.ny >= 0 && v->model.ny <= GAIN_SUM_NY_MAX;
}

#endif
