# Figure 5.6 (Section 5.4): the hover in the p1-p2 plane at D = 0.025, 0.125 and 0.225 s (red solid, black dash,
# blue dash-dot as in the thesis), each with the circle of its largest deviation over the final half. The
# experiment had wind and sensor noise, so the disturbed runs are drawn (the undisturbed ones converge to a point).
#   orchestrator plot --compare scenarios/comparisons/figure_5_6.yaml    (results/figure_5_6/)
name: figure-5.6
thesis: Section 5.4, Figures 5.4-5.6
title: "Figure 5.6: hover with wind"
figures: [plane_p1p2, positions]
runs:
  - scenario: ../chapter5/section_5_4_hover_delay_025_disturbed.yaml
    label: D = 0.025 s
    style: {color: tab:red, linestyle: "-"}
  - scenario: ../chapter5/section_5_4_hover_delay_125_disturbed.yaml
    label: D = 0.125 s
    style: {color: k, linestyle: "--"}
  - scenario: ../chapter5/section_5_4_hover_delay_225_disturbed.yaml
    label: D = 0.225 s
    style: {color: tab:blue, linestyle: "-."}
