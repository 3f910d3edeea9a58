# Chapter 4: how much Vicon latency the linear controller u = K x, K = -[2I, 3I] (Section 4.5.1), tolerates with
# and without the predictor (4.14a), on the ideal-attitude plant (the model the LMIs are derived on).
#   * without the predictor (DLY_PRED_ON = 0) the loop is e'' = -2 e(t - D) - 3 e'(t - D): exact margin 0.442 s
#     (frequency domain, orchestrator lmi margin --npsi 2 3);
#   * with the predictor, its internal delay stays at the design value 0.2 s while the true link delay varies:
#     the margin then says how far the true delay may exceed the design value; LMI (4.19) guarantees the
#     prediction error for delays up to D_max = 0.300 s (epsilon = 0.1) when the predictor knows the delay.
#     A stable interval that does not start at 0 (a mismatched predictor) is reported as non-monotone.
name: chapter4-predictor-margin
thesis: Section 4.5.1, Figure 4.4, (4.14a), (4.19)
scenario: ../chapter4/section_4_5_1_known_delay_predictor.yaml
set:
  stop_time: 15.0
delay:
  links: [0, 1]                  # plant.p -> pred.p_D and plant.v -> pred.v_D (the Vicon links), scaled together
  range: [0.0, 1.0]
  tolerance: 0.01
  spot_check: 2
variations:
  grid:
    predictor:
      - {value: "on", set: {pred.enabled: true}}
      - {value: "off", set: {pred.enabled: false}}
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0
  window: 3.0
  bound: 0.3                     # m, about the initial offset (0.2 m)
  growth: 1.0
theory:
  - {when: {predictor: "off"}, values: {exact_linear: 0.4420}}
  - {when: {predictor: "on"}, values: {lmi_4_19: 0.3001}}
