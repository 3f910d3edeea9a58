/* LinearStateSpace's equations (fmus/models/linear_state_space.py, its ZOH discretisation in
 * fmus/models/matrix_exponential.py, the checks of fmus/components/linear_state_space_fmu.py), without FMI: the
 * model source that fmi2_linear_state_space.c (and any later FMI 3 wrapper) wraps. */
#ifndef LINEAR_STATE_SPACE_MODEL_H
#define LINEAR_STATE_SPACE_MODEL_H

#include <stddef.h>

#define LSS_MAX 8 /* nx, nu, ny <= 8 */

typedef struct {
    int nx, nu, ny; /* 0 until initialized */
    double a[LSS_MAX][LSS_MAX], b[LSS_MAX][LSS_MAX], c[LSS_MAX][LSS_MAX], d[LSS_MAX][LSS_MAX];
    double x[LSS_MAX];
    int discretised;                                   /* phi, gamma hold the step h */
    double h, phi[LSS_MAX][LSS_MAX], gamma[LSS_MAX][LSS_MAX];
} LssModel;

/* LinearStateSpace.initialize: 1 and the model built from the full-size (8x8, row-major) parameters, or 0 and
 * why in `why` (the Python FMU's message without its "LinearStateSpace: " prefix). */
int lss_init(LssModel *m, int nx, int nu, int ny, const double *a, const double *b, const double *c,
             const double *d, const double *x0, char *why, size_t size);

/* y[0..ny-1] = C x + D u */
void lss_output(const LssModel *m, const double *u, double *y);

/* x <- Phi(h) x + Gamma(h) u, Phi and Gamma recomputed when h changes: 1, or 0 and why (the discretisation
 * failed: a non-finite or singular matrix). */
int lss_advance(LssModel *m, const double *u, double h, char *why, size_t size);

#endif
