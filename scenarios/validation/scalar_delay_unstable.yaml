# Section 4.2.2, system (4.3): x' = -x(t) - 2 x(t - D), built from the plant x' = -x + u and the feedback
# u = -2 x through a connection with delay D. The frequency-domain analysis of the thesis gives stability
# exactly for D < 2 pi / (3 sqrt 3) = 1.2092 s. Here D = 1.4 s: |x| grows.
name: scalar-delay-unstable
thesis: Section 4.2.2, equation (4.3)
description: Scalar delay system x' = -x - 2 x(t - D) with D = 1.4 s (unstable)
stop_time: 40.0
base_step: 0.01
algorithm: gauss-seidel

components:
  plant:
    fmu: LinearStateSpace
    description: x' = -x + u, y = x
    direct_feedthrough: false   # D = 0: the output is the state
    parameters:
      nx: 1
      nu: 1
      ny: 1
      A: [[-1.0]]
      B: [[1.0]]
      C: [[1.0]]
      x0: [1.0]
  feedback:
    fmu: GainSum
    description: u = -2 x
    parameters:
      nu: 1
      ny: 1
      K: [[-2.0]]

connections:
  - from: plant.y[1]
    to: feedback.u[1]
  - from: feedback.y[1]
    to: plant.u[1]
    delay: 1.4
    initial: 0.0          # no feedback before the first measurement arrives

record:
  interval: 0.01
  variables:
    - plant.x[1]
    - feedback.y[1]
