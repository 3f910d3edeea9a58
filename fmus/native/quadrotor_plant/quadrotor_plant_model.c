/* The quadrotor plant of Section 2.1 in C: fmus/models/quadrotor_plant.py, rigid_body.py and rotors.py, and the
 * parameter checks of fmus/components/quadrotor_plant_fmu.py (see quadrotor_plant_model.h).
 *
 * Bit for bit with the Python model: every operation below is the one CPython performs on its floats, in its
 * order (left to right; Python's min/max, float % and math.atan2 included), the matrices are inverted by
 * portable_linalg.solve's elimination, and sin, cos, tan, asin, atan2, exp, sqrt come from the same libm. The
 * build compiles without -ffast-math and for x86-64 without FMA (no -march), so no product is fused into a sum:
 * each double operation is rounded once, as in CPython. The equation numbers are the thesis' (Section 2.1,
 * Section 3.4 for tau_g and tau_r).
 */
#include "quadrotor_plant_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qcs_python_text.h" /* Python's min, max, float % and repr */

const char *const QP_INPUT_MODE_NAMES[QP_N_INPUT_MODES] = {"thrust_torque", "rotor_speeds"};

void qp_default_parameters(QpParameters *p) {
    memset(p, 0, sizeof *p);
    p->mass = 1.6;
    p->J[0] = 0.03, p->J[1] = 0.03, p->J[2] = 0.05;
    p->g = 9.8;
    p->arm_length = 0.25;
    p->rotor_inertia = 0.0002;
    p->thrust_coefficient = 8.5e-6;
    p->torque_ratio = 0.016;
    strcpy(p->input_mode, "thrust_torque");
    p->ground_friction = 0.5;
    p->max_substep = 0.001;
}

/* ------------------------------------------------------------------------- Python's arithmetic */
/* math.atan2 of CPython: its own NaN, libm's atan2 otherwise (the other special cases agree with C99's). */
static double py_atan2(double y, double x) {
    if (isnan(x) || isnan(y)) return NAN;
    return atan2(y, x);
}

/* ------------------------------------------------------------------------- portable_linalg.solve */
/* x with a x = b for an n x n matrix a (n <= 4) and m right-hand sides b (n x m, row-major, overwritten by x):
 * Gaussian elimination with partial pivoting, the first largest pivot (numpy's argmax: a NaN counts as the
 * largest), each row operation elementwise, then back-substitution from the last row. 0 when a is singular. */
static int solve(int n, double a[4][4], int m, double b[4][4]) {
    for (int k = 0; k < n; k++) {
        int pivot = k;
        double best = fabs(a[k][k]);
        if (!isnan(best))
            for (int i = k + 1; i < n; i++) {
                const double candidate = fabs(a[i][k]);
                if (isnan(candidate) || candidate > best) {
                    pivot = i, best = candidate;
                    if (isnan(candidate)) break;
                }
            }
        if (a[pivot][k] == 0.0 || !isfinite(a[pivot][k])) return 0;
        if (pivot != k)
            for (int j = 0; j < 4; j++) {
                double t = a[k][j];
                a[k][j] = a[pivot][j], a[pivot][j] = t;
                t = b[k][j];
                b[k][j] = b[pivot][j], b[pivot][j] = t;
            }
        for (int i = k + 1; i < n; i++) {
            const double factor = a[i][k] / a[k][k];
            if (factor != 0.0) {
                for (int j = k; j < n; j++) a[i][j] = a[i][j] - factor * a[k][j];
                for (int j = 0; j < m; j++) b[i][j] = b[i][j] - factor * b[k][j];
            }
        }
    }
    double x[4][4];
    for (int i = n - 1; i >= 0; i--) {
        double acc[4];
        for (int j = 0; j < m; j++) acc[j] = b[i][j];
        for (int k = i + 1; k < n; k++)
            for (int j = 0; j < m; j++) acc[j] = acc[j] - a[i][k] * x[k][j];
        for (int j = 0; j < m; j++) x[i][j] = acc[j] / a[i][i];
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < m; j++) b[i][j] = x[i][j];
    return 1;
}

/* ------------------------------------------------------------------------- rigid body (rigid_body.py) */
/* quaternion_from_euler: the unit quaternion of R = Rz(psi) Ry(theta) Rx(phi); 0 when an angle is infinite
 * (math.cos refuses it: "math domain error"). */
