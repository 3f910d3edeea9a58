/* The outer-loop controllers of fmus/models/outer_loop.py (its float paths: references, nested_floats,
 * rotation_zoh_apply, thrust_attitude_*) and saturation.py (Saturation.apply3, smooth_saturation_float), with the
 * same checks and messages. Every operation is the Python model's, in its order, on IEEE doubles rounded once
 * each (no -ffast-math, no FMA contraction); sin, cos, asin, atan, exp, sqrt and pow come from the same libm as
 * Python's math module, so the outputs are bit-identical. Two places do not share Python's code: the three-
 * argument math.hypot of the N^psi thrust bound (here squares exact by fma, a double-double sum and one
 * correction: correctly rounded as CPython's is, but for rare hard cases) and numpy's eigvalsh in the (3.12)
 * design warning (Jacobi rotations here: the same value to rounding). */
#include "outer_loop_model.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qcs_python_text.h"

const char *const OUTER_LOOP_CONTROLLER_NAMES[] = {"body_nested", "body_nested_integral", "body_tracking",
                                                   "npsi_nested", "npsi_linear", NULL};
const char *const OUTER_LOOP_SATURATION_NAMES[] = {"smooth", "hard", NULL};

/* sqrt(sys.float_info.max) / 4: the largest M - L for which 2 (M - L)^2 in (3.18) stays finite */
#define MAX_LEVEL_GAP (1.3407807929942596e154 / 4)

/* ------------------------------------------------------------------------- helpers */
static double arcsin_clipped(double x) { return asin(py_min(1.0, py_max(-1.0, x))); } /* outer_loop._arcsin */

/* sqrt(a^2 + b^2 + c^2) as math.hypot(a, b, c) gives it: correctly rounded (the squares exact, summed in double-
 * double, after a power-of-two scaling that loses nothing, then one differential correction). */
static double hypot3(double a, double b, double c) {
    a = fabs(a), b = fabs(b), c = fabs(c);
    if (isinf(a) || isinf(b) || isinf(c)) return INFINITY;
    if (isnan(a) || isnan(b) || isnan(c)) return NAN;
    const double largest = py_max(a, py_max(b, c));
    if (largest == 0.0) return 0.0;
    int exponent;
    frexp(largest, &exponent);
    if (exponent < -1000) return DBL_MIN * hypot3(a / DBL_MIN, b / DBL_MIN, c / DBL_MIN);
    const double scale = ldexp(1.0, -exponent);
    const double x[3] = {a * scale, b * scale, c * scale};
    double hi = 0.0, lo = 0.0; /* the sum of squares as hi + lo */
    for (int i = 0; i < 3; i++) {
        const double square = x[i] * x[i], square_error = fma(x[i], x[i], -square);
        const double sum = hi + square, sum_error = fabs(hi) >= fabs(square) ? (hi - sum) + square : (square - sum) + hi;
        hi = sum;
        lo += square_error + sum_error;
    }
    double h = sqrt(hi + lo);
    const double hh = h * h, hh_error = fma(h, h, -hh);
    const double residual = ((hi - hh) - hh_error) + lo; /* (hi + lo) - h^2, to double precision */
    h += residual / (2.0 * h);
    return h / scale;
}

/* ------------------------------------------------------------------------- checks */
static void levels_text(const double x[3], char *out, size_t size) { py_numpy_str(x, 3, out, size); }

/* outer_loop._per_axis: a level or gain must be finite */
static int finite3(const char *name, const double x[3], char *error, size_t size) {
    if (isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2])) return 1;
    char text[128];
    levels_text(x, text, sizeof text);
    snprintf(error, size, "%s must be finite, got %s", name, text);
    return 0;
}

