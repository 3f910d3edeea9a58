# Section 4.6 (Figures 4.9-4.10, experiment, here simulated): total delay D = 0.125 s
# (0.025 s Vicon + 0.1 s added), controller (4.48) u = -4 v^psi - 2 p^psi, predictor (4.30)-(4.31) with
# D0 = 0.12 s, Delta D = 0.05 s and the K~_e printed in Section 4.6; hover at [0, 0, -1] m.
#   (--set pred.enabled=false gives the run without the predictor, Figure 4.9.)
#   Against the thesis ("performance is improved significantly" with the predictor, Figure 4.10): here the run
#   with the predictor is slightly slower: |p - p_d| = 0.311 m at 1 s with it, 0.286 m without (0.175 / 0.161 m at
#   2 s; orchestrator run this file, and again with --set pred.enabled=false, |p - p_d| from timeseries.csv).
#   D = 0.125 s is well inside the exact delay margin of K = -[2I, 4I] on the outer-loop model, 0.359 s
#   (phase margin atan(4 w / 2) / w at w^2 = 8 + sqrt(68)), so there is little for the predictor to improve.
#   plant: ideal-attitude plant: the attitude follows (phi_d, theta_d, psi_d) exactly, the model the
#   analysis of Chapter 4 is proved on.
#   outer: u = K x in N^psi, x = [p^psi; v^psi] (4.43), K = -[2I, 4I], mapped to (T, phi_d, theta_d) by (4.45)
#          with the corrected (4.45c) (docs/explanation/thesis-notes.md).
#   Vicon: position and velocity reach the predictor over a link with delay D = 0.125 s.
name: section-4.6-hover
thesis: Section 4.6, (4.48), (4.38)
stop_time: 40.0
base_step: 0.001
algorithm: gauss-seidel
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 0.469 m, 4.75 deg, 0.8 m

components:
  ref:
    fmu: Reference
    parameters: {trajectory: hover, point: [0.0, 0.0, -1.0], yaw: 0.0}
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
  plant:
    fmu: QuadrotorPlant
    parameters: {ideal_attitude: true, p0: [0.3, -0.3, -0.8]}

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
  - {from: outer.phi_d, to: "plant.eta_cmd[1]"}
  - {from: outer.theta_d, to: "plant.eta_cmd[2]"}
  - {from: outer.psi_d_out, to: "plant.eta_cmd[3]"}
  - {from: outer.T, to: plant.T}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, ref.p_d, ref.psi_d, pred.p_pred, pred.p_D, pred.prediction_error,
              outer.T, outer.phi_d, outer.theta_d, outer.psi_d_out, outer.u]
