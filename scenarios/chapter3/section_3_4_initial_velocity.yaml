# Section 3.4, Figure 3.6: the hover simulation started with velocity [-9, 9, 0] m/s, so that the angles reach
# their bounds: theta_m = arcsin(M2/g) = 22.92 deg, phi_m = arcsin(tan theta_m) = 25.01 deg,
# T_max = m (g + M2) = 21.786 N (M2 = 3.8163, Table 3.3). Everything else as section_3_4_hover.yaml.
name: section-3.4-initial-velocity
thesis: Section 3.4, Figure 3.6, Tables 3.1 and 3.3
stop_time: 40.0
base_step: 0.001
algorithm: gauss-seidel
seed: 36
divergence_limit: 1.0e3
divergence: {distance: 30, tilt: 60, ground: 0.0}   # m, deg, m of height; the run reaches 17.5 m, 31.9 deg, 0.787 m

components:
  ref:
    fmu: Reference
    parameters:
      trajectory: hover
      point: [0.0, 0.0, -1.2]
      yaw: 0.29670597283903605   # 17 deg
  outer:
    fmu: OuterLoop
    parameters:
      controller: body_nested
      saturation: smooth
      k1: [0.9, 0.9, 0.9]
      k2: [0.8, 0.8, 0.8]
      M2: [3.8163, 3.8163, 3.8163]
      L2: [3.778137, 3.778137, 3.778137]
      M1: [0.6094134981, 0.6094134981, 0.6094134981]
      L1: [0.603319363119, 0.603319363119, 0.603319363119]
  inner:
    fmu: AttitudeController
    parameters:
      torque_mode: pd_feedforward
      kp: [4.0, 4.0, 4.0]         # k_eta of Section 3.4
      kd: [1.2, 1.2, 1.2]         # k_omega of Section 3.4
  plant:
    fmu: QuadrotorPlant
    parameters:
      mass: 1.6
      J: [0.03, 0.03, 0.05]
      rotor_inertia: 0.0002
      arm_length: 0.25
      rotor_inertia_torques: true
      motor_time_constant: 0.03   # no motor model in the thesis; 30 ms keeps tau_r physical (docs/explanation/thesis-notes.md)
      p0: [-1.0, -1.0, -0.8]
      v0: [-9.0, 9.0, 0.0]
    start:
      force: [0.0, 0.0, 0.0]      # external force in N (--set plant.force=[...] for a disturbance)

connections:
  # measurements: position and velocity come over the Vicon radio link
  - {from: plant.p, to: outer.p}
  - {from: plant.v, to: outer.v}
  - {from: plant.eta, to: outer.eta}
  - {from: plant.omega, to: outer.omega}
  - {from: "plant.eta_dot[3]", to: outer.psi_dot}
  - {from: plant.eta, to: inner.eta}
  - {from: plant.omega, to: inner.omega}
  # reference
  - {from: ref.p_d, to: outer.p_d}
  - {from: ref.v_d, to: outer.v_d}
  - {from: ref.a_d, to: outer.a_d}
  - {from: ref.psi_d, to: outer.psi_d}
  - {from: ref.psi_d_dot, to: "inner.eta_d_dot[3]"}
  - {from: ref.psi_d_ddot, to: "inner.eta_d_ddot[3]"}
  # outer loop -> inner loop -> plant
  - {from: outer.phi_d, to: "inner.eta_d[1]"}
  - {from: outer.theta_d, to: "inner.eta_d[2]"}
  - {from: outer.psi_d_out, to: "inner.eta_d[3]"}
  - {from: outer.T, to: plant.T}
  - {from: inner.tau, to: plant.tau}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, plant.omega, ref.p_d, ref.v_d, ref.psi_d, outer.T, outer.phi_d,
              outer.theta_d, outer.psi_d_out, outer.phi_m, outer.theta_m, outer.T_max, inner.tau]