/* saturation.check_levels */
static int check_levels(const double L[3], const double M[3], int smooth, char *error, size_t size) {
    char lt[128], mt[128];
    levels_text(L, lt, sizeof lt);
    levels_text(M, mt, sizeof mt);
    if (!(L[0] > 0.0 && L[1] > 0.0 && L[2] > 0.0)) {
        snprintf(error, size, "saturation linear bounds L must be positive, got L = %s", lt);
        return 0;
    }
    if (L[0] > M[0] || L[1] > M[1] || L[2] > M[2]) {
        snprintf(error, size, "saturation needs L <= M componentwise, got L = %s, M = %s%s", lt, mt,
                 smooth ? " (L == M means a hard corner)" : "");
        return 0;
    }
    double widest = M[0] - L[0];
    for (int j = 1; j < 3; j++) widest = fmax(widest, M[j] - L[j]);
    if (widest > MAX_LEVEL_GAP) {
        char text[64];
        snprintf(text, sizeof text, "%g", widest);
        snprintf(error, size, "saturation levels too far apart: M - L = %s exceeds %.3g, beyond which (3.18) "
                 "overflows doubles", text, MAX_LEVEL_GAP);
        return 0;
    }
    return 1;
}

/* _check_bounds_finite */
static int bounds_finite(const OuterLoopModel *m, char *error, size_t size) {
    const double bounds[3] = {m->theta_m, m->phi_m, m->T_max};
    static const char *const NAMES[3] = {"theta_m", "phi_m", "T_max"};
    char bad[160] = "";
    size_t used = 0;
    for (int i = 0; i < 3; i++)
        if (!isfinite(bounds[i])) {
            char value[40];
            py_float_repr(bounds[i], value, sizeof value);
            used += (size_t)snprintf(bad + used, sizeof bad - used, "%s%s = %s", used ? ", " : "", NAMES[i], value);
        }
    if (!used) return 1;
    const double *mo = m->M[m->levels - 1];
    char a[40], b[40], c[40];
    py_float_repr(mo[0], a, sizeof a), py_float_repr(mo[1], b, sizeof b), py_float_repr(mo[2], c, sizeof c);
    snprintf(error, size, "the outer saturation levels M = [%s, %s, %s] are too large: the bounds they imply are not "
             "finite (%s)", a, b, c, bad);
    return 0;
}

