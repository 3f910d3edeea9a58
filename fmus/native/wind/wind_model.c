/* Wind's equations in C, in the floating-point order of the Python model (fmus/models/turbulence.py), so that the
 * outputs are the Python FMU's bit for bit:
 *   the forming filters H_u, H_v, H_w (von Karman or Dryden, MIL-F-8785C) in controllable canonical form, the
 *   angular-rate filters p_g, q_g, r_g, all driven by unit white noise with sqrt(pi) in B;
 *   per decoupled group of states: the stationary covariance P (A P + P A^T + B B^T = 0 by Kronecker
 *   vectorisation and Gaussian elimination), the initial state x0 = chol(P) z, the exact step
 *   x_{k+1} = Ad x_k + F z_k with Ad = e^{A h}, F F^T = Qd (Van Loan's matrix exponential over h / 2^k, doubled
 *   back), F the pivoted Cholesky factor;
 *   z from numpy's default_rng(seed).standard_normal, one by one (numpy's blocks of 32 steps and its (count, n)
 *   arrays are the same stream in row order).
 * Products are portable_linalg.matmul's and matvec's (sums over the inner index from the first product on,
 * ascending), the matrix exponential is matrix_exponential.expm's, the solve portable_linalg.solve's, the factor
 * portable_linalg.cholesky_psd's, the step and the output _sparse_matvec's (from 0.0, the nonzero entries in
 * column order). Equation numbers: the thesis' Section 3.4 (wind gust disturbance, Table 3.2). */
#include "wind_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qcs_portable_linalg.h"
#include "qcs_python_text.h"

const char *const WIND_MODEL_NAMES[] = {"von_karman", "dryden", "discrete_gust", "none", NULL};
const char *const WIND_GUST_SHAPE_NAMES[] = {"rise_hold", "pulse", NULL};

static const double PI = 3.141592653589793; /* math.pi */
static const double FOOT = 0.3048;          /* m */
static const double NOISE_INTENSITY = 3.141592653589793; /* two-sided intensity pi of the driving white noise */
static const double MIN_CORRELATION_TIMES = 5.0;
#define LOW_ALTITUDE_LIMIT (1000.0 * FOOT) /* m, MIL-F-8785C low-altitude region */

#define G WIND_MAX_GROUP /* a group's Kronecker system is G^2 square, its Van Loan block 2 G: both fit a QcsSquare */

/* ------------------------------------------------------------------------- scales (Section 3.4, Table 3.2) */
/* low_altitude_scales: MIL-F-8785C low-altitude L and sigma, height in m (sign ignored), W20 in m/s */
static int low_altitude_scales(double height, double W20, double out[6], char *why, size_t size) {
    const double h = fabs(height);
    if (h <= 0.0) {
        snprintf(why, size, "height must be nonzero to derive the turbulence scales (or set L_u, L_v, L_w)");
        return 0;
    }
    const double poly = 0.177 + 0.000823 * (h / FOOT); /* the standard's polynomial, h in feet */
    const double L_uv = h / pow(poly, 1.2);             /* L_u = L_v = h / (0.177 + 0.000823 h)^1.2 */
    const double sigma_w = 0.1 * W20;                   /* sigma_w = 0.1 W20 */
    const double sigma_uv = sigma_w / pow(poly, 0.4);   /* sigma_u / sigma_w = 1 / (0.177 + 0.000823 h)^0.4 */
    const double values[6] = {L_uv, L_uv, h, sigma_uv, sigma_uv, sigma_w};
    memcpy(out, values, sizeof values);
    return 1;
}

