/* LinearStateSpace's equations in C, in the floating-point order of the Python model, so that the results are
 * the Python FMU's bit for bit:
 *   x' = A x + B u, y = C x + D u, advanced exactly over each step with u held (zero-order hold):
 *   x(t+h) = Phi x(t) + Gamma u(t), [[Phi, Gamma], [0, I]] = exp([[A, B], [0, 0]] h)   (Van Loan)
 * Products are portable_linalg.matmul's (sums over the inner index from its first product on, ascending), the
 * matrix exponential is matrix_exponential.expm's (scaling and squaring with Higham's degree-13 Pade
 * approximant, the same sums in the same order) and its solve is portable_linalg.solve's (Gaussian elimination,
 * the first largest pivot, dividing by the pivot). */
#include "linear_state_space_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define N_MAX (2 * LSS_MAX) /* the Van Loan block is (nx + nu) square */

typedef double Square[N_MAX][N_MAX];

int lss_init(LssModel *m, int nx, int nu, int ny, const double *a, const double *b, const double *c,
             const double *d, const double *x0, char *why, size_t size) {
    const struct { const char *name; int value; } sizes[] = {{"nx", nx}, {"nu", nu}, {"ny", ny}};
    for (int s = 0; s < 3; s++)
        if (!(1 <= sizes[s].value && sizes[s].value <= LSS_MAX)) {
            snprintf(why, size, "%s = %d is outside 1..%d", sizes[s].name, sizes[s].value, LSS_MAX);
            return 0;
        }
    const struct { const char *name; const double *m; int rows, cols; } matrices[] = {
        {"A", a, nx, nx}, {"B", b, nx, nu}, {"C", c, ny, nx}, {"D", d, ny, nu}};
    for (int k = 0; k < 4; k++)
        for (int i = 0; i < LSS_MAX; i++)
            for (int j = 0; j < LSS_MAX; j++)
                /* a NaN compares unequal to 0, so it counts as set, as in numpy's `!= 0.0` */
                if ((i >= matrices[k].rows || j >= matrices[k].cols) && matrices[k].m[i * LSS_MAX + j] != 0.0) {
                    snprintf(why, size, "%s[%d,%d] is set but %s is %dx%d for nx=%d, nu=%d, ny=%d", matrices[k].name,
                             i + 1, j + 1, matrices[k].name, matrices[k].rows, matrices[k].cols, nx, nu, ny);
                    return 0;
                }
    memset(m, 0, sizeof *m);
    m->nx = nx;
    m->nu = nu;
    m->ny = ny;
    for (int i = 0; i < LSS_MAX; i++) {
        m->x[i] = i < nx ? x0[i] : 0.0;
        for (int j = 0; j < LSS_MAX; j++) {
            m->a[i][j] = a[i * LSS_MAX + j];
            m->b[i][j] = b[i * LSS_MAX + j];
            m->c[i][j] = c[i * LSS_MAX + j];
            m->d[i][j] = d[i * LSS_MAX + j];
        }
    }
    return 1;
}

/* portable_linalg.matvec (rows @ x): each row summed from its first product on */
static void matvec(const double rows[][LSS_MAX], int n, int k, const double *x, double *out) {
    for (int i = 0; i < n; i++) {
        double total = rows[i][0] * x[0];
        for (int j = 1; j < k; j++) total += rows[i][j] * x[j];
        out[i] = total;
    }
}

void lss_output(const LssModel *m, const double *u, double *y) {
    double cx[LSS_MAX], du[LSS_MAX];
    matvec(m->c, m->ny, m->nx, m->x, cx);
    matvec(m->d, m->ny, m->nu, u, du);
    for (int i = 0; i < m->ny; i++) y[i] = cx[i] + du[i];
}

/* ------------------------------------------------------------------------- matrix_exponential.expm */
/* portable_linalg.matmul of two n x n matrices: out = outer(a[:, 0], b[0]), then += outer(a[:, p], b[p]) */
static void matmul(const Square a, const Square b, int n, Square out) {
    Square r;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) r[i][j] = a[i][0] * b[0][j];
    for (int p = 1; p < n; p++)
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) r[i][j] += a[i][p] * b[p][j];
    memcpy(out, r, sizeof r);
}