/* ------------------------------------------------------------------------- make_controller */
int outer_loop_build(OuterLoopModel *m, const OuterLoopParameters *q, char *error, size_t size) {
    memset(m, 0, sizeof *m);
    m->controller = q->controller, m->saturation = q->saturation;
    if (q->controller == NPSI_LINEAR) {
        if (q->integral) {
            snprintf(error, size, "integral = true is not available for npsi_linear (u = K x has no integrator)");
            return 0;
        }
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 6; j++)
                if (!isfinite(q->K[i][j])) {
                    snprintf(error, size, "K must be finite: K[%d,%d] = %s", i + 1, j + 1,
                             isnan(q->K[i][j]) ? "nan" : q->K[i][j] > 0 ? "inf" : "-inf");
                    return 0;
                }
        if (!(q->mass > 0.0) || !(q->g > 0.0)) {
            char a[40], b[40];
            py_float_repr(q->mass, a, sizeof a), py_float_repr(q->g, b, sizeof b);
            snprintf(error, size, "mass and g must be positive, got mass = %s, g = %s", a, b);
            return 0;
        }
        memcpy(m->K, q->K, sizeof m->K);
        m->npsi = 1;
        m->mass = q->mass, m->g = q->g;
        m->theta_m = m->phi_m = M_PI / 2; /* only the range of arcsin */
        m->T_max = INFINITY;
        return 1;
    }
    if (q->controller == BODY_NESTED && q->integral) {
        snprintf(error, size, "integral = true with body_nested: use controller = body_nested_integral");
        return 0;
    }
    const int n = q->integral || q->controller == BODY_NESTED_INTEGRAL ? 3 : 2;
    m->levels = n;
    m->tracking = q->controller == BODY_TRACKING;
    m->npsi = q->controller == NPSI_NESTED;
    char name[16];
    for (int i = 0; i < n; i++) {
        snprintf(name, sizeof name, "k%d", i + 1);
        if (!finite3(name, q->k[i], error, size)) return 0;
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < 3; j++)
            if (!(q->k[i][j] > 0.0)) {
                char text[3][128];
                for (int r = 0; r < n; r++) {
                    char a[40], b[40], c[40];
                    py_float_repr(q->k[r][0], a, sizeof a), py_float_repr(q->k[r][1], b, sizeof b);
                    py_float_repr(q->k[r][2], c, sizeof c);
                    snprintf(text[r], sizeof text[r], "[%s, %s, %s]", a, b, c);
                }
                snprintf(error, size, "gains must be positive, got [%s, %s%s%s]", text[0], text[1], n == 3 ? ", " : "",
                         n == 3 ? text[2] : "");
                return 0;
            }
    memcpy(m->k, q->k, sizeof m->k);
    for (int i = 0; i < n; i++) {
        snprintf(name, sizeof name, "L%d", i + 1);
        if (!finite3(name, q->L[i], error, size)) return 0;
        snprintf(name, sizeof name, "M%d", i + 1);
        if (!finite3(name, q->M[i], error, size)) return 0;
        if (!check_levels(q->L[i], q->M[i], q->saturation == SATURATION_SMOOTH, error, size)) return 0;
        for (int j = 0; j < 3; j++) {
            m->L[i][j] = q->L[i][j], m->M[i][j] = q->M[i][j];
            m->beta[i][j] = q->M[i][j] - q->L[i][j];
        }
    }
    if (!(q->mass > 0.0) || !(q->g > 0.0)) {
        char a[40], b[40];
        py_float_repr(q->mass, a, sizeof a), py_float_repr(q->g, b, sizeof b);
        snprintf(error, size, "mass and g must be positive, got mass = %s, g = %s", a, b);
        return 0;
    }
    m->mass = q->mass, m->g = q->g;
    const double *mo = m->M[n - 1];
    if (m->npsi) { /* npsi_bounds: tan = M_j / (g - M_3), T <= m ||(M1, M2, g + M3)|| */
        if (mo[2] >= m->g) {
            m->theta_m = m->phi_m = M_PI / 2;
        } else {
            m->theta_m = atan(mo[0] / (m->g - mo[2]));
            m->phi_m = atan(mo[1] / (m->g - mo[2]));
        }
        m->T_max = m->mass * hypot3(mo[0], mo[1], m->g + mo[2]);
    } else { /* |u1| <= M_1 in (3.10a); |u2| <= M_2 and c_theta >= c_theta_m in (3.10b); c c <= 1 in (3.10c) */
        m->theta_m = arcsin_clipped(mo[0] / m->g);
        m->phi_m = arcsin_clipped(mo[1] / (m->g * cos(m->theta_m)));
        m->T_max = m->mass * (m->g + mo[2]);
    }
    return bounds_finite(m, error, size);
}

/* ------------------------------------------------------------------------- the laws */
/* Saturation.apply3 of level i: hard (clip at M) or smooth (3.18), written M - 2 beta^2 e / D */
static double saturate(const OuterLoopModel *m, int i, int j, double x) {
    const double L = m->L[i][j], M = m->M[i][j], beta = m->beta[i][j];
    if (m->saturation == SATURATION_HARD) return py_min(py_max(x, -M), M);
    const double ax = fabs(x);
    if (ax <= L) return x;
    const double e = exp(-2.0 * (ax - L));
    const double gap = beta > 0.0 ? 2.0 * beta * beta * e / (1.0 + (2.0 * beta - 1.0) * e) : 0.0; /* (3.18) */
    return copysign(L + beta - gap, x);
}