/* resolve_scales: each L_i, sigma_i > 0 given takes precedence over the low-altitude one */
static int resolve_scales(const WindParameters *p, double out[6], char *why, size_t size) {
    const double given[6] = {p->L[0], p->L[1], p->L[2], p->sigma[0], p->sigma[1], p->sigma[2]};
    int all_given = 1;
    for (int i = 0; i < 6; i++) {
        if (given[i] < 0.0) {
            char list[200], item[32];
            size_t used = (size_t)snprintf(list, sizeof list, "[");
            for (int j = 0; j < 6; j++) {
                py_float_repr(given[j], item, sizeof item);
                used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", j ? ", " : "", item);
            }
            snprintf(why, size, "scale lengths and intensities must be >= 0 (0 = from height and W20), got %s]",
                     list);
            return 0;
        }
        all_given = all_given && given[i] > 0.0;
    }
    if (all_given) {
        memcpy(out, given, sizeof given);
        return 1;
    }
    double derived[6];
    if (!low_altitude_scales(p->height, p->W20, derived, why, size)) return 0;
    for (int i = 0; i < 6; i++) out[i] = given[i] > 0.0 ? given[i] : derived[i];
    return 1;
}

/* ------------------------------------------------------------------------- portable_linalg (the rest of it in
 * qcs_portable_linalg.h) */
/* matmul(a, b.T) of two n x n matrices */
static void matmul_transposed(const QcsSquare a, const QcsSquare b, int n, QcsSquare out) {
    QcsSquare r;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) r[i][j] = a[i][0] * b[j][0];
    for (int p = 1; p < n; p++)
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) r[i][j] += a[i][p] * b[j][p];
    memcpy(out, r, sizeof r);
}

/* pivoted_cholesky then cholesky_psd: F with F F^T = Q (rows permuted back), Q symmetric positive semi-definite */
static void cholesky_psd(const QcsSquare q, int n, QcsSquare f) {
    QcsSquare rows, low = {{0.0}};
    int perm[G];
    double diag[G];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) rows[i][j] = 0.5 * (q[i][j] + q[j][i]);
    double largest = 0.0;
    for (int i = 0; i < n; i++) {
        perm[i] = i;
        diag[i] = rows[i][i];
        largest = i == 0 ? fabs(diag[i]) : py_max(largest, fabs(diag[i]));
    }
    const double tol = (double)n * 2.220446049250313e-16 * largest;
    for (int k = 0; k < n; k++) {
        int best = k;
        for (int i = k + 1; i < n; i++)
            if (diag[i] > diag[best]) best = i;
        if (!(diag[best] > tol)) break;
        if (best != k) {
            int t = perm[k];
            perm[k] = perm[best];
            perm[best] = t;
            double d = diag[k];
            diag[k] = diag[best];
            diag[best] = d;
            for (int j = 0; j < n; j++) {
                d = low[k][j];
                low[k][j] = low[best][j];
                low[best][j] = d;
            }
        }
        const double d = sqrt(diag[k]);
        low[k][k] = d;
        const int pk = perm[k];
        for (int i = k + 1; i < n; i++) {
            double total = rows[perm[i]][pk];
            for (int j = 0; j < k; j++) total -= low[i][j] * low[k][j];
            low[i][k] = total / d;
            diag[i] -= low[i][k] * low[i][k];
        }
    }
    for (int i = 0; i < n; i++) memcpy(f[perm[i]], low[i], sizeof low[i]);
}

/* ------------------------------------------------------------------------- discretisation */
/* a group's A (n x n) and B (n x WIND_NOISES), and B B^T = matmul(B, B.T) */
typedef struct {
    int n;
    double a[G][G], b[G][WIND_NOISES];
} Group;

static void b_bt(const Group *g, QcsSquare out) {
    for (int i = 0; i < g->n; i++)
        for (int j = 0; j < g->n; j++) {
            double total = g->b[i][0] * g->b[j][0];
            for (int k = 1; k < WIND_NOISES; k++) total += g->b[i][k] * g->b[j][k];
            out[i][j] = total;
        }
}

/* stationary_covariance: P with A P + P A^T + B B^T = 0 (A Hurwitz), by Kronecker vectorisation:
 * (I (x) A + A (x) I) vec(P) = -vec(B B^T), vec column-major; then 0.5 (P + P^T). 0 when singular. */
