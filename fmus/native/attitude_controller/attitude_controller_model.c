/* AttitudePid's equations in C (fmus/models/attitude_pid.py), in the floating-point order of its floats path:
 *   e_eta   = wrap(eta - eta_d)                      (yaw wrapped; every axis, as the Python model does)
 *   e_omega = W(phi, theta) omega - eta_dot_d          (2.8), Section 3.3.2
 *   tau_bar = -k_p e_eta - k_i int(e_eta) - k_d e_omega + eta_ddot_d       (3.15), (4.41a)
 * then, by torque_mode: pd_feedforward (tau = tau_bar, Section 3.4), simplified (tau = J tau_bar, Section 3.5),
 * virtual_control (tau solved from tau_bar = W_dot w + W J^-1 (-w x Jw + tau), Section 3.3.2); torque limits
 * by clamping; anti-windup by conditional integration of the held step and the clamp +-integral_limit.
 *
 * Bitwise with the Python model where it computes on Python floats (pd_feedforward, simplified): every
 * operation below is the one CPython performs, in its order (its float % and min/max included), and sin,
 * cos, tan come from the same libm. virtual_control solves its 3x3 system there with portable_linalg's
 * elimination (dividing by the pivot, where this LU multiplies by its reciprocal): agreement to rounding.
 * x86-64 SSE2 arithmetic without -ffast-math and without FMA contraction (the build does not target FMA):
 * each double operation is rounded once, as in CPython.
 */
#include "attitude_controller_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qcs_python_text.h" /* Python's float %, min and max */

const char *const ATTITUDE_MODE_NAMES[ATTITUDE_N_MODES + 1] = {"virtual_control", "simplified", "pd_feedforward",
                                                               NULL};

static double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

static double wrap(double a, double b) {
    const double pi = M_PI, two_pi = 2.0 * M_PI;
    return py_mod(a - b + pi, two_pi) - pi;
}

void attitude_build(AttitudeModel *m, AttitudeMode mode, const double J[3], const double kp[3], const double ki[3],
                    const double kd[3], const double integral_limit[3], const double torque_limit[3]) {
    memset(m, 0, sizeof *m);
    m->mode = mode;
    for (int i = 0; i < 3; i++) {
        m->J[i] = J[i], m->kp[i] = kp[i], m->ki[i] = ki[i], m->kd[i] = kd[i];
        m->integral_limit[i] = integral_limit[i] > 0 ? integral_limit[i] : INFINITY; /* 0 = none */
        m->torque_limit[i] = torque_limit[i] > 0 ? torque_limit[i] : INFINITY;
    }
}

/* AttitudePid._errors_floats: e_eta = wrap(eta - eta_d), e_omega = W w - eta_dot_d (2.8), Section 3.3.2. */
static void errors(const AttitudeInputs *x, double e[3], double w[3]) {
    const double *eta = x->eta, *omega = x->omega, *eta_d = x->eta_d, *eta_d_dot = x->eta_d_dot;
    const double phi = eta[0], theta = eta[1], psi = eta[2];
    e[0] = wrap(phi, eta_d[0]);
    e[1] = wrap(theta, eta_d[1]);
    e[2] = wrap(psi, eta_d[2]);
    const double sphi = sin(phi), cphi = cos(phi), ttheta = tan(theta), ctheta = cos(theta);
    const double wx = omega[0], wy = omega[1], wz = omega[2];
    w[0] = wx + sphi * ttheta * wy + cphi * ttheta * wz - eta_d_dot[0]; /* (2.8) */
    w[1] = cphi * wy - sphi * wz - eta_d_dot[1];
    w[2] = sphi / ctheta * wy + cphi / ctheta * wz - eta_d_dot[2];
}

/* AttitudePid._torque_from_virtual: solve tau_bar + E3 eta_ddot_d = W_dot w + W J^-1 (-w x Jw + tau) for tau
 * (Section 3.3.2), with W and dW/dt from (2.8); W omega_dot = accel - W_dot w by LU with partial pivoting. */
