# Section 4.6 (Figures 4.11-4.13, experiment, here simulated): total delay D = 0.125 s
# (0.025 s Vicon + 0.1 s added), controller (4.48) u = -4 v^psi - 2 p^psi, predictor (4.30)-(4.31) with
# D0 = 0.12 s, Delta D = 0.05 s and the K~_e printed in Section 4.6; circle of radius 0.3 m at 0.04 pi m/s, height -1 m.
#   (--set pred.enabled=false gives the run without the predictor, Figure 4.11.)
#   plant: full rigid-body plant (Section 2.1, Table 3.1) with the Section 3.4 PD inner loop.
#   outer: u = K x in N^psi, x = [p^psi; v^psi] (4.43), K = -[2I, 4I], mapped to (T, phi_d, theta_d) by (4.45)
#          with the corrected (4.45c) (docs/explanation/thesis-notes.md).
#   Vicon: position and velocity reach the predictor over a link with delay D = 0.125 s.
base: section_4_6_circle.yaml
name: section-4.6-circle-full-plant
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
