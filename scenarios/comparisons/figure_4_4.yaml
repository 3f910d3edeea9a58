# Figure 4.4 (Section 4.5.1, known delay D = 0.2 s, K = -[2I, 3I]): p^n with the predictor (4.14a) (red), without
# delay (black dots) and with the delay but no predictor (blue dashes; the thesis calls it unstable, here it
# converges: the exact delay margin of K = -[2I, 3I] is 0.442 s, docs/explanation/thesis-notes.md).
#   orchestrator plot --compare scenarios/comparisons/figure_4_4.yaml    (results/figure_4_4/)
name: figure-4.4
thesis: Section 4.5.1, Figure 4.4
title: "Figure 4.4: D = 0.2 s"
figures: [positions, tracking_error]
runs:
  - scenario: ../chapter4/section_4_5_1_known_delay_predictor.yaml
    label: predictor (4.14a), D = 0.2 s
    style: {color: tab:red, linestyle: "-"}
  - scenario: ../chapter4/section_4_5_1_no_delay.yaml
    label: no delay
    style: {color: k, linestyle: ":"}
  - scenario: ../chapter4/section_4_5_1_known_delay_no_predictor.yaml
    label: no predictor, D = 0.2 s
    style: {color: tab:blue, linestyle: "--"}