static void torque_from_virtual(const AttitudeModel *m, const AttitudeInputs *in, const double accel[3],
                                double tau[3]) {
    const double *omega = in->omega;
    const double phi = in->eta[0], theta = in->eta[1];
    const double sp = sin(phi), cp = cos(phi), tt = tan(theta), ct = cos(theta);
    double W[3][3] = {{1.0, sp * tt, cp * tt}, {0.0, cp, -sp}, {0.0, sp / ct, cp / ct}}; /* (2.8) */
    double rates[3];
    for (int i = 0; i < 3; i++) rates[i] = W[i][0] * omega[0] + W[i][1] * omega[1] + W[i][2] * omega[2];
    const double phi_dot = rates[0], theta_dot = rates[1];
    const double sec2 = 1.0 / (ct * ct);
    const double W_dot[3][3] = {
        {0.0, cp * tt * phi_dot + sp * sec2 * theta_dot, -sp * tt * phi_dot + cp * sec2 * theta_dot},
        {0.0, -sp * phi_dot, -cp * phi_dot},
        {0.0, (cp * phi_dot + sp * tt * theta_dot) / ct, (-sp * phi_dot + cp * tt * theta_dot) / ct}};
    double b[3];
    for (int i = 0; i < 3; i++)
        b[i] = accel[i] - (W_dot[i][0] * omega[0] + W_dot[i][1] * omega[1] + W_dot[i][2] * omega[2]);
    /* LU with partial pivoting (LAPACK dgetf2's order: the first largest pivot, the column scaled by its
     * reciprocal, a rank-1 update), then the unit-lower and upper triangular solves */
    int perm[3] = {0, 1, 2};
    for (int k = 0; k < 3; k++) {
        int p = k;
        for (int i = k + 1; i < 3; i++)
            if (fabs(W[i][k]) > fabs(W[p][k])) p = i;
        if (p != k) {
            for (int j = 0; j < 3; j++) {
                const double t = W[k][j];
                W[k][j] = W[p][j];
                W[p][j] = t;
            }
            const int t = perm[k];
            perm[k] = perm[p];
            perm[p] = t;
        }
        if (W[k][k] != 0.0) {
            const double reciprocal = 1.0 / W[k][k];
            for (int i = k + 1; i < 3; i++) W[i][k] *= reciprocal;
        }
        for (int i = k + 1; i < 3; i++)
            for (int j = k + 1; j < 3; j++) W[i][j] -= W[i][k] * W[k][j];
    }
    double x[3] = {b[perm[0]], b[perm[1]], b[perm[2]]};
    for (int k = 0; k < 3; k++)
        for (int i = k + 1; i < 3; i++) x[i] -= x[k] * W[i][k];
    for (int k = 2; k >= 0; k--) {
        x[k] /= W[k][k];
        for (int i = 0; i < k; i++) x[i] -= x[k] * W[i][k];
    }
    /* tau = J omega_dot + w x J w, J = diag(J) as the 3x3 matrix numpy multiplies */
    const double *Jd = m->J;
    const double J[3][3] = {{Jd[0], 0.0, 0.0}, {0.0, Jd[1], 0.0}, {0.0, 0.0, Jd[2]}};
    double Jw[3], Jx[3];
    for (int i = 0; i < 3; i++) {
        Jw[i] = J[i][0] * omega[0] + J[i][1] * omega[1] + J[i][2] * omega[2];
        Jx[i] = J[i][0] * x[0] + J[i][1] * x[1] + J[i][2] * x[2];
    }
    tau[0] = Jx[0] + (omega[1] * Jw[2] - omega[2] * Jw[1]);
    tau[1] = Jx[1] + (omega[2] * Jw[0] - omega[0] * Jw[2]);
    tau[2] = Jx[2] + (omega[0] * Jw[1] - omega[1] * Jw[0]);
}

void attitude_torque(AttitudeModel *m, const AttitudeInputs *x, double out[3]) {
    const double *kp = m->kp, *ki = m->ki, *kd = m->kd, *f = x->eta_d_ddot;
    double e[3], w[3], tau[3];
    errors(x, e, w);
    const double *s = m->integral;
    for (int i = 0; i < 3; i++) tau[i] = -kp[i] * e[i] - ki[i] * s[i] - kd[i] * w[i] + f[i]; /* (3.15), (4.41a) */
    if (m->mode == ATTITUDE_VIRTUAL_CONTROL) {
        double accel[3];
        memcpy(accel, tau, sizeof accel);
        torque_from_virtual(m, x, accel, tau);
    } else if (m->mode == ATTITUDE_SIMPLIFIED) { /* tau^b ~ J tau_bar, J = diag(J) with its zeros multiplied */
        const double *Jd = m->J;
        const double J[3][3] = {{Jd[0], 0.0, 0.0}, {0.0, Jd[1], 0.0}, {0.0, 0.0, Jd[2]}};
        double t[3];
        for (int i = 0; i < 3; i++) t[i] = J[i][0] * tau[0] + J[i][1] * tau[1] + J[i][2] * tau[2];
        memcpy(tau, t, sizeof t);
    } /* else pd_feedforward: the Section 3.4 inner loop, gains in N m per rad and per rad/s */
    for (int i = 0; i < 3; i++) {
        const double l = m->torque_limit[i];
        const double limited = py_min(py_max(tau[i], -l), l);
        m->saturated[i] = sign_of(tau[i] - limited);
        out[i] = limited;
    }
}

/* with ki = 0 on every axis the integral does not enter (3.15) and stays 0, as in the Python model */
void attitude_advance(AttitudeModel *m, double h, const AttitudeInputs *x) {
    const double *eta = x->eta, *eta_d = x->eta_d, *ki = m->ki;
    if (ki[0] == 0.0 && ki[1] == 0.0 && ki[2] == 0.0) return;
    for (int i = 0; i < 3; i++) {
        const double lim = m->integral_limit[i];
        const double e = wrap(eta[i], eta_d[i]);
        /* integrating e grows -ki*integral in the direction -sign(e); skip where that pushes into a limit */
        if (m->saturated[i] == 0.0 || sign_of(-e) != m->saturated[i])
            m->integral[i] = py_min(py_max(m->integral[i] + h * e, -lim), lim);
        else
            m->integral[i] = py_min(py_max(m->integral[i], -lim), lim);
    }
}
