/* The predictors of fmus/models/predictor.py (SynchronizationPredictor, MotionControlPredictor, HistoryBuffer),
 * with the exponential of fmus/models/matrix_exponential.py (qcs_portable_linalg.h's qcs_expm) and the
 * products of fmus/models/portable_linalg.py, with the same checks and messages. Every operation is the Python
 * model's, in its order (sums over the inner index from first to last, the zeros of the matrices with their signs), on
 * IEEE doubles rounded once each (no -ffast-math, no FMA contraction); sin, cos, asin and sqrt come from the same
 * libm as Python's math module, so the results are bit-identical. */
#include "predictor_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qcs_portable_linalg.h"
#include "qcs_python_text.h"

const char *const PREDICTOR_FORM_NAMES[] = {"known_delay", "known_delay_control", "unknown_lambda", "unknown_delay",
                                            NULL};
const char *const PREDICTOR_SOURCE_NAMES[] = {"applied", "nominal", NULL};
const char *const PREDICTOR_COORDINATE_NAMES[] = {"pv", "sum", "image", NULL};
const char *const PREDICTOR_FMU_COORDINATE_NAMES[] = {"pv", "sum", NULL};

/* Van Loan's block [[M h, I h], [0, 0]] is (2 n) square */
_Static_assert(2 * PREDICTOR_MAX_STATES <= QCS_LINALG_MAX, "the Van Loan block fits a QcsSquare");

/* ------------------------------------------------------------------------- portable_linalg */
/* matmul of an (n, k) and a (k, m) matrix: out[i][j] = a[i][0] b[0][j] + a[i][1] b[1][j] + ... (out may not
 * alias a or b) */
static void matmul(int n, int k, int m, const double *a, int lda, const double *b, int ldb, double *out, int ldo) {
    for (int i = 0; i < n; i++)
        for (int j = 0; j < m; j++) {
            double total = a[i * lda] * b[j];
            for (int p = 1; p < k; p++) total += a[i * lda + p] * b[p * ldb + j];
            out[i * ldo + j] = total;
        }
}

/* matvec_rows: out[i] = a[i][0] x[0] + a[i][1] x[1] + ... (out may not alias x) */
static void matvec(int n, int m, const double *a, int lda, const double *x, double *out) {
    for (int i = 0; i < n; i++) {
        double total = a[i * lda] * x[0];
        for (int j = 1; j < m; j++) total += a[i * lda + j] * x[j];
        out[i] = total;
    }
}

/* zoh_discretize(a, eye(n), h): (Phi, Gamma) from exp([[A h, I h], [0, 0]]) (Van Loan) */
static int zoh_discretize(int n, const double a[6][6], double h, double phi[6][6], double gamma[6][6], char *error,
                          size_t size) {
    QcsSquare block = {{0.0}}, e;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            block[i][j] = a[i][j] * h;
            block[i][n + j] = (i == j ? 1.0 : 0.0) * h;
        }
    const int status = qcs_expm(block, 2 * n, e);
    if (status != QCS_EXPM_OK) { /* the last line of the Python model's traceback */
        snprintf(error, size, "%s", status == QCS_EXPM_NOT_FINITE
                                        ? "ValueError: the matrix exponential needs a finite matrix"
                                        : "numpy.linalg.LinAlgError: singular matrix");
        return 0;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) phi[i][j] = e[i][j], gamma[i][j] = e[i][n + j];
    return 1;
}

/* ------------------------------------------------------------------------- HistoryBuffer */
static void history_init(PredictorHistory *h, int length, int width) {
    h->length = length, h->width = width, h->newest = 0;
}

static void history_fill(PredictorHistory *h, const double *row) {
    for (int i = 0; i < h->length; i++) memcpy(h->rows[i], row, (size_t)h->width * sizeof(double));
    h->newest = 0;
}

static void history_push(PredictorHistory *h, const double *row) {
    h->newest = (h->newest + 1) % h->length;
    memcpy(h->rows[h->newest], row, (size_t)h->width * sizeof(double));
}

static const double *history_back(const PredictorHistory *h, int d) {
    return h->rows[((h->newest - d) % h->length + h->length) % h->length];
}

