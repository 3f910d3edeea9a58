# MAVLink hardware-in-the-loop hover (issue 13, section 4): the Section 3.4 plant (Table 3.1, rotor-inertia
# torques, 30 ms motor lag) flown by an autopilot over MAVLink through the MavlinkBridge FMU, in lockstep: each
# 1 ms step the bridge sends HIL_SENSOR (and ODOMETRY, the Vicon-like pose; HIL_GPS at 10 Hz) and waits for the
# HIL_ACTUATOR_CONTROLS that answers it. The vehicle starts hovering at p(0) = [-1, -1, -0.8] m (the rotors
# hold the hover throttle until the autopilot arms); the peer autopilot flies it to p_d = [0, 0, -1.2] m,
# psi_d = 17 deg with the Chapter 3 controller (README, "MAVLink hardware-in-the-loop").
#
# With the peer autopilot (two shells; the bridge listens, the peer connects):
#   orchestrator run scenarios/hil/mavlink_hover.yaml
#   python -m orchestrator.hil.peer --connect tcp:127.0.0.1:4560
# With PX4: scenarios/hil/px4_sitl_takeoff.yaml (SITL, lockstep) and px4_hitl_takeoff.yaml (a board, free-running)
# write the PX4 side out step by step; docs/how-to/px4-in-the-loop.md explains both.
name: mavlink-hil-hover
thesis: Section 3.4 plant and controller (Tables 3.1, 3.3) behind a MAVLink HIL link
stop_time: 10.0
base_step: 0.001
algorithm: gauss-seidel
seed: 13
divergence_limit: 1.0e3

components:
  plant:
    fmu: QuadrotorPlant
    parameters:
      mass: 1.6
      J: [0.03, 0.03, 0.05]
      rotor_inertia: 0.0002
      arm_length: 0.25
      thrust_coefficient: 8.5e-6
      torque_ratio: 0.016
      input_mode: rotor_speeds
      rotor_inertia_torques: true
      motor_time_constant: 0.03
      p0: [-1.0, -1.0, -0.8]
      ground_contact: true               # the floor at z = 0: an autopilot that disarms lands it
  bridge:
    fmu: MavlinkBridge
    parameters:
      connection: tcpin:127.0.0.1:4560
      timeout: 2.0                       # s of wall time per answer (the run fails past it)
      connect_timeout: 60.0              # s to connect and get the first answer
      odometry_rate: 1000.0              # every step: the peer flies on it
      gps_rate: 10.0
      rotor_speed_max: 1000.0            # rad/s at a command of 1 (f = u c_f Omega_max^2)
      idle_throttle: 0.4611764705882353  # hover: m g / (4 c_f Omega_max^2)

connections:
  - {from: plant.p, to: bridge.p}
  - {from: plant.v, to: bridge.v}
  - {from: plant.eta, to: bridge.eta}
  - {from: plant.omega, to: bridge.omega}
  - {from: bridge.rotor_speed_cmd, to: plant.rotor_speed_cmd}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, plant.omega, plant.rotor_speed, bridge.throttle, bridge.accelerometer,
              bridge.gyro, bridge.magnetometer, bridge.abs_pressure, bridge.pressure_alt]
