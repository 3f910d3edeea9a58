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

#include "qcs_portable_linalg.h"

/* the Van Loan block is (nx + nu) square: a QcsSquare holds it */
_Static_assert(2 * LSS_MAX <= QCS_LINALG_MAX, "the Van Loan block fits a QcsSquare");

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

/* matrix_exponential.zoh_discretize: Phi, Gamma from exp([[A h, B h], [0, 0]]) */
static int discretise(LssModel *m, double h, char *why, size_t size) {
    const int n = m->nx, k = m->nu, total = n + k;
    QcsSquare block = {{0.0}}, e;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) block[i][j] = m->a[i][j] * h;
        for (int j = 0; j < k; j++) block[i][n + j] = m->b[i][j] * h;
    }
    const int status = qcs_expm(block, total, e);
    if (status != QCS_EXPM_OK) {
        snprintf(why, size, "%s", qcs_expm_why(status));
        return 0;
    }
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