/* ------------------------------------------------------------------------- coordinates */
void predictor_system_matrices(PredictorCoordinates coordinates, double A0[6][6], double A1[6][6], double B[6][3]) {
    static const double A0_BAR[3][3] = {{0.0, -1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}; /* sk(n3) */
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            const int diagonal_block = (i < 3) == (j < 3);
            /* chi A0 = -psi_dot diag(A0bar, A0bar), (4.42) */
            A0[i][j] = -(diagonal_block ? A0_BAR[i % 3][j % 3] : 0.0);
            A1[i][j] = i < 3 && j == i + 3 ? 1.0 : 0.0;
            if (coordinates == COORDINATES_IMAGE) A1[i][j] = -A1[i][j]; /* Section 4.4.2 */
        }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 3; j++) {
            const double eye = i % 3 == j ? 1.0 : 0.0;
            if (coordinates == COORDINATES_PV) B[i][j] = i < 3 ? 0.0 : eye;   /* (4.43) */
            else if (coordinates == COORDINATES_SUM) B[i][j] = eye;           /* (4.44) */
            else B[i][j] = i < 3 ? -eye : eye;                                /* (4.46)-(4.47) */
        }
}

/* to_coordinates: x from (p^psi, v^psi) or (q, v^v) */
static void to_coordinates(const double first[3], const double v[3], PredictorCoordinates c, double x[6]) {
    for (int i = 0; i < 3; i++) {
        x[i] = c == COORDINATES_PV ? first[i] : c == COORDINATES_SUM ? first[i] + v[i] /* (4.44) */
                                                                    : first[i] - v[i]; /* Section 4.4.2 */
        x[3 + i] = v[i];
    }
}

/* from_coordinates: its inverse */
static void from_coordinates(const double x[6], PredictorCoordinates c, double first[3], double v[3]) {
    for (int i = 0; i < 3; i++) {
        first[i] = c == COORDINATES_PV ? x[i] : c == COORDINATES_SUM ? x[i] - x[3 + i] : x[i] + x[3 + i];
        v[i] = x[3 + i];
    }
}

/* delay_steps: D / h as an integer, D >= 0 a multiple of the step (at most PREDICTOR_MAX_DELAY_STEPS) */
static int delay_steps(double delay, double step, const char *name, int *d, char *error, size_t size) {
    char a[40], b[40], c[40];
    if (!(step > 0.0) || !isfinite(step)) {
        py_float_repr(step, a, sizeof a);
        snprintf(error, size, "the predictor step must be positive, got %s", a);
        return 0;
    }
    if (!(delay >= 0.0) || !isfinite(delay)) {
        py_float_repr(delay, a, sizeof a);
        snprintf(error, size, "%s must be >= 0, got %s", name, a);
        return 0;
    }
    const double steps = nearbyint(delay / step); /* round(): halves to even */
    py_float_repr(delay, a, sizeof a), py_float_repr(step, b, sizeof b), py_float_repr(steps * step, c, sizeof c);
    if (fabs(steps * step - delay) > 1e-9 * py_max(step, delay)) {
        snprintf(error, size, "%s = %s s is not a multiple of the predictor step %s s (the history of z is kept on "
                 "the step grid; nearest: %s s)", name, a, b, c);
        return 0;
    }
    if (steps > PREDICTOR_MAX_DELAY_STEPS) {
        snprintf(error, size, "%s = %s s is %.0f steps of %s s: this twin keeps at most %d steps of history (the "
                 "Python Predictor has no such bound)", name, a, steps, b, PREDICTOR_MAX_DELAY_STEPS);
        return 0;
    }
    *d = (int)steps;
    return 1;
}

/* finite_matrix: the first entry that is not finite, named 1-based */
static int finite_matrix(const double *a, int rows, int cols, int ld, const char *name, char *error, size_t size) {
    for (int i = 0; i < rows; i++)
        for (int j = 0; j < cols; j++)
            if (!isfinite(a[i * ld + j])) {
                char text[40];
                py_float_repr(a[i * ld + j], text, sizeof text);
                snprintf(error, size, "%s must be finite: %s[%d,%d] = %s", name, name, i + 1, j + 1, text);
                return 0;
            }
    return 1;
}