/* _NestedSaturation.nested_floats: u of (3.6) / (3.11) / (5.3) from the errors d (position) and v (velocity) */
static void nested(const OuterLoopModel *m, const double d[3], const double v[3], double u[3]) {
    const double(*k)[3] = m->k;
    double s[3];
    if (m->levels == 3) { /* Remark 3.3: y1 = k2 k3 xi + (k2 + k3) delta1 + v, y2 = k3 delta1 + v, y3 = v */
        for (int j = 0; j < 3; j++) {
            const double a = k[0][j], b = k[1][j], c = k[2][j];
            s[j] = saturate(m, 0, j, a * (b * c * m->xi[j] + (b + c) * d[j] + v[j]));
        }
        for (int j = 0; j < 3; j++) s[j] = saturate(m, 1, j, k[1][j] * (k[2][j] * d[j] + v[j]) + s[j]);
        for (int j = 0; j < 3; j++) s[j] = saturate(m, 2, j, k[2][j] * v[j] + s[j]);
    } else { /* y1 = k2 delta1 + v, y2 = v (Section 3.3.1) */
        for (int j = 0; j < 3; j++) s[j] = saturate(m, 0, j, k[0][j] * (k[1][j] * d[j] + v[j]));
        for (int j = 0; j < 3; j++) s[j] = saturate(m, 1, j, k[1][j] * v[j] + s[j]);
    }
    for (int j = 0; j < 3; j++) u[j] = -s[j]; /* (3.6), (3.11), (5.3) */
}

/* _body_errors: delta1 = R^T (p - p_d) (3.4), delta2 = R^T v, R = Rz(psi) Ry(theta) Rx(phi) */
static void body_errors(const OuterLoopModel *m, const OuterLoopInputs *x, double d1[3], double d2[3]) {
    const double phi = x->eta[0], theta = x->eta[1], psi = x->eta[2];
    const double cf = cos(phi), sf = sin(phi), ct = cos(theta), st = sin(theta), cp = cos(psi), sp = sin(psi);
    const double r00 = ct * cp, r10 = ct * sp, r20 = -st; /* columns of R = rows of R^T */
    const double r01 = sf * st * cp - cf * sp, r11 = sf * st * sp + cf * cp, r21 = sf * ct;
    const double r02 = cf * st * cp + sf * sp, r12 = cf * st * sp - sf * cp, r22 = cf * ct;
    double v[3];
    for (int j = 0; j < 3; j++) v[j] = m->tracking ? x->v[j] - x->v_d[j] : x->v[j]; /* (3.13) */
    const double e0 = x->p[0] - x->p_d[0], e1 = x->p[1] - x->p_d[1], e2 = x->p[2] - x->p_d[2];
    d1[0] = r00 * e0 + r10 * e1 + r20 * e2;
    d1[1] = r01 * e0 + r11 * e1 + r21 * e2;
    d1[2] = r02 * e0 + r12 * e1 + r22 * e2;
    d2[0] = r00 * v[0] + r10 * v[1] + r20 * v[2];
    d2[1] = r01 * v[0] + r11 * v[1] + r21 * v[2];
    d2[2] = r02 * v[0] + r12 * v[1] + r22 * v[2];
}

/* _npsi_errors: p^psi = R_psi^T (p - p_d), v^psi = R_psi^T (v - v_d), R_psi^T a_d (4.42), (5.1) */
static void npsi_errors(const OuterLoopInputs *x, double ep[3], double ev[3], double ra[3]) {
    const double c = cos(x->eta[2]), s = sin(x->eta[2]);
    const double e0 = x->p[0] - x->p_d[0], e1 = x->p[1] - x->p_d[1], e2 = x->p[2] - x->p_d[2];
    const double f0 = x->v[0] - x->v_d[0], f1 = x->v[1] - x->v_d[1], f2 = x->v[2] - x->v_d[2];
    const double *a = x->a_d;
    ep[0] = c * e0 + s * e1, ep[1] = c * e1 - s * e0, ep[2] = e2;
    ev[0] = c * f0 + s * f1, ev[1] = c * f1 - s * f0, ev[2] = f2;
    ra[0] = c * a[0] + s * a[1], ra[1] = c * a[1] - s * a[0], ra[2] = a[2];
}

