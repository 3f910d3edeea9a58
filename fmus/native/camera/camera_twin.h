/* CameraC's variables and hooks for the twin headers, one source for its FMI 2 wrapper (fmi2_camera.c,
 * on qcs_fmi2_twin.h) and its FMI 3 one (fmi3_camera.c, on qcs_fmi3_twin.h). Included twice by each: after
 * the first include of the twin header for Values, after the second for the table and the hooks. */
#ifndef CAMERA_TWIN_VALUES
#define CAMERA_TWIN_VALUES

#include <stdint.h>
#include "camera_model.h"
#include "qcs_numpy_random.h"

/* Value references, as in modelDescription.xml (those of the Python Camera). */
enum {
    VR_N_POINTS = 0, VR_POINTS = 1, VR_DESIRED_MODE = 25, VR_DESIRED_IMAGE = 26, VR_DESIRED_P = 42,
    VR_DESIRED_PSI = 45, VR_FOCAL_LENGTH = 46, VR_PRINCIPAL_POINT = 47, VR_PIXEL_RATIO = 49, VR_IMAGE_SIZE = 50,
    VR_CAMERA_OFFSET = 52, VR_CAMERA_ROTATION = 55, VR_INTERACTION_DEPTH = 64, VR_PIXEL_NOISE = 65, VR_SEED = 66,
    VR_P = 67, VR_ETA = 70,
    VR_Q = 73, VR_ALPHA = 76, VR_FEATURES_VALID = 77, VR_N_VISIBLE = 78, VR_U = 79, VR_V = 87, VR_YV1 = 95,
    VR_YV2 = 103, VR_VISIBLE = 111, VR_Q_STAR = 119, VR_ALPHA_STAR = 122, VR_Z_STAR = 123, VR_L = 124
};

typedef struct {
    TwinValues t;
    Phase phase;
    fmi2Real time; /* the communication point after the last step */
    CameraModel model;
    QcsRandom rng; /* the pixel noise's numpy Generator */
} Values;

#elif !defined(CAMERA_TWIN_HOOKS)
#define CAMERA_TWIN_HOOKS

#define REALS(name, vr, rows, cols) {name, vr, rows, cols, TWIN_REAL, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0, NULL}
#define POSITIVE(name, vr, rows) {name, vr, rows, 0, TWIN_REAL, TWIN_PARAMETER, 0, 1, 0, 1, 0.0, 0.0, NULL}
#define AT_LEAST_0(name, vr, type) {name, vr, 0, 0, type, TWIN_PARAMETER, 0, 1, 0, 0, 0.0, 0.0, NULL}

