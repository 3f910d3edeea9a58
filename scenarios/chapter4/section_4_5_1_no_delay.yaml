# Section 4.5.1, Figure 4.4's black dots: u = K x with K = -[2I, 3I] and no delay, the curve the predictor-based
# controller should reproduce. The loop of section_4_5_1_known_delay_predictor.yaml (hover at [0, 0, -1] m from
# [0, 0, -0.8] m, yaw 0.2 + 0.2 sin(0.3 t), ideal-attitude plant) with the controller reading p and v directly:
# no Vicon link, no predictor (outer.u_offset stays 0).
# Measured (orchestrator run this file; |p - p_d| from timeseries.csv): 0.120 m at 1 s, 0.050 m at 2 s, the
# undelayed response 0.2 (2 e^-t - e^-2t) m; the predictor run gives the same 0.120 m and 0.050 m.
name: section-4.5.1-no-delay
thesis: Section 4.5.1, Figure 4.4 (no delay, black dots)
stop_time: 20.0
base_step: 0.001
algorithm: gauss-seidel
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 0.2 m, 0 deg, 0.8 m

components:
  ref:
    fmu: Reference
    parameters: {trajectory: hover, point: [0.0, 0.0, -1.0], yaw: 0.2, yaw_amplitude: 0.2, yaw_omega: 0.3}
  outer:
    fmu: OuterLoop
    parameters:
      controller: npsi_linear
      K: [[-2, 0, 0, -3, 0, 0], [0, -2, 0, 0, -3, 0], [0, 0, -2, 0, 0, -3]]
  plant:
    fmu: QuadrotorPlant
    parameters: {ideal_attitude: true, p0: [0.0, 0.0, -0.8]}

connections:
  - {from: plant.p, to: outer.p}
  - {from: plant.v, to: outer.v}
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
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, ref.p_d, ref.psi_d, outer.T, outer.phi_d, outer.theta_d,
              outer.psi_d_out, outer.u]
