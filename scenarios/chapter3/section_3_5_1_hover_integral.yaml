# Section 3.5.1 (experiment, here simulated): hovering at p_d = [0, 0, -1.2] m, psi_d = 0, with the
# integral-augmented controller (3.11), Table 3.4: k1 = 1.0, k2 = 0.8, k3 = 3.6, M3 = 4.5 (= g sin 27.3 deg),
# L = 0.95 M at every level and M_i = b L_(i+1) with b = 0.1613 (the printed 0.1614 is rounded up).
# The experiment's inner-loop gains are normalised to the platform; the simulation uses the Section 3.4 PD.
# The integrator can cancel at most m M1 = 0.169 N per axis (M1 = 0.1057 m/s^2): larger constant
# forces leave an offset (--set plant.force=[0.1, 0.06, 0.0] is within reach).
name: section-3.5.1-hover-integral
thesis: Section 3.5.1, Table 3.4, (3.11)
stop_time: 60.0
base_step: 0.001
algorithm: gauss-seidel
seed: 351
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 0.469 m, 3.3 deg, 1 m

components:
  ref:
    fmu: Reference
    parameters:
      trajectory: hover
      point: [0.0, 0.0, -1.2]
      yaw: 0.0
  outer:
    fmu: OuterLoop
    parameters:
      controller: body_nested_integral
      saturation: smooth
      k1: [1.0, 1.0, 1.0]
      k2: [0.8, 0.8, 0.8]
      k3: [3.6, 3.6, 3.6]
      M3: [4.5, 4.5, 4.5]
      L3: [4.2749999999999995, 4.2749999999999995, 4.2749999999999995]
      M2: [0.6895574999999999, 0.6895574999999999, 0.6895574999999999]
      L2: [0.6550796249999999, 0.6550796249999999, 0.6550796249999999]
      M1: [0.1056643435125, 0.1056643435125, 0.1056643435125]
      L1: [0.10038112633687499, 0.10038112633687499, 0.10038112633687499]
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
      p0: [0.3, -0.3, -1.0]
      v0: [0.0, 0.0, 0.0]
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
