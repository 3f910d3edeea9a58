/* ReferenceC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_reference.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_reference.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. */
#ifndef REFERENCE_TWIN_VALUES
#define REFERENCE_TWIN_VALUES

#include <stdint.h>
#include "reference_model.h"

/* Value references, as in modelDescription.xml (those of the Python Reference). */
enum {
    VR_TRAJECTORY = 0, VR_POINT = 1, VR_END_POINT = 4, VR_VERTICES = 7, VR_N_VERTICES = 31, VR_SPEED = 32,
    VR_REPEAT = 33, VR_RADIUS = 34, VR_CENTER = 35, VR_PHASE0 = 38, VR_DIRECTION = 39, VR_START_TIME = 40,
    VR_HEIGHT_AMPLITUDE = 41, VR_HEIGHT_OMEGA = 42, VR_YAW = 43, VR_YAW_AMPLITUDE = 44, VR_YAW_OMEGA = 45,
    VR_P_D = 46, VR_V_D = 49, VR_A_D = 52, VR_PSI_D = 55
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    ReferenceModel model;
    double now;    /* the time of the outputs */
    double origin; /* the start of the trajectory in use (a switch moves it) */
    int published; /* a constant reference's outputs are set: later steps leave them */
} Values;

#elif !defined(REFERENCE_TWIN_HOOKS)
#define REFERENCE_TWIN_HOOKS

#define PARAMETER(name, vr, rows, cols, type, tunable) \
    {name, vr, rows, cols, type, TWIN_PARAMETER, tunable, 0, 0, 0, 0.0, 0.0, NULL}
#define BOUNDED(name, vr, type, has_min, min, exclusive, has_max, max) \
    {name, vr, 0, 0, type, TWIN_PARAMETER, 0, has_min, has_max, exclusive, min, max, NULL}
#define OUTPUT(name, vr, rows) {name, vr, rows, 0, TWIN_REAL, TWIN_OUTPUT, 0, 0, 0, 0, 0.0, 0.0, NULL}

enum { T_TRAJECTORY = 0 }; /* the table row retune looks at */

static const TwinVariable VARIABLES[] = {
    {"trajectory", VR_TRAJECTORY, 0, 0, TWIN_STRING, TWIN_PARAMETER, 1, 0, 0, 0, 0.0, 0.0, REFERENCE_TRAJECTORY_NAMES},
    PARAMETER("point", VR_POINT, 3, 0, TWIN_REAL, 1),
    PARAMETER("end_point", VR_END_POINT, 3, 0, TWIN_REAL, 0),
    PARAMETER("vertices", VR_VERTICES, REFERENCE_MAX_VERTICES, 3, TWIN_REAL, 0),
    BOUNDED("n_vertices", VR_N_VERTICES, TWIN_INTEGER, 1, 2.0, 0, 1, (double)REFERENCE_MAX_VERTICES),
    BOUNDED("speed", VR_SPEED, TWIN_REAL, 1, 0.0, 0, 0, 0.0),
    {"repeat", VR_REPEAT, 0, 0, TWIN_STRING, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, REFERENCE_REPEAT_NAMES},
    BOUNDED("radius", VR_RADIUS, TWIN_REAL, 1, 0.0, 1, 0, 0.0),
    PARAMETER("center", VR_CENTER, 3, 0, TWIN_REAL, 0),
    PARAMETER("phase0", VR_PHASE0, 0, 0, TWIN_REAL, 0),
    BOUNDED("direction", VR_DIRECTION, TWIN_INTEGER, 1, -1.0, 0, 1, 1.0),
    PARAMETER("start_time", VR_START_TIME, 0, 0, TWIN_REAL, 0),
    PARAMETER("height_amplitude", VR_HEIGHT_AMPLITUDE, 0, 0, TWIN_REAL, 0),
    PARAMETER("height_omega", VR_HEIGHT_OMEGA, 0, 0, TWIN_REAL, 0),
    PARAMETER("yaw", VR_YAW, 0, 0, TWIN_REAL, 1),
    PARAMETER("yaw_amplitude", VR_YAW_AMPLITUDE, 0, 0, TWIN_REAL, 0),
    PARAMETER("yaw_omega", VR_YAW_OMEGA, 0, 0, TWIN_REAL, 0),
    OUTPUT("p_d", VR_P_D, 3),
    OUTPUT("v_d", VR_V_D, 3),
    OUTPUT("a_d", VR_A_D, 3),
    OUTPUT("psi_d", VR_PSI_D, 0),
    OUTPUT("psi_d_dot", VR_PSI_D + 1, 0),
    OUTPUT("psi_d_ddot", VR_PSI_D + 2, 0),
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    /* the triangle of Section 3.5.2 (NED, m) as the default vertices */
    static const double TRIANGLE[3][3] = {{0.5, 0.5, -1.2}, {-0.5, 0.5, -1.2}, {-0.5, -0.5, -1.2}};
    strcpy(t->strings[VR_TRAJECTORY], "hover");
    strcpy(t->strings[VR_REPEAT], "loop");
    t->reals[VR_POINT + 2] = t->reals[VR_END_POINT + 2] = t->reals[VR_CENTER + 2] = -1.2;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) t->reals[VR_VERTICES + 3 * i + j] = TRIANGLE[i][j];
    t->ints[VR_N_VERTICES] = 3;
    t->reals[VR_SPEED] = 0.1;
    t->reals[VR_RADIUS] = 1.0;
    t->ints[VR_DIRECTION] = 1;
}

