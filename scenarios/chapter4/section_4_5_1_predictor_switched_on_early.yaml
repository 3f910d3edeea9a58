# Section 4.5.1, known delay, the predictor switched on in flight early enough to see it: the loop of
# section_4_5_1_predictor_switched_on.yaml (D = 0.2 s, K = -[2I, 3I], hover at [0, 0, -1] m from -0.8 m) with the
# predictor (4.14a) switched on at t = 0.25 s (once the Vicon link has delivered its first D of samples) instead of
# 10 s, while the height still converges.
# Measured (orchestrator run; |p - p_d| from timeseries.csv at 1 / 2 / 3 s): 0.111 / 0.045 / 0.017 m, between the
# run without the predictor (0.094 / 0.039 / 0.016 m) and the one with it from the start (0.120 / 0.050 / 0.019 m,
# equal to the undelayed loop, section_4_5_1_no_delay.yaml). With D = 0.2 s inside this loop's delay margin
# (0.442 s), the predictor makes the response that of the undelayed loop, which is slower than the delayed one.
# orchestrator plot --compare scenarios/comparisons/section_4_5_1_predictor_switch.yaml draws the three.
name: section-4.5.1-predictor-switched-on-early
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
      enabled: false              # switched on at t = 0.25 s (events)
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

events:
  - at: 0.25
    description: predictor on (DLY_PRED_ON)
    set: {pred.enabled: true}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, ref.p_d, ref.psi_d, pred.p_pred, pred.p_D, pred.prediction_error,
              outer.T, outer.phi_d, outer.theta_d, outer.psi_d_out, outer.u]
