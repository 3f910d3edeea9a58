# Chapter 5: delay margin of the nested saturation controller (5.4) hovering at [0, 0, -1] m (Table 5.1: M2 = L2 = 5,
# M1 = L1 = 0.72, hard saturation as Remark 5.6 assumes), with the delay on both Vicon links (position and
# velocity, scaled together), for
#   * the ideal-attitude plant (the attitude follows the outer loop's command: the model Theorem 5.4 is proved on)
#     and the full plant (inner-loop PID, rotor-inertia torques, 30 ms motor lag),
#   * no yaw motion (epsilon = sup |psi_dot| = 0) and a yaw sinusoid psi_d = 0.5 sin(0.2 t) (epsilon = 0.1),
#   * M1 = L1 = 0.36, 0.72, 1.08 (all satisfy (5.7), sqrt 3 M1 <= L2 / 2).
# Theory, as numbers (orchestrator/analysis computes them; these were computed by hand for this file):
#   lmi_5_9:     largest D with G < 0 in (5.9), Gamma_i = I (Schur complement, bisection on D): 0.2727 s for
#                epsilon = 0 and 0.2609 s for epsilon = 0.1 (the thesis prints 0.2725 and 0.2608, Remark 5.6);
#                (5.9) does not depend on M1.
#   emulation:   largest D satisfying (5.5), (5.6) and (5.8) with M = L (Remark 5.6), which with the LMI is the
#                bound of Theorem 5.4; 0.1442 s for Table 5.1 with epsilon = 0 (the thesis' "0.14 s").
#   exact_linear: the ideal-attitude loop without yaw motion, inside both saturations' linear regions, is
#                e'' = -e(t - D) - 2 e'(t - D) per axis; s^2 + (2 s + 1) e^(-sD) = 0 has its crossing at
#                omega^2 = 2 + sqrt 5, D = atan(2 omega) / omega = 0.6474 s (frequency domain; M1 does not enter).
# The extra delays 0.025, 0.125, 0.225 s are those of Section 5.4 (Figures 5.4-5.6): report/deviation_vs_delay.png
# shows the largest horizontal deviation over the final half of each run against the delay, like Figure 5.6.
name: chapter5-hover-margin
thesis: Section 5.3, Theorem 5.4, Remark 5.6; Section 5.4, Table 5.1, Figure 5.6
description: Delay margin of the Chapter 5 nested-saturation hover, ideal-attitude and full plant, with and without
  yaw motion, against M1; compared with the LMI (5.9), the emulation bound of Theorem 5.4 and the exact linear margin.
scenario: ../chapter5/section_5_4_hover_delay_025.yaml
set:
  stop_time: 20.0
add_connections:                 # the ideal-attitude plant takes the attitude command directly (unused otherwise)
  - {from: outer.phi_d, to: "plant.eta_cmd[1]"}
  - {from: outer.theta_d, to: "plant.eta_cmd[2]"}
  - {from: outer.psi_d_out, to: "plant.eta_cmd[3]"}
delay:
  links: [0, 1]                  # plant.p -> outer.p and plant.v -> outer.v (the Vicon links), scaled together
  range: [0.0, 1.0]
  tolerance: 0.005
  spot_check: 2
  extra: [0.025, 0.125, 0.225]
variations:
  grid:
    plant.ideal_attitude: [true, false]
    epsilon:
      - {value: 0.0, set: {ref.yaw_amplitude: 0.0, ref.yaw_omega: 0.0}}
      - {value: 0.1, set: {ref.yaw_amplitude: 0.5, ref.yaw_omega: 0.2}}
    M1:
      - {value: 0.36, set: {outer.M1: [0.36, 0.36, 0.36], outer.L1: [0.36, 0.36, 0.36]}}
      - {value: 0.72, set: {outer.M1: [0.72, 0.72, 0.72], outer.L1: [0.72, 0.72, 0.72]}}
      - {value: 1.08, set: {outer.M1: [1.08, 1.08, 1.08], outer.L1: [1.08, 1.08, 1.08]}}
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0             # m: the vehicle has left the flight volume
  window: 5.0
  bound: 0.5                     # m, about the initial offset (0.47 m): bounded near the hover point ...
  growth: 1.0                    # ... and not growing: a slow decay near the margin still counts as stable
  deviation:                     # Figure 5.6: horizontal deviation over the final half of the run
    signals: ["plant.p[1] - ref.p_d[1]", "plant.p[2] - ref.p_d[2]"]
    fraction: 0.5
theory:
  - {when: {epsilon: 0.0}, values: {lmi_5_9: 0.2727}}
  - {when: {epsilon: 0.1}, values: {lmi_5_9: 0.2609}}
  - {when: {epsilon: 0.0, M1: 0.36}, values: {emulation: 0.1126}}
  - {when: {epsilon: 0.1, M1: 0.36}, values: {emulation: 0.1100}}
  - {when: {epsilon: 0.0, M1: 0.72}, values: {emulation: 0.1442}}
  - {when: {epsilon: 0.1, M1: 0.72}, values: {emulation: 0.1395}}
  - {when: {epsilon: 0.0, M1: 1.08}, values: {emulation: 0.0727}}
  - {when: {epsilon: 0.1, M1: 1.08}, values: {emulation: 0.0704}}
  - {when: {plant.ideal_attitude: true, epsilon: 0.0}, values: {exact_linear: 0.6474}}
