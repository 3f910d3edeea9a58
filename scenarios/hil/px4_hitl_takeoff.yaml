# PX4 HITL, a flight controller free-running on its own clock (issue 20): the Section 3.4 plant behind the
# MavlinkBridge in mode free_running, over the board's serial (USB) port at 921600 baud. The run must be paced to
# the wall clock (orchestrator run --realtime 1): the board stamps its HIL_ACTUATOR_CONTROLS with its uptime and
# ignores the sensor timestamps, so each 2 ms exchange (500 Hz HIL_SENSOR) sends what is due and applies the
# newest answer that has arrived (older ones are dropped and counted); an exchange without a new one holds the
# last command, up to max_missed in a row. The rates use 69 % of the 921600-baud link (HIL_SENSOR 500 Hz,
# ODOMETRY 100 Hz, HIL_GPS 10 Hz; the bridge refuses rates above 100 % and warns above 80 %).
#
# The PX4 side, step by step (docs/how-to/px4-in-the-loop.md explains each parameter):
#   1. in QGroundControl: Vehicle Setup > Safety > HITL Enabled (SYS_HITL = 1), the airframe "HIL Quadcopter X"
#      (or a quad-x with the motor geometry of arm_length), EKF2_EV_CTRL = 15, EKF2_HGT_REF = 3 (vision),
#      MPC_THR_HOVER = 0.46, MIS_TAKEOFF_ALT = 1; reboot the board; close QGroundControl (it holds the port).
#   2. orchestrator run scenarios/hil/px4_hitl_takeoff.yaml --realtime 1 \
#        --set bridge.connection=serial:/dev/ttyACM0:921600
#   3. arm, take off and land from QGroundControl over a second link (mavlink-router -e 127.0.0.1:14550 can share
#      the port: then connect the bridge with udpin:127.0.0.1:14560 and set bridge.baud=921600 for the bandwidth
#      check), or from the board's MAVLink shell: commander arm; commander takeoff; commander land.
# With the PX4 stand-in of the tests instead (a pty pair as the serial link): tests/test_px4_flight.py.
name: px4-hitl-takeoff
thesis: Section 3.4 plant (Table 3.1) behind a MAVLink HIL link, a PX4 board in HITL, free-running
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
    step: 0.002                          # 500 Hz HIL_SENSOR
    parameters:
      connection: serial:/dev/ttyACM0:921600
      mode: free_running
      max_missed: 25                     # 50 ms without a new answer (the last command held) ends the run
      connect_timeout: 60.0              # s of wall time to the first answer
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
