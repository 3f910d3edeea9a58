# Section 3.4 hover (the shipped section_3_4_hover.yaml) with a sensor fault: the Vicon position the outer loop
# receives freezes for 0.5 s at t = 8 s (the motion-capture system loses the markers and repeats its last
# sample), while velocity and attitude keep arriving. At 8 s the vehicle is 2 cm from p_d and still closing in;
# the frozen position makes the loop act on a stale error, and the run parts from the shipped hover by at most
# 0.5 mm (near t = 9.7 s), identical before 8 s: the saturated, slow outer loop is forgiving of a short freeze.
# Lengthen it (events[0].fault.duration) to see where it is not. events.csv and the time plots mark the fault.
name: section-3.4-hover-vicon-freeze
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

events:
  - at: 8.0
    description: Vicon position freezes (0.5 s)
    fault: {connection: "plant.p -> outer.p", kind: stuck, duration: 0.5}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, plant.omega, ref.p_d, ref.psi_d, outer.T, outer.phi_d, outer.theta_d,
              outer.psi_d_out, outer.phi_m, outer.theta_m, outer.T_max, inner.tau]