static int quaternion_from_euler(double phi, double theta, double psi, double q[4]) {
    if (isinf(phi) || isinf(theta) || isinf(psi)) return 0;
    const double cr = cos(phi / 2), sr = sin(phi / 2);
    const double cp = cos(theta / 2), sp = sin(theta / 2);
    const double cy = cos(psi / 2), sy = sin(psi / 2);
    q[0] = cr * cp * cy + sr * sp * sy;
    q[1] = sr * cp * cy - cr * sp * sy;
    q[2] = cr * sp * cy + sr * cp * sy;
    q[3] = cr * cp * sy - sr * sp * cy;
    return 1;
}

/* RigidBody.euler: the ZYX angles (phi, theta, psi) from the entries of R (Section 2.1.2) that they need. */
static void euler(const double x[13], double eta[3]) {
    const double q0 = x[6], q1 = x[7], q2 = x[8], q3 = x[9];
    const double r00 = 1 - 2 * (q2 * q2 + q3 * q3), r10 = 2 * (q1 * q2 + q0 * q3);
    const double r20 = 2 * (q1 * q3 - q0 * q2), r21 = 2 * (q2 * q3 + q0 * q1), r22 = 1 - 2 * (q1 * q1 + q2 * q2);
    eta[0] = py_atan2(r21, r22);
    eta[1] = -asin(py_max(-1.0, py_min(1.0, r20)));
    eta[2] = py_atan2(r10, r00);
}

/* euler_rates: eta_dot = W(phi, theta) omega^b (2.8). */
static void euler_rates(double phi, double theta, const double w[3], double out[3]) {
    const double sphi = sin(phi), cphi = cos(phi), ttheta = tan(theta), ctheta = cos(theta);
    out[0] = w[0] + sphi * ttheta * w[1] + cphi * ttheta * w[2];
    out[1] = cphi * w[1] - sphi * w[2];
    out[2] = sphi / ctheta * w[1] + cphi / ctheta * w[2];
}

/* What RigidBody.derivative takes besides the state; rate_disturbance and air_velocity NULL when absent. */
typedef struct {
    double thrust, torque[3], force[3], gyro_momentum, drag;
    const double *rate_disturbance, *air_velocity;
} Forcing;

