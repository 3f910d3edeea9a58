/* The shipped Section 3.4 hover (scenarios/chapter3/section_3_4_hover.yaml) as one plain C loop: the physical
 * limit of this machine for this model, which the co-simulation is measured against (issue 21, "How it is
 * shown"). No FMI, no master, no allocation in the loop: the equations at their rates, and nothing else.
 *
 *   ref:    hover at p_d = [0, 0, -1.2] m, psi_d = 17 deg (constant: v_d = a_d = 0, psi_d' = psi_d'' = 0)
 *   outer:  body-frame nested saturation (3.6) with the smooth saturation (3.18) and the mapping (3.10),
 *           Table 3.3 levels (fmus/models/outer_loop.py, saturation.py)
 *   inner:  the Section 3.4 PD with feed-forward, k_eta = 4, k_omega = 1.2 (fmus/models/attitude_pid.py)
 *   plant:  Table 3.1 rigid body (2.2), (2.6), quaternion attitude, one RK4 step per 1 ms; rotor speeds from
 *           the inverse mixer (2.7) through the 30 ms first-order motor lag, the forces from the mean speeds
 *           over the step, the rotor-inertia torques tau_g and tau_r of Section 3.4 (fmus/models/quadrotor_plant.py,
 *           rotors.py, rigid_body.py)
 *   rates:  every component at the 1 ms base step, in the master's Gauss-Seidel order (the plant steps on the
 *           T and tau of t_k, then the outer and the inner loop compute those of t_{k+1} from its outputs at
 *           t_{k+1}); recorded every 10 ms.
 *
 * Every operation is the Python models' float path, in its order (CPython's float % and min/max included,
 * sin/cos/exp/atan2 from the same libm), so the trajectory is the co-simulation's; tests/test_plain_c_baseline.py
 * compiles this file with the project's compiler flags and checks it.
 *
 * Usage: plain_c_baseline [stop_time [repeats]]: prints one line per recorded row (time, then the 26 recorded
 * values in the scenario's record order, %.17g) on stdout, and "loop_seconds <best of repeats>" on stderr.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* --------------------------------------------------------------------------------- the scenario's parameters */
static const double H = 0.001;       /* base_step: every component's step */
static const int RECORD_EVERY = 10;  /* record interval 0.01 s */
/* plant, Table 3.1 */
static const double MASS = 1.6, G = 9.8, J1 = 0.03, J2 = 0.03, J3 = 0.05, ARM = 0.25, J_R = 0.0002;
static const double C_F = 8.5e-6, ALPHA = 0.016, TAU_M = 0.03, MAX_SUBSTEP = 0.001;
static const double P0[3] = {-1.0, -1.0, -0.8};
/* outer, Table 3.3 */
static const double K1 = 0.9, K2 = 0.8;
static const double M1 = 0.6094134981, L1 = 0.603319363119, M2 = 3.8163, L2 = 3.778137;
/* inner, Section 3.4 */
static const double K_ETA = 4.0, K_OMEGA = 1.2;
/* ref */
static const double P_D[3] = {0.0, 0.0, -1.2}, PSI_D = 0.29670597283903605;

#define N_RECORDED 26

/* Python's min(a, b) and max(a, b): the first argument unless the second is strictly smaller / greater. */
static double py_min(double a, double b) { return b < a ? b : a; }
static double py_max(double a, double b) { return b > a ? b : a; }

/* CPython's float % (float_rem): the result has the sign of the divisor. */
static double py_mod(double vx, double wx) {
    double mod = fmod(vx, wx);
    if (mod != 0.0) {
        if ((wx < 0) != (mod < 0)) mod += wx;
    } else {
        mod = copysign(0.0, wx);
    }
    return mod;
}

/* ------------------------------------------------------------------------------------ rotors (rotors.py) */
/* portable_linalg.solve(a, b) for the 4x4 mixer against the identity: Gaussian elimination with partial
 * pivoting (the first largest pivot), dividing by the pivot, then back substitution. */
