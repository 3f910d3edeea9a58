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
base: section_4_5_1_known_delay_predictor.yaml
name: section-4.5.1-predictor-switched-on
components:
  pred:
    parameters: {enabled: false}
events:
- at: 10.0
  description: predictor on (DLY_PRED_ON)
  set: {pred.enabled: true}
