# Section 3.4, simulation of the nested-saturation controller (Figures 3.3-3.5), without the disturbances
# (wind, measurement noise and sample delays: section_3_4_hover_disturbed.yaml).
#   plant:  Table 3.1 (m = 1.6 kg, J = diag(0.03, 0.03, 0.05), J_r = 0.0002, l = 0.25), g = 9.8,
#           rotor-inertia torques tau_g, tau_r on ("Unmodelled dynamics"), rotor speeds from the inverse
#           mixer (2.7) through a 30 ms first-order motor lag. The thesis gives no motor model; without one the
#           speeds jump every step and tau_r is an impulse per step that destabilises the yaw loop
#           (docs/explanation/thesis-notes.md).
#   outer:  body-frame nested saturation (3.6) with mapping (3.10), smooth saturation (3.18), Table 3.3:
#           k1 = 0.9, k2 = 0.8, M2 = 3.8163 (= g sin 22.9 deg), L2 = 0.99 M2, M1 = b L2, L1 = 0.99 M1,
#           b = 0.1613 (the printed 0.1614 violates b < 1/(1 + 3 sqrt 3) = 0.161390; docs/explanation/thesis-notes.md).
#   inner:  the Section 3.4 PD with feed-forward, k_eta = 4, k_omega = 1.2 (torques per rad, per rad/s).
#   start:  hovering at p(0) = [-1, -1, -0.8] m, p_d = [0, 0, -1.2] m, psi_d = 17 deg.
name: section-3.4-hover
thesis: Section 3.4, Figures 3.3-3.5, Tables 3.1 and 3.3
stop_time: 20.0
base_step: 0.001
algorithm: gauss-seidel
seed: 34
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 1.47 m, 3.45 deg, 0.8 m

components:
  ref:
    fmu: Reference
    parameters:
      trajectory: hover
      point: [0.0, 0.0, -1.2]
      yaw: 0.29670597283903605        # 17 deg
  outer:
    fmu: OuterLoop
    parameters:
      controller: body_nested
      saturation: smooth
      mass: 1.6
      g: 9.8
      k1: [0.9, 0.9, 0.9]
      k2: [0.8, 0.8, 0.8]
      M2: [3.8163, 3.8163, 3.8163]
      L2: [3.778137, 3.778137, 3.778137]          # 0.99 M2
      M1: [0.6094134981, 0.6094134981, 0.6094134981]       # b L2 with b = 0.1613
      L1: [0.603319363119, 0.603319363119, 0.603319363119]       # 0.99 M1
  inner:
    fmu: AttitudeController
    parameters:
      torque_mode: pd_feedforward
      kp: [4.0, 4.0, 4.0]                         # k_eta
      kd: [1.2, 1.2, 1.2]                         # k_omega
  plant:
    fmu: QuadrotorPlant
    parameters:
      mass: 1.6
      J: [0.03, 0.03, 0.05]
      rotor_inertia: 0.0002
      arm_length: 0.25
      rotor_inertia_torques: true
      motor_time_constant: 0.03
      p0: [-1.0, -1.0, -0.8]

connections:
  # measurements (wind and noise FMUs will sit on these links)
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
  variables: [plant.p, plant.v, plant.eta, plant.omega, ref.p_d, ref.psi_d, outer.T, outer.phi_d, outer.theta_d,
              outer.psi_d_out, outer.phi_m, outer.theta_m, outer.T_max, inner.tau]