/* RigidBody.derivative (J diagonal: the only J the FMU builds): (2.2), (2.3), (2.6), the quaternion kinematics. */
static void derivative(const QpModel *b, const double x[13], const Forcing *f, double d[13]) {
    const double vx = x[3], vy = x[4], vz = x[5], q0 = x[6], q1 = x[7], q2 = x[8], q3 = x[9];
    double wx = x[10], wy = x[11], wz = x[12];
    /* R (body to N) from the quaternion, Section 2.1.2: its third column carries the thrust (2.3) */
    const double r02 = 2 * (q1 * q3 + q0 * q2), r12 = 2 * (q2 * q3 - q0 * q1), r22 = 1 - 2 * (q1 * q1 + q2 * q2);
    const double fb3 = -f->thrust; /* (2.3) */
    const double m = b->m;
    double ax, ay, az;
    if (f->drag != 0.0) {
        const double r00 = 1 - 2 * (q2 * q2 + q3 * q3), r01 = 2 * (q1 * q2 - q0 * q3);
        const double r10 = 2 * (q1 * q2 + q0 * q3), r11 = 1 - 2 * (q1 * q1 + q3 * q3);
        const double r20 = 2 * (q1 * q3 - q0 * q2), r21 = 2 * (q2 * q3 + q0 * q1);
        /* body drag F_drag^b = -[kappa v1^b, kappa v2^b, 0] on the velocity relative to the air (Section 2.1.1) */
        double ux = vx, uy = vy, uz = vz;
        if (f->air_velocity) ux = vx - f->air_velocity[0], uy = vy - f->air_velocity[1], uz = vz - f->air_velocity[2];
        const double fb1 = 0.0 - f->drag * (r00 * ux + r10 * uy + r20 * uz);
        const double fb2 = 0.0 - f->drag * (r01 * ux + r11 * uy + r21 * uz);
        /* (2.2b) m v_dot = m g n3 + R F^b, plus the external force in N */
        ax = (r00 * fb1 + r01 * fb2 + r02 * fb3 + f->force[0]) / m;
        ay = (r10 * fb1 + r11 * fb2 + r12 * fb3 + f->force[1]) / m;
        az = b->g + (r20 * fb1 + r21 * fb2 + r22 * fb3 + f->force[2]) / m;
    } else {
        /* (2.2b) with F^b = [0, 0, -T]: the same sums without their zero terms */
        ax = (r02 * fb3 + f->force[0]) / m;
        ay = (r12 * fb3 + f->force[1]) / m;
        az = b->g + (r22 * fb3 + f->force[2]) / m;
    }
    double t1 = f->torque[0], t2 = f->torque[1];
    const double t3 = f->torque[2];
    if (f->gyro_momentum != 0.0) {
        /* tau_g^b = sum_i delta_i J_r Omega_i [theta_dot, -phi_dot, 0] (Section 2.1.2), Euler rates from (2.8) */
        const double r20 = 2 * (q1 * q3 - q0 * q2), r21 = 2 * (q2 * q3 + q0 * q1);
        const double phi = py_atan2(r21, r22), theta = -asin(py_max(-1.0, py_min(1.0, r20)));
        const double sp = sin(phi), cp = cos(phi), tt = tan(theta);
        t1 += f->gyro_momentum * (cp * wy - sp * wz);
        t2 -= f->gyro_momentum * (wx + sp * tt * wy + cp * tt * wz);
    }
    /* (2.6) J w_dot = -w x Jw + tau with J diagonal (the thesis' J, Table 3.1) */
    const double hx = b->J[0] * wx, hy = b->J[1] * wy, hz = b->J[2] * wz;
    d[10] = b->J_inv[0] * (t1 - (wy * hz - wz * hy));
    d[11] = b->J_inv[1] * (t2 - (wz * hx - wx * hz));
    d[12] = b->J_inv[2] * (t3 - (wx * hy - wy * hx));
    if (f->rate_disturbance) {
        /* Section 3.4 adds wind turbulence "as a disturbance to the rotational rates": it turns the attitude */
        wx = wx + f->rate_disturbance[0], wy = wy + f->rate_disturbance[1], wz = wz + f->rate_disturbance[2];
    }
    /* quaternion kinematics q_dot = 1/2 q (x) [0, w], Section 2.1.2; (2.2a) p_dot = v */
    d[0] = vx, d[1] = vy, d[2] = vz, d[3] = ax, d[4] = ay, d[5] = az;
    d[6] = 0.5 * (-q1 * wx - q2 * wy - q3 * wz);
    d[7] = 0.5 * (q0 * wx - q3 * wy + q2 * wz);
    d[8] = 0.5 * (q3 * wx + q0 * wy - q1 * wz);
    d[9] = 0.5 * (-q2 * wx + q1 * wy + q0 * wz);
}

/* _rk4_step: one classical RK4 step of length dt, |q| kept at 1. */
static void rk4_step(const QpModel *b, double x[13], const Forcing *f, double dt, double half, double sixth) {
    double k1[13], k2[13], k3[13], k4[13], stage[13];
    derivative(b, x, f, k1);
    for (int i = 0; i < 13; i++) stage[i] = x[i] + half * k1[i];
    derivative(b, stage, f, k2);
    for (int i = 0; i < 13; i++) stage[i] = x[i] + half * k2[i];
    derivative(b, stage, f, k3);
    for (int i = 0; i < 13; i++) stage[i] = x[i] + dt * k3[i];
    derivative(b, stage, f, k4);
    for (int i = 0; i < 13; i++) x[i] = x[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    const double norm = sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]);
    x[6] = x[6] / norm, x[7] = x[7] / norm, x[8] = x[8] / norm, x[9] = x[9] / norm;
}

/* _touch_down: inelastic contact, on the ground, the downward velocity gone, level at the heading, omega 0. */
static void touch_down(double x[13], double ground_z) {
    const double q0 = x[6], q1 = x[7], q2 = x[8], q3 = x[9];
    const double psi = py_atan2(2 * (q1 * q2 + q0 * q3), 1 - 2 * (q2 * q2 + q3 * q3)); /* yaw of R (2.1.2) */
    x[2] = ground_z, x[5] = 0.0;
    x[6] = cos(0.5 * psi), x[7] = 0.0, x[8] = 0.0, x[9] = sin(0.5 * psi);
    x[10] = x[11] = x[12] = 0.0;
}

