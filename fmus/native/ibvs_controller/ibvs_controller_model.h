/* The image-based visual-servoing outer loop of fmus/models/ibvs.py in C, without FMI: the virtual-camera image
 * kinematics (4.46)-(4.47) in x = [q - v^v; v^v], u = K (x - x*), the unknown-lambda synchronization predictor
 * (4.23)-(4.25) of fmus/models/predictor.py (z on the step grid, its history, integrated exactly over each step
 * by the zero-order-hold exponential), the delayed velocity and yaw from a history of (psi, v), the yaw reference
 * from alpha, the mapping (4.45) and the lost-feature mode. The FMI 2 wrapper is fmi2_ibvs_controller.c. */
#ifndef IBVS_CONTROLLER_MODEL_H
#define IBVS_CONTROLLER_MODEL_H

#include <stddef.h>

/* The histories hold d + 1 rows, d = D / h: the delay may span this many steps (the Python model has no limit). */
#define IBVS_MAX_DELAY_STEPS 1000
#define IBVS_HISTORY (IBVS_MAX_DELAY_STEPS + 1)

enum { IBVS_MODE_SERVOING = 0, IBVS_MODE_LOST = 1 };

/* The IbvsController FMU's parameters (IbvsControllerModel's arguments but the step). */
typedef struct {
    double q_star[3], alpha_star;
    double K[3][6], Ke_tilde[3][6];
    double delay, lambda_estimate;
    int predictor_enabled, velocity_delayed;
    double mass, g;
} IbvsParameters;

/* IbvsInputs: at a grid point, the delayed features and their validity, the velocity in N, yaw and yaw rate. */
typedef struct {
    double q[3];
    int valid;
    double alpha, v[3], psi, psi_dot;
} IbvsInputs;

typedef struct {
    double T, phi_d, theta_d, psi_d, u[3];
    int mode;
    double z[6];
} IbvsOutput;

/* SynchronizationPredictor, form unknown_lambda, control_source applied, n = 6, m = 3 (plain values). */
typedef struct {
    double A0[6][6], A1[6][6], B[6][3], L[6][6], Ke_tilde[3][6];
    double lam, step;
    int d;
    double z[6], x_D[6], e_D[6];
    double history[IBVS_HISTORY][6]; /* z on the grid: a ring of d + 1 rows, `newest` the last pushed */
    int newest;
    int cached;                      /* phi, gamma hold the step's exponential for chi = cache_key */
    double cache_key, phi[6][6], gamma[6][6];
} IbvsPredictor;

/* A built controller (plain values: copying it copies the model, its histories included). */
typedef struct {
    IbvsParameters c;
    double x_star[6];
    int d, enabled;
    IbvsPredictor core;
    double history[IBVS_HISTORY][4]; /* psi, v in N on the grid */
    int newest;
    double u[3], psi_dot, psi_target;
    int mode, need_start;
} IbvsModel;

/* IbvsControllerModel(..., step): 1, or 0 with the Python model's ValueError text in error. */
int ibvs_build(IbvsModel *model, const IbvsParameters *parameters, double step, char *error, size_t size);

/* IbvsControllerModel.start: the histories filled with the first sample, the outputs there. */
void ibvs_start(IbvsModel *model, const IbvsInputs *s, IbvsOutput *out);

/* IbvsControllerModel.step: advance over the step just ended, then take the inputs at the new grid point;
 * 0 with the reason when the predictor's exponential cannot be formed (a yaw rate that is not finite). */
int ibvs_step(IbvsModel *model, const IbvsInputs *s, IbvsOutput *out, char *error, size_t size);

#endif