/* ------------------------------------------------------------------------- SynchronizationPredictor */
int sync_predictor_build(SyncPredictor *p, int n, int m, const double A0[6][6], const double A1[6][6],
                         const double B[6][3], PredictorForm form, double lam, const double Ke[6][6],
                         const double Ke_tilde[3][6], const double K[3][6], double delay, double delay_estimate,
                         double step, PredictorControlSource control_source, char *error, size_t size) {
    memset(p, 0, sizeof *p);
    if (!(1 <= n && n <= PREDICTOR_MAX_STATES && 1 <= m && m <= PREDICTOR_MAX_INPUTS)) {
        snprintf(error, size, "need A0, A1 n x n and B n x m with n <= %d, m <= %d; got (%d, %d), (%d, %d), (%d, %d)",
                 PREDICTOR_MAX_STATES, PREDICTOR_MAX_INPUTS, n, n, n, n, n, m);
        return 0;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            if (!(fabs(A0[j][i] - -A0[i][j]) <= 1e-12)) { /* np.allclose(A0.T, -A0, rtol=0, atol=1e-12) */
                snprintf(error, size, "A0 must be skew-symmetric (A0^T = -A0, assumption of (4.11))");
                return 0;
            }
    p->n = n, p->m = m, p->form = form, p->control_source = control_source;
    memcpy(p->A0, A0, sizeof p->A0), memcpy(p->A1, A1, sizeof p->A1), memcpy(p->B, B, sizeof p->B);
    p->lam = lam, p->step_size = step;
    /* the correction goes into the control: (4.21), (4.25), (4.31) */
    const int control_form = form != FORM_KNOWN_DELAY;
    if (form == FORM_KNOWN_DELAY) {
        if (!Ke) {
            snprintf(error, size, "Ke (%d x %d) is required for this form", n, n);
            return 0;
        }
        if (!finite_matrix(&Ke[0][0], n, n, 6, "Ke", error, size)) return 0;
        memcpy(p->Ke, Ke, sizeof p->Ke), p->has_Ke = 1;
    }
    if (control_form) {
        if (!Ke_tilde) {
            snprintf(error, size, "Ke_tilde (%d x %d) is required for this form", m, n);
            return 0;
        }
        if (!finite_matrix(&Ke_tilde[0][0], m, n, 6, "Ke_tilde", error, size)) return 0;
        memcpy(p->Ke_tilde, Ke_tilde, sizeof p->Ke_tilde), p->has_Ke_tilde = 1;
    }
    if (control_source == SOURCE_NOMINAL) {
        if (!K) {
            snprintf(error, size, "K (%d x %d) is required for this form", m, n);
            return 0;
        }
        if (!finite_matrix(&K[0][0], m, n, 6, "K", error, size)) return 0;
        memcpy(p->K, K, sizeof p->K), p->has_K = 1;
    }
    if (form == FORM_KNOWN_DELAY) memcpy(p->L, p->Ke, sizeof p->L); /* K_e of (4.14a) */
    else matmul(n, m, n, &p->B[0][0], 3, &p->Ke_tilde[0][0], 6, &p->L[0][0], 6); /* B K~_e: (4.21), (4.23), (4.30) */
    if (form == FORM_UNKNOWN_DELAY) {
        p->delay = delay_estimate;
        if (!delay_steps(p->delay, step, "delay_estimate", &p->d, error, size)) return 0;
    } else {
        p->delay = delay;
        if (!delay_steps(p->delay, step, "delay", &p->d, error, size)) return 0;
    }
    history_init(&p->history, p->d + 1, n); /* z(t), z(t - h), ..., z(t - D) */
    return 1;
}

/* Take the delayed measurement at the current grid point: e_D = z(t - D) - x_D (z(t - D0) for unknown_delay). */
void sync_predictor_sample(SyncPredictor *p, const double *x_D) {
    const double *z_delayed = history_back(&p->history, p->d);
    for (int i = 0; i < p->n; i++) {
        p->x_D[i] = x_D[i];
        p->e_D[i] = z_delayed[i] - p->x_D[i];
    }
}

/* z(0) = x_D(0); the history before t = 0 holds z(0). */
void sync_predictor_start(SyncPredictor *p, const double *x_D) {
    memcpy(p->z, x_D, (size_t)p->n * sizeof(double));
    history_fill(&p->history, p->z);
    sync_predictor_sample(p, x_D);
}

/* -K~_e (z_D - x_D), added to the control: (4.21), (4.25), (4.31); zero for (4.14a) */
void sync_predictor_correction(const SyncPredictor *p, double *out) {
    if (!p->has_Ke_tilde) {
        for (int i = 0; i < p->m; i++) out[i] = 0.0;
        return;
    }
    double negated[3][6];
    for (int i = 0; i < p->m; i++)
        for (int j = 0; j < p->n; j++) negated[i][j] = -p->Ke_tilde[i][j];
    matvec(p->m, p->n, &negated[0][0], 6, p->e_D, out);
}

/* M of z' = M z + w: chi A0 + lambda A1 (4.11), + B K for the nominal control ((4.14a) with (4.12), (4.32)) */
static void effective_matrix(const SyncPredictor *p, double chi, double m_eff[6][6]) {
    const int n = p->n;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) m_eff[i][j] = chi * p->A0[i][j] + p->lam * p->A1[i][j];
    if (p->has_K) {
        double bk[6][6];
        matmul(n, p->m, n, &p->B[0][0], 3, &p->K[0][0], 6, &bk[0][0], 6);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) m_eff[i][j] = m_eff[i][j] + bk[i][j];
    }
}