/* _on_the_ground: vertical and rotational motion held by the ground, the horizontal velocity changed by the
 * horizontal force (2.2b) and by Coulomb friction mu N (N / m = rates[5]), at most mu N dt, never reversed. */
static void on_the_ground(double x[13], const double rates[13], double dt, double ground_z, double friction) {
    const double vx = x[3], vy = x[4];
    const double wx = vx + dt * rates[3], wy = vy + dt * rates[4];
    const double brake = friction * rates[5] * dt;
    const double speed = sqrt(wx * wx + wy * wy);
    double ux, uy;
    if (speed <= brake) {
        ux = uy = 0.0;
    } else {
        const double keep = 1.0 - brake / speed;
        ux = wx * keep, uy = wy * keep;
    }
    x[0] = x[0] + 0.5 * dt * (vx + ux);
    x[1] = x[1] + 0.5 * dt * (vy + uy);
    x[2] = ground_z, x[3] = ux, x[4] = uy, x[5] = 0.0;
    x[10] = x[11] = x[12] = 0.0;
}

/* RigidBody._step_over_ground: in the air the RK4 step, ended on the ground if it ends below; on the ground the
 * contact step while the net vertical force without the ground points down (or is zero). */
static void step_over_ground(QpModel *b, double x[13], const Forcing *f, double dt, double half, double sixth) {
    if (b->contact) {
        double rates[13];
        derivative(b, x, f, rates);
        if (rates[5] >= 0.0) {
            on_the_ground(x, rates, dt, b->ground_z, b->ground_friction);
            return;
        }
        b->contact = 0; /* lift-off: the net force points up */
    }
    rk4_step(b, x, f, dt, half, sixth);
    if (x[2] > b->ground_z) {
        b->contact = 1;
        touch_down(x, b->ground_z);
    }
}

/* RigidBody.advance_floats: over h in equal RK4 sub-steps no longer than max_substep. */
static int advance(QpModel *b, double h, Forcing *f, char *message, size_t size) {
    if (f->rate_disturbance && f->rate_disturbance[0] == 0.0 && f->rate_disturbance[1] == 0.0 &&
        f->rate_disturbance[2] == 0.0)
        f->rate_disturbance = NULL;
    const double steps = ceil(h / b->max_substep - 1e-9); /* math.ceil: an int, or Python refuses */
    if (!isfinite(steps)) {
        snprintf(message, size, "cannot convert float %s to integer", isnan(steps) ? "NaN" : "infinity");
        return 0;
    }
    const double n = py_max(1.0, steps);
    const double dt = h / n, half = 0.5 * dt, sixth = dt / 6.0;
    for (double i = 0; i < n; i++) {
        if (b->has_ground)
            step_over_ground(b, b->x, f, dt, half, sixth);
        else
            rk4_step(b, b->x, f, dt, half, sixth);
    }
    return 1;
}

/* ------------------------------------------------------------------------- rotors (rotors.py) */
/* Rotors.speeds_for_floats: f = M^-1 [T, tau] (2.7), Omega_i = sqrt(f_i / c_f), negative thrusts clipped. */
static void speeds_for(const QpModel *r, double thrust, double t1, double t2, double t3, double out[4]) {
    for (int i = 0; i < 4; i++) {
        const double *u = r->unmix[i];
        out[i] = sqrt(py_max(u[0] * thrust + u[1] * t1 + u[2] * t2 + u[3] * t3, 0.0) / r->c_f);
    }
}

static double clip(const QpModel *r, double c) { return py_min(py_max(c, r->speed_min), r->speed_max); }

/* Rotors.step_floats: the speeds moved toward the limited command over h (exact first-order lag, or at once),
 * then T and tau from the mean speeds through (2.7) when `actuate`, tau_r^b and tau_g^b's momentum when
 * `torques` (Section 3.4, "Unmodelled dynamics"). */
