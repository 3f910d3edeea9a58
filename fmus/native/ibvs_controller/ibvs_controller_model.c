/* The IBVS outer loop of fmus/models/ibvs.py and the unknown-lambda SynchronizationPredictor of
 * fmus/models/predictor.py it runs on, with the same checks and messages and the same operations in the same
 * order: products are portable_linalg's (matvec rows summed from their first product on), the step's exponential
 * is matrix_exponential.zoh_discretize's (Van Loan's block, the expm of qcs_portable_linalg.h), the matrices carry numpy's
 * signed zeros (-np.block(...), -np.eye) and the mapping (4.45) is outer_loop.thrust_attitude_npsi /
 * virtual_control_npsi's numpy path. Each double operation is rounded once (no
 * -ffast-math, no FMA contraction) and sin, cos, asin, sqrt come from the same libm as Python's math module, so
 * every output is bit-identical. */
#include "ibvs_controller_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qcs_portable_linalg.h"
#include "qcs_python_text.h"

#define N_BLOCK 12 /* Van Loan's block of z' = M z + w: (n + n) square, n = 6 */
_Static_assert(N_BLOCK <= QCS_LINALG_MAX, "the Van Loan block fits a QcsSquare");

/* ------------------------------------------------------------------------- small products */
/* portable_linalg.matvec_rows: each row summed from its first product on */
static void matvec(const double *rows, int n, int k, const double *x, double *out) {
    for (int i = 0; i < n; i++) {
        double total = rows[i * k] * x[0];
        for (int j = 1; j < k; j++) total += rows[i * k + j] * x[j];
        out[i] = total;
    }
}

static double arcsin_clipped(double x) { return asin(py_min(1.0, py_max(-1.0, x))); } /* outer_loop._arcsin */

/* (4.45a), (4.45b) and the corrected (4.45c): T, phi_d, theta_d from the N^psi virtual control */
static void thrust_attitude_npsi(const double u[3], double g, double mass, double *thrust, double *phi,
                                 double *theta) {
    const double f[3] = {u[0] - g * 0.0, u[1] - g * 0.0, u[2] - g * 1.0}; /* u - g n3 */
    double ff = 0.0;
    for (int j = 0; j < 3; j++) ff += f[j] * f[j];
    *thrust = mass * sqrt(ff); /* (4.45a) */
    if (*thrust == 0.0) {      /* free fall: no attitude is implied, keep level */
        *thrust = 0.0, *phi = 0.0, *theta = 0.0;
        return;
    }
    *phi = arcsin_clipped(mass * u[1] / *thrust);                      /* (4.45b) */
    *theta = arcsin_clipped(-mass * u[0] / (*thrust * cos(*phi)));     /* (4.45c), corrected sign and cos */
}

/* u^psi = g n3 - (T/m) [c_phi s_theta, -s_phi, c_phi c_theta] (Section 4.4.1): what T, phi, theta realise */
static void virtual_control_npsi(double thrust, double phi, double theta, double g, double mass, double u[3]) {
    const double cf = cos(phi), k = thrust / mass;
    u[0] = g * 0.0 - k * (cf * sin(theta));
    u[1] = g * 0.0 - k * -sin(phi);
    u[2] = g * 1.0 - k * (cf * cos(theta));
}

/* camera.wrap_half_pi: alpha modulo pi into [-pi/2, pi/2) */
static double wrap_half_pi(double a) { return py_mod(a + 0.5 * M_PI, M_PI) - 0.5 * M_PI; }

/* ------------------------------------------------------------------------- HistoryBuffer */
static int ring_index(int newest, int d, int length) { return ((newest - d) % length + length) % length; }

/* ------------------------------------------------------------------------- SynchronizationPredictor */
static void predictor_sample(IbvsPredictor *p, const double x_D[6]) {
    const double *z_delayed = p->history[ring_index(p->newest, p->d, p->d + 1)];
    for (int i = 0; i < 6; i++) {
        p->x_D[i] = x_D[i];
        p->e_D[i] = z_delayed[i] - x_D[i]; /* z(t - D) - x_D */
    }
}

static void predictor_start(IbvsPredictor *p, const double x_D[6]) {
    memcpy(p->z, x_D, sizeof p->z); /* z(0) = x_D; the history before t = 0 holds z(0) */
    for (int r = 0; r <= p->d; r++) memcpy(p->history[r], p->z, sizeof p->z);
    p->newest = 0;
    predictor_sample(p, x_D);
}

/* -K~_e (z_D - x_D): the correction of (4.25) */
static void predictor_correction(const IbvsPredictor *p, double out[3]) {
    double negated[3][6];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 6; j++) negated[i][j] = -p->Ke_tilde[i][j];
    matvec(&negated[0][0], 3, 6, p->e_D, out);
}

