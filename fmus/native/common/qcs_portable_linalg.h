/* fmus/models/portable_linalg.py's products and solve and fmus/models/matrix_exponential.py's expm in C, in the
 * same floating-point order, so that a native twin's discretisation is its Python model's bit for bit:
 *   qcs_matmul   matmul of two n x n matrices: out = outer(a[:, 0], b[0]), then += outer(a[:, p], b[p]);
 *   qcs_solve    solve(a, b), b of m columns: Gaussian elimination with partial pivoting (the first largest
 *                pivot, a NaN before anything, as numpy's argmax), dividing by the pivot;
 *   qcs_norm1    norm1: the largest column sum of magnitudes, summed row by row (NaN when a sum is, as numpy's max);
 *   qcs_expm     expm: scaling and squaring with Higham's degree-13 Pade approximant.
 * Matrices are QcsSquare (n <= QCS_LINALG_MAX used). Header-only: static functions. */
#ifndef QCS_PORTABLE_LINALG_H
#define QCS_PORTABLE_LINALG_H

#include <math.h>
#include <string.h>

#define QCS_LINALG_MAX 16

typedef double QcsSquare[QCS_LINALG_MAX][QCS_LINALG_MAX];

/* qcs_expm's results */
enum { QCS_EXPM_OK = 0, QCS_EXPM_NOT_FINITE = 1, QCS_EXPM_SINGULAR = 2 };

/* the one-line reason of a qcs_expm result other than QCS_EXPM_OK, as the Python models word it */
__attribute__((unused)) static const char *qcs_expm_why(int status) {
    return status == QCS_EXPM_NOT_FINITE ? "the matrix exponential needs a finite matrix"
                                         : "the matrix exponential's Pade denominator is singular";
}

__attribute__((unused)) static void qcs_matmul(const QcsSquare a, const QcsSquare b, int n, QcsSquare out) {
    QcsSquare r;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) r[i][j] = a[i][0] * b[0][j];
    for (int p = 1; p < n; p++)
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) r[i][j] += a[i][p] * b[p][j];
    for (int i = 0; i < n; i++) memcpy(out[i], r[i], sizeof(double) * (size_t)n);
}

/* x with a x = b (a n x n, b n x m; a and b are overwritten): 1, or 0 when a is singular (or not finite) */
__attribute__((unused)) static int qcs_solve(QcsSquare a, QcsSquare b, int n, int m, QcsSquare x) {
    for (int k = 0; k < n; k++) {
        int pivot = k;
        for (int i = k; i < n; i++) {
            if (isnan(a[i][k])) {
                pivot = i;
                break;
            }
            if (fabs(a[i][k]) > fabs(a[pivot][k])) pivot = i;
        }
        if (a[pivot][k] == 0.0 || !isfinite(a[pivot][k])) return 0;
        if (pivot != k) {
            for (int j = 0; j < n; j++) {
                const double t = a[k][j];
                a[k][j] = a[pivot][j];
                a[pivot][j] = t;
            }
            for (int j = 0; j < m; j++) {
                const double t = b[k][j];
                b[k][j] = b[pivot][j];
                b[pivot][j] = t;
            }
        }
        for (int i = k + 1; i < n; i++) {
            const double factor = a[i][k] / a[k][k];
            if (factor != 0.0) {
                for (int j = k; j < n; j++) a[i][j] = a[i][j] - factor * a[k][j];
                for (int j = 0; j < m; j++) b[i][j] = b[i][j] - factor * b[k][j];
            }
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double acc[QCS_LINALG_MAX];
        for (int j = 0; j < m; j++) acc[j] = b[i][j];
        for (int p = i + 1; p < n; p++)
            for (int j = 0; j < m; j++) acc[j] = acc[j] - a[i][p] * x[p][j];
        for (int j = 0; j < m; j++) x[i][j] = acc[j] / a[i][i];
    }
    return 1;
}

__attribute__((unused)) static double qcs_norm1(const QcsSquare a, int n) {
    double sums[QCS_LINALG_MAX] = {0.0};
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) sums[j] = sums[j] + fabs(a[i][j]);
    double norm = n > 0 ? sums[0] : 0.0;
    for (int j = 0; j < n; j++) {
        if (isnan(sums[j])) return NAN;
        if (sums[j] > norm) norm = sums[j];
    }
    return norm;
}

/* exp(a) of an n x n matrix (n >= 1): QCS_EXPM_OK, QCS_EXPM_NOT_FINITE (a not finite) or QCS_EXPM_SINGULAR (the
 * Pade denominator) */
__attribute__((unused)) static int qcs_expm(const QcsSquare a_in, int n, QcsSquare out) {
    /* Pade(13) coefficients of Higham (2005), "The scaling and squaring method for the matrix exponential
     * revisited", as in matrix_exponential._B13 */
    static const double b[14] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                                 1187353796428800.0, 129060195264000.0, 10559470521600.0, 670442572800.0,
                                 33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0};
    const double theta13 = 5.371920351148152;
    QcsSquare a, a2, a4, a6, t, w, u, v, p, q;
    const double norm = qcs_norm1(a_in, n);
    if (!isfinite(norm)) return QCS_EXPM_NOT_FINITE;
    int s = 0; /* the least s with norm / 2^s <= theta_13, counted exactly */
    while (norm / ldexp(1.0, s) > theta13) s++;
    const double scale = ldexp(1.0, s);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) a[i][j] = a_in[i][j] / scale;
    qcs_matmul(a, a, n, a2);
    qcs_matmul(a2, a2, n, a4);
    qcs_matmul(a4, a2, n, a6);
    /* u = a (a6 (b13 a6 + b11 a4 + b9 a2) + b7 a6 + b5 a4 + b3 a2 + b1 I) */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) t[i][j] = b[13] * a6[i][j] + b[11] * a4[i][j] + b[9] * a2[i][j];
    qcs_matmul(a6, t, n, w);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            t[i][j] = w[i][j] + b[7] * a6[i][j] + b[5] * a4[i][j] + b[3] * a2[i][j] + b[1] * (i == j ? 1.0 : 0.0);
    qcs_matmul(a, t, n, u);
    /* v = a6 (b12 a6 + b10 a4 + b8 a2) + b6 a6 + b4 a4 + b2 a2 + b0 I */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) t[i][j] = b[12] * a6[i][j] + b[10] * a4[i][j] + b[8] * a2[i][j];
    qcs_matmul(a6, t, n, w);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            v[i][j] = w[i][j] + b[6] * a6[i][j] + b[4] * a4[i][j] + b[2] * a2[i][j] + b[0] * (i == j ? 1.0 : 0.0);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            p[i][j] = v[i][j] - u[i][j];
            q[i][j] = v[i][j] + u[i][j];
        }
    if (!qcs_solve(p, q, n, n, out)) return QCS_EXPM_SINGULAR;
    for (int k = 0; k < s; k++) qcs_matmul(out, out, n, out);
    return QCS_EXPM_OK;
}

#endif