static void rotors_step(QpModel *r, const double command[4], double h, double *thrust, double torque[3],
                        double *gyro) {
    double c[4], e[4], m[4], a[4];
    for (int i = 0; i < 4; i++) c[i] = clip(r, command[i]);
    const double *before = r->speeds;
    if (r->tau_m > 0.0) {
        const double decay = exp(-h / r->tau_m);
        const double ratio = r->tau_m / h;
        for (int i = 0; i < 4; i++) e[i] = c[i] + (before[i] - c[i]) * decay;
        /* the exact mean of the exponential approach over the step: what the forces see on average */
        const double rest = 1.0 - decay;
        for (int i = 0; i < 4; i++) m[i] = c[i] + (before[i] - c[i]) * ratio * rest;
    } else {
        for (int i = 0; i < 4; i++) e[i] = m[i] = c[i];
    }
    /* the mean acceleration over the step drives the reaction torque tau_r */
    for (int i = 0; i < 4; i++) a[i] = (e[i] - before[i]) / h;
    memcpy(r->speeds, e, sizeof e);
    memcpy(r->mean_speeds, m, sizeof m);
    memcpy(r->accelerations, a, sizeof a);
    if (r->rotors_actuate) {
        double f[4];
        for (int i = 0; i < 4; i++) f[i] = r->c_f * (m[i] * m[i]);
        double out[4];
        for (int i = 0; i < 4; i++) /* (2.7) */
            out[i] = r->mix[i][0] * f[0] + r->mix[i][1] * f[1] + r->mix[i][2] * f[2] + r->mix[i][3] * f[3];
        *thrust = out[0];
        torque[0] = out[1], torque[1] = out[2], torque[2] = out[3];
    }
    if (!r->rotor_torques) {
        *gyro = 0.0;
        return;
    }
    /* tau_r^b = sum_i delta_i J_r Omega_i_dot b3 and tau_g's momentum, delta = [-1, -1, 1, 1] */
    torque[0] = torque[0] + 0.0;
    torque[1] = torque[1] + 0.0;
    torque[2] = torque[2] + r->J_r * (-a[0] - a[1] + a[2] + a[3]);
    *gyro = r->J_r * (-m[0] - m[1] + m[2] + m[3]);
}

/* ------------------------------------------------------------------------- parameters */
/* fmus.shell._check_bounds of a parameter with min 0: 0 and the ParameterError's message when refused. */
static int check_bound(const char *name, double value, int exclusive, char *message, size_t size) {
    const char *requirement = NULL;
    if (isnan(value)) requirement = "must be a number";
    else if (exclusive && !(value > 0.0)) requirement = "must be > 0";
    else if (!(value >= 0.0)) requirement = "must be >= 0";
    if (!requirement) return 1;
    char text[64];
    py_format_value(value, text, sizeof text);
    snprintf(message, size, "parameter %s = %s: %s", name, text, requirement);
    return 0;
}

/* FmuShell.check_parameters: the declared bounds and allowed strings in declaration order. */
static int check_declared(const QpParameters *p, char *message, size_t size) {
    if (!check_bound("mass", p->mass, 1, message, size)) return 0;
    for (int i = 0; i < 3; i++) {
        char name[8];
        snprintf(name, sizeof name, "J[%d]", i + 1);
        if (!check_bound(name, p->J[i], 1, message, size)) return 0;
    }
    if (!check_bound("g", p->g, 0, message, size) || !check_bound("arm_length", p->arm_length, 1, message, size) ||
        !check_bound("rotor_inertia", p->rotor_inertia, 0, message, size) ||
        !check_bound("thrust_coefficient", p->thrust_coefficient, 1, message, size) ||
        !check_bound("torque_ratio", p->torque_ratio, 1, message, size))
        return 0;
    int known = 0;
    for (int k = 0; k < QP_N_INPUT_MODES; k++) known |= strcmp(p->input_mode, QP_INPUT_MODE_NAMES[k]) == 0;
    if (!known) {
        char text[2 * QP_MAX_MODE_LENGTH + 16];
        py_str_repr(p->input_mode, text, sizeof text);
        snprintf(message, size, "parameter input_mode = %s: allowed values are %s, %s", text, QP_INPUT_MODE_NAMES[0],
                 QP_INPUT_MODE_NAMES[1]);
        return 0;
    }
    return check_bound("drag_coefficient", p->drag_coefficient, 0, message, size) &&
           check_bound("motor_time_constant", p->motor_time_constant, 0, message, size) &&
           check_bound("rotor_speed_min", p->rotor_speed_min, 0, message, size) &&
           check_bound("rotor_speed_max", p->rotor_speed_max, 0, message, size) &&
           check_bound("ground_friction", p->ground_friction, 0, message, size) &&
           check_bound("max_substep", p->max_substep, 1, message, size);
}

