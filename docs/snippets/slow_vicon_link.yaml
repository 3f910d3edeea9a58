# Recipe "a slow Vicon link": the docs' hover at a 1 kHz base step, the Vicon position and velocity delivered at
# 100 Hz (every 10th sample of the 1 kHz plant) with a 20 ms delay; the controller holds each sample in between.
name: docs-slow-vicon-link
thesis: Section 4.5.1 (outer-loop model, K = -[2I, 3I], without the predictor)
stop_time: 20.0
base_step: 0.001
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
    parameters: {ideal_attitude: true, p0: [-0.5, 0.5, -0.8]}

connections:
  # --8<-- [start:vicon]
  - {from: plant.p, to: outer.p, channel: vicon_100hz}
  - {from: plant.v, to: outer.v, channel: vicon_100hz}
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

record:
  variables: [plant.p, plant.v, ref.p_d, outer.p, outer.T]

# --8<-- [start:channel]
channels:
  vicon_100hz:
    delay: 0.02                     # s
    every: 10                       # every 10th sample of the 1 kHz source: 100 Hz
# --8<-- [end:channel]