void outer_loop_references(const OuterLoopModel *m, const OuterLoopInputs *x, double *thrust, double *phi,
                           double *theta, double u[3]) {
    if (!m->npsi) { /* thrust_attitude_body: (3.10), with g - a_d3 for tracking (3.14) */
        double d1[3], d2[3];
        body_errors(m, x, d1, d2);
        nested(m, d1, d2, u);
        const double g_eff = m->tracking ? m->g - x->a_d[2] : m->g;
        *theta = -arcsin_clipped(u[0] / g_eff);          /* (3.10a), (3.14a) */
        const double ct = cos(*theta);
        *phi = arcsin_clipped(u[1] / (g_eff * ct));      /* (3.10b), (3.14b) */
        *thrust = m->mass * (g_eff * ct * cos(*phi) - u[2]); /* (3.10c), (3.14c) */
        return;
    }
    double ep[3], ev[3], ra[3];
    npsi_errors(x, ep, ev, ra);
    if (m->levels) { /* the feedforward R_psi^T a_d makes the error dynamics exactly (5.2) */
        double un[3];
        nested(m, ep, ev, un);
        for (int j = 0; j < 3; j++) u[j] = un[j] + ra[j] + x->u_offset[j];
    } else { /* u = K x (4.43) + R_psi^T a_d + the (4.21) offset; sum() of CPython 3.11: 0 + each term, first to
              * last (3.12 compensates its float sums: a Python FMU built there would differ in the last bits) */
        const double e[6] = {ep[0], ep[1], ep[2], ev[0], ev[1], ev[2]};
        for (int i = 0; i < 3; i++) {
            double total = 0.0;
            for (int j = 0; j < 6; j++) total += m->K[i][j] * e[j];
            u[i] = total + ra[i] + x->u_offset[i];
        }
    }
    /* thrust_attitude_npsi_floats: (4.45a), (4.45b) and the corrected (4.45c) */
    const double f0 = u[0], f1 = u[1], f2 = u[2] - m->g;
    *thrust = m->mass * sqrt(f0 * f0 + f1 * f1 + f2 * f2); /* (4.45a) */
    if (*thrust == 0.0) { /* free fall: no attitude is implied, keep level */
        *thrust = *phi = *theta = 0.0;
        return;
    }
    *phi = arcsin_clipped(m->mass * u[1] / *thrust);                 /* (4.45b) */
    *theta = arcsin_clipped(-m->mass * u[0] / (*thrust * cos(*phi))); /* (4.45c) corrected: printed sign/cos wrong */
}

/* rotation_zoh_apply: xi(h) = E xi + G d for xi' = -sk(w) xi + d, w and d held over h, exactly (Rodrigues) */
static void rotation_zoh_apply(const double w[3], double h, double xi[3], const double d[3]) {
    const double a = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * h;
    double s_a, c_a, d_a;
    if (a < 1e-3) { /* series, so that small rates lose no digits to cancellation */
        const double a2 = a * a;
        s_a = 1 - a2 / 6 + a2 * a2 / 120;
        c_a = 0.5 - a2 / 24 + a2 * a2 / 720;
        d_a = 1.0 / 6 - a2 / 120 + a2 * a2 / 5040;
    } else {
        s_a = sin(a) / a;
        c_a = (1 - cos(a)) / (a * a);
        d_a = (a - sin(a)) / pow(a, 3.0);
    }
#define CROSS(out, y) \
    (out)[0] = w[1] * (y)[2] - w[2] * (y)[1], (out)[1] = w[2] * (y)[0] - w[0] * (y)[2], (out)[2] = w[0] * (y)[1] - w[1] * (y)[0]
    double x1[3], x2[3], g1[3], g2[3];
    CROSS(x1, xi);
    CROSS(x2, x1);
    CROSS(g1, d);
    CROSS(g2, g1);
#undef CROSS
    const double hs = h * s_a, hhc = h * h * c_a, hhhd = pow(h, 3.0) * d_a;
    for (int i = 0; i < 3; i++) xi[i] = xi[i] - hs * x1[i] + hhc * x2[i] + h * d[i] - hhc * g1[i] + hhhd * g2[i];
}

