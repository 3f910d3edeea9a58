"""Plain-Python, single-process implementation of the Section 3.4 hover loop: the benchmark's baseline.

The same model classes the FMUs bundle (fmus.models), stepped at the same rates with the same semantics as
the master's Gauss-Seidel algorithm (reference and plant first, then the outer loop and the inner loop reading
the end-of-step values; outer loop and reference may run slower, holding their outputs), but no FMI, no
co-simulation master. Its results must equal the co-simulation's (tests/test_closed_loop.py checks it). It calls
the models' per-step float paths, as the FMUs do (QuadrotorPlantModel.outputs, Trajectory.sample_floats, the
controllers' references, AttitudePid.torque_floats), so that its time is the model math of the co-simulation.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from fmus.models.attitude_pid import AttitudePid
from fmus.models.outer_loop import OuterLoopInputs, make_controller
from fmus.models.quadrotor_plant import QuadrotorPlantModel
from fmus.models.references import build_reference
from fmus.models.rigid_body import RigidBody
from fmus.models.rotors import Rotors

B = 0.1613
M2 = 3.8163


@dataclass
class HoverResult:
    t: np.ndarray
    p: np.ndarray
    eta: np.ndarray
    wall_time: float


def section_3_4_hover(stop_time: float = 20.0, h: float = 0.001, outer_ratio: int = 1,
                      rotor_inertia_torques: bool = True, motor_time_constant: float = 0.03,
                      record_every: int = 10) -> HoverResult:
    """Table 3.3 gains, p(0) = [-1, -1, -0.8], p_d = [0, 0, -1.2], psi_d = 17 deg; outer/ref every outer_ratio steps."""
    ref = build_reference("hover", point=(0.0, 0.0, -1.2), yaw=math.radians(17.0))
    L2 = 0.99 * M2
    M1 = B * L2
    outer = make_controller("body_nested", gains=[[0.9] * 3, [0.8] * 3, [3.6] * 3],
                            M=[[M1] * 3, [M2] * 3, [4.5] * 3], L=[[0.99 * M1] * 3, [L2] * 3, [0.95 * 4.5] * 3],
                            saturation="smooth", mass=1.6, g=9.8)
    inner = AttitudePid([4.0] * 3, [0.0] * 3, [1.2] * 3, (0.03, 0.03, 0.05), "pd_feedforward")
    # as scenarios/chapter3/section_3_4_hover.yaml: rotor torques through a 30 ms motor lag
    plant = QuadrotorPlantModel(RigidBody(1.6, (0.03, 0.03, 0.05), 9.8, 0.001, p0=(-1.0, -1.0, -0.8)),
                                Rotors(0.25, 8.5e-6, 0.016, 0.0002, time_constant=motor_time_constant),
                                rotor_torques=rotor_inertia_torques, motor_model=motor_time_constant > 0)
    zero3, zero4 = [0.0] * 3, [0.0] * 4
    n = int(round(stop_time / h))
    h_outer = outer_ratio * h

    def outer_inputs(s):
        p, v, eta, omega, eta_dot = plant.outputs()
        return OuterLoopInputs(p=p, v=v, eta=list(eta), omega=omega, psi_dot=eta_dot[2], p_d=s[0], v_d=s[1],
                               a_d=s[2], psi_d=s[3])

    def outer_references(x):  # (T, phi_d, theta_d, psi_d)
        thrust, phi, theta, _ = outer.references(x)
        return thrust, phi, theta, x.psi_d

    def inner_torque(out, s):
        _, _, eta, omega, _ = plant.outputs()
        return list(eta), omega, [out[1], out[2], out[3]], [0.0, 0.0, s[4]], [0.0, 0.0, s[5]]

    # initialization, in data-flow order: reference, plant, outer loop, inner loop
    s = ref.sample_floats(0.0)  # (p_d, v_d, a_d, psi_d, psi_d_dot, psi_d_ddot)
    out = outer_references(outer_inputs(s))
    tau = inner.torque_floats(*inner_torque(out, s))
    ts, ps, etas = [0.0], [plant.body.p.copy()], [plant.body.eta.copy()]
    wall0 = time.perf_counter()
    for k in range(n):
        due = k % outer_ratio == 0
        if due:
            s_next = ref.sample_floats((k + outer_ratio) * h)  # a non-feedthrough source publishes at t_{k+n}
        plant.step(h, out[0], tau, zero4, zero3, zero3, zero3, zero3)
        if k % outer_ratio == outer_ratio - 1:
            s = s_next
        if due:
            x = outer_inputs(s)
            outer.step(h_outer, x)
            out = outer_references(x)
        args = inner_torque(out, s)
        inner.advance(h, *args[:4])
        tau = inner.torque_floats(*args)
        if (k + 1) % record_every == 0:
            ts.append((k + 1) * h)
            ps.append(plant.body.p.copy())
            etas.append(plant.body.eta.copy())
    wall = time.perf_counter() - wall0
    return HoverResult(np.array(ts), np.array(ps), np.array(etas), wall)


if __name__ == "__main__":
    r = section_3_4_hover()
    e = np.linalg.norm(r.p - [0, 0, -1.2], axis=1)
    print(f"error at 7 s {e[r.t >= 7][0]:.4f} m, at 20 s {e[-1]:.2e} m, wall {r.wall_time:.2f} s")
