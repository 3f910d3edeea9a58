"""The Section 3.4 hover loop as one plain-float Python loop: the floor the co-simulation is measured against.

Same equations, rates and integrator as scenarios/chapter3/section_3_4_hover.yaml with
``rotor_inertia_torques: false, motor_time_constant: 0`` (then the commanded T and tau act on the rigid body
directly and the model is the textbook single loop): the rigid body (2.2), (2.6) with a quaternion attitude and
one RK4 step per 1 ms communication step, the body-frame nested saturation (3.6) with the smooth saturation (3.18)
and the mapping (3.10), the Section 3.4 PD inner loop with feed-forward, everything at 1 ms with the master's
Gauss-Seidel order (plant first, then the outer and inner loops on its end-of-step outputs). No numpy, no classes,
no project imports: `math` on floats, written out once, so that nothing but the arithmetic costs time.
tests/test_plain_float_baseline.py checks it against the co-simulation to 1e-9.

Run: python benchmarks/plain_float_baseline.py
"""
from __future__ import annotations

import math
import time

# Table 3.1 and Table 3.3 (b = 0.1613, see thesis-errata.md), as in the scenario file
MASS, G = 1.6, 9.8
J1, J2, J3 = 0.03, 0.03, 0.05
K1, K2 = 0.9, 0.8
M2, L2 = 3.8163, 3.778137
M1, L1 = 0.6094134981, 0.603319363119
K_ETA, K_OMEGA = 4.0, 1.2
P0 = (-1.0, -1.0, -0.8)
P_D = (0.0, 0.0, -1.2)
PSI_D = 0.29670597283903605  # 17 deg


def derivative(s, thrust, t1, t2, t3):
    """Rigid-body state derivative with thrust T along -b3 (2.3) and body torque tau, J diagonal."""
    _, _, _, vx, vy, vz, a0, a1, a2, a3, bx, by, bz = s
    # third column of R (body to N) from the quaternion, Section 2.1.2: where the thrust points
    r02 = 2 * (a1 * a3 + a0 * a2)
    r12 = 2 * (a2 * a3 - a0 * a1)
    r22 = 1 - 2 * (a1 * a1 + a2 * a2)
    fb3 = -thrust
    # (2.2b) m v_dot = m g n3 + R F^b
    ax = (r02 * fb3) / MASS
    ay = (r12 * fb3) / MASS
    az = G + (r22 * fb3) / MASS
    # (2.6) J w_dot = -w x Jw + tau
    hx, hy, hz = J1 * bx, J2 * by, J3 * bz
    c1, c2, c3 = t1 - (by * hz - bz * hy), t2 - (bz * hx - bx * hz), t3 - (bx * hy - by * hx)
    # quaternion kinematics q_dot = 1/2 q (x) [0, w]; (2.2a) p_dot = v
    return (vx, vy, vz, ax, ay, az,
            0.5 * (-a1 * bx - a2 * by - a3 * bz), 0.5 * (a0 * bx - a3 * by + a2 * bz),
            0.5 * (a3 * bx + a0 * by - a1 * bz), 0.5 * (-a2 * bx + a1 * by + a0 * bz),
            c1 / J1, c2 / J2, c3 / J3)


