# Section 5.4 hovering at [0, 0, -1] m with the N^psi nested-saturation controller and a measurement delay.
# controller (5.4): u = -Sigma2(y2(t - D) + Sigma1(y1(t - D))) in N^psi, y1 = p + v, y2 = v (errors to the
# reference), Table 5.1: M2 = 5.0, M1 = 0.72, L = M (Remark 5.6), hard saturation. D = 0.025 s on the position and
# velocity links (0.025 s is the platform's own Vicon latency, Section 5.4). The analysis of Section 5.3 gives
# a tolerable delay of about 0.14 s for these bounds. The thesis adds an integral term on the platform; with no
# steady disturbance in this simulation it is left out (outer.integral: true with M3/L3 adds it).
name: section-5.4-hover-delay-025
thesis: Section 5.4, Figures 5.2-5.6, Table 5.1
stop_time: 30.0
base_step: 0.001
algorithm: gauss-seidel
seed: 54
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 0.469 m, 1.62 deg, 0.8 m

components:
  ref:
    fmu: Reference
    parameters:
      trajectory: hover
      point: [0.0, 0.0, -1.0]
      yaw: 0.0
  outer:
    fmu: OuterLoop
    parameters:
      controller: npsi_nested
      saturation: hard       # M = L, as Remark 5.6 assumes
      k1: [1.0, 1.0, 1.0]
      k2: [1.0, 1.0, 1.0]
      M2: [5.0, 5.0, 5.0]
      L2: [5.0, 5.0, 5.0]
      M1: [0.72, 0.72, 0.72]
      L1: [0.72, 0.72, 0.72]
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
      p0: [-0.3, 0.3, -0.8]
      v0: [0.0, 0.0, 0.0]
    start:
      force: [0.0, 0.0, 0.0]      # external force in N (--set plant.force=[...] for a disturbance)

connections:
  # measurements: position and velocity come over the Vicon radio link (delay 0.025 s)
  - {from: plant.p, to: outer.p, delay: 0.025}
  - {from: plant.v, to: outer.v, delay: 0.025}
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
