# Section 4.5.1, known delay (Figure 4.4): D = 0.2 s, K = -[2I, 3I], hover at [0, 0, -1] m from [0, 0, -0.8] m,
# yaw 0.2 + 0.2 sin(0.3 t) (|psi_dot| <= 0.06 < epsilon = 0.1 of LMI (4.19)).
#   pred:  predictor (4.14a) with the K_e printed in Section 4.5.1 (LMI (4.19), epsilon = 0.1, D_max = 0.3 s);
#          ON.
#   plant: full rigid-body plant (Section 2.1, Table 3.1) with the Section 3.4 PD inner loop.
#   outer: u = K x in N^psi, x = [p^psi; v^psi] (4.43), K = -[2I, 3I], mapped to (T, phi_d, theta_d) by (4.45)
#          with the corrected (4.45c) (docs/explanation/thesis-notes.md).
#   Vicon: position and velocity reach the predictor over a link with delay D = 0.2 s.
base: section_4_5_1_known_delay_predictor.yaml
name: section-4.5.1-known-delay-predictor-full-plant
components:
  inner:
    fmu: AttitudeController
    parameters:
      torque_mode: pd_feedforward
      kp: [4.0, 4.0, 4.0]
      kd: [1.2, 1.2, 1.2]
  plant:   # the full rigid-body plant (ideal_attitude false, the FMU's default), commanded by inner
    parameters: {rotor_inertia_torques: false, ideal_attitude: false}
connections:
- {from: outer.phi_d, to: 'inner.eta_d[1]'}
- {from: outer.theta_d, to: 'inner.eta_d[2]'}
- {from: outer.psi_d_out, to: 'inner.eta_d[3]'}
- {from: ref.psi_d_dot, to: 'inner.eta_d_dot[3]'}
- {from: ref.psi_d_ddot, to: 'inner.eta_d_ddot[3]'}
- {from: plant.eta, to: inner.eta}
- {from: plant.omega, to: inner.omega}
- {from: inner.tau, to: plant.tau}
# the ideal-attitude plant's attitude commands go to the inner loop instead
- {to: 'plant.eta_cmd[1]', remove: true}
- {to: 'plant.eta_cmd[2]', remove: true}
- {to: 'plant.eta_cmd[3]', remove: true}
