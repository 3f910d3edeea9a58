# PX4 SITL in lockstep (issue 20): the Section 3.4 plant (Table 3.1, 30 ms motor lag) behind the MavlinkBridge,
# which PX4's simulator_mavlink connects to on TCP 4560. PX4 boots on the sensor time it is sent (the bridge
# waits at most boot_wait per exchange until the first answer), then each 4 ms exchange (250 Hz HIL_SENSOR, the
# IMU rate of Gazebo's iris, so that PX4's rate loop answers every one) waits for its HIL_ACTUATOR_CONTROLS.
# Arm, take off to 1 m, hover, land: the vehicle starts at rest on the ground at p = 0 (the plant's ground contact);
# the rotors stand still while PX4 is disarmed (idle_throttle 0), and a disarm in flight drops it to the ground.
#
# The PX4 side, step by step (docs/how-to/px4-in-the-loop.md explains each parameter):
#   1. orchestrator run scenarios/hil/px4_sitl_takeoff.yaml --set bridge.connection=tcpin:0.0.0.0:4560
#   2. in PX4-Autopilot: make px4_sitl none_iris   (newer: make px4_sitl none; PX4_SIM_HOSTNAME for another host)
#   3. in the pxh> shell:
#        param set EKF2_EV_CTRL 15          # fuse external vision: horizontal and vertical position, velocity, yaw
#        param set EKF2_HGT_REF 3           # height from vision
#        param set EKF2_GPS_CTRL 0          # (optional) vision only, as the thesis' Vicon
#        param set MPC_THR_HOVER 0.46       # m g / (4 c_f Omega_max^2)
#        param set MIS_TAKEOFF_ALT 1.0
#        commander arm
#        commander takeoff                  # climbs to 1 m and hovers
#        commander land                     # lands; the land detector disarms (COM_DISARM_LAND)
#   Restart PX4 for every run: its lockstep clock cannot go back to this run's t = 0.
# With the PX4 stand-in of the tests instead: tests/test_px4_flight.py.
name: px4-sitl-takeoff
thesis: Section 3.4 plant (Table 3.1) behind a MAVLink HIL link, PX4 SITL in lockstep
stop_time: 16.0
base_step: 0.001
algorithm: gauss-seidel
seed: 20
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
      motor_time_constant: 0.03
      p0: [0.0, 0.0, 0.0]
      ground_contact: true               # the floor at z = 0: at rest until PX4 lifts it, landed after
  bridge:
    fmu: MavlinkBridge
    step: 0.004                          # 250 Hz HIL_SENSOR
    parameters:
      connection: tcpin:127.0.0.1:4560
      mode: lockstep
      timeout: 1.0                       # s of wall time per answer (Gazebo's poll timeout)
      max_missed: 10                     # unanswered exchanges in a row (the last command held) that end the run
      boot_wait: 0.05                    # s per exchange until PX4's first answer
      connect_timeout: 120.0             # s to connect and get the first answer
      odometry_rate: 100.0               # external vision (estimator VISION: EKF2 fuses it)
      gps_rate: 10.0
      rotor_speed_max: 1000.0            # rad/s at a command of 1 (f = u c_f Omega_max^2)
      idle_throttle: 0.0                 # rotors stopped while disarmed (the vehicle rests on the ground)

connections:
  - {from: plant.p, to: bridge.p}
  - {from: plant.v, to: bridge.v}
  - {from: plant.eta, to: bridge.eta}
  - {from: plant.omega, to: bridge.omega}
  - {from: bridge.rotor_speed_cmd, to: plant.rotor_speed_cmd}

record:
  interval: 0.01
  variables: [plant.p, plant.v, plant.eta, plant.omega, plant.rotor_speed, bridge.throttle, bridge.command_age]
