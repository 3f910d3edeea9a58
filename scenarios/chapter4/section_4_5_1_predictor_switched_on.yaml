# Section 4.5.1, known delay, the predictor switched on in flight (Figure 4.4's experiment as the platform did
# it with DLY_PRED_ON): the loop of section_4_5_1_known_delay_predictor.yaml (D = 0.2 s, K = -[2I, 3I]) flies
# the first 10 s without prediction (the controller gets the delayed p_D, v_D; the predictor's z integrates the
# applied control all along, so it is synchronized when it takes over) and with the predictor (4.14a) from
# t = 10 s on. Until 10 s the run equals section_4_5_1_known_delay_predictor with enabled: false bit for bit.
# events.csv and the plots mark the switch.
# Why it shows nothing: by t = 10 s the hover has converged (|p - p_d| = 3.3e-5 m), so the switch changes the
# flight by at most 7e-7 m (max |p3| difference to the no-predictor run over the whole run; orchestrator run this
# file and section_4_5_1_known_delay_no_predictor.yaml, compare plant.p[3] in timeseries.csv).
# section_4_5_1_predictor_switched_on_early.yaml switches at 0.25 s, where the effect is visible
# (scenarios/comparisons/section_4_5_1_predictor_switch.yaml overlays the three).
name: section-4.5.1-predictor-switched-on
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
      enabled: false              # switched on at t = 10 s (events)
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
  - at: 10.0
    description: predictor on (DLY_PRED_ON)
    set: {pred.enabled: true}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, ref.p_d, ref.psi_d, pred.p_pred, pred.p_D, pred.prediction_error,
              outer.T, outer.phi_d, outer.theta_d, outer.psi_d_out, outer.u]
