/* matrix_exponential.expm of fmus/models in C, for the native twins that discretise a linear system exactly
 * (LinearStateSpaceC, IbvsControllerC): scaling and squaring with Higham's degree-13 Pade approximant, products
 * as portable_linalg.matmul (sums over the inner index from its first product on, ascending) and the solve as
 * portable_linalg.solve (Gaussian elimination, the first largest pivot, dividing by the pivot), so that the
 * result is the Python model's bit for bit. Header-only (static functions) on QcsSquare matrices of
 * QCS_EXPM_MAX x QCS_EXPM_MAX of which the leading n x n are used. */
#ifndef QCS_EXPM_H
#define QCS_EXPM_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#define QCS_EXPM_MAX 16

typedef double QcsSquare[QCS_EXPM_MAX][QCS_EXPM_MAX];

/* portable_linalg.matmul of two n x n matrices: out = outer(a[:, 0], b[0]), then += outer(a[:, p], b[p]) */
__attribute__((unused)) static void qcs_matmul(const QcsSquare a, const QcsSquare b, int n, QcsSquare out) {
    QcsSquare r;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) r[i][j] = a[i][0] * b[0][j];
    for (int p = 1; p < n; p++)
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) r[i][j] += a[i][p] * b[p][j];
    memcpy(out, r, sizeof r);
}

/* portable_linalg.solve(a, b) with a matrix right-hand side: 0 when a is singular (or not finite) */
__attribute__((unused)) static int qcs_solve(QcsSquare a, QcsSquare b, int n, QcsSquare x) {
    for (int k = 0; k < n; k++) {
        int pivot = k; /* numpy's argmax of |a[k:, k]|: the first largest, a NaN before anything */
        for (int i = k; i < n; i++) {
            if (isnan(a[i][k])) {
                pivot = i;
                break;
            }
            if (fabs(a[i][k]) > fabs(a[pivot][k])) pivot = i;
        }
        if (a[pivot][k] == 0.0 || !isfinite(a[pivot][k])) return 0;
        if (pivot != k)
            for (int j = 0; j < n; j++) {
                double t = a[k][j];
                a[k][j] = a[pivot][j];
                a[pivot][j] = t;
                t = b[k][j];
                b[k][j] = b[pivot][j];
                b[pivot][j] = t;
            }
        for (int i = k + 1; i < n; i++) {
            const double factor = a[i][k] / a[k][k];
            if (factor != 0.0) {
                for (int j = k; j < n; j++) a[i][j] = a[i][j] - factor * a[k][j];
                for (int j = 0; j < n; j++) b[i][j] = b[i][j] - factor * b[k][j];
            }
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double acc[QCS_EXPM_MAX];
        for (int j = 0; j < n; j++) acc[j] = b[i][j];
        for (int p = i + 1; p < n; p++)
            for (int j = 0; j < n; j++) acc[j] = acc[j] - a[i][p] * x[p][j];
        for (int j = 0; j < n; j++) x[i][j] = acc[j] / a[i][i];
    }
    return 1;
}

/* Pade(13) coefficients of Higham (2005), "The scaling and squaring method for the matrix exponential
 * revisited", as in matrix_exponential._B13 */
__attribute__((unused)) static const double QCS_PADE13[14] = {
    64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0, 129060195264000.0,
    10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0};
__attribute__((unused)) static const double QCS_THETA13 = 5.371920351148152;

/* out = b0 m0 + b1 m1 + b2 m2, summed left to right, elementwise */
__attribute__((unused)) static void qcs_combination(double b0, const QcsSquare m0, double b1, const QcsSquare m1,
                                                   double b2, const QcsSquare m2, int n, QcsSquare out) {
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) out[i][j] = b0 * m0[i][j] + b1 * m1[i][j] + b2 * m2[i][j];
}

/* exp(a) of an n x n matrix; 0 and why when a is not finite or the Pade denominator is singular */
__attribute__((unused)) static int qcs_expm(const QcsSquare a_in, int n, QcsSquare out, char *why, size_t size) {
    QcsSquare a, a2, a4, a6, t, w, u, v, p, q;
    double sums[QCS_EXPM_MAX] = {0.0}; /* norm1: the largest column sum of magnitudes, summed row by row */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) sums[j] = sums[j] + fabs(a_in[i][j]);
    double norm = 0.0;
    for (int j = 0; j < n; j++) {
        if (!isfinite(sums[j])) { /* numpy's max is then NaN or inf: refused */
            snprintf(why, size, "the matrix exponential needs a finite matrix");
            return 0;
        }
        if (sums[j] > norm) norm = sums[j];
    }
    int s = 0; /* the least s with norm / 2^s <= theta_13, counted exactly */
    while (norm / ldexp(1.0, s) > QCS_THETA13) s++;
    const double scale = ldexp(1.0, s);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) a[i][j] = a_in[i][j] / scale;
    const double *b = QCS_PADE13;
    qcs_matmul(a, a, n, a2);
    qcs_matmul(a2, a2, n, a4);
    qcs_matmul(a4, a2, n, a6);
    /* u = a (a6 (b13 a6 + b11 a4 + b9 a2) + b7 a6 + b5 a4 + b3 a2 + b1 I) */
    qcs_combination(b[13], a6, b[11], a4, b[9], a2, n, t);
    qcs_matmul(a6, t, n, w);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            t[i][j] = w[i][j] + b[7] * a6[i][j] + b[5] * a4[i][j] + b[3] * a2[i][j] + b[1] * (i == j ? 1.0 : 0.0);
    qcs_matmul(a, t, n, u);
    /* v = a6 (b12 a6 + b10 a4 + b8 a2) + b6 a6 + b4 a4 + b2 a2 + b0 I */
    qcs_combination(b[12], a6, b[10], a4, b[8], a2, n, t);
    qcs_matmul(a6, t, n, w);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            v[i][j] = w[i][j] + b[6] * a6[i][j] + b[4] * a4[i][j] + b[2] * a2[i][j] + b[0] * (i == j ? 1.0 : 0.0);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            p[i][j] = v[i][j] - u[i][j];
            q[i][j] = v[i][j] + u[i][j];
        }
    if (!qcs_solve(p, q, n, out)) {
        snprintf(why, size, "the matrix exponential's Pade denominator is singular");
        return 0;
    }
    for (int k = 0; k < s; k++) qcs_matmul(out, out, n, out);
    return 1;
}

#endif
