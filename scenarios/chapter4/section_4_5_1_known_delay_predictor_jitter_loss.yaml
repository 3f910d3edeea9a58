# Section 4.5.1, known delay (Figure 4.4) over a radio that jitters and drops packets: the same loop as
# section_4_5_1_known_delay_predictor.yaml (D = 0.2 s, predictor (4.14a) ON, K = -[2I, 3I]), with the Vicon
# position and velocity sent together over one channel (`channels: vicon_radio`, one realisation for both links):
#   delay:  0.2 s +- 0.02 s, uniform jitter per packet (the predictor still assumes exactly D = 0.2 s);
#   loss:   5 % of the packets, in bursts of 3 on average (Gilbert-Elliott); the predictor holds the last sample;
#   order:  in order (a late packet never replaces a newer one).
# The thesis assumes a constant delay (Chapter 6 names time-varying delay as future work). Measured: the hover
# converges as in the constant case (position error 5.2 cm at 2 s, 2.6 mm at 5 s, as there), while the
# prediction error z(t - D) - x_D after 5 s is 6e-5 instead of 2e-15: the predictor (4.14a) is exact only for
# the delay it was built for. summary.json "links" reports the realised delays, loss rate (4.7 % here) and the
# longest burst (18 packets).
# Delivered in order at 1 kHz, "0.2 +- 0.02 s" acts as about 0.188 s: a packet is superseded before it arrives
# whenever a later one drew a shorter delay, so 80 % of the packets that are not lost arrive stale and are
# discarded (summary.json links: stale_discarded 15324 of 19068 delivered, mean_age_s 0.1879, delay_s mean 0.185
# over the accepted packets; orchestrator run this file). The predictor still assumes 0.2 s.
name: section-4.5.1-known-delay-predictor-jitter-loss
thesis: Section 4.5.1, Figure 4.4, (4.14a), (4.19); Chapter 6 (time-varying delay)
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
  # the Vicon radio: both links share one channel
  - {from: plant.p, to: pred.p_D, channel: vicon_radio}
  - {from: plant.v, to: pred.v_D, channel: vicon_radio}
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

channels:
  vicon_radio:
    delay: 0.2
    jitter: {distribution: uniform, spread: 0.02}
    loss: {model: gilbert_elliott, rate: 0.05, burst: 3}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, ref.p_d, ref.psi_d, pred.p_pred, pred.p_D, pred.prediction_error,
              outer.T, outer.phi_d, outer.theta_d, outer.psi_d_out, outer.u]
