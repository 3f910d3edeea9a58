# Section 5.4 hover at D = 0.125 s with the Section 3.4 disturbances
# Same as section_5_4_hover_delay_125.yaml with the unmodelled effects of Section 3.4 switched on:
#   wind:    von Karman turbulence, Table 3.2 (W20 = 3 m/s, L_w = 1.2 m = the desired height, V = 0.05 m/s),
#            gust velocity into the plant's drag and the MIL-F-8785C angular rates added to its rotational
#            rates ("we add the wind turbulence as a disturbance to the rotational rates")
#   sensors: Vicon position with noise at 100 Hz, velocity by low-pass numerical differentiation, AHRS angles
#            and rates with noise (Measurements FMU defaults)
#   delays:  "one sample time delay to the position and angular velocity loops, and two samples time delay to
#            the linear velocity" with a sample of 0.01 s (the Vicon rate);
#            here the Section 5.4 Vicon link delay replaces them: position D = 0.125 s, velocity
#            D + one sample (the velocity filtering on the ground station)
#   plant:   rotor-inertia torques tau_g, tau_r through a 30 ms motor lag; body drag kappa = 0.1 N s/m so
#            that the gust acts on the vehicle (the thesis does not give kappa); torque_ratio c_tau/c_f = 0.1 m
#            so that the rotors can produce the yaw torques the Section 3.4 inner loop asks for (over 1 N m): with
#            the typical 0.016 m the yaw authority at hover is 0.25 N m, the mixer clips rotor thrusts (which
#            raises the total thrust), and the reaction torque with the one-sample rate delay makes the yaw loop
#            oscillate and the run diverge (docs/explanation/thesis-notes.md)
base: section_5_4_hover_delay_025_disturbed.yaml
name: section-5.4-hover-delay-125-disturbed
connections:
- {from: sensors.p_meas, to: outer.p, delay: 0.125}
- {from: sensors.v_meas, to: outer.v, delay: 0.135}
