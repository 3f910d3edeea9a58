# Section 3.5.2 (experiment, here simulated): tracking a triangle through [0.5, 0.5, -1.2], [-0.5, 0.5, -1.2],
# [-0.5, -0.5, -1.2] m at 0.08 m/s, twice round (perimeter 2 + sqrt 2 = 3.414 m, 42.7 s a lap). On each edge the
# reference acceleration is zero, as Corollary 3.5 requires; the tracking controller (3.13)-(3.14) with the
# integral term and the Table 3.4 parameters ("We use the same controller parameters as in Case 1").
name: section-3.5.2-triangle
thesis: Section 3.5.2, Figures 3.9-3.12, Corollary 3.5
stop_time: 86.0
base_step: 0.001
algorithm: gauss-seidel
seed: 352
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 0.042 m, 2.79 deg, 1.2 m

components:
  ref:
    fmu: Reference
    parameters:
      trajectory: triangle
      vertices: [[0.5, 0.5, -1.2], [-0.5, 0.5, -1.2], [-0.5, -0.5, -1.2]]
      n_vertices: 3
      speed: 0.08
      repeat: loop
      yaw: 0.0
  outer:
    fmu: OuterLoop
    parameters:
      controller: body_tracking
      integral: true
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
      p0: [0.5, 0.5, -1.2]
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