/* RigidBody._start_over: none above the ground; on it, level and still (as a vehicle set down). */
static int start_over_ground(QpModel *b, char *message, size_t size) {
    const double *x = b->x;
    char z[40], ground[40];
    py_float_repr(x[2], z, sizeof z);
    py_float_repr(b->ground_z, ground, sizeof ground);
    if (x[2] > b->ground_z) {
        snprintf(message, size, "p0[3] = %s is below the ground (ground_z = %s; z points down): start on the "
                 "ground or above it", z, ground);
        return 0;
    }
    if (x[2] == b->ground_z && x[5] >= 0.0) { /* on the ground, not moving up */
        double eta[3];
        euler(x, eta);
        if (eta[0] != 0.0 || eta[1] != 0.0 || x[10] != 0.0 || x[11] != 0.0 || x[12] != 0.0 || x[5] != 0.0) {
            char phi[40], theta[40], w[3][40], vz[40];
            py_float_repr(eta[0], phi, sizeof phi);
            py_float_repr(eta[1], theta, sizeof theta);
            for (int i = 0; i < 3; i++) py_float_repr(x[10 + i], w[i], sizeof w[i]);
            py_float_repr(x[5], vz, sizeof vz);
            snprintf(message, size, "a vehicle that starts on the ground (p0[3] = ground_z = %s) starts level and "
                     "still: eta0[1], eta0[2], omega0 and v0[3] must be 0, got roll %s, pitch %s rad, omega0 "
                     "[%s, %s, %s], v0[3] %s", ground, phi, theta, w[0], w[1], w[2], vz);
            return 0;
        }
        b->contact = 1;
    }
    return 1;
}

int qp_rotor_torque_warning(const QpParameters *p, char *message, size_t size) {
    if (!(p->rotor_inertia_torques && p->motor_time_constant == 0 && strcmp(p->input_mode, "thrust_torque") == 0))
        return 0;
    /* Without motor dynamics the rotor speeds jump every step and tau_r = J_r sum delta dOmega/dt becomes a
     * momentum kick per step; with the Section 3.4 yaw gains that kick alone destabilises the loop. */
    snprintf(message, size, "rotor_inertia_torques without a motor model (motor_time_constant = 0): tau_r is an "
             "impulse per communication step; set motor_time_constant (e.g. 0.03 s)");
    return 1;
}

