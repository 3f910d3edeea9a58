# Section 4.5.1, known delay, the predictor switched on in flight early enough to see it: the loop of
# section_4_5_1_predictor_switched_on.yaml (D = 0.2 s, K = -[2I, 3I], hover at [0, 0, -1] m from -0.8 m) with the
# predictor (4.14a) switched on at t = 0.25 s (once the Vicon link has delivered its first D of samples) instead of
# 10 s, while the height still converges.
# Measured (orchestrator run; |p - p_d| from timeseries.csv at 1 / 2 / 3 s): 0.111 / 0.045 / 0.017 m, between the
# run without the predictor (0.094 / 0.039 / 0.016 m) and the one with it from the start (0.120 / 0.050 / 0.019 m,
# equal to the undelayed loop, section_4_5_1_no_delay.yaml). With D = 0.2 s inside this loop's delay margin
# (0.442 s), the predictor makes the response that of the undelayed loop, which is slower than the delayed one.
# orchestrator plot --compare scenarios/comparisons/section_4_5_1_predictor_switch.yaml draws the three.
base: section_4_5_1_known_delay_predictor.yaml
name: section-4.5.1-predictor-switched-on-early
components:
  pred:
    parameters: {enabled: false}
events:
- at: 0.25
  description: predictor on (DLY_PRED_ON)
  set: {pred.enabled: true}
