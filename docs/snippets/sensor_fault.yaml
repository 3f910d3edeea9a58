# Recipe "a sensor fault": the docs' hover with the Vicon position the controller receives frozen for 1 s at
# t = 1 s (the motion-capture system loses the markers and repeats its last sample), then a 0.1 m bias on p1 for
# 1 s from t = 3 s. Velocity keeps arriving.
name: docs-sensor-fault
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
    parameters: {ideal_attitude: true, p0: [-0.5, 0.5, -0.8]}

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

record:
  variables: [plant.p, plant.v, ref.p_d, outer.p, outer.T]

# --8<-- [start:events]
events:
  - at: 1.0
    description: Vicon markers lost
    fault: {connection: "plant.p -> outer.p", kind: stuck, duration: 1.0}
  - at: 3.0
    description: Vicon calibration off by 10 cm in p1
    fault: {connection: 0, kind: bias, value: [0.1, 0.0, 0.0], duration: 1.0}
# --8<-- [end:events]