void outer_loop_step(OuterLoopModel *m, double h, const OuterLoopInputs *x) {
    if (m->levels != 3 || !(h > 0.0)) return;
    double w[3], d1[3], d2[3];
    if (m->npsi) { /* xi' = -psi_dot A0bar xi + p^psi (Section 5.4), psi_dot A0bar = sk(psi_dot n3) */
        double ra[3];
        w[0] = w[1] = 0.0, w[2] = x->psi_dot;
        npsi_errors(x, d1, d2, ra);
    } else { /* xi' = -sk(omega^b) xi + delta1 (Remark 3.3) */
        memcpy(w, x->omega, sizeof w);
        body_errors(m, x, d1, d2);
    }
    rotation_zoh_apply(w, h, m->xi, d1);
}

/* ------------------------------------------------------------------------- design conditions */
static double min3(const double x[3]) { return fmin(fmin(x[0], x[1]), x[2]); }
static double max3(const double x[3]) { return fmax(fmax(x[0], x[1]), x[2]); }
static double dot3(const double x[3]) { return 0.0 + x[0] * x[0] + x[1] * x[1] + x[2] * x[2]; } /* portable_linalg.dot */

/* _at_most: a non-strict condition met with equality must not fail on rounding */
static int at_most(double lhs, double rhs) { return lhs <= rhs + 1e-12 * py_max(1.0, fabs(rhs)); }

/* The smallest eigenvalue of a symmetric 3x3 matrix, by cyclic Jacobi rotations. */
static double min_eigenvalue(double a[3][3]) {
    for (int sweep = 0; sweep < 50; sweep++) {
        const double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
        if (off == 0.0) break;
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                if (a[p][q] == 0.0) continue;
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t = copysign(1.0, theta) / (fabs(theta) + sqrt(theta * theta + 1.0));
                const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 3; k++) { /* A <- J^T A J */
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq, a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; k++) {
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk, a[q][k] = s * apk + c * aqk;
                }
            }
    }
    return fmin(fmin(a[0][0], a[1][1]), a[2][2]);
}

typedef struct {
    char name[48];
    const char *statement;
    double lhs, rhs;
    int holds;
} Condition;

/* check_nested_conditions(M, L, gains) of the levels in use, as outer_loop.py computes them (a and b derived
 * from the levels, a in the middle of its interval); their str() for those that fail */