int qp_initialize(QpModel *model, const QpParameters *p, char *message, size_t size) {
    if (!check_declared(p, message, size)) return 0;
    if (0.0 < p->rotor_speed_max && p->rotor_speed_max <= p->rotor_speed_min) {
        char value[64], minimum[40];
        py_format_value(p->rotor_speed_max, value, sizeof value);
        py_float_repr(p->rotor_speed_min, minimum, sizeof minimum);
        snprintf(message, size, "parameter rotor_speed_max = %s: must be > rotor_speed_min = %s (or 0: no limit)",
                 value, minimum);
        return 0;
    }
    QpModel b;
    memset(&b, 0, sizeof b);
    /* Ground */
    b.has_ground = p->ground_contact != 0;
    if (b.has_ground) {
        char text[40];
        if (!isfinite(p->ground_z)) {
            py_float_repr(p->ground_z, text, sizeof text);
            snprintf(message, size, "ground_z must be a finite height in N [m], got %s", text);
            return 0;
        }
        if (!(p->ground_friction >= 0 && isfinite(p->ground_friction))) {
            py_float_repr(p->ground_friction, text, sizeof text);
            snprintf(message, size, "ground_friction must be a finite coefficient >= 0, got %s", text);
            return 0;
        }
        b.ground_z = p->ground_z, b.ground_friction = p->ground_friction;
    }
    /* RigidBody: J diagonal, J^-1 by portable_linalg.inv (for a diagonal J its entries are 1 / J_i, and it is
     * singular when a J_i is infinite) */
    b.m = p->mass;
    for (int i = 0; i < 3; i++) {
        if (!isfinite(p->J[i])) {
            snprintf(message, size, "singular matrix");
            return 0;
        }
        b.J[i] = p->J[i];
        b.J_inv[i] = 1.0 / p->J[i];
    }
    b.g = p->g;
    b.max_substep = p->max_substep;
    for (int i = 0; i < 3; i++) {
        b.x[i] = p->p0[i];
        b.x[3 + i] = p->v0[i];
        b.x[10 + i] = p->omega0[i];
    }
    if (!quaternion_from_euler(p->eta0[0], p->eta0[1], p->eta0[2], b.x + 6)) {
        snprintf(message, size, "math domain error");
        return 0;
    }
    if (b.has_ground && !start_over_ground(&b, message, size)) return 0;
    /* Rotors */
    const double speed_max = p->rotor_speed_max > 0 ? p->rotor_speed_max : INFINITY;
    if (p->motor_time_constant < 0 || p->rotor_speed_min < 0 || speed_max <= p->rotor_speed_min) {
        char tau[40], lo[40], hi[40];
        py_float_repr(p->motor_time_constant, tau, sizeof tau);
        py_float_repr(p->rotor_speed_min, lo, sizeof lo);
        py_float_repr(speed_max, hi, sizeof hi);
        snprintf(message, size, "need motor_time_constant >= 0 and 0 <= rotor_speed_min < rotor_speed_max, got %s, "
                 "%s, %s", tau, lo, hi);
        return 0;
    }
    b.c_f = p->thrust_coefficient;
    /* mixer_matrix: [T, tau1, tau2, tau3] = M f, (2.7) with alpha_i = alpha for every rotor */
    const double a = p->arm_length / sqrt(2.0), alpha = p->torque_ratio;
    const double mix[4][4] = {{1.0, 1.0, 1.0, 1.0}, {-a, a, a, -a}, {a, -a, a, -a}, {-alpha, -alpha, alpha, alpha}};
    double lu[4][4];
    memcpy(b.mix, mix, sizeof mix);
    memcpy(lu, mix, sizeof mix);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) b.unmix[i][j] = i == j ? 1.0 : 0.0;
    if (!solve(4, lu, 4, b.unmix)) {
        snprintf(message, size, "singular matrix");
        return 0;
    }
    b.J_r = p->rotor_inertia;
    b.tau_m = p->motor_time_constant;
    b.speed_min = p->rotor_speed_min, b.speed_max = speed_max;
    /* QuadrotorPlantModel */
    b.input_mode = strcmp(p->input_mode, "rotor_speeds") == 0 ? QP_ROTOR_SPEEDS : QP_THRUST_TORQUE;
    if (p->ideal_attitude && b.has_ground) {
        snprintf(message, size, "ground_contact needs ideal_attitude = false: the ideal attitude is the command, "
                 "the ground could not level it");
        return 0;
    }
    b.rotor_torques = p->rotor_inertia_torques != 0;
    b.drag = p->drag_coefficient;
    b.ideal_attitude = p->ideal_attitude != 0;
    const int motor_model = p->motor_time_constant > 0 || p->rotor_speed_max > 0 || p->rotor_speed_min > 0;
    /* Rotor speeds are simulated when something depends on them; they produce the forces when driven by speeds
     * or through a motor model, else the commanded T and tau act exactly (Section 3.4 adds tau_g and tau_r). */
    b.uses_rotors = (b.input_mode == QP_ROTOR_SPEEDS || b.rotor_torques || motor_model) && !b.ideal_attitude;
    b.rotors_actuate = (b.input_mode == QP_ROTOR_SPEEDS || motor_model) && !b.ideal_attitude;
    b.first_step = 1;
    if (b.uses_rotors) {
        /* the vehicle starts hovering, its rotors at hover speed; set down on the ground, with them stopped */
        if (b.contact)
            for (int i = 0; i < 4; i++) b.speeds[i] = clip(&b, 0.0);
        else
            speeds_for(&b, b.m * b.g, 0.0, 0.0, 0.0, b.speeds);
        memcpy(b.mean_speeds, b.speeds, sizeof b.speeds);
    }
    QpOutputs out; /* the outputs must be computable (the ideal attitude's W of (2.8)) */
    if (!qp_outputs(&b, &out, message, size)) return 0;
    *model = b;
    return 1;
}

