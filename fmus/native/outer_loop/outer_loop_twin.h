/* OuterLoopC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_outer_loop.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_outer_loop.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. */
#ifndef OUTER_LOOP_TWIN_VALUES
#define OUTER_LOOP_TWIN_VALUES

#include <stdint.h>
#include "outer_loop_model.h"

/* Value references, as in modelDescription.xml (those of the Python OuterLoop). */
enum {
    VR_CONTROLLER = 0, VR_SATURATION = 1, VR_MASS = 2, VR_G = 3, VR_INTEGRAL = 4, VR_K1 = 5, VR_K2 = 8, VR_K3 = 11,
    VR_M1 = 14, VR_L1 = 17, VR_M2 = 20, VR_L2 = 23, VR_M3 = 26, VR_L3 = 29, VR_K = 32,
    VR_P = 50, VR_V = 53, VR_ETA = 56, VR_OMEGA = 59, VR_PSI_DOT = 62, VR_P_D = 63, VR_V_D = 66, VR_A_D = 69,
    VR_PSI_D = 72, VR_U_OFFSET = 73,
    VR_T = 76, VR_PHI_D = 77, VR_THETA_D = 78, VR_PSI_D_OUT = 79, VR_PHI_M = 80, VR_THETA_M = 81, VR_T_MAX = 82,
    VR_U = 83
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    OuterLoopModel model;
} Values;

#elif !defined(OUTER_LOOP_TWIN_HOOKS)
#define OUTER_LOOP_TWIN_HOOKS

#define STRING(name, vr, tunable, allowed) \
    {name, vr, 0, 0, TWIN_STRING, TWIN_PARAMETER, tunable, 0, 0, 0, 0.0, 0.0, allowed}
#define POSITIVE(name, vr, rows) {name, vr, rows, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, 1, 0.0, 0.0, NULL}