static int stationary_covariance(const Group *g, QcsSquare out) {
    const int n = g->n, nn = n * n;
    QcsSquare lhs, rhs, p, bb;
    b_bt(g, bb);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++)
            for (int j = 0; j < n; j++)
                for (int l = 0; l < n; l++)
                    lhs[i * n + k][j * n + l] = (i == j ? 1.0 : 0.0) * g->a[k][l] + g->a[i][j] * (k == l ? 1.0 : 0.0);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) rhs[i + n * j][0] = -bb[i][j];
    if (!qcs_solve(lhs, rhs, nn, 1, p)) return 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) out[i][j] = 0.5 * (p[i + n * j][0] + p[j + n * i][0]);
    return 1;
}

/* discretize: Ad = e^{A h}, Qd = int_0^h e^{As} B B^T e^{A^T s} ds (Van Loan over h / 2^k, doubled back) */
static int discretize(const Group *g, double h, QcsSquare ad, QcsSquare qd, char *why, size_t size) {
    if (!(h > 0.0)) {
        char text[32];
        py_float_repr(h, text, sizeof text);
        snprintf(why, size, "step must be positive, got %s", text);
        return 0;
    }
    const int n = g->n;
    QcsSquare a = {{0.0}}, m = {{0.0}}, e, bb, e12, t;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) a[i][j] = g->a[i][j];
    const double norm = qcs_norm1(a, n) * h;
    int halvings = 0;
    if (norm > 1.0) {
        const double up = ceil(log2(norm));
        if (isinf(up)) {
            snprintf(why, size, "cannot convert float infinity to integer");
            return 0;
        }
        halvings = (int)up;
    }
    const double sub = h / ldexp(1.0, halvings);
    b_bt(g, bb);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            m[i][j] = -g->a[i][j] * sub;
            m[i][n + j] = bb[i][j] * sub;
            m[n + i][n + j] = g->a[j][i] * sub;
        }
    const int status = qcs_expm(m, 2 * n, e);
    if (status != QCS_EXPM_OK) {
        snprintf(why, size, status == QCS_EXPM_NOT_FINITE ? "the matrix exponential needs a finite matrix"
                                                          : "singular matrix");
        return 0;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            ad[i][j] = e[n + j][n + i]; /* e^{A sub} = F22^T */
            e12[i][j] = e[i][n + j];
        }
    qcs_matmul(ad, e12, n, qd); /* Van Loan: Qd = F22^T F12 */
    for (int k = 0; k < halvings; k++) { /* x over 2 sub-steps: Ad^2, Ad Qd Ad^T + Qd */
        qcs_matmul(ad, qd, n, t);
        matmul_transposed(t, ad, n, t);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) qd[i][j] = t[i][j] + qd[i][j];
        qcs_matmul(ad, ad, n, ad);
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) t[i][j] = 0.5 * (qd[i][j] + qd[j][i]);
    memcpy(qd, t, sizeof t);
    return 1;
}

static void group_of(const WindModel *m, int g, Group *out) {
    const int n = out->n = m->group_size[g];
    for (int i = 0; i < n; i++) {
        const int r = m->groups[g][i];
        for (int j = 0; j < n; j++) out->a[i][j] = m->a[r][m->groups[g][j]];
        for (int k = 0; k < WIND_NOISES; k++) out->b[i][k] = m->b[r][k];
    }
}

/* TurbulenceBank.transition(h): [Ad F] over all states, block diagonal over the groups */
static int transition(WindModel *m, double h, char *why, size_t size) {
    const int n = m->n;
    double rows[WIND_MAX_STATES][2 * WIND_MAX_STATES] = {{0.0}}; /* the previous transition stays on a refusal */
    for (int g = 0; g < m->n_groups; g++) {
        Group group;
        QcsSquare ad, qd, f;
        group_of(m, g, &group);
        if (!discretize(&group, h, ad, qd, why, size)) return 0;
        cholesky_psd(qd, group.n, f);
        for (int i = 0; i < group.n; i++)
            for (int j = 0; j < group.n; j++) {
                rows[m->groups[g][i]][m->groups[g][j]] = ad[i][j];
                rows[m->groups[g][i]][n + m->groups[g][j]] = f[i][j];
            }
    }
    memcpy(m->transition, rows, sizeof rows);
    m->h = h;
    m->has_transition = 1;
    return 1;
}