static const TwinVariable VARIABLES[] = {
    {"n_points", VR_N_POINTS, 0, 0, TWIN_INTEGER, TWIN_PARAMETER, 0, 1, 1, 0, 2.0, (double)CAMERA_MAX_POINTS, NULL},
    REALS("points", VR_POINTS, CAMERA_MAX_POINTS, 3),
    {"desired_mode", VR_DESIRED_MODE, 0, 0, TWIN_STRING, TWIN_PARAMETER, 0, 0, 0, 0, 0.0, 0.0,
     CAMERA_DESIRED_MODE_NAMES},
    REALS("desired_image", VR_DESIRED_IMAGE, CAMERA_MAX_POINTS, 2),
    REALS("desired_p", VR_DESIRED_P, 3, 0),
    REALS("desired_psi", VR_DESIRED_PSI, 0, 0),
    POSITIVE("focal_length", VR_FOCAL_LENGTH, 0),
    REALS("principal_point", VR_PRINCIPAL_POINT, 2, 0),
    POSITIVE("pixel_ratio", VR_PIXEL_RATIO, 0),
    POSITIVE("image_size", VR_IMAGE_SIZE, 2),
    REALS("camera_offset", VR_CAMERA_OFFSET, 3, 0),
    REALS("camera_rotation", VR_CAMERA_ROTATION, 3, 3),
    AT_LEAST_0("interaction_depth", VR_INTERACTION_DEPTH, TWIN_REAL),
    AT_LEAST_0("pixel_noise", VR_PIXEL_NOISE, TWIN_REAL),
    AT_LEAST_0("seed", VR_SEED, TWIN_INTEGER),
    TWIN_PORT("p", VR_P, 3, TWIN_INPUT), TWIN_PORT("eta", VR_ETA, 3, TWIN_INPUT),
    TWIN_PORT("q", VR_Q, 3, TWIN_OUTPUT), TWIN_PORT("alpha", VR_ALPHA, 0, TWIN_OUTPUT),
    TWIN_PORT("features_valid", VR_FEATURES_VALID, 0, TWIN_OUTPUT),
    TWIN_PORT("n_visible", VR_N_VISIBLE, 0, TWIN_OUTPUT),
    TWIN_PORT("u", VR_U, CAMERA_MAX_POINTS, TWIN_OUTPUT), TWIN_PORT("v", VR_V, CAMERA_MAX_POINTS, TWIN_OUTPUT),
    TWIN_PORT("yv1", VR_YV1, CAMERA_MAX_POINTS, TWIN_OUTPUT), TWIN_PORT("yv2", VR_YV2, CAMERA_MAX_POINTS, TWIN_OUTPUT),
    TWIN_PORT("visible", VR_VISIBLE, CAMERA_MAX_POINTS, TWIN_OUTPUT), TWIN_PORT("q_star", VR_Q_STAR, 3, TWIN_OUTPUT),
    TWIN_PORT("alpha_star", VR_ALPHA_STAR, 0, TWIN_OUTPUT), TWIN_PORT("z_star", VR_Z_STAR, 0, TWIN_OUTPUT),
    TWIN_PORT("L", VR_L, 2 * CAMERA_MAX_POINTS * 6, TWIN_OUTPUT),
};

TWIN_TABLE(VARIABLES)

static void twin_defaults(TwinValues *t) {
    /* Section 4.5.2: the object points in N [m] and their desired normalized image positions; a Pixy-like
     * camera (208 px focal length, 320 x 200 pixels), camera frame = body frame */
    static const double POINTS[4][3] = {{0.1, -0.1, 0.0}, {0.2, 0.2, 0.0}, {-0.3, 0.3, 0.0}, {-0.4, -0.4, 0.0}};
    double *r = t->reals;
    t->ints[VR_N_POINTS] = 4;
    for (int k = 0; k < 4; k++)
        for (int j = 0; j < 3; j++) {
            r[VR_POINTS + 3 * k + j] = POINTS[k][j];
            if (j < 2) r[VR_DESIRED_IMAGE + 2 * k + j] = POINTS[k][j];
        }
    strcpy(t->strings[VR_DESIRED_MODE], "image");
    r[VR_DESIRED_P + 2] = -1.0;
    r[VR_FOCAL_LENGTH] = 208.0;
    r[VR_PRINCIPAL_POINT] = 320.0 / 2, r[VR_PRINCIPAL_POINT + 1] = 200.0 / 2;
    r[VR_PIXEL_RATIO] = 1.0;
    r[VR_IMAGE_SIZE] = 320.0, r[VR_IMAGE_SIZE + 1] = 200.0;
    for (int i = 0; i < 3; i++) r[VR_CAMERA_ROTATION + 4 * i] = 1.0;
}