int sync_predictor_discretize(SyncPredictor *p, double chi, char *error, size_t size) {
    if (p->cached && !(p->cache_chi != chi)) return 1;
    double m_eff[6][6];
    effective_matrix(p, chi, m_eff);
    if (!zoh_discretize(p->n, m_eff, p->step_size, p->phi, p->gamma, error, size)) return 0;
    p->cached = 1, p->cache_chi = chi;
    return 1;
}

/* w of z' = M z + w: the held control and the delayed correction */
static void held_terms(const SyncPredictor *p, const double *u, double w[6]) {
    const int n = p->n;
    double injected[6];
    if (p->control_source == SOURCE_APPLIED) { /* B u + L e_D: (4.14a), (4.21), (4.23)-(4.24), (4.30)-(4.31) */
        double bu[6];
        matvec(n, p->m, &p->B[0][0], 3, u, bu);
        matvec(n, n, &p->L[0][0], 6, p->e_D, injected);
        for (int i = 0; i < n; i++) w[i] = bu[i] + injected[i];
    } else if (p->form == FORM_KNOWN_DELAY) { /* (4.14a) with u(z) = K z in M */
        matvec(n, n, &p->L[0][0], 6, p->e_D, w);
    } else { /* (4.21), (4.23) + (4.25), (4.32): the correction cancels in B u~ + B K~_e e_D */
        for (int i = 0; i < n; i++) w[i] = 0.0;
    }
}

void sync_predictor_advance(SyncPredictor *p, double chi, const double *u) {
    (void)chi; /* discretized for it by sync_predictor_discretize */
    const int n = p->n;
    double w[6], pz[6], gw[6];
    held_terms(p, u, w);
    matvec(n, n, &p->phi[0][0], 6, p->z, pz);
    matvec(n, n, &p->gamma[0][0], 6, w, gw);
    for (int i = 0; i < n; i++) p->z[i] = pz[i] + gw[i];
    history_push(&p->history, p->z);
}

/* ------------------------------------------------------------------------- MotionControlPredictor */
/* R_psi of Section 4.4.1 (N^psi to N) and its transpose, as yaw_rotation(psi) and .T give them */
static void yaw_rotation(double psi, double r[3][3], double rt[3][3]) {
    const double c = cos(psi), s = sin(psi);
    const double rows[3][3] = {{c, -s, 0.0}, {s, c, 0.0}, {0.0, 0.0, 1.0}};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            if (r) r[i][j] = rows[i][j];
            if (rt) rt[i][j] = rows[j][i];
        }
}

static void reference_row(const MotionSample *s, double row[7]) {
    row[0] = s->psi;
    memcpy(row + 1, s->p_d, sizeof s->p_d);
    memcpy(row + 4, s->v_d, sizeof s->v_d);
}

/* x_D: the delayed measurement in the predictor's coordinates, against the reference and yaw at t - D */
static void measured_state(const MotionPredictor *p, const MotionSample *s, double x[6]) {
    const double *ref = history_back(&p->reference, p->core.d);
    double rt[3][3], ep[3], ev[3], first[3], v[3];
    yaw_rotation(ref[0], NULL, rt);
    for (int i = 0; i < 3; i++) ep[i] = s->p_D[i] - ref[1 + i], ev[i] = s->v_D[i] - ref[4 + i];
    matvec(3, 3, &rt[0][0], 3, ep, first); /* p^psi = R_psi^T (p - p_d), v^psi = R_psi^T (v - v_d), (4.42) */
    matvec(3, 3, &rt[0][0], 3, ev, v);
    to_coordinates(first, v, p->coordinates, x);
}

int motion_predictor_build(MotionPredictor *p, const MotionPredictorParameters *q, char *error, size_t size) {
    memset(p, 0, sizeof *p);
    if (!(q->mass > 0.0 && q->g > 0.0)) {
        char a[40], b[40];
        py_float_repr(q->mass, a, sizeof a), py_float_repr(q->g, b, sizeof b);
        snprintf(error, size, "mass and g must be positive, got mass = %s, g = %s", a, b);
        return 0;
    }
    double A0[6][6], A1[6][6], B[6][3];
    predictor_system_matrices(q->coordinates, A0, A1, B);
    if (!sync_predictor_build(&p->core, 6, 3, A0, A1, B, q->form, q->lambda_estimate, q->Ke, q->Ke_tilde, q->K,
                              q->delay, q->delay_estimate, q->step, q->control_source, error, size))
        return 0;
    p->coordinates = q->coordinates;
    p->enabled = q->enabled;
    p->mass = q->mass, p->g = q->g;
    history_init(&p->reference, p->core.d + 1, 7);
    return 1;
}

