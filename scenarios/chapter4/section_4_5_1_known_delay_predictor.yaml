# Section 4.5.1, known delay (Figure 4.4): D = 0.2 s, K = -[2I, 3I], hover at [0, 0, -1] m from [0, 0, -0.8] m,
# yaw 0.2 + 0.2 sin(0.3 t) (|psi_dot| <= 0.06 < epsilon = 0.1 of LMI (4.19)).
#   pred:  predictor (4.14a) with the K_e printed in Section 4.5.1 (LMI (4.19), epsilon = 0.1, D_max = 0.3 s);
#          ON.
#   plant: ideal-attitude plant: the attitude follows (phi_d, theta_d, psi_d) exactly, the model the
#   analysis of Chapter 4 is proved on.
#   outer: u = K x in N^psi, x = [p^psi; v^psi] (4.43), K = -[2I, 3I], mapped to (T, phi_d, theta_d) by (4.45)
#          with the corrected (4.45c) (docs/explanation/thesis-notes.md).
#   Vicon: position and velocity reach the predictor over a link with delay D = 0.2 s.
name: section-4.5.1-known-delay-predictor
thesis: Section 4.5.1, Figure 4.4, (4.14a), (4.19)
stop_time: 20.0
base_step: 0.001
algorithm: gauss-seidel
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 0.2 m, 0 deg, 0.8 m

components:
  ref:
    fmu: Reference
    parameters: {trajectory: hover, point: [0.0, 0.0, -1.0], yaw: 0.2, yaw_amplitude: 0.2, yaw_omega: 0.3}
  pred:
    fmu: Predictor
    parameters:
      form: known_delay
      enabled: true
      coordinates: pv
      delay: 0.2
      Ke: [[-1.11, 0, 0, -0.25, 0, 0], [0, -1.11, 0, 0, -0.25, 0], [0, 0, -1.13, 0, 0, -0.26], [0.18, 0, 0, -1.53, 0, 0], [0, 0.18, 0, 0, -1.53, 0], [0, 0, 0.18, 0, 0, -1.62]]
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