/* Camera._measure: one frame from the pose inputs, into the outputs */
static void measure(Values *v) {
    double *r = v->t.reals;
    const CameraModel *m = &v->model;
    const int n = m->c.n;
    double noise[CAMERA_MAX_POINTS][2];
    const int noisy = m->c.pixel_noise > 0.0;
    for (int k = 0; noisy && k < n; k++)
        for (int j = 0; j < 2; j++) noise[k][j] = qcs_random_normal(&v->rng, 0.0, m->c.pixel_noise);
    CameraFrame frame;
    camera_measure(&v->model, r + VR_P, r + VR_ETA, noisy ? (const double (*)[2])noise : NULL, &frame);
    memcpy(r + VR_Q, frame.q, sizeof frame.q);
    r[VR_ALPHA] = frame.alpha;
    r[VR_FEATURES_VALID] = frame.valid ? 1.0 : 0.0;
    r[VR_N_VISIBLE] = (double)frame.n_visible;
    for (int k = 0; k < CAMERA_MAX_POINTS; k++) {
        r[VR_U + k] = k < n ? frame.u[k] : 0.0;
        r[VR_V + k] = k < n ? frame.v[k] : 0.0;
        r[VR_YV1 + k] = k < n ? frame.yv[k][0] : 0.0;
        r[VR_YV2 + k] = k < n ? frame.yv[k][1] : 0.0;
        r[VR_VISIBLE + k] = k < n && frame.visible[k] ? 1.0 : 0.0;
    }
    /* L: the rows of the visible points at positive depth (true, or the constant estimate), zero otherwise */
    const double depth_estimate = r[VR_INTERACTION_DEPTH];
    memset(r + VR_L, 0, 2 * CAMERA_MAX_POINTS * 6 * sizeof(double));
    for (int k = 0; k < n; k++) {
        const double depth = depth_estimate <= 0.0 ? frame.depth[k] : depth_estimate;
        if (frame.visible[k] && depth > 0.0)
            camera_interaction_rows(frame.y[k], depth, m->c.focal_length, r + VR_L + 12 * k);
    }
}

static int twin_initialize(Instance *inst, char *error, size_t size) {
    Values *v = &inst->v;
    const double *r = v->t.reals;
    CameraParameters c;
    memset(&c, 0, sizeof c);
    c.n = v->t.ints[VR_N_POINTS];
    memcpy(c.points, r + VR_POINTS, sizeof c.points);
    c.desired_mode = strcmp(v->t.strings[VR_DESIRED_MODE], "pose") == 0 ? CAMERA_DESIRED_POSE : CAMERA_DESIRED_IMAGE;
    memcpy(c.desired_image, r + VR_DESIRED_IMAGE, sizeof c.desired_image);
    memcpy(c.desired_p, r + VR_DESIRED_P, sizeof c.desired_p);
    c.desired_psi = r[VR_DESIRED_PSI];
    c.focal_length = r[VR_FOCAL_LENGTH];
    memcpy(c.principal_point, r + VR_PRINCIPAL_POINT, sizeof c.principal_point);
    c.pixel_ratio = r[VR_PIXEL_RATIO];
    memcpy(c.image_size, r + VR_IMAGE_SIZE, sizeof c.image_size);
    memcpy(c.offset, r + VR_CAMERA_OFFSET, sizeof c.offset);
    memcpy(c.r_bc, r + VR_CAMERA_ROTATION, sizeof c.r_bc);
    c.pixel_noise = r[VR_PIXEL_NOISE];
    CameraModel model;
    if (!camera_build(&model, &c, error, size)) return 0;
    v->model = model;
    qcs_random_seed(&v->rng, (uint64_t)v->t.ints[VR_SEED]);
    double *out = v->t.reals;
    memcpy(out + VR_Q_STAR, model.q_star, sizeof model.q_star);
    out[VR_ALPHA_STAR] = model.alpha_star;
    out[VR_Z_STAR] = model.z_star;
    measure(v);
    return 1;
}

static int twin_retune(Instance *inst, uint64_t changed, char *error, size_t size) {
    (void)inst, (void)changed, (void)error, (void)size;
    return 1; /* no tunable parameters */
}

static void twin_step(Instance *inst, double current_time, double step_size) {
    (void)current_time, (void)step_size;
    measure(&inst->v);
}

static void twin_log_warnings(Instance *inst) { (void)inst; }

static int twin_state_valid(const Values *v) {
    const CameraParameters *c = &v->model.c;
    /* n = 0: a state taken before the model was built */
    return c->n >= 0 && c->n <= CAMERA_MAX_POINTS && (c->desired_mode == CAMERA_DESIRED_IMAGE ||
                                                      c->desired_mode == CAMERA_DESIRED_POSE);
}

#endif
