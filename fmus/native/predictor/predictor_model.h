/* The synchronization-based predictors of fmus/models/predictor.py in C, without FMI: the general predictor of
 * Section 4.3 for x' = chi A0 x + lambda A1 x + B u (4.11) in its four forms ((4.14a), (4.21), (4.23)-(4.25),
 * (4.30)-(4.31)), integrated by the zero-order-hold exponential on its step grid, its history of z, and the
 * motion-control predictor of the UAV outer loop (4.42) in the coordinates (4.43) or (4.44); the visual-servoing
 * coordinates (4.46)-(4.47) at the model level, as in Python. The FMI 2 wrapper is fmi2_predictor.c. */
#ifndef PREDICTOR_MODEL_H
#define PREDICTOR_MODEL_H

#include <stddef.h>

#define PREDICTOR_MAX_STATES 6
#define PREDICTOR_MAX_INPUTS 3
/* The longest delay the history holds, in steps (2 s at the shipped 1 ms step). The Python model allocates any
 * length; a plain-valued state (copied by fmi2GetFMUstate) needs a bound, and a longer delay is refused. */
#define PREDICTOR_MAX_DELAY_STEPS 4000
#define PREDICTOR_HISTORY_WIDTH 7 /* z (n <= 6), or the reference row (psi, p_d, v_d) */

typedef enum { FORM_KNOWN_DELAY, FORM_KNOWN_DELAY_CONTROL, FORM_UNKNOWN_LAMBDA, FORM_UNKNOWN_DELAY,
               PREDICTOR_N_FORMS } PredictorForm;
typedef enum { SOURCE_APPLIED, SOURCE_NOMINAL, PREDICTOR_N_SOURCES } PredictorControlSource;
typedef enum { COORDINATES_PV, COORDINATES_SUM, COORDINATES_IMAGE, PREDICTOR_N_COORDINATES } PredictorCoordinates;

/* predictor.FORMS, CONTROL_SOURCES, COORDINATES and FMU_COORDINATES, in their order (NULL-terminated) */
extern const char *const PREDICTOR_FORM_NAMES[];
extern const char *const PREDICTOR_SOURCE_NAMES[];
extern const char *const PREDICTOR_COORDINATE_NAMES[];
extern const char *const PREDICTOR_FMU_COORDINATE_NAMES[];

/* HistoryBuffer: rows on the step grid, `newest` the last pushed. */
typedef struct {
    int length, width, newest;
    double rows[PREDICTOR_MAX_DELAY_STEPS + 1][PREDICTOR_HISTORY_WIDTH];
} PredictorHistory;

/* SynchronizationPredictor (plain values: copying it copies the predictor, its history included). */
typedef struct {
    int n, m;
    PredictorForm form;
    PredictorControlSource control_source;
    double A0[6][6], A1[6][6], B[6][3];
    double lam, step_size;
    int has_Ke, has_Ke_tilde, has_K;
    double Ke[6][6], Ke_tilde[3][6], K[3][6];
    double L[6][6]; /* the injection gain of the delayed term: K_e (4.14a) or B K~_e (4.21), (4.23), (4.30) */
    double delay;
    int d;
    double z[6], x_D[6], e_D[6];
    PredictorHistory history;
    int cached; /* phi, gamma discretize M for chi = cache_chi */
    double cache_chi, phi[6][6], gamma[6][6];
} SyncPredictor;

/* The inputs at a communication point: the delayed measurement in N and the undelayed yaw and reference. */
typedef struct {
    double p_D[3], v_D[3], psi, p_d[3], v_d[3];
} MotionSample;

typedef struct {
    double p_pred[3], v_pred[3], u_correction[3], z[6], prediction_error[6];
} MotionOutput;

/* MotionControlPredictor */
typedef struct {
    SyncPredictor core;
    PredictorCoordinates coordinates;
    int enabled;
    double mass, g;
    PredictorHistory reference; /* (psi, p_d, v_d) on the same grid */
    MotionSample last;
} MotionPredictor;

/* The parameters of MotionControlPredictor (the Predictor FMU's). */
typedef struct {
    PredictorForm form;
    PredictorCoordinates coordinates;
    PredictorControlSource control_source;
    double delay, delay_estimate, lambda_estimate, mass, g, step;
    int enabled;
    double Ke[6][6], Ke_tilde[3][6], K[3][6];
} MotionPredictorParameters;

/* (A0, A1, B) of (4.11) in the coordinates (4.43), (4.44) or Section 4.4.2 (n = 6, m = 3). */
void predictor_system_matrices(PredictorCoordinates coordinates, double A0[6][6], double A1[6][6], double B[6][3]);

/* SynchronizationPredictor(A0, A1, B, ...) for n states and m inputs (the leading n x n, n x m, m x n blocks of
 * the arrays): 1, or 0 with the Python model's ValueError text in error. Ke, Ke_tilde, K: NULL where not given. */
int sync_predictor_build(SyncPredictor *p, int n, int m, const double A0[6][6], const double A1[6][6],
                         const double B[6][3], PredictorForm form, double lam, const double Ke[6][6],
                         const double Ke_tilde[3][6], const double K[3][6], double delay, double delay_estimate,
                         double step, PredictorControlSource control_source, char *error, size_t size);
void sync_predictor_start(SyncPredictor *p, const double *x_D);
void sync_predictor_sample(SyncPredictor *p, const double *x_D);
void sync_predictor_correction(const SyncPredictor *p, double *out);
/* Phi and Gamma of the step for chi (kept until chi changes): 1, or 0 with the Python error in error. */
int sync_predictor_discretize(SyncPredictor *p, double chi, char *error, size_t size);
/* z(t + h) with chi (discretized before), the applied u (applied source; ignored for nominal) and the last e_D. */
void sync_predictor_advance(SyncPredictor *p, double chi, const double *u);

int motion_predictor_build(MotionPredictor *p, const MotionPredictorParameters *q, char *error, size_t size);
void motion_predictor_start(MotionPredictor *p, const MotionSample *s, MotionOutput *out);
void motion_predictor_sample(MotionPredictor *p, const MotionSample *s, MotionOutput *out);
/* The step from the last sample: yaw rate, applied u^psi and a_d held. prepare can fail (the exponential of a
 * matrix that is not finite), advance cannot: call prepare with the same psi_dot first. */
int motion_predictor_prepare(MotionPredictor *p, double psi_dot, char *error, size_t size);
void motion_predictor_advance(MotionPredictor *p, double psi_dot, const double u[3], const double a_d[3]);
void motion_predictor_output(const MotionPredictor *p, MotionOutput *out);

#endif
