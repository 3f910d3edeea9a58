# Figure 4.13 (Section 4.6): the circle of Figures 4.11 (no predictor) and 4.12 (predictor (4.30)-(4.31)) at
# D = 0.125 s in one 3D view; the thesis draws the run with the predictor as the red solid line.
#   orchestrator plot --compare scenarios/comparisons/figure_4_13.yaml   (results/figure_4_13/)
name: figure-4.13
thesis: Section 4.6, Figures 4.11-4.13
title: "Figure 4.13: circle, D = 0.125 s"
figures: [trajectory_3d, plane_p1p2, tracking_error]
runs:
  - scenario: ../chapter4/section_4_6_circle.yaml
    label: with predictor (Figure 4.12)
    style: {color: tab:red, linestyle: "-"}
  - scenario: ../chapter4/section_4_6_circle.yaml
    set: {pred.enabled: false}
    label: without predictor (Figure 4.11)
    style: {color: tab:blue, linestyle: "--"}
