# Section 3.5.1 (integral controller) with the Section 3.4 disturbances
# Same as section_3_5_1_hover_integral.yaml with the unmodelled effects of Section 3.4 switched on:
#   wind:    von Karman turbulence, Table 3.2 (W20 = 3 m/s, L_w = 1.2 m = the desired height, V = 0.05 m/s),
#            gust velocity into the plant's drag and the MIL-F-8785C angular rates added to its rotational
#            rates ("we add the wind turbulence as a disturbance to the rotational rates")
#   sensors: Vicon position with noise at 100 Hz, velocity by low-pass numerical differentiation, AHRS angles
#            and rates with noise (Measurements FMU defaults)
#   delays:  "one sample time delay to the position and angular velocity loops, and two samples time delay to
#            the linear velocity" with a sample of 0.01 s (the Vicon rate)
#   plant:   rotor-inertia torques tau_g, tau_r through a 30 ms motor lag; body drag kappa = 0.1 N s/m so
#            that the gust acts on the vehicle (the thesis does not give kappa); torque_ratio c_tau/c_f = 0.1 m
#            so that the rotors can produce the yaw torques the Section 3.4 inner loop asks for (over 1 N m): with
#            the typical 0.016 m the yaw authority at hover is 0.25 N m, the mixer clips rotor thrusts (which
#            raises the total thrust), and the reaction torque with the one-sample rate delay makes the yaw loop
#            oscillate and the run diverge (docs/explanation/thesis-notes.md)
name: section-3.5.1-hover-integral-disturbed
thesis: Section 3.5.1, Table 3.4, (3.11); Section 3.4 unmodelled effects
stop_time: 60.0
base_step: 0.001
algorithm: gauss-seidel
seed: 351
divergence_limit: 1.0e3
divergence: {distance: 3, tilt: 30, ground: 0.0}   # m, deg, m of height; the run reaches 0.469 m, 3.39 deg, 1 m
components:
  ref:
    fmu: Reference
    parameters:
      trajectory: hover
      point: [0.0, 0.0, -1.2]
      yaw: 0.0
  wind:
    fmu: Wind
    parameters: {model: von_karman, W20: 3.0, V: 0.05, height: 1.2}
  sensors:
    fmu: Measurements
    parameters: {vicon_rate: 100.0}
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
      kp: [4.0, 4.0, 4.0]
      kd: [1.2, 1.2, 1.2]
  plant:
    fmu: QuadrotorPlant
    parameters:
      mass: 1.6
      J: [0.03, 0.03, 0.05]
      rotor_inertia: 0.0002
      arm_length: 0.25
      rotor_inertia_torques: true
      motor_time_constant: 0.03
      p0: [0.3, -0.3, -1.0]
      v0: [0.0, 0.0, 0.0]
      drag_coefficient: 0.1
      torque_ratio: 0.1
    start:
      force: [0.0, 0.0, 0.0]
connections:
- {from: wind.gust_velocity, to: plant.wind_velocity}
- {from: wind.rate_disturbance, to: plant.wind_rate}
- {from: plant.p, to: sensors.p}
- {from: plant.eta, to: sensors.eta}
- {from: plant.omega, to: sensors.omega}
- {from: sensors.p_meas, to: outer.p, delay: 0.01}
- {from: sensors.v_meas, to: outer.v, delay: 0.02}
- {from: sensors.eta_meas, to: outer.eta}
- {from: sensors.omega_meas, to: outer.omega, delay: 0.01}
- {from: sensors.psi_dot_meas, to: outer.psi_dot}
- {from: sensors.eta_meas, to: inner.eta}
- {from: sensors.omega_meas, to: inner.omega, delay: 0.01}
- {from: ref.p_d, to: outer.p_d}
- {from: ref.v_d, to: outer.v_d}
- {from: ref.a_d, to: outer.a_d}
- {from: ref.psi_d, to: outer.psi_d}
- {from: ref.psi_d_dot, to: 'inner.eta_d_dot[3]'}
- {from: ref.psi_d_ddot, to: 'inner.eta_d_ddot[3]'}
- {from: outer.phi_d, to: 'inner.eta_d[1]'}
- {from: outer.theta_d, to: 'inner.eta_d[2]'}
- {from: outer.psi_d_out, to: 'inner.eta_d[3]'}
- {from: outer.T, to: plant.T}
- {from: inner.tau, to: plant.tau}
record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, plant.omega, ref.p_d, ref.v_d, ref.psi_d, outer.T, outer.phi_d, outer.theta_d,
    outer.psi_d_out, outer.phi_m, outer.theta_m, outer.T_max, inner.tau, wind.gust_velocity, wind.rate_disturbance,
    sensors.p_meas, sensors.v_meas]
