# Recipe "a wind gust": the docs' hover with a 1-cosine gust of 3 m/s along n1 (MIL-F-8785C discrete gust) that
# builds up over 1 s from t = 2 s and holds, acting through a body drag of 0.3 N s/m.
name: docs-wind-gust
thesis: Section 4.5.1 (outer-loop model, K = -[2I, 3I], without the predictor)
stop_time: 20.0
base_step: 0.01
seed: 1
divergence: {distance: 3, tilt: 30}

components:
  ref:
    fmu: Reference
    parameters: {trajectory: hover, point: [0.0, 0.0, -1.0]}
  outer:
    fmu: OuterLoop
    parameters:
      controller: npsi_linear
      K: [[-2, 0, 0, -3, 0, 0], [0, -2, 0, 0, -3, 0], [0, 0, -2, 0, 0, -3]]
  plant:
    fmu: QuadrotorPlant
    parameters: {ideal_attitude: true, p0: [-0.5, 0.5, -0.8], drag_coefficient: 0.3}
  # --8<-- [start:wind]
  wind:
    fmu: Wind
    parameters:
      model: discrete_gust
      gust_amplitude: [3.0, 0.0, 0.0]   # m/s along u, v, w (u: the mean-wind axis, heading 0 = n1)
      gust_start: 2.0                   # s
      gust_duration: 1.0                # s: the rise of rise_hold
      gust_shape: rise_hold
  # --8<-- [end:wind]

connections:
  # --8<-- [start:vicon]
  - {from: plant.p, to: outer.p}       # connection 0: the Vicon position
  - {from: plant.v, to: outer.v}       # connection 1: the Vicon velocity
  # --8<-- [end:vicon]
  - {from: plant.eta, to: outer.eta}
  - {from: ref.p_d, to: outer.p_d}
  - {from: ref.v_d, to: outer.v_d}
  - {from: ref.a_d, to: outer.a_d}
  - {from: ref.psi_d, to: outer.psi_d}
  - {from: outer.phi_d, to: "plant.eta_cmd[1]"}
  - {from: outer.theta_d, to: "plant.eta_cmd[2]"}
  - {from: outer.psi_d_out, to: "plant.eta_cmd[3]"}
  - {from: outer.T, to: plant.T}
  # --8<-- [start:wind-links]
  - {from: wind.gust_velocity, to: plant.wind_velocity}
  # --8<-- [end:wind-links]

record:
  variables: [plant.p, plant.v, ref.p_d, outer.p, outer.T, wind.gust_velocity]
