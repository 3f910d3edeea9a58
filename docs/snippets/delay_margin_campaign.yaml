# Recipe "a delay-margin campaign": how much Vicon latency the docs' hover (vicon_hover.yaml: u = Kx with
# K = -[2I, 3I] on the ideal-attitude plant) tolerates. Its loop is e'' = -2 e(t - D) - 3 e'(t - D), whose exact
# delay margin is 0.442 s (orchestrator lmi margin --npsi 2 3): the campaign should bracket it.
name: docs-delay-margin
scenario: vicon_hover.yaml
set:
  stop_time: 15.0
delay:
  links: [0, 1]                  # plant.p -> outer.p and plant.v -> outer.v, delayed together
  range: [0.0, 1.0]              # s: the search bracket
  tolerance: 0.01                # s: the final bracket width
  spot_check: 2                  # two stable-looking delays below the margin, to check monotonicity
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0             # m: the run stops as diverged beyond this
  window: 3.0                    # s: the final window whose envelope is judged
  bound: 0.3                     # m: stable if the final envelope is below this ...
  growth: 1.0                    # ... and no larger than the window before
theory:
  exact_linear: 0.4420