/* ------------------------------------------------------------------------- the filter bank */
/* _canonical: controllable canonical (a, b, c) of num(x)/den(x), ascending coefficients, order n = len(den) - 1 */
static void canonical(const double *num, int n_num, const double *den, int n, double a[G][G], double b[G],
                      double c[G]) {
    const double lead = den[n];
    memset(a, 0, sizeof(double) * G * G);
    for (int i = 0; i + 1 < n; i++) a[i][i + 1] = 1.0;
    for (int j = 0; j < n; j++) a[n - 1][j] = -den[j] / lead;
    for (int i = 0; i < n; i++) b[i] = i == n - 1 ? 1.0 : 0.0;
    for (int i = 0; i < n; i++) c[i] = i < n_num ? num[i] / lead : 0.0;
}

/* the normalised polynomials in T s of turbulence.py, ascending powers: num, den */
typedef struct {
    int n_num, n_den;
    double num[3], den[4];
} Form;

static const Form VON_KARMAN_U = {2, 3, {1.0, 0.25}, {1.0, 1.357, 0.1987}};
static const Form VON_KARMAN_VW = {3, 4, {1.0, 2.7478, 0.3398}, {1.0, 2.9958, 1.9754, 0.1539}};
static const Form DRYDEN_U = {1, 2, {1.0}, {1.0, 1.0}};
static const Form DRYDEN_VW = {2, 3, {1.0, 1.7320508075688772}, {1.0, 2.0, 1.0}}; /* sqrt(3) */

/* the stationary variance of filter i (states from start, n of them) driven by its column of B alone */
static int filter_variance(const WindModel *m, int i, int start, int n, double *var) {
    Group g;
    QcsSquare p;
    memset(&g, 0, sizeof g);
    g.n = n;
    for (int r = 0; r < n; r++) {
        for (int j = 0; j < n; j++) g.a[r][j] = m->a[start + r][start + j];
        g.b[r][0] = m->b[start + r][i];
    }
    if (!stationary_covariance(&g, p)) return 0;
    /* matvec(C[i:i+1, block], matvec(P, C[i, block])) */
    double pc[G];
    for (int r = 0; r < n; r++) {
        double total = p[r][0] * m->c[i][start];
        for (int j = 1; j < n; j++) total += p[r][j] * m->c[i][start + j];
        pc[r] = total;
    }
    double total = m->c[i][start] * pc[0];
    for (int j = 1; j < n; j++) total += m->c[i][start + j] * pc[j];
    *var = total;
    return 1;
}

