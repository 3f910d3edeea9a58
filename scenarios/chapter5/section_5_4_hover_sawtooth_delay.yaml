# Section 5.4 hovering at [0, 0, -1] m with the N^psi nested-saturation controller (5.4) (Table 5.1: M2 = 5.0,
# M1 = 0.72, L = M, hard saturation) over a sampled network: the Vicon position and velocity reach the
# controller with a sawtooth delay that rises from 0.025 s to 0.225 s at the rate of time and drops back every
# 0.2 s, i.e. a network that delivers a fresh measurement every 0.2 s, 25 ms after it was taken, and holds it in
# between (the time-varying delay d(t) of the sampled-data literature; the thesis' Section 5.3 takes a constant
# D). The receiver sees p(t - d(t)) exactly on the grid. Compare with section_5_4_hover_delay_025/125/225 (the
# constant delays at the sawtooth's bottom, middle and top) and with the tolerable constant delay of Section 5.3
# (about 0.14 s for these bounds).
name: section-5.4-hover-sawtooth-delay
thesis: Section 5.4, Table 5.1; Section 5.3 (constant D); Chapter 6 (time-varying delay)
stop_time: 30.0
base_step: 0.001
algorithm: gauss-seidel
seed: 54
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 0.469 m, 1.8 deg, 0.8 m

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
      motor_time_constant: 0.03   # no motor model in the thesis; 30 ms keeps tau_r physical (README, Thesis notes)
      p0: [-0.3, 0.3, -0.8]
      v0: [0.0, 0.0, 0.0]
    start:
      force: [0.0, 0.0, 0.0]      # external force in N (--set plant.force=[...] for a disturbance)

connections:
  # measurements: position and velocity come over one sampled network (channels: vicon_network)
  - {from: plant.p, to: outer.p, channel: vicon_network}
  - {from: plant.v, to: outer.v, channel: vicon_network}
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

channels:
  vicon_network:
    delay: {sawtooth: {low: 0.025, high: 0.225}}   # period high - low = 0.2 s: a sample every 0.2 s

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, plant.omega, ref.p_d, ref.v_d, ref.psi_d, outer.T, outer.phi_d,
              outer.theta_d, outer.psi_d_out, outer.phi_m, outer.theta_m, outer.T_max, inner.tau]
