/* LinearStateSpaceC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_linear_state_space.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_linear_state_space.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. */
#ifndef LINEAR_STATE_SPACE_TWIN_VALUES
#define LINEAR_STATE_SPACE_TWIN_VALUES

#include <stdint.h>
#include "linear_state_space_model.h"

/* Value references, as in modelDescription.xml (those of the Python LinearStateSpace); A[i,j] is
 * VR_A + 8 (i-1) + (j-1), B, C, D likewise. */
enum {
    VR_NX = 0, VR_NU = 1, VR_NY = 2, VR_A = 3, VR_B = 67, VR_C = 131, VR_D = 195, VR_X0 = 259, VR_U = 267,
    VR_Y = 275, VR_X = 283
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    LssModel model; /* the state x, Phi and Gamma of the last step size */
} Values;

#elif !defined(LINEAR_STATE_SPACE_TWIN_HOOKS)
#define LINEAR_STATE_SPACE_TWIN_HOOKS

#define SIZE(name, vr) {name, vr, 0, 0, TWIN_INTEGER, TWIN_PARAMETER, 0, 1, 1, 0, 1.0, LSS_MAX, NULL}
#define MATRIX(name, vr) {name, vr, LSS_MAX, LSS_MAX, TWIN_REAL, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL}
#define VECTOR(name, vr, causality) {name, vr, LSS_MAX, 0, TWIN_REAL, causality, 0, 0, 0, 0, 0.0, 0.0, NULL}

static const TwinVariable VARIABLES[] = {
    SIZE("nx", VR_NX), SIZE("nu", VR_NU), SIZE("ny", VR_NY),
    MATRIX("A", VR_A), MATRIX("B", VR_B), MATRIX("C", VR_C), MATRIX("D", VR_D),
    VECTOR("x0", VR_X0, TWIN_PARAMETER), VECTOR("u", VR_U, TWIN_INPUT),
    VECTOR("y", VR_Y, TWIN_OUTPUT), VECTOR("x", VR_X, TWIN_OUTPUT),
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    t->ints[VR_NX] = t->ints[VR_NU] = t->ints[VR_NY] = 1;
}

static void update_outputs(Values *v) {
    lss_output(&v->model, v->t.reals + VR_U, v->t.reals + VR_Y);
    memcpy(v->t.reals + VR_X, v->model.x, (size_t)v->model.nx * sizeof(double));
}

/* LinearStateSpace.initialize (nx, nu, ny checked against 1..8 by the table) */
static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    const fmi2Real *r = v->t.reals;
    const fmi2Integer *n = v->t.ints;
    if (!lss_init(&v->model, n[VR_NX], n[VR_NU], n[VR_NY], r + VR_A, r + VR_B, r + VR_C, r + VR_D, r + VR_X0,
                  error, size))
        return 0;
    update_outputs(v);
    return 1;
}

static int twin_try_step(Instance *inst, double current_time, double step_size, char *error, size_t size) {
    (void)current_time;
    if (!lss_advance(&inst->v.model, inst->v.t.reals + VR_U, step_size, error, size)) return 0;
    update_outputs(&inst->v);
    return 1;
}

static void twin_log_warnings(Instance *inst) { (void)inst; }

/* its model of a size the arrays hold (0 before initialization) */
static int twin_state_valid(const Values *v) {
    const int n[3] = {v->model.nx, v->model.nu, v->model.ny};
    for (int s = 0; s < 3; s++)
        if (n[s] < 0 || n[s] > LSS_MAX) return 0;
    return 1;
}

#endif