/* turbulence_system: A, B, C of the filter bank, y = [u, v, w, p, q, r] = C x */
static int turbulence_system(WindModel *m, int normalize_variance, double span, char *why, size_t size) {
    const double *s = m->scales, V = m->V;
    const Form *forms[3];
    if (m->kind == WIND_VON_KARMAN) forms[0] = &VON_KARMAN_U, forms[1] = forms[2] = &VON_KARMAN_VW;
    else forms[0] = &DRYDEN_U, forms[1] = forms[2] = &DRYDEN_VW;
    /* gust_filters: K and T = L / V of H_u, H_v, H_w (Section 3.4) */
    const double gains[3] = {s[3] * sqrt(2.0 * s[0] / (PI * V)), /* sigma_u sqrt(2 L_u / (pi V)) */
                             s[4] * sqrt(s[1] / (PI * V)),       /* sigma_v sqrt(L_v / (pi V)) */
                             s[5] * sqrt(s[2] / (PI * V))};      /* sigma_w sqrt(L_w / (pi V)) */
    const double times[3] = {s[0] / V, s[1] / V, s[2] / V};
    memset(m->a, 0, sizeof m->a);
    memset(m->b, 0, sizeof m->b);
    memset(m->c, 0, sizeof m->c);
    int starts[3], sizes[3], start = 0;
    for (int i = 0; i < 3; i++) {
        /* K G(T s) with G = c (x I - a)^-1 b is realised as (a / T, b / T, K c) */
        double a[G][G], b[G], c[G];
        const int n = forms[i]->n_den - 1;
        canonical(forms[i]->num, forms[i]->n_num, forms[i]->den, n, a, b, c);
        for (int r = 0; r < n; r++) {
            for (int j = 0; j < n; j++) m->a[start + r][start + j] = a[r][j] / times[i];
            m->b[start + r][i] = sqrt(NOISE_INTENSITY) * b[r] / times[i];
            m->c[i][start + r] = gains[i] * c[r];
        }
        starts[i] = start, sizes[i] = n;
        start += n;
    }
    if (normalize_variance)
        for (int i = 0; i < 3; i++) {
            double var;
            if (!filter_variance(m, i, starts[i], sizes[i], &var)) {
                snprintf(why, size, "singular matrix");
                return 0;
            }
            const double target = pow(s[3 + i], 2.0);
            for (int r = 0; r < sizes[i]; r++) m->b[starts[i] + r][i] *= sqrt(target / var);
        }
    const int ip = start, iq = start + 1, ir = start + 2;
    m->n = start + 3;
    /* p_g: MIL-F-8785C, H_p = sigma_w sqrt(0.8/V) (pi/(4b))^(1/6) / (L_w^(1/3) (1 + (4b/(pi V)) s)) */
    const double tau_p = 4.0 * span / (PI * V);
    m->a[ip][ip] = -1.0 / tau_p;
    m->b[ip][3] = sqrt(NOISE_INTENSITY) / tau_p;
    m->c[3][ip] = s[5] * sqrt(0.8 / V) * pow(PI / (4.0 * span), 1.0 / 6.0) / pow(s[2], 1.0 / 3.0);
    /* q_g = (s/V) / (1 + tau_q s) w_g = (w_g - z_q) / (V tau_q), z_q' = (w_g - z_q) / tau_q, tau_q = 4b/(pi V) */
    const double tau_q = 4.0 * span / (PI * V);
    for (int j = 0; j < m->n; j++) m->a[iq][j] += m->c[2][j] / tau_q;
    m->a[iq][iq] -= 1.0 / tau_q;
    for (int j = 0; j < m->n; j++) m->c[4][j] = m->c[2][j] / (V * tau_q);
    m->c[4][iq] = -1.0 / (V * tau_q);
    /* r_g = -(s/V) / (1 + tau_r s) v_g = -(v_g - z_r) / (V tau_r), tau_r = 3b/(pi V) */
    const double tau_r = 3.0 * span / (PI * V);
    for (int j = 0; j < m->n; j++) m->a[ir][j] += m->c[1][j] / tau_r;
    m->a[ir][ir] -= 1.0 / tau_r;
    for (int j = 0; j < m->n; j++) m->c[5][j] = -m->c[1][j] / (V * tau_r);
    m->c[5][ir] = 1.0 / (V * tau_r);
    return 1;
}

/* independent_groups: the states connected through A or a shared noise input of B, each group's states
 * ascending, the groups in the order of their first state */
static int independent_groups(WindModel *m, char *why, size_t size) {
    const int n = m->n;
    int group[WIND_MAX_STATES], todo[WIND_MAX_STATES], count = 0;
    for (int i = 0; i < n; i++) group[i] = -1;
    for (int seed = 0; seed < n; seed++) {
        if (group[seed] >= 0) continue;
        int top = 0;
        todo[top++] = seed;
        group[seed] = count;
        while (top > 0) {
            const int i = todo[--top];
            for (int j = 0; j < n; j++) {
                if (group[j] >= 0) continue;
                double shared = 0.0;
                for (int k = 0; k < WIND_NOISES; k++) shared += fabs(m->b[i][k]) * fabs(m->b[j][k]);
                if (m->a[i][j] != 0.0 || m->a[j][i] != 0.0 || shared != 0.0) {
                    group[j] = count;
                    todo[top++] = j;
                }
            }
        }
        count++;
    }
    m->n_groups = count;
    for (int g = 0; g < count; g++) {
        m->group_size[g] = 0;
        for (int i = 0; i < n; i++)
            if (group[i] == g) {
                if (m->group_size[g] == G) {
                    snprintf(why, size, "a group of more than %d coupled turbulence states", G);
                    return 0;
                }
                m->groups[g][m->group_size[g]++] = i;
            }
    }
    return 1;
}

