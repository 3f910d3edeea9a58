# Section 4.6 (Figures 4.11-4.13, experiment, here simulated): total delay D = 0.125 s
# (0.025 s Vicon + 0.1 s added), controller (4.48) u = -4 v^psi - 2 p^psi, predictor (4.30)-(4.31) with
# D0 = 0.12 s, Delta D = 0.05 s and the K~_e printed in Section 4.6; circle of radius 0.3 m at 0.04 pi m/s, height -1 m.
#   (--set pred.enabled=false gives the run without the predictor, Figure 4.11.)
#   plant: full rigid-body plant (Section 2.1, Table 3.1) with the Section 3.4 PD inner loop.
#   outer: u = K x in N^psi, x = [p^psi; v^psi] (4.43), K = -[2I, 4I], mapped to (T, phi_d, theta_d) by (4.45)
#          with the corrected (4.45c) (docs/explanation/thesis-notes.md).
#   Vicon: position and velocity reach the predictor over a link with delay D = 0.125 s.
name: section-4.6-circle-full-plant
thesis: Section 4.6, (4.48), (4.38)
stop_time: 40.0
base_step: 0.001
algorithm: gauss-seidel
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 0.378 m, 2.82 deg, 0.8 m

components:
  ref:
    fmu: Reference
    parameters: {trajectory: circle, radius: 0.3, speed: 0.12566370614359174,
                 center: [0.0, 0.0, -1.0], yaw: 0.0}
  pred:
    fmu: Predictor
    parameters:
      form: unknown_delay
      coordinates: sum
      delay_estimate: 0.12
      Ke_tilde: [[-0.9996, 0, 0, -1.2529, 0, 0], [0, -0.9996, 0, 0, -1.2529, 0], [0, 0, -1.0225, 0, 0, -1.2883]]
  outer:
    fmu: OuterLoop
    parameters:
      controller: npsi_linear
      K: [[-2, 0, 0, -4, 0, 0], [0, -2, 0, 0, -4, 0], [0, 0, -2, 0, 0, -4]]
  inner:
    fmu: AttitudeController
    parameters: {torque_mode: pd_feedforward, kp: [4.0, 4.0, 4.0], kd: [1.2, 1.2, 1.2]}
  plant:
    fmu: QuadrotorPlant
    parameters: {rotor_inertia_torques: false, p0: [0.3, -0.3, -0.8]}

connections:
  # the delayed Vicon link
  - {from: plant.p, to: pred.p_D, delay: 0.125}
  - {from: plant.v, to: pred.v_D, delay: 0.125}
  # undelayed on-board signals and the reference
  - {from: "plant.eta[3]", to: pred.psi}
  - {from: "plant.eta_dot[3]", to: pred.psi_dot}
  - {from: ref.p_d, to: pred.p_d}
  - {from: ref.v_d, to: pred.v_d}
  - {from: ref.a_d, to: pred.a_d}
  - {from: outer.u, to: pred.u}
  # the prediction replaces the measurement in the controller
  - {from: pred.p_pred, to: outer.p}
  - {from: pred.v_pred, to: outer.v}
  - {from: pred.u_correction, to: outer.u_offset}
  - {from: plant.eta, to: outer.eta}
  - {from: ref.p_d, to: outer.p_d}
  - {from: ref.v_d, to: outer.v_d}
  - {from: ref.a_d, to: outer.a_d}
  - {from: ref.psi_d, to: outer.psi_d}
  - {from: outer.phi_d, to: "inner.eta_d[1]"}
  - {from: outer.theta_d, to: "inner.eta_d[2]"}
  - {from: outer.psi_d_out, to: "inner.eta_d[3]"}
  - {from: ref.psi_d_dot, to: "inner.eta_d_dot[3]"}
  - {from: ref.psi_d_ddot, to: "inner.eta_d_ddot[3]"}
  - {from: plant.eta, to: inner.eta}
  - {from: plant.omega, to: inner.omega}
  - {from: inner.tau, to: plant.tau}
  - {from: outer.T, to: plant.T}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, ref.p_d, ref.psi_d, pred.p_pred, pred.p_D, pred.prediction_error,
              outer.T, outer.phi_d, outer.theta_d, outer.psi_d_out, outer.u]
