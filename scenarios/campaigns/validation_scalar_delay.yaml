# Validation of the margin search on Section 4.2.2, system (4.3): x' = -x(t) - 2 x(t - D). The frequency-domain
# analysis gives stability exactly for D < 2 pi / (3 sqrt 3) = 1.2092 s (crossing at omega = sqrt 3).
# The master's delay grid is the base step, 0.01 s, so the search ends on two adjacent grid delays: the margin must
# come out within the tolerance plus one base step of 1.2092 s. Gauss-Seidel has no algorithmic lag; Jacobi adds
# one base step on the feedthrough link plant.y -> feedback.u, so its configured-delay margin is one step lower
# and its total loop latency (delay + lag + hold) is the same.
name: validation-scalar-delay
thesis: Section 4.2.2, equation (4.3)
description: Margin of x' = -x - 2 x(t - D) under Gauss-Seidel and Jacobi (exact 2 pi / (3 sqrt 3) = 1.2092 s).
scenario: ../validation/scalar_delay_stable.yaml
set:
  stop_time: 60.0            # long enough for a 10 s window-over-window growth test near the margin
delay:
  links: [1]                 # feedback.y[1] -> plant.u[1]
  range: [0.0, 2.0]
  tolerance: 0.001           # finer than the 0.01 s grid: the search ends on adjacent grid delays
  spot_check: 3              # monotonicity: three delays below the margin must be stable too
variations:
  grid:
    algorithm: [gauss-seidel, jacobi]
stability:
  signals: ["plant.x[1]"]
  diverge_above: 10.0        # x(0) = 1
  window: 10.0
  bound: 1.0
  growth: 1.0                # stable: the final 10 s envelope is no larger than the one before
  growth_stop:               # the loop is linear: sustained exponential growth is divergence (ends the run)
    factor: 1.1              # at least 1.1 x per 2.5 s window ...
    windows: 2               # ... over two consecutive windows ...
    window: 2.5
    after: 5.0               # ... not before t = 5 s (the first delay interval is a transient)
theory:
  exact_linear: 1.2092       # 2 pi / (3 sqrt 3), frequency domain
