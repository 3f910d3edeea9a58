# Section 4.5.1, the predictor switched on in flight: never, at t = 0.25 s (while the height still converges) and
# from the start; the run switched on at 10 s equals "never" to 7e-7 m (the hover has converged by then).
#   orchestrator plot --compare scenarios/comparisons/section_4_5_1_predictor_switch.yaml
name: section-4.5.1-predictor-switch
thesis: Section 4.5.1, Figure 4.4, (4.14a)
title: "Predictor switched on, D = 0.2 s"
figures: [positions, tracking_error]
runs:
  - scenario: ../chapter4/section_4_5_1_known_delay_predictor.yaml
    label: predictor from t = 0
  - scenario: ../chapter4/section_4_5_1_known_delay_no_predictor.yaml
    label: no predictor
  - scenario: ../chapter4/section_4_5_1_predictor_switched_on_early.yaml
    label: predictor on at t = 0.25 s