/* TurbulenceBank.__init__: the groups, the stationary initial state x0 = factor z, z the first n normals */
static int turbulence_bank(WindModel *m, uint64_t seed, char *why, size_t size) {
    const int n = m->n;
    double factor[WIND_MAX_STATES][WIND_MAX_STATES] = {{0.0}};
    if (!independent_groups(m, why, size)) return 0;
    for (int g = 0; g < m->n_groups; g++) {
        Group group;
        QcsSquare p, f;
        group_of(m, g, &group);
        if (!stationary_covariance(&group, p)) {
            snprintf(why, size, "singular matrix");
            return 0;
        }
        cholesky_psd(p, group.n, f);
        for (int i = 0; i < group.n; i++)
            for (int j = 0; j < group.n; j++) factor[m->groups[g][i]][m->groups[g][j]] = f[i][j];
    }
    qcs_random_seed(&m->rng, seed);
    double z[WIND_MAX_STATES];
    for (int i = 0; i < n; i++) z[i] = qcs_random_standard_normal(&m->rng);
    for (int i = 0; i < n; i++) { /* matvec(factor, z) */
        double total = factor[i][0] * z[0];
        for (int j = 1; j < n; j++) total += factor[i][j] * z[j];
        m->x[i] = total;
    }
    m->has_transition = 0;
    return 1;
}

/* TurbulenceBank.advance(h): x <- Ad x + F z */
static int advance(WindModel *m, double h, char *why, size_t size) {
    if (!m->has_transition || h != m->h) {
        if (!transition(m, h, why, size)) return 0;
    }
    const int n = m->n;
    double xz[2 * WIND_MAX_STATES], next[WIND_MAX_STATES];
    memcpy(xz, m->x, sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) xz[n + i] = qcs_random_standard_normal(&m->rng);
    for (int i = 0; i < n; i++) {
        double total = 0.0; /* _sparse_matvec */
        for (int j = 0; j < 2 * n; j++)
            if (m->transition[i][j] != 0.0) total += m->transition[i][j] * xz[j];
        next[i] = total;
    }
    memcpy(m->x, next, sizeof(double) * (size_t)n);
    return 1;
}

/* ------------------------------------------------------------------------- the wind */
/* one_minus_cosine: MIL-F-8785C 3.7.3.1 in time (pulse: rise and fall within the duration) */
static double one_minus_cosine(double t, double start, double duration, WindGustShape shape) {
    const double tau = t - start;
    if (tau <= 0.0) return 0.0;
    if (shape == WIND_RISE_HOLD) return tau >= duration ? 1.0 : 0.5 * (1.0 - cos(PI * tau / duration));
    return tau >= duration ? 0.0 : 0.5 * (1.0 - cos(2.0 * PI * tau / duration));
}

static void update(WindModel *m, double t) {
    if (m->turbulent) {
        double y[WIND_OUTPUTS];
        for (int i = 0; i < WIND_OUTPUTS; i++) { /* the output C x, _sparse_matvec */
            double total = 0.0;
            for (int j = 0; j < m->n; j++)
                if (m->c[i][j] != 0.0) total += m->c[i][j] * m->x[j];
            y[i] = total;
        }
        memcpy(m->uvw, y, sizeof m->uvw);
        memcpy(m->rates, y + 3, sizeof m->rates);
    } else if (m->kind == WIND_DISCRETE_GUST) {
        const double unit = one_minus_cosine(t, m->gust_start, m->gust_duration, m->shape);
        for (int i = 0; i < 3; i++) m->uvw[i] = m->gust_amplitude[i] * unit;
    }
}