static void inverse4(double a[4][4], double x[4][4]) {
    double b[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    for (int k = 0; k < 4; k++) {
        int pivot = k;
        for (int i = k + 1; i < 4; i++)
            if (fabs(a[i][k]) > fabs(a[pivot][k])) pivot = i;
        for (int j = 0; j < 4 && pivot != k; j++) {
            double t = a[k][j];
            a[k][j] = a[pivot][j];
            a[pivot][j] = t;
            t = b[k][j];
            b[k][j] = b[pivot][j];
            b[pivot][j] = t;
        }
        for (int i = k + 1; i < 4; i++) {
            const double factor = a[i][k] / a[k][k];
            if (factor != 0.0) {
                for (int j = k; j < 4; j++) a[i][j] = a[i][j] - factor * a[k][j];
                for (int j = 0; j < 4; j++) b[i][j] = b[i][j] - factor * b[k][j];
            }
        }
    }
    for (int i = 3; i >= 0; i--) {
        double acc[4];
        for (int j = 0; j < 4; j++) acc[j] = b[i][j];
        for (int p = i + 1; p < 4; p++)
            for (int j = 0; j < 4; j++) acc[j] = acc[j] - a[i][p] * x[p][j];
        for (int j = 0; j < 4; j++) x[i][j] = acc[j] / a[i][i];
    }
}

/* Rotors.speeds_for_floats: f = M^-1 [T, tau] (2.7), Omega_i = sqrt(f_i / c_f), negative thrusts clipped */
static void speeds_for(const double unmix[4][4], double thrust, const double tau[3], double out[4]) {
    for (int i = 0; i < 4; i++)
        out[i] = sqrt(py_max(unmix[i][0] * thrust + unmix[i][1] * tau[0] + unmix[i][2] * tau[1] +
                             unmix[i][3] * tau[2], 0.0) / C_F);
}

/* ------------------------------------------------------------------------------- rigid body (rigid_body.py) */
/* RigidBody.derivative with drag 0, no external force and no rate disturbance, J diagonal */
static void derivative(const double x[13], double thrust, const double torque[3], double gyro, double d[13]) {
    const double vx = x[3], vy = x[4], vz = x[5], q0 = x[6], q1 = x[7], q2 = x[8], q3 = x[9];
    const double wx = x[10], wy = x[11], wz = x[12];
    /* the third column of R (body to N), Section 2.1.2: where the thrust points (2.3) */
    const double r02 = 2 * (q1 * q3 + q0 * q2), r12 = 2 * (q2 * q3 - q0 * q1), r22 = 1 - 2 * (q1 * q1 + q2 * q2);
    const double fb3 = -thrust;                         /* (2.3) */
    const double ax = (r02 * fb3 + 0.0) / MASS;         /* (2.2b) m v_dot = m g n3 + R F^b + F_ext, F_ext = 0 */
    const double ay = (r12 * fb3 + 0.0) / MASS;
    const double az = G + (r22 * fb3 + 0.0) / MASS;
    double t1 = torque[0], t2 = torque[1];
    const double t3 = torque[2];
    if (gyro != 0.0) {
        /* tau_g^b = sum_i delta_i J_r Omega_i [theta_dot, -phi_dot, 0] (Section 2.1.2), Euler rates from (2.8) */
        const double r20 = 2 * (q1 * q3 - q0 * q2), r21 = 2 * (q2 * q3 + q0 * q1);
        const double phi = atan2(r21, r22), theta = -asin(py_max(-1.0, py_min(1.0, r20)));
        const double sp = sin(phi), cp = cos(phi), tt = tan(theta);
        t1 += gyro * (cp * wy - sp * wz);
        t2 -= gyro * (wx + sp * tt * wy + cp * tt * wz);
    }
    /* (2.6) J w_dot = -w x Jw + tau, J diagonal, J^-1 = diag(1 / J_i) (portable_linalg.inv of a diagonal) */
    const double hx = J1 * wx, hy = J2 * wy, hz = J3 * wz;
    const double i1 = 1.0 / J1, i2 = 1.0 / J2, i3 = 1.0 / J3;
    d[0] = vx, d[1] = vy, d[2] = vz, d[3] = ax, d[4] = ay, d[5] = az;
    /* quaternion kinematics q_dot = 1/2 q (x) [0, w], Section 2.1.2; (2.2a) p_dot = v */
    d[6] = 0.5 * (-q1 * wx - q2 * wy - q3 * wz);
    d[7] = 0.5 * (q0 * wx - q3 * wy + q2 * wz);
    d[8] = 0.5 * (q3 * wx + q0 * wy - q1 * wz);
    d[9] = 0.5 * (-q2 * wx + q1 * wy + q0 * wz);
    d[10] = i1 * (t1 - (wy * hz - wz * hy));
    d[11] = i2 * (t2 - (wz * hx - wx * hz));
    d[12] = i3 * (t3 - (wx * hy - wy * hx));
}

/* _rk4_step: one classical RK4 step of length dt, |q| kept at 1 */
static void rk4_step(double x[13], double thrust, const double torque[3], double gyro, double dt, double half,
                     double sixth) {
    double k1[13], k2[13], k3[13], k4[13], s[13];
    derivative(x, thrust, torque, gyro, k1);
    for (int i = 0; i < 13; i++) s[i] = x[i] + half * k1[i];
    derivative(s, thrust, torque, gyro, k2);
    for (int i = 0; i < 13; i++) s[i] = x[i] + half * k2[i];
    derivative(s, thrust, torque, gyro, k3);
    for (int i = 0; i < 13; i++) s[i] = x[i] + dt * k3[i];
    derivative(s, thrust, torque, gyro, k4);
    for (int i = 0; i < 13; i++) x[i] = x[i] + sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    const double norm = sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9]);
    x[6] = x[6] / norm, x[7] = x[7] / norm, x[8] = x[8] / norm, x[9] = x[9] / norm;
}

