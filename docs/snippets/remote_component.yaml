# Recipe "a remote component": the docs' hover (vicon_hover.yaml) with its outer loop served by another process
# (or machine) and stepped in lockstep over ZeroMQ: start `orchestrator serve OuterLoop --bind 127.0.0.1:5555`
# first. The results are those of the local run, bit for bit.
name: docs-remote-component
thesis: Section 4.5.1 (outer-loop model, K = -[2I, 3I], without the predictor)
stop_time: 20.0
base_step: 0.01
seed: 1
divergence: {distance: 3, tilt: 30}

components:
  ref:
    fmu: Reference
    parameters: {trajectory: hover, point: [0.0, 0.0, -1.0]}
  # --8<-- [start:remote]
  outer:
    remote: tcp://127.0.0.1:5555    # instead of fmu: where `orchestrator serve OuterLoop` listens
    timeout: 5                      # s: the longest wait for a reply
    parameters:                     # as for a local FMU: sent to the server's instance
      controller: npsi_linear
      K: [[-2, 0, 0, -3, 0, 0], [0, -2, 0, 0, -3, 0], [0, 0, -2, 0, 0, -3]]
  # --8<-- [end:remote]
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