void motion_predictor_output(const MotionPredictor *p, MotionOutput *out) {
    const MotionSample *s = &p->last;
    if (p->enabled) {
        double first[3], v[3], r[3][3], rp[3], rv[3];
        from_coordinates(p->core.z, p->coordinates, first, v);
        yaw_rotation(s->psi, r, NULL);
        matvec(3, 3, &r[0][0], 3, first, rp);
        matvec(3, 3, &r[0][0], 3, v, rv);
        for (int i = 0; i < 3; i++) out->p_pred[i] = rp[i] + s->p_d[i], out->v_pred[i] = rv[i] + s->v_d[i];
        sync_predictor_correction(&p->core, out->u_correction);
    } else { /* DLY_PRED_ON off: the delayed measurement, no correction */
        for (int i = 0; i < 3; i++) out->p_pred[i] = s->p_D[i], out->v_pred[i] = s->v_D[i], out->u_correction[i] = 0.0;
    }
    memcpy(out->z, p->core.z, sizeof out->z);
    memcpy(out->prediction_error, p->core.e_D, sizeof out->prediction_error);
}

/* MotionControlPredictor.start (starting: the histories before t = 0 hold this sample, z(0) = x_D(0)) and
 * .sample (the inputs at the grid point just reached) */
static void take_sample(MotionPredictor *p, const MotionSample *s, MotionOutput *out, int starting) {
    double row[7], x[6];
    reference_row(s, row);
    if (starting) history_fill(&p->reference, row);
    else history_push(&p->reference, row);
    measured_state(p, s, x);
    if (starting) sync_predictor_start(&p->core, x);
    else sync_predictor_sample(&p->core, x);
    p->last = *s;
    motion_predictor_output(p, out);
}

void motion_predictor_start(MotionPredictor *p, const MotionSample *s, MotionOutput *out) {
    take_sample(p, s, out, 1);
}

void motion_predictor_sample(MotionPredictor *p, const MotionSample *s, MotionOutput *out) {
    take_sample(p, s, out, 0);
}

int motion_predictor_prepare(MotionPredictor *p, double psi_dot, char *error, size_t size) {
    return sync_predictor_discretize(&p->core, psi_dot, error, size);
}

static double arcsin_clipped(double x) { return asin(py_min(1.0, py_max(-1.0, x))); } /* outer_loop._arcsin */

/* The applied u^psi through the OuterLoop's mapping (4.45) and back (Section 4.4.1), less R_psi^T a_d. */
static void feedback_control(const MotionPredictor *p, const double u[3], const double a_d[3], double u_fb[3]) {
    const double m = p->mass, g = p->g;
    const double f0 = u[0] - 0.0, f1 = u[1] - 0.0, f2 = u[2] - g; /* u - g n3 */
    double thrust = m * sqrt(0.0 + f0 * f0 + f1 * f1 + f2 * f2); /* (4.45a) */
    double phi = 0.0, theta = 0.0;
    if (thrust == 0.0) { /* free fall: no attitude is implied, keep level */
        thrust = 0.0;
    } else {
        phi = arcsin_clipped(m * u[1] / thrust);                  /* (4.45b) */
        theta = arcsin_clipped(-m * u[0] / (thrust * cos(phi)));  /* (4.45c) corrected: printed sign/cos are wrong */
    }
    /* u^psi = g n3 - (T/m) [c_phi s_theta, -s_phi, c_phi c_theta] (Section 4.4.1) */
    const double cf = cos(phi), k = thrust / m;
    const double realised[3] = {g * 0.0 - k * (cf * sin(theta)), g * 0.0 - k * -sin(phi),
                                g * 1.0 - k * (cf * cos(theta))};
    double rt[3][3], ra[3];
    yaw_rotation(p->last.psi, NULL, rt);
    matvec(3, 3, &rt[0][0], 3, a_d, ra);
    for (int i = 0; i < 3; i++) u_fb[i] = realised[i] - ra[i];
}

void motion_predictor_advance(MotionPredictor *p, double psi_dot, const double u[3], const double a_d[3]) {
    double u_fb[3] = {0.0, 0.0, 0.0};
    if (p->core.control_source == SOURCE_APPLIED) feedback_control(p, u, a_d, u_fb);
    sync_predictor_advance(&p->core, psi_dot, u_fb);
}