int outer_loop_failed_conditions(const OuterLoopModel *m, char messages[][160], int capacity) {
    const int n = m->levels;
    if (n < 2) return 0;
    Condition c[16];
    int count = 0;
    double ratios[2][3], b = -INFINITY, ratio_min = INFINITY;
    for (int i = 0; i + 1 < n; i++)
        for (int j = 0; j < 3; j++) {
            ratios[i][j] = m->M[i][j] / m->L[i + 1][j];
            b = fmax(b, ratios[i][j]), ratio_min = fmin(ratio_min, ratios[i][j]);
        }
    double a_hi = 1.0 - 2.0 * b, a_lo = -INFINITY;
    for (int i = 0; i + 1 < n; i++) {
        const double *li = m->L[i + 1];
        a_hi = py_min(a_hi, (min3(li) - b * max3(li)) / sqrt(dot3(li)) - b);
        const double mmax = max3(m->M[i]), lmin = min3(li);
        a_lo = i == 0 ? 2.0 * (mmax * mmax) / (b * (lmin * lmin)) : py_max(a_lo, 2.0 * (mmax * mmax) / (b * (lmin * lmin)));
    }
    const double a = a_lo < a_hi ? 0.5 * (a_lo + a_hi) : a_hi;
    const double b_bound = 1.0 / (1.0 + 3.0 * sqrt(3.0)); /* Theorem 3.1 with equal L_2j */
    int close = 1;
    for (int i = 0; i + 1 < n; i++)
        for (int j = 0; j < 3; j++) close &= fabs(ratios[i][j] - b) <= 0.0 + 1e-12 * fabs(b);
    c[count++] = (Condition){"b bound", "b < 1/(1 + 3 sqrt 3)", b, b_bound, b < b_bound};
    c[count++] = (Condition){"property 5", "M_i = b L_(i+1) for one b", ratio_min, b, close};
    for (int i = 0; i + 1 < n; i++) {
        char sfx[32] = "";
        if (i > 0) snprintf(sfx, sizeof sfx, "[%d,%d]", i + 1, i + 2);
        const double *lo = m->M[i], *li = m->L[i + 1];
        Condition c7 = {"", "2b + a <= 1", 2 * b + a, 1.0, at_most(2 * b + a, 1.0)};
        const double r8 = sqrt(py_max(a * b, 0.0) / 2) * min3(li);
        Condition c8 = {"", "max M_1j < sqrt(ab/2) min L_2j", max3(lo), r8, max3(lo) < r8};
        const double l9 = (a + b) * sqrt(dot3(li)), r9 = min3(li) - b * max3(li);
        Condition c9 = {"", "(a+b) sqrt(sum L_2j^2) <= min L_2j - b max L_2j", l9, r9, at_most(l9, r9)};
        snprintf(c7.name, sizeof c7.name, "(3.7)%s", sfx);
        snprintf(c8.name, sizeof c8.name, "(3.8)%s", sfx);
        snprintf(c9.name, sizeof c9.name, "(3.9)%s", sfx);
        c[count++] = c7, c[count++] = c8, c[count++] = c9;
    }
    double margin = INFINITY;
    int all_positive = 1;
    for (int j = 0; j < 3; j++) {
        const double x = m->k[1][j] - m->k[0][j] / 4;
        margin = fmin(margin, x);
        all_positive &= x > 0;
    }
    c[count++] = (Condition){"k2 > k1/4", "k2 > k1/4", margin, 0.0, all_positive};
    if (n == 3) {
        double eig = INFINITY;
        for (int j = 0; j < 3; j++) {
            const double k1 = m->k[0][j], k2 = m->k[1][j], k3 = m->k[2][j];
            double q[3][3] = {{k1, k1 / 2, k1 / 2}, {k1 / 2, k2, k2 / 2}, {k1 / 2, k2 / 2, k3}};
            eig = py_min(eig, min_eigenvalue(q));
        }
        c[count++] = (Condition){"(3.12)", "min eigenvalue > 0", eig, 0.0, eig > 0.0};
    }
    /* a quantity that overflowed to inf or nan proves nothing: every condition built on it fails */
    const int derived_finite = isfinite(b) && isfinite(a) && isfinite(a_lo) && isfinite(a_hi);
    int failed = 0;
    for (int i = 0; i < count; i++) {
        const int gain_condition = strcmp(c[i].name, "k2 > k1/4") == 0 || strcmp(c[i].name, "(3.12)") == 0;
        const int holds = c[i].holds && isfinite(c[i].lhs) && isfinite(c[i].rhs) && (derived_finite || gain_condition);
        if (holds || failed >= capacity) continue;
        char lhs[32], rhs[32]; /* Python's format(x, ".6g"): nan without a sign */
        snprintf(lhs, sizeof lhs, isnan(c[i].lhs) ? "nan" : "%.6g", c[i].lhs);
        snprintf(rhs, sizeof rhs, isnan(c[i].rhs) ? "nan" : "%.6g", c[i].rhs);
        if (snprintf(messages[failed], 160, "%s %s: %s vs %s -> FAILS", c[i].name, c[i].statement, lhs, rhs) >= 160)
            messages[failed][159] = '\0';
        failed++;
    }
    return failed;
}