/* z(t + h) = Phi z + Gamma w for z' = (chi A0 + lambda^ A1) z + B u + B K~_e (z_D - x_D) held over h (4.23) */
static int predictor_advance(IbvsPredictor *p, double chi, const double u[3], char *why, size_t size) {
    double bu[6], le[6], w[6];
    matvec(&p->B[0][0], 6, 3, u, bu);
    matvec(&p->L[0][0], 6, 6, p->e_D, le);
    for (int i = 0; i < 6; i++) w[i] = bu[i] + le[i];
    if (!p->cached || p->cache_key != chi) {
        QcsSquare block = {{0.0}}, e;
        for (int i = 0; i < 6; i++) {
            for (int j = 0; j < 6; j++) block[i][j] = (chi * p->A0[i][j] + p->lam * p->A1[i][j]) * p->step;
            for (int j = 0; j < 6; j++) block[i][6 + j] = (i == j ? 1.0 : 0.0) * p->step;
        }
        const int status = qcs_expm(block, N_BLOCK, e);
        if (status != QCS_EXPM_OK) {
            snprintf(why, size, "%s", qcs_expm_why(status));
            return 0;
        }
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) p->phi[i][j] = e[i][j], p->gamma[i][j] = e[i][6 + j];
        p->cache_key = chi;
        p->cached = 1;
    }
    double pz[6], gw[6];
    matvec(&p->phi[0][0], 6, 6, p->z, pz);
    matvec(&p->gamma[0][0], 6, 6, w, gw);
    for (int i = 0; i < 6; i++) p->z[i] = pz[i] + gw[i];
    p->newest = (p->newest + 1) % (p->d + 1);
    memcpy(p->history[p->newest], p->z, sizeof p->z);
    return 1;
}

/* ------------------------------------------------------------------------- the controller */
/* predictor.delay_steps: D / h as an integer, D a multiple of the step */
static int delay_steps(double delay, double step, int *d, char *error, size_t size) {
    char a[40], b[40], c[40];
    py_float_repr(step, b, sizeof b);
    py_float_repr(delay, a, sizeof a);
    if (!(step > 0.0) || !isfinite(step)) {
        snprintf(error, size, "the predictor step must be positive, got %s", b);
        return 0;
    }
    if (!(delay >= 0.0) || !isfinite(delay)) {
        snprintf(error, size, "delay must be >= 0, got %s", a);
        return 0;
    }
    const double steps = nearbyint(delay / step); /* Python's round: half to even */
    if (fabs(steps * step - delay) > 1e-9 * py_max(step, delay)) {
        py_float_repr(steps * step, c, sizeof c);
        snprintf(error, size, "delay = %s s is not a multiple of the predictor step %s s (the history of z is kept "
                 "on the step grid; nearest: %s s)", a, b, c);
        return 0;
    }
    if (steps > IBVS_MAX_DELAY_STEPS) {
        snprintf(error, size, "delay = %s s is %.0f steps of %s s: this native twin keeps at most %d steps of "
                 "history", a, steps, b, IBVS_MAX_DELAY_STEPS);
        return 0;
    }
    *d = (int)steps;
    return 1;
}

int ibvs_build(IbvsModel *m, const IbvsParameters *c, double step, char *error, size_t size) {
    if (!(c->mass > 0.0 && c->g > 0.0)) {
        char a[40], b[40];
        py_float_repr(c->mass, a, sizeof a);
        py_float_repr(c->g, b, sizeof b);
        snprintf(error, size, "mass and g must be positive, got mass = %s, g = %s", a, b);
        return 0;
    }
    for (int i = 0; i < 3; i++) /* predictor._matrix / outer_loop.finite_matrix: the first entry not finite */
        for (int j = 0; j < 6; j++)
            if (!isfinite(c->Ke_tilde[i][j])) {
                char a[40];
                py_float_repr(c->Ke_tilde[i][j], a, sizeof a);
                snprintf(error, size, "Ke_tilde must be finite: Ke_tilde[%d,%d] = %s", i + 1, j + 1, a);
                return 0;
            }
    int d;
    if (!delay_steps(c->delay, step, &d, error, size)) return 0;
    memset(m, 0, sizeof *m);
    m->c = *c;
    for (int i = 0; i < 3; i++) m->x_star[i] = c->q_star[i], m->x_star[3 + i] = 0.0;
    /* visual_servoing_matrices (4.46)-(4.47): A0 = -diag(A0bar, A0bar), A1 = -[0 I; 0 0], B = [-I; I], with the
     * signed zeros of numpy's negations */
    static const double A0_BAR[3][3] = {{0.0, -1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}; /* sk(n3) */
    IbvsPredictor *p = &m->core;
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            p->A0[i][j] = -((i < 3) == (j < 3) ? A0_BAR[i % 3][j % 3] : 0.0);
            p->A1[i][j] = -(i < 3 && j == i + 3 ? 1.0 : 0.0);
        }
        for (int j = 0; j < 3; j++) p->B[i][j] = i < 3 ? -(i == j ? 1.0 : 0.0) : (i - 3 == j ? 1.0 : 0.0);
    }
    memcpy(p->Ke_tilde, c->Ke_tilde, sizeof p->Ke_tilde);
    for (int i = 0; i < 6; i++) /* L = B K~_e, the injection gain of (4.23) */
        for (int j = 0; j < 6; j++) p->L[i][j] = p->B[i][0] * c->Ke_tilde[0][j] + p->B[i][1] * c->Ke_tilde[1][j] +
                                                 p->B[i][2] * c->Ke_tilde[2][j];
    p->lam = c->lambda_estimate;
    p->step = step;
    p->d = d;
    m->d = d;
    m->enabled = c->predictor_enabled;
    m->mode = IBVS_MODE_LOST;
    m->need_start = 1;
    return 1;
}