int wind_build(WindModel *m, const WindParameters *p, char *why, size_t size) {
    if ((unsigned)p->model >= WIND_N_MODELS || (unsigned)p->gust_shape >= WIND_N_SHAPES) {
        snprintf(why, size, "model or gust_shape out of range");
        return 0;
    }
    if (p->model == WIND_DISCRETE_GUST && !(p->gust_duration > 0.0)) {
        char text[32];
        py_float_repr(p->gust_duration, text, sizeof text);
        snprintf(why, size, "gust_duration must be positive, got %s", text);
        return 0;
    }
    memset(m, 0, sizeof *m);
    m->kind = p->model;
    m->shape = p->gust_shape;
    m->V = p->V;
    m->height = fabs(p->height);
    /* wind_axes: u along the heading, v to its right, w down */
    const double c = cos(p->heading), s = sin(p->heading);
    const double axes[3][3] = {{c, -s, 0.0}, {s, c, 0.0}, {0.0, 0.0, 1.0}};
    memcpy(m->axes, axes, sizeof axes);
    memcpy(m->mean_wind, p->mean_wind, sizeof m->mean_wind);
    memcpy(m->gust_amplitude, p->gust_amplitude, sizeof m->gust_amplitude);
    m->gust_start = p->gust_start;
    m->gust_duration = p->gust_duration;
    m->turbulent = p->model == WIND_VON_KARMAN || p->model == WIND_DRYDEN;
    if (m->turbulent) {
        char text[32];
        if (!resolve_scales(p, m->scales, why, size)) return 0;
        if (p->V <= 0.0) {
            py_float_repr(p->V, text, sizeof text);
            snprintf(why, size, "airspeed V must be positive, got %s", text);
            return 0;
        }
        if (p->span <= 0.0) {
            py_float_repr(p->span, text, sizeof text);
            snprintf(why, size, "span must be positive, got %s", text);
            return 0;
        }
        if (!turbulence_system(m, p->normalize_variance, p->span, why, size)) return 0;
        if (!turbulence_bank(m, p->seed, why, size)) return 0;
    }
    update(m, 0.0);
    return 1;
}

double wind_correlation_time(const WindModel *m) {
    if (!m->turbulent) return 0.0;
    return py_max(py_max(m->scales[0], m->scales[1]), m->scales[2]) / m->V;
}

int wind_warnings(const WindModel *m, int has_duration, double duration, char messages[][WIND_MESSAGE], int max) {
    int count = 0;
    if (!m->turbulent) return 0;
    const double tc = wind_correlation_time(m);
    if (has_duration && duration < MIN_CORRELATION_TIMES * tc && count < max) {
        const double err = sqrt(tc / (2.0 * py_max(duration, 1e-300)));
        snprintf(messages[count++], WIND_MESSAGE,
                 "the run (%.6g s) is shorter than %g correlation times L/V = %.6g s: its sample sigma may differ "
                 "from the specified one by ~%.0f %% or more (at V = %g m/s the turbulence is nearly a random "
                 "constant)", duration, MIN_CORRELATION_TIMES, tc, 100 * err, m->V);
    }
    if (m->height > LOW_ALTITUDE_LIMIT && count < max)
        snprintf(messages[count++], WIND_MESSAGE, "height %g m is above the MIL-F-8785C low-altitude region (1000 ft)",
                 m->height);
    return count;
}

void wind_start(WindModel *m, double t0) { update(m, t0); }

int wind_step(WindModel *m, double t, double h, char *why, size_t size) {
    if (m->turbulent && !advance(m, h, why, size)) return 0;
    update(m, t + h);
    return 1;
}

void wind_air_velocity(const WindModel *m, double out[3]) {
    for (int i = 0; i < 3; i++) { /* mean_wind + matvec(axes, uvw) */
        double total = m->axes[i][0] * m->uvw[0];
        for (int j = 1; j < 3; j++) total += m->axes[i][j] * m->uvw[j];
        out[i] = m->mean_wind[i] + total;
    }
}