/* ------------------------------------------------------------------------- the plant (quadrotor_plant.py) */
int qp_step(QpModel *model, double h, const QpInputs *in, char *message, size_t size) {
    memcpy(model->rate_disturbance, in->wind_rate, sizeof model->rate_disturbance);
    Forcing f = {.thrust = in->T, .drag = model->drag, .air_velocity = in->wind_velocity};
    memcpy(f.force, in->force, sizeof f.force);
    if (model->ideal_attitude) {
        /* The attitude follows the command exactly and at once; the Euler rates are those of the held command. */
        double previous[3], q[4];
        euler(model->x, previous);
        if (!quaternion_from_euler(in->eta_cmd[0], in->eta_cmd[1], in->eta_cmd[2], q)) {
            snprintf(message, size, "math domain error (eta_cmd is infinite)");
            return 0;
        }
        if (h == 0.0) {
            snprintf(message, size, "float division by zero");
            return 0;
        }
        memcpy(model->x + 6, q, sizeof q);
        model->x[10] = model->x[11] = model->x[12] = 0.0;
        const double two_pi = 2.0 * M_PI;
        for (int i = 0; i < 3; i++)
            model->eta_dot_ideal[i] = py_mod((in->eta_cmd[i] - previous[i]) + M_PI, two_pi) - M_PI;
        for (int i = 0; i < 3; i++) model->eta_dot_ideal[i] = model->eta_dot_ideal[i] / h;
        return advance(model, h, &f, message, size);
    }
    memcpy(f.torque, in->tau, sizeof f.torque);
    f.rate_disturbance = model->rate_disturbance;
    if (model->uses_rotors) {
        if (h == 0.0) {
            snprintf(message, size, "float division by zero");
            return 0;
        }
        double command[4];
        if (model->input_mode == QP_ROTOR_SPEEDS)
            memcpy(command, in->rotor_speed_cmd, sizeof command);
        else
            speeds_for(model, in->T, in->tau[0], in->tau[1], in->tau[2], command); /* inverse of (2.7) */
        if (model->first_step && model->tau_m == 0.0)
            /* the rotors were spinning for the first command already: no start-up impulse in tau_r */
            for (int i = 0; i < 4; i++) model->speeds[i] = clip(model, command[i]);
        model->first_step = 0;
        /* the forces see the mean speed over the step (exact without lag, O(h^2) with it) */
        rotors_step(model, command, h, &f.thrust, f.torque, &f.gyro_momentum);
    }
    return advance(model, h, &f, message, size);
}

int qp_outputs(const QpModel *model, QpOutputs *out, char *message, size_t size) {
    const double *x = model->x;
    double eta[3];
    euler(x, eta);
    memcpy(out->p, x, sizeof out->p);
    memcpy(out->v, x + 3, sizeof out->v);
    memcpy(out->eta, eta, sizeof eta);
    if (model->ideal_attitude) {
        /* omega^b = W^-1 eta_dot (2.8) with the Euler rates of the held command, by portable_linalg.solve */
        const double sphi = sin(eta[0]), cphi = cos(eta[0]), ttheta = tan(eta[1]), ctheta = cos(eta[1]);
        double w[4][4] = {{1.0, sphi * ttheta, cphi * ttheta}, {0.0, cphi, -sphi}, {0.0, sphi / ctheta, cphi / ctheta}};
        double rates[4][4] = {{model->eta_dot_ideal[0]}, {model->eta_dot_ideal[1]}, {model->eta_dot_ideal[2]}};
        if (!solve(3, w, 1, rates)) {
            snprintf(message, size, "singular matrix");
            return 0;
        }
        for (int i = 0; i < 3; i++) out->omega[i] = rates[i][0];
        memcpy(out->eta_dot, model->eta_dot_ideal, sizeof out->eta_dot);
    } else if (model->contact) { /* held by the ground: nothing turns it */
        memcpy(out->omega, x + 10, sizeof out->omega);
        out->eta_dot[0] = out->eta_dot[1] = out->eta_dot[2] = 0.0;
    } else {
        const double *d = model->rate_disturbance;
        for (int i = 0; i < 3; i++) out->omega[i] = x[10 + i] + d[i];
        euler_rates(eta[0], eta[1], out->omega, out->eta_dot); /* (2.8) */
    }
    if (model->uses_rotors)
        memcpy(out->rotor_speed, model->speeds, sizeof out->rotor_speed);
    else
        memset(out->rotor_speed, 0, sizeof out->rotor_speed);
    out->landed = model->contact && x[3] == 0.0 && x[4] == 0.0;
    return 1;
}