static const TwinVariable VARIABLES[] = {
    STRING("controller", VR_CONTROLLER, 0, OUTER_LOOP_CONTROLLER_NAMES),
    STRING("saturation", VR_SATURATION, 1, OUTER_LOOP_SATURATION_NAMES),
    POSITIVE("mass", VR_MASS, 0),
    POSITIVE("g", VR_G, 0),
    {"integral", VR_INTEGRAL, 0, 0, TWIN_BOOLEAN, TWIN_PARAMETER, 1, 0, 0, 0, 0.0, 0.0, NULL},
    POSITIVE("k1", VR_K1, 3), POSITIVE("k2", VR_K2, 3), POSITIVE("k3", VR_K3, 3),
    POSITIVE("M1", VR_M1, 3), POSITIVE("L1", VR_L1, 3), POSITIVE("M2", VR_M2, 3), POSITIVE("L2", VR_L2, 3),
    POSITIVE("M3", VR_M3, 3), POSITIVE("L3", VR_L3, 3),
    {"K", VR_K, 3, 6, TWIN_REAL, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL},
    TWIN_PORT("p", VR_P, 3, TWIN_INPUT), TWIN_PORT("v", VR_V, 3, TWIN_INPUT), TWIN_PORT("eta", VR_ETA, 3, TWIN_INPUT),
    TWIN_PORT("omega", VR_OMEGA, 3, TWIN_INPUT), TWIN_PORT("psi_dot", VR_PSI_DOT, 0, TWIN_INPUT),
    TWIN_PORT("p_d", VR_P_D, 3, TWIN_INPUT), TWIN_PORT("v_d", VR_V_D, 3, TWIN_INPUT),
    TWIN_PORT("a_d", VR_A_D, 3, TWIN_INPUT),
    TWIN_PORT("psi_d", VR_PSI_D, 0, TWIN_INPUT), TWIN_PORT("u_offset", VR_U_OFFSET, 3, TWIN_INPUT),
    TWIN_PORT("T", VR_T, 0, TWIN_OUTPUT), TWIN_PORT("phi_d", VR_PHI_D, 0, TWIN_OUTPUT),
    TWIN_PORT("theta_d", VR_THETA_D, 0, TWIN_OUTPUT),
    TWIN_PORT("psi_d_out", VR_PSI_D_OUT, 0, TWIN_OUTPUT), TWIN_PORT("phi_m", VR_PHI_M, 0, TWIN_OUTPUT),
    TWIN_PORT("theta_m", VR_THETA_M, 0, TWIN_OUTPUT), TWIN_PORT("T_max", VR_T_MAX, 0, TWIN_OUTPUT),
    TWIN_PORT("u", VR_U, 3, TWIN_OUTPUT),
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    /* Table 3.3 (k1, k2, M2, b = 0.1613 rather than the printed 0.1614, L = 0.99 M) and, for the third level of
     * the integral controller, Table 3.4 (k3, M3, L3 = 0.95 M3); K = -[2I, 3I] of Section 4.5.1 in (4.43) */
    const double m2 = 3.8163, m1 = 0.1613 * 0.99 * m2, m3 = 4.5;
    strcpy(t->strings[VR_CONTROLLER], "body_nested");
    strcpy(t->strings[VR_SATURATION], "smooth");
    t->reals[VR_MASS] = 1.6;
    t->reals[VR_G] = 9.8;
    for (int j = 0; j < 3; j++) {
        t->reals[VR_K1 + j] = 0.9, t->reals[VR_K2 + j] = 0.8, t->reals[VR_K3 + j] = 3.6;
        t->reals[VR_M1 + j] = m1, t->reals[VR_L1 + j] = 0.99 * m1;
        t->reals[VR_M2 + j] = m2, t->reals[VR_L2 + j] = 0.99 * m2;
        t->reals[VR_M3 + j] = m3, t->reals[VR_L3 + j] = 0.95 * m3;
    }
    for (int i = 0; i < 3; i++) /* -2.0 * np.eye(3): the zeros are -0.0 */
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

/* OuterLoop._make_model */
static int make_model(const TwinValues *t, OuterLoopModel *model, char *error, size_t size) {
    OuterLoopParameters q;
    memset(&q, 0, sizeof q);
    const double *r = t->reals;
    q.controller = (OuterLoopController)index_of(OUTER_LOOP_CONTROLLER_NAMES, t->strings[VR_CONTROLLER]);
    q.saturation = (OuterLoopSaturation)index_of(OUTER_LOOP_SATURATION_NAMES, t->strings[VR_SATURATION]);
    q.mass = r[VR_MASS], q.g = r[VR_G];
    q.integral = t->bools[VR_INTEGRAL] != fmi2False;
    static const int GAINS[3] = {VR_K1, VR_K2, VR_K3}, M[3] = {VR_M1, VR_M2, VR_M3}, L[3] = {VR_L1, VR_L2, VR_L3};
    for (int i = 0; i < 3; i++) {
        memcpy(q.k[i], r + GAINS[i], sizeof q.k[i]);
        memcpy(q.M[i], r + M[i], sizeof q.M[i]);
        memcpy(q.L[i], r + L[i], sizeof q.L[i]);
    }
    memcpy(q.K, r + VR_K, sizeof q.K);
    return outer_loop_build(model, &q, error, size);
}

static void inputs_now(const TwinValues *t, OuterLoopInputs *x) {
    const double *r = t->reals;
    memcpy(x->p, r + VR_P, sizeof x->p);
    memcpy(x->v, r + VR_V, sizeof x->v);
    memcpy(x->eta, r + VR_ETA, sizeof x->eta);
    memcpy(x->omega, r + VR_OMEGA, sizeof x->omega);
    x->psi_dot = r[VR_PSI_DOT];
    memcpy(x->p_d, r + VR_P_D, sizeof x->p_d);
    memcpy(x->v_d, r + VR_V_D, sizeof x->v_d);
    memcpy(x->a_d, r + VR_A_D, sizeof x->a_d);
    x->psi_d = r[VR_PSI_D];
    memcpy(x->u_offset, r + VR_U_OFFSET, sizeof x->u_offset);
}

/* OuterLoop._use: the model and the bounds its levels imply (T_max 0: none) */
static void use(Values *v, const OuterLoopModel *model) {
    v->model = *model;
    v->t.reals[VR_PHI_M] = model->phi_m;
    v->t.reals[VR_THETA_M] = model->theta_m;
    v->t.reals[VR_T_MAX] = isfinite(model->T_max) ? model->T_max : 0.0;
}

static void update_outputs(Values *v, const OuterLoopInputs *x) {
    double *r = v->t.reals;
    outer_loop_references(&v->model, x, r + VR_T, r + VR_PHI_D, r + VR_THETA_D, r + VR_U);
    r[VR_PSI_D_OUT] = x->psi_d;
}

static int twin_initialize(Instance *inst, char *error, size_t size) {
    OuterLoopModel model;
    if (!make_model(&inst->v.t, &model, error, size)) return 0;
    use(&inst->v, &model);
    OuterLoopInputs x;
    inputs_now(&inst->v.t, &x);
    update_outputs(&inst->v, &x);
    return 1;
}

static int twin_retune(Instance *inst, uint64_t changed, char *error, size_t size) {
    (void)changed;
    OuterLoopModel model;
    if (!make_model(&inst->v.t, &model, error, size)) return 0; /* e.g. integral with body_nested */
    if (model.levels == 3 && inst->v.model.levels == 3) /* only the saturation changed: the integrator goes on */
        memcpy(model.xi, inst->v.model.xi, sizeof model.xi);
    use(&inst->v, &model);
    return 1;
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    (void)current_time;
    OuterLoopInputs x; /* the same inputs for the integrator over the step and the outputs at its end */
    inputs_now(&inst->v.t, &x);
    outer_loop_step(&inst->v.model, step_size, &x);
    update_outputs(&inst->v, &x);
}

static void twin_log_warnings(Instance *inst) {
    char messages[16][160];
    const int n = outer_loop_failed_conditions(&inst->v.model, messages, 16);
    for (int i = 0; i < n; i++) log_message(inst, fmi2Warning, "logStatusWarning", MODEL ": design condition %s",
                                            messages[i]);
}

static int twin_state_valid(const Values *v) {
    const OuterLoopModel *m = &v->model;
    return (unsigned)m->controller < OUTER_LOOP_N_CONTROLLERS && (unsigned)m->saturation < OUTER_LOOP_N_SATURATIONS &&
           (m->levels == 0 || m->levels == 2 || m->levels == 3);
}

#endif