/* portable_linalg.solve(a, b) with a matrix right-hand side: 0 when a is singular (or not finite) */
static int solve(Square a, Square b, int n, Square x) {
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
        double acc[N_MAX];
        for (int j = 0; j < n; j++) acc[j] = b[i][j];
        for (int p = i + 1; p < n; p++)
            for (int j = 0; j < n; j++) acc[j] = acc[j] - a[i][p] * x[p][j];
        for (int j = 0; j < n; j++) x[i][j] = acc[j] / a[i][i];
    }
    return 1;
}

/* Pade(13) coefficients of Higham (2005), "The scaling and squaring method for the matrix exponential
 * revisited", as in matrix_exponential._B13 */
static const double B13[14] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                               1187353796428800.0, 129060195264000.0, 10559470521600.0, 670442572800.0,
                               33522128640.0, 1323241920.0, 40840800.0, 960960.0, 16380.0, 182.0, 1.0};
static const double THETA13 = 5.371920351148152;

/* out = b0 m0 + b1 m1 + b2 m2, summed left to right, elementwise */
static void combination(double b0, const Square m0, double b1, const Square m1, double b2, const Square m2, int n,
                        Square out) {
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) out[i][j] = b0 * m0[i][j] + b1 * m1[i][j] + b2 * m2[i][j];
}

/* exp(a) of an n x n matrix; 0 and why when a is not finite or the Pade denominator is singular */
static int expm(const Square a_in, int n, Square out, char *why, size_t size) {
    Square a, a2, a4, a6, t, w, u, v, p, q;
    double sums[N_MAX] = {0.0}; /* norm1: the largest column sum of magnitudes, summed row by row */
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
    while (norm / ldexp(1.0, s) > THETA13) s++;
    const double scale = ldexp(1.0, s);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) a[i][j] = a_in[i][j] / scale;
    const double *b = B13;
    matmul(a, a, n, a2);
    matmul(a2, a2, n, a4);
    matmul(a4, a2, n, a6);
    /* u = a (a6 (b13 a6 + b11 a4 + b9 a2) + b7 a6 + b5 a4 + b3 a2 + b1 I) */
    combination(b[13], a6, b[11], a4, b[9], a2, n, t);
    matmul(a6, t, n, w);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            t[i][j] = w[i][j] + b[7] * a6[i][j] + b[5] * a4[i][j] + b[3] * a2[i][j] + b[1] * (i == j ? 1.0 : 0.0);
    matmul(a, t, n, u);
    /* v = a6 (b12 a6 + b10 a4 + b8 a2) + b6 a6 + b4 a4 + b2 a2 + b0 I */
    combination(b[12], a6, b[10], a4, b[8], a2, n, t);
    matmul(a6, t, n, w);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            v[i][j] = w[i][j] + b[6] * a6[i][j] + b[4] * a4[i][j] + b[2] * a2[i][j] + b[0] * (i == j ? 1.0 : 0.0);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            p[i][j] = v[i][j] - u[i][j];
            q[i][j] = v[i][j] + u[i][j];
        }
    if (!solve(p, q, n, out)) {
        snprintf(why, size, "the matrix exponential's Pade denominator is singular");
        return 0;
    }
    for (int k = 0; k < s; k++) matmul(out, out, n, out);
    return 1;
}

/* matrix_exponential.zoh_discretize: Phi, Gamma from exp([[A h, B h], [0, 0]]) */
static int discretise(LssModel *m, double h, char *why, size_t size) {
    const int n = m->nx, k = m->nu, total = n + k;
    Square block = {{0.0}}, e;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) block[i][j] = m->a[i][j] * h;
        for (int j = 0; j < k; j++) block[i][n + j] = m->b[i][j] * h;
    }
    if (!expm(block, total, e, why, size)) return 0;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) m->phi[i][j] = e[i][j];
        for (int j = 0; j < k; j++) m->gamma[i][j] = e[i][n + j];
    }
    m->h = h;
    m->discretised = 1;
    return 1;
}

int lss_advance(LssModel *m, const double *u, double h, char *why, size_t size) {
    if (!m->discretised || h != m->h) {
        if (!discretise(m, h, why, size)) return 0;
    }
    double px[LSS_MAX], gu[LSS_MAX];
    matvec(m->phi, m->nx, m->nx, m->x, px);
    matvec(m->gamma, m->nx, m->nu, u, gu);
    for (int i = 0; i < m->nx; i++) m->x[i] = px[i] + gu[i];
    return 1;
}