/* RigidBody.euler: ZYX Euler angles of R */
static void euler(const double x[13], double eta[3]) {
    const double q0 = x[6], q1 = x[7], q2 = x[8], q3 = x[9];
    const double r00 = 1 - 2 * (q2 * q2 + q3 * q3), r10 = 2 * (q1 * q2 + q0 * q3);
    const double r20 = 2 * (q1 * q3 - q0 * q2), r21 = 2 * (q2 * q3 + q0 * q1), r22 = 1 - 2 * (q1 * q1 + q2 * q2);
    eta[0] = atan2(r21, r22);
    eta[1] = -asin(py_max(-1.0, py_min(1.0, r20)));
    eta[2] = atan2(r10, r00);
}

/* ------------------------------------------------------------------------------------ outer loop (3.6), (3.10) */
/* smooth_saturation_float: (3.18) with beta = M - L */
static double smooth_saturation(double x, double l, double beta) {
    const double ax = fabs(x);
    if (ax <= l) return x;
    const double e = exp(-2.0 * (ax - l));
    const double gap = beta > 0.0 ? 2.0 * beta * beta * e / (1.0 + (2.0 * beta - 1.0) * e) : 0.0;
    return copysign(l + beta - gap, x);
}

static double arcsin_clipped(double x) { return asin(py_min(1.0, py_max(-1.0, x))); }

/* BodyFrameNestedSaturation.references: (T, phi_d, theta_d) from p, v, eta and the hover point */
static void outer_loop(const double p[3], const double v[3], const double eta[3], double *thrust, double *phi_d,
                       double *theta_d) {
    const double cf = cos(eta[0]), sf = sin(eta[0]), ct = cos(eta[1]), st = sin(eta[1]), cp = cos(eta[2]),
                 sp = sin(eta[2]);
    /* the columns of R = Rz(psi) Ry(theta) Rx(phi) (3.4): delta1 = R^T (p - p_d), delta2 = R^T v */
    const double r00 = ct * cp, r10 = ct * sp, r20 = -st;
    const double r01 = sf * st * cp - cf * sp, r11 = sf * st * sp + cf * cp, r21 = sf * ct;
    const double r02 = cf * st * cp + sf * sp, r12 = cf * st * sp - sf * cp, r22 = cf * ct;
    const double e0 = p[0] - P_D[0], e1 = p[1] - P_D[1], e2 = p[2] - P_D[2];
    const double d[3] = {r00 * e0 + r10 * e1 + r20 * e2, r01 * e0 + r11 * e1 + r21 * e2, r02 * e0 + r12 * e1 + r22 * e2};
    const double w[3] = {r00 * v[0] + r10 * v[1] + r20 * v[2], r01 * v[0] + r11 * v[1] + r21 * v[2],
                         r02 * v[0] + r12 * v[1] + r22 * v[2]};
    double u[3];
    for (int i = 0; i < 3; i++) {
        /* (3.6): u = -sigma2(k2 v + sigma1(k1 (k2 delta1 + v))), each sigma the smooth (3.18) */
        const double s1 = smooth_saturation(K1 * (K2 * d[i] + w[i]), L1, M1 - L1);
        const double s2 = smooth_saturation(K2 * w[i] + s1, L2, M2 - L2);
        u[i] = -s2;
    }
    const double theta = -arcsin_clipped(u[0] / G); /* (3.10a) */
    const double ctheta = cos(theta);
    const double phi = arcsin_clipped(u[1] / (G * ctheta)); /* (3.10b) */
    *thrust = MASS * (G * ctheta * cos(phi) - u[2]);        /* (3.10c) */
    *phi_d = phi;
    *theta_d = theta;
}

