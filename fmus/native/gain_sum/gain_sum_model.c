/* GainSum's equations in C, in the floating-point order of the Python model (fmus/models/gain_sum.py, whose
 * product is portable_linalg.matvec: each row summed from its first product on, j ascending, then + c), so the
 * results are the Python FMU's bit for bit. */
#include "gain_sum_model.h"

#include <stdio.h>

int gain_sum_init(GainSumModel *m, int nu, int ny, const double k[GAIN_SUM_NY_MAX * GAIN_SUM_NU_MAX],
                  const double c[GAIN_SUM_NY_MAX], char *why, size_t size) {
    if (!(1 <= nu && nu <= GAIN_SUM_NU_MAX && 1 <= ny && ny <= GAIN_SUM_NY_MAX)) {
        snprintf(why, size, "nu = %d, ny = %d: each must be in 1..8", nu, ny);
        return 0;
    }
    /* a NaN compares unequal to 0, so it counts as set, as in numpy's `!= 0.0` */
    for (int i = 0; i < GAIN_SUM_NY_MAX; i++) {
        int outside = i >= ny && c[i] != 0.0;
        for (int j = 0; j < GAIN_SUM_NU_MAX; j++)
            outside |= (i >= ny || j >= nu) && k[i * GAIN_SUM_NU_MAX + j] != 0.0;
        if (outside) {
            snprintf(why, size, "K or c has entries beyond ny=%d, nu=%d", ny, nu);
            return 0;
        }
    }
    m->nu = nu;
    m->ny = ny;
    for (int i = 0; i < GAIN_SUM_NY_MAX; i++) {
        m->c[i] = c[i];
        for (int j = 0; j < GAIN_SUM_NU_MAX; j++) m->k[i][j] = k[i * GAIN_SUM_NU_MAX + j];
    }
    return 1;
}

void gain_sum_output(const GainSumModel *m, const double *u, double *y) {
    for (int i = 0; i < m->ny; i++) {
        double total = m->k[i][0] * u[0];
        for (int j = 1; j < m->nu; j++) total += m->k[i][j] * u[j];
        y[i] = total + m->c[i];
    }
}