/* x_D = [q_D - v^v_D; v^v_D], v^v_D = R_psi(t - D)^T v(t - D) */
static void measured_state(const IbvsModel *m, const IbvsInputs *s, double x[6]) {
    const double *past = m->history[ring_index(m->newest, m->d, m->d + 1)];
    const double *v = m->c.velocity_delayed ? s->v : past + 1;
    const double c = cos(past[0]), sn = sin(past[0]);
    const double rt[9] = {c, sn, 0.0, -sn, c, 0.0, 0.0, 0.0, 1.0}; /* yaw_rotation(psi).T */
    double vv[3];
    matvec(rt, 3, 3, v, vv);
    for (int i = 0; i < 3; i++) x[i] = s->q[i] - vv[i], x[3 + i] = vv[i];
}

static void output(const IbvsModel *m, double thrust, double phi, double theta, IbvsOutput *out) {
    out->T = thrust, out->phi_d = phi, out->theta_d = theta, out->psi_d = m->psi_target;
    memcpy(out->u, m->u, sizeof out->u);
    out->mode = m->mode;
    memcpy(out->z, m->core.z, sizeof out->z);
}

static void update(IbvsModel *m, const IbvsInputs *s, IbvsOutput *out) {
    m->psi_dot = s->psi_dot;
    if (!s->valid) { /* features lost: level, hover thrust, the yaw reference held; z frozen, restarted later */
        m->mode = IBVS_MODE_LOST, m->need_start = 1;
        memset(m->u, 0, sizeof m->u);
        output(m, m->c.mass * m->c.g, 0.0, 0.0, out);
        return;
    }
    m->mode = IBVS_MODE_SERVOING;
    double x_D[6], e[6];
    measured_state(m, s, x_D);
    m->psi_target = m->history[ring_index(m->newest, m->d, m->d + 1)][0] + wrap_half_pi(s->alpha - m->c.alpha_star);
    if (m->need_start) {
        predictor_start(&m->core, x_D);
        m->need_start = 0;
    } else {
        predictor_sample(&m->core, x_D);
    }
    if (m->enabled) { /* (4.25): u~ = K (z - x*) - K~_e (z(t - D) - x_D) */
        double ku[3], correction[3];
        for (int i = 0; i < 6; i++) e[i] = m->core.z[i] - m->x_star[i];
        matvec(&m->c.K[0][0], 3, 6, e, ku);
        predictor_correction(&m->core, correction);
        for (int i = 0; i < 3; i++) m->u[i] = ku[i] + correction[i];
    } else { /* u = K (x_D - x*) */
        for (int i = 0; i < 6; i++) e[i] = x_D[i] - m->x_star[i];
        matvec(&m->c.K[0][0], 3, 6, e, m->u);
    }
    double thrust, phi, theta;
    thrust_attitude_npsi(m->u, m->c.g, m->c.mass, &thrust, &phi, &theta); /* (4.45) */
    output(m, thrust, phi, theta, out);
}

static void history_row(const IbvsInputs *s, double row[4]) {
    row[0] = s->psi;
    memcpy(row + 1, s->v, 3 * sizeof(double));
}

void ibvs_start(IbvsModel *m, const IbvsInputs *s, IbvsOutput *out) {
    double row[4];
    history_row(s, row);
    for (int r = 0; r <= m->d; r++) memcpy(m->history[r], row, sizeof row);
    m->newest = 0;
    m->psi_target = s->psi;
    m->need_start = 1;
    update(m, s, out);
}

int ibvs_step(IbvsModel *m, const IbvsInputs *s, IbvsOutput *out, char *error, size_t size) {
    if (m->mode == IBVS_MODE_SERVOING) { /* z over the step just ended, with the control the plant realised */
        double thrust, phi, theta, realised[3];
        thrust_attitude_npsi(m->u, m->c.g, m->c.mass, &thrust, &phi, &theta);
        virtual_control_npsi(thrust, phi, theta, m->c.g, m->c.mass, realised);
        if (!predictor_advance(&m->core, m->psi_dot, realised, error, size)) return 0;
    }
    double row[4];
    history_row(s, row);
    m->newest = (m->newest + 1) % (m->d + 1);
    memcpy(m->history[m->newest], row, sizeof row);
    update(m, s, out);
    return 1;
}
