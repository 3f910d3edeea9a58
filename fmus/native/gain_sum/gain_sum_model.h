/* GainSum's equations (fmus/models/gain_sum.py, the checks of fmus/components/gain_sum_fmu.py), without FMI:
 * the model source that fmi2_gain_sum.c (and any later FMI 3 wrapper) wraps. */
#ifndef GAIN_SUM_MODEL_H
#define GAIN_SUM_MODEL_H

#include <stddef.h>

#define GAIN_SUM_NU_MAX 8
#define GAIN_SUM_NY_MAX 8

typedef struct {
    int nu, ny; /* 0 until initialized */
    double k[GAIN_SUM_NY_MAX][GAIN_SUM_NU_MAX];
    double c[GAIN_SUM_NY_MAX];
} GainSumModel;

/* GainSum.initialize: 1 and the model built from the full-size parameters, or 0 and why in `why` (the Python
 * FMU's message without its "GainSum: " prefix). nu and ny are checked against 1..8 before this is called. */
int gain_sum_init(GainSumModel *m, int nu, int ny, const double k[GAIN_SUM_NY_MAX * GAIN_SUM_NU_MAX],
                  const double c[GAIN_SUM_NY_MAX], char *why, size_t size);

/* y[0..ny-1] = K u + c */
void gain_sum_output(const GainSumModel *m, const double *u, double *y);

#endif
