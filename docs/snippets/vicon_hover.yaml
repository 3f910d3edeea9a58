# The hover of the docs' recipes: the outer-loop model the delay theorems are proved on (Section 4.5.1): an
# ideal-attitude plant (the attitude follows the command exactly), u = Kx with K = -[2I, 3I] in N^psi (4.45), and
# the Vicon position and velocity sent to the controller over two links (connections 0 and 1) that the recipes
# delay, slow down or break. Without delay it settles from 0.5 m off in about 5 s.
name: docs-vicon-hover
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