static int index_of(const char *const *names, const char *name) {
    for (int i = 0; names[i]; i++)
        if (strcmp(names[i], name) == 0) return i;
    return -1;
}

/* Reference._build: the trajectory from the current parameters, starting at origin */
static int build(const TwinValues *t, double origin, ReferenceModel *model, char *error, size_t size) {
    ReferenceParameters q;
    memset(&q, 0, sizeof q);
    q.trajectory = (ReferenceTrajectory)index_of(REFERENCE_TRAJECTORY_NAMES, t->strings[VR_TRAJECTORY]);
    q.repeat = (ReferenceRepeat)index_of(REFERENCE_REPEAT_NAMES, t->strings[VR_REPEAT]);
    const double *r = t->reals;
    memcpy(q.point, r + VR_POINT, sizeof q.point);
    memcpy(q.end_point, r + VR_END_POINT, sizeof q.end_point);
    memcpy(q.vertices, r + VR_VERTICES, sizeof q.vertices);
    memcpy(q.center, r + VR_CENTER, sizeof q.center);
    q.n_vertices = t->ints[VR_N_VERTICES];
    q.direction = t->ints[VR_DIRECTION];
    q.speed = r[VR_SPEED], q.radius = r[VR_RADIUS], q.phase0 = r[VR_PHASE0];
    q.height_amplitude = r[VR_HEIGHT_AMPLITUDE], q.height_omega = r[VR_HEIGHT_OMEGA];
    q.yaw = r[VR_YAW], q.yaw_amplitude = r[VR_YAW_AMPLITUDE], q.yaw_omega = r[VR_YAW_OMEGA];
    return reference_build(model, &q, origin, error, size);
}

/* Reference._update_outputs */
static void update_outputs(Values *v, double t) {
    v->now = t;
    if (v->published) return; /* a constant reference: every sample is the one published */
    double *r = v->t.reals;
    reference_sample(&v->model, t, r + VR_P_D, r + VR_V_D, r + VR_A_D, r + VR_PSI_D);
    v->published = reference_constant(&v->model);
}

static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    ReferenceModel model;
    const double origin = v->t.reals[VR_START_TIME];
    if (!build(&v->t, origin, &model, error, size)) return 0;
    v->origin = origin;
    v->model = model;
    v->published = 0;
    update_outputs(v, v->time); /* the start time */
    return 1;
}

static int twin_retune(Instance *inst, uint64_t changed, char *error, size_t size) {
    Values *v = &inst->v;
    const double origin = changed & ((uint64_t)1 << T_TRAJECTORY) ? py_max(v->t.reals[VR_START_TIME], v->now)
                                                                  : v->origin;
    ReferenceModel model;
    if (!build(&v->t, origin, &model, error, size)) return 0; /* e.g. a line whose end is its new start */
    v->model = model;
    v->origin = origin;
    v->published = 0;
    return 1;
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    update_outputs(&inst->v, current_time + step_size);
}

static void twin_log_warnings(Instance *inst) { (void)inst; }

static int twin_state_valid(const Values *v) {
    return (unsigned)v->model.kind < REFERENCE_N_TRAJECTORIES && (unsigned)v->model.repeat < REFERENCE_N_REPEATS &&
           v->model.n_route >= 0 && v->model.n_route <= REFERENCE_MAX_ROUTE;
}

#endif