/* -------------------------------------------------------------------------------- inner loop, Section 3.4 */
/* AttitudePid.torque_floats, pd_feedforward with k_i = 0 and no limits: (3.15) with the feed-forward eta_ddot_d */
static void inner_loop(const double eta[3], const double omega[3], const double eta_d[3], double tau[3]) {
    const double pi = M_PI, two_pi = 2.0 * M_PI;
    double e[3], w[3];
    for (int i = 0; i < 3; i++) e[i] = py_mod(eta[i] - eta_d[i] + pi, two_pi) - pi; /* wrapped */
    const double sphi = sin(eta[0]), cphi = cos(eta[0]), ttheta = tan(eta[1]), ctheta = cos(eta[1]);
    const double wx = omega[0], wy = omega[1], wz = omega[2];
    /* e_omega = W w - eta_dot_d (2.8), eta_dot_d = [0, 0, psi_d'] = 0 */
    w[0] = wx + sphi * ttheta * wy + cphi * ttheta * wz - 0.0;
    w[1] = cphi * wy - sphi * wz - 0.0;
    w[2] = sphi / ctheta * wy + cphi / ctheta * wz - 0.0;
    for (int i = 0; i < 3; i++) {
        const double t = -K_ETA * e[i] - 0.0 * 0.0 - K_OMEGA * w[i] + 0.0;   /* (3.15), eta_ddot_d = 0 */
        tau[i] = py_min(py_max(t, -INFINITY), INFINITY);                      /* no torque limit */
    }
}

/* ------------------------------------------------------------------------------------------------- the loop */
typedef struct {
    double x[13];                 /* p, v, q, omega */
    double speeds[4];             /* rotor speeds */
    double thrust, tau[3];        /* the controllers' outputs of the current communication point */
} Flight;

/* What the scenario records, in its order: plant.p, v, eta, omega, ref.p_d, ref.psi_d, outer.T, phi_d, theta_d,
 * psi_d_out, phi_m, theta_m, T_max, inner.tau. */
static void record(const double x[13], const double eta[3], const double omega[3], double thrust, double phi_d,
                   double theta_d, const double bounds[3], const double tau[3], double *row) {
    int j = 0;
    for (int i = 0; i < 6; i++) row[j++] = x[i];
    for (int i = 0; i < 3; i++) row[j++] = eta[i];
    for (int i = 0; i < 3; i++) row[j++] = omega[i];
    for (int i = 0; i < 3; i++) row[j++] = P_D[i];
    row[j++] = PSI_D;
    row[j++] = thrust, row[j++] = phi_d, row[j++] = theta_d, row[j++] = PSI_D;
    for (int i = 0; i < 3; i++) row[j++] = bounds[i];
    for (int i = 0; i < 3; i++) row[j++] = tau[i];
}

