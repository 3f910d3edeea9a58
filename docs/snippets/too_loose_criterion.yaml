# The stability-criteria page's worked example: the delay-margin campaign of the recipe with a criterion that is
# too loose. The runs are 6 s long, the window 1 s, the bound 1 m (twice the initial offset) and the envelope may
# grow 50 % from one window to the next: a slowly growing oscillation above the true margin (0.442 s) still
# passes, so the "margin" comes out too large.
name: docs-too-loose-criterion
scenario: vicon_hover.yaml
set:
  stop_time: 6.0
delay:
  links: [0, 1]
  range: [0.0, 1.0]
  tolerance: 0.01
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0
  window: 1.0
  bound: 1.0
  growth: 1.5
theory:
  exact_linear: 0.4420
