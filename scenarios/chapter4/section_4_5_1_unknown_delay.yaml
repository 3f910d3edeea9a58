# Section 4.5.1, unknown delay (Figures 4.5-4.6): true D = 0.2 s, estimate D0 = 0.18 s, Delta D = 0.02 s;
# unit circle at 0.2828 m/s, height -1.2 + 0.2 sin(0.4 t), yaw 0.2 + 0.2 sin(0.3 t), from [0, 0, -0.8] m.
#   pred:  predictor (4.30) with controller (4.31) in the coordinates (4.44), the K~_e printed in Section 4.5.1
#          (LMIs (4.38)); the correction -K~_e (z(t - D0) - x_D) goes to the outer loop's u_offset.
#   plant: ideal-attitude plant: the attitude follows (phi_d, theta_d, psi_d) exactly, the model the
#   analysis of Chapter 4 is proved on.
#   outer: u = K x in N^psi, x = [p^psi; v^psi] (4.43), K = -[2I, 3I], mapped to (T, phi_d, theta_d) by (4.45)
#          with the corrected (4.45c) (docs/explanation/thesis-notes.md).
#   Vicon: position and velocity reach the predictor over a link with delay D = 0.2 s.
name: section-4.5.1-unknown-delay
thesis: Section 4.5.1, Figures 4.5-4.6, (4.30)-(4.31), (4.38)
stop_time: 40.0
base_step: 0.001
algorithm: gauss-seidel
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 1.08 m, 11.5 deg, 0.8 m

components:
  ref:
    fmu: Reference
    parameters: {trajectory: circle, radius: 1.0, speed: 0.2828, center: [0.0, 0.0, -1.2],
                 height_amplitude: 0.2, height_omega: 0.4, yaw: 0.2, yaw_amplitude: 0.2, yaw_omega: 0.3}
  pred:
    fmu: Predictor
    parameters:
      form: unknown_delay
      coordinates: sum
      delay_estimate: 0.18
      Ke_tilde: [[-0.6275, 0, 0, -0.7797, 0, 0], [0, -0.6275, 0, 0, -0.7797, 0], [0, 0, -0.6416, 0, 0, -0.8009]]
  outer:
    fmu: OuterLoop
    parameters:
      controller: npsi_linear
      K: [[-2, 0, 0, -3, 0, 0], [0, -2, 0, 0, -3, 0], [0, 0, -2, 0, 0, -3]]
  plant:
    fmu: QuadrotorPlant
    parameters: {ideal_attitude: true, p0: [0.0, 0.0, -0.8]}

connections:
  # the delayed Vicon link
  - {from: plant.p, to: pred.p_D, delay: 0.2}
  - {from: plant.v, to: pred.v_D, delay: 0.2}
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
  - {from: outer.phi_d, to: "plant.eta_cmd[1]"}
  - {from: outer.theta_d, to: "plant.eta_cmd[2]"}
  - {from: outer.psi_d_out, to: "plant.eta_cmd[3]"}
  - {from: outer.T, to: plant.T}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, ref.p_d, ref.psi_d, pred.p_pred, pred.p_D, pred.prediction_error,
              outer.T, outer.phi_d, outer.theta_d, outer.psi_d_out, outer.u]