/* Fly from t = 0 for n steps; rows[(k / RECORD_EVERY) * N_RECORDED ...] for every recorded step k. */
static void fly(long n, double *rows) {
    /* rotors: the mixer (2.7) and its inverse */
    const double a = ARM / sqrt(2.0);
    double mix[4][4] = {{1.0, 1.0, 1.0, 1.0}, {-a, a, a, -a}, {a, -a, a, -a}, {-ALPHA, -ALPHA, ALPHA, ALPHA}};
    double work[4][4], unmix[4][4];
    memcpy(work, mix, sizeof work);
    inverse4(work, unmix);
    /* the outer loop's bounds of its outer level M2 (BodyFrameNestedSaturation) */
    const double theta_m = arcsin_clipped(M2 / G);
    const double bounds[3] = {arcsin_clipped(M2 / (G * cos(theta_m))), theta_m, MASS * (G + M2)};
    /* RK4 sub-steps of the plant step */
    const long substeps = (long)py_max(1.0, ceil(H / MAX_SUBSTEP - 1e-9));
    const double dt = H / (double)substeps, half = 0.5 * dt, sixth = dt / 6.0;
    const double decay = exp(-H / TAU_M), ratio = TAU_M / H, rest = 1.0 - decay;

    Flight f;
    memset(&f, 0, sizeof f);
    /* hovering at p0, level: quaternion_from_euler(0, 0, 0), the rotors at hover speed */
    const double c0 = cos(0.0 / 2), s0 = sin(0.0 / 2);
    for (int i = 0; i < 3; i++) f.x[i] = P0[i];
    f.x[6] = c0 * c0 * c0 + s0 * s0 * s0, f.x[7] = s0 * c0 * c0 - c0 * s0 * s0;
    f.x[8] = c0 * s0 * c0 + s0 * c0 * s0, f.x[9] = c0 * c0 * s0 - s0 * s0 * c0;
    const double no_torque[3] = {0.0, 0.0, 0.0};
    speeds_for(unmix, MASS * G, no_torque, f.speeds);

    double eta[3], omega[3], phi_d, theta_d;
    for (long k = 0;; k++) {
        /* the plant's outputs at t_k (the wind's rate disturbance is 0: omega = omega + 0) */
        euler(f.x, eta);
        for (int i = 0; i < 3; i++) omega[i] = f.x[10 + i] + 0.0;
        /* the outer and the inner loop on them: T and tau of t_k */
        outer_loop(f.x, f.x + 3, eta, &f.thrust, &phi_d, &theta_d);
        const double eta_d[3] = {phi_d, theta_d, PSI_D};
        inner_loop(eta, omega, eta_d, f.tau);
        if (k % RECORD_EVERY == 0)
            record(f.x, eta, omega, f.thrust, phi_d, theta_d, bounds, f.tau, rows + (k / RECORD_EVERY) * N_RECORDED);
        if (k == n) break;
        /* the plant over [t_k, t_k+1] with T and tau held (QuadrotorPlantModel.step, Rotors.step_floats) */
        double command[4], mean[4], accel[4], forces[4];
        speeds_for(unmix, f.thrust, f.tau, command); /* inverse of (2.7) */
        for (int i = 0; i < 4; i++) {
            const double c = py_min(py_max(command[i], 0.0), INFINITY), b = f.speeds[i];
            const double e = c + (b - c) * decay;    /* exact first-order lag over the step */
            mean[i] = c + (b - c) * ratio * rest;    /* its mean over the step: what the forces see */
            accel[i] = (e - b) / H;                  /* the mean acceleration: tau_r */
            f.speeds[i] = e;
        }
        for (int i = 0; i < 4; i++) forces[i] = C_F * (mean[i] * mean[i]); /* f_i = c_f Omega_i^2 */
        double out[4];
        for (int r = 0; r < 4; r++)
            out[r] = mix[r][0] * forces[0] + mix[r][1] * forces[1] + mix[r][2] * forces[2] + mix[r][3] * forces[3];
        /* tau_r^b = sum_i delta_i J_r Omega_i_dot b3, and tau_g's momentum sum_i delta_i J_r Omega_i */
        const double torque[3] = {out[1] + 0.0, out[2] + 0.0, out[3] + J_R * (-accel[0] - accel[1] + accel[2] + accel[3])};
        const double gyro = J_R * (-mean[0] - mean[1] + mean[2] + mean[3]);
        for (long s = 0; s < substeps; s++) rk4_step(f.x, out[0], torque, gyro, dt, half, sixth);
    }
}

static double seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    const double stop_time = argc > 1 ? atof(argv[1]) : 20.0;
    const int repeats = argc > 2 ? atoi(argv[2]) : 1;
    if (!(stop_time > 0.0 && stop_time < 1e6) || repeats < 1) {
        fprintf(stderr, "usage: %s [stop_time (s, > 0) [repeats (>= 1)]]\n", argv[0]);
        return 2;
    }
    const long n = lround(stop_time / H);
    const long n_rows = n / RECORD_EVERY + 1;
    double *rows = malloc((size_t)n_rows * N_RECORDED * sizeof(double));
    if (!rows) {
        fprintf(stderr, "%s: cannot allocate %ld rows\n", argv[0], n_rows);
        return 1;
    }
    double best = INFINITY;
    for (int r = 0; r < repeats; r++) {
        const double start = seconds();
        fly(n, rows);
        const double wall = seconds() - start;
        best = wall < best ? wall : best;
    }
    for (long k = 0; k < n_rows; k++) {
        printf("%.17g", (double)(k * RECORD_EVERY) * H);
        for (int j = 0; j < N_RECORDED; j++) printf(" %.17g", rows[k * N_RECORDED + j]);
        putchar('\n');
    }
    fprintf(stderr, "loop_seconds %.9g\n", best);
    free(rows);
    return 0;
}