def section_3_4_hover_plain(stop_time: float = 20.0, h: float = 0.001, record_every: int = 10):
    """(times, positions [(p1, p2, p3), ...] every record_every steps from t = 0, wall time of the loop [s])."""
    exp, asin, cos, sin, atan2, sqrt, pi = math.exp, math.asin, math.cos, math.sin, math.atan2, math.sqrt, math.pi
    two_pi = 2.0 * pi
    half, sixth = 0.5 * h, h / 6.0
    beta1, beta2 = M1 - L1, M2 - L2
    pd1, pd2, pd3 = P_D
    # rigid-body state: p, v (N), unit quaternion q (body to N, scalar first), body rates w
    px, py, pz = P0
    vx = vy = vz = 0.0
    q0, q1, q2, q3 = 1.0, 0.0, 0.0, 0.0
    wx = wy = wz = 0.0
    n = int(round(stop_time / h))
    times, positions = [0.0], [(px, py, pz)]
    thrust = t1 = t2 = t3 = 0.0
    wall0 = time.perf_counter()
    for k in range(n + 1):
        if k > 0:
            # ---- plant: one RK4 step of (2.2), (2.6) with T and tau held
            x = (px, py, pz, vx, vy, vz, q0, q1, q2, q3, wx, wy, wz)
            d1 = derivative(x, thrust, t1, t2, t3)
            d2 = derivative(tuple(a + half * b for a, b in zip(x, d1)), thrust, t1, t2, t3)
            d3 = derivative(tuple(a + half * b for a, b in zip(x, d2)), thrust, t1, t2, t3)
            d4 = derivative(tuple(a + h * b for a, b in zip(x, d3)), thrust, t1, t2, t3)
            px, py, pz, vx, vy, vz, q0, q1, q2, q3, wx, wy, wz = (
                a + sixth * (b1 + 2.0 * b2 + 2.0 * b3 + b4) for a, b1, b2, b3, b4 in zip(x, d1, d2, d3, d4))
            norm = sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
            q0, q1, q2, q3 = q0 / norm, q1 / norm, q2 / norm, q3 / norm  # keep |q| = 1
            if k % record_every == 0:
                times.append(k * h)
                positions.append((px, py, pz))
        # ---- plant outputs: ZYX Euler angles of R, body rates, Euler rates (2.8)
        r00, r10 = 1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 + q0 * q3)
        r20, r21, r22 = 2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)
        theta = -asin(max(-1.0, min(1.0, r20)))
        phi, psi = atan2(r21, r22), atan2(r10, r00)
        # ---- outer loop: delta1 = R^T (p - p_d), delta2 = R^T v with R = Rz(psi) Ry(theta) Rx(phi) of the measured eta
        cf, sf, ct, st, cp, sp = cos(phi), sin(phi), cos(theta), sin(theta), cos(psi), sin(psi)
        e1, e2, e3 = px - pd1, py - pd2, pz - pd3
        c00, c01, c02 = ct * cp, ct * sp, -st
        c10, c11, c12 = sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct
        c20, c21, c22 = cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct
        delta1 = (c00 * e1 + c01 * e2 + c02 * e3, c10 * e1 + c11 * e2 + c12 * e3, c20 * e1 + c21 * e2 + c22 * e3)
        delta2 = (c00 * vx + c01 * vy + c02 * vz, c10 * vx + c11 * vy + c12 * vz, c20 * vx + c21 * vy + c22 * vz)
        u = []
        for dp, dv in zip(delta1, delta2):
            # (3.6): u = -sigma2(k2 v + sigma1(k1 (k2 delta1 + v))), each sigma the smooth (3.18)
            y = K1 * (K2 * dp + dv)
            ay_ = abs(y)
            if ay_ > L1:
                e = exp(-2.0 * (ay_ - L1))
                y = math.copysign(L1 + beta1 - 2.0 * beta1 * beta1 * e / (1.0 + (2.0 * beta1 - 1.0) * e), y)
            y = K2 * dv + y
            ay_ = abs(y)
            if ay_ > L2:
                e = exp(-2.0 * (ay_ - L2))
                y = math.copysign(L2 + beta2 - 2.0 * beta2 * beta2 * e / (1.0 + (2.0 * beta2 - 1.0) * e), y)
            u.append(-y)
        # (3.10): theta_d, phi_d, T from u
        theta_d = -asin(min(1.0, max(-1.0, u[0] / G)))
        ctd = cos(theta_d)
        phi_d = asin(min(1.0, max(-1.0, u[1] / (G * ctd))))
        thrust = MASS * (G * ctd * cos(phi_d) - u[2])
        # ---- inner loop, Section 3.4: tau = -k_eta (eta - eta_d) - k_omega (W w - eta_dot_d) + eta_ddot_d
        tt, ctheta = math.tan(theta), cos(theta)
        phi_dot = wx + sf * tt * wy + cf * tt * wz  # (2.8)
        theta_dot = cf * wy - sf * wz
        psi_dot = sf / ctheta * wy + cf / ctheta * wz
        e_psi = (psi - PSI_D + pi) % two_pi - pi  # yaw error wrapped
        e_phi = (phi - phi_d + pi) % two_pi - pi
        e_theta = (theta - theta_d + pi) % two_pi - pi
        t1 = -K_ETA * e_phi - K_OMEGA * phi_dot
        t2 = -K_ETA * e_theta - K_OMEGA * theta_dot
        t3 = -K_ETA * e_psi - K_OMEGA * psi_dot
    wall = time.perf_counter() - wall0
    return times, positions, wall


if __name__ == "__main__":
    times, positions, wall = section_3_4_hover_plain()
    err = math.dist(positions[-1], P_D)
    print(f"plain-float Section 3.4 hover: 20 s at 1 kHz in {wall:.3f} s; error at 20 s {err:.2e} m")
