# Section 5.4 tracking the line [0.5, 0.5, -1] <-> [-0.5, -0.5, -1] m at 0.1 m/s with a measurement delay.
# controller (5.4): u = -Sigma2(y2(t - D) + Sigma1(y1(t - D))) in N^psi, y1 = p + v, y2 = v (errors to the
# reference), Table 5.1: M2 = 5.0, M1 = 0.72, L = M (Remark 5.6), hard saturation. D = 0.025 s on the position and
# velocity links (0.025 s is the platform's own Vicon latency, Section 5.4). The analysis of Section 5.3 gives
# a tolerable delay of about 0.14 s for these bounds. The thesis adds an integral term on the platform; with no
# steady disturbance in this simulation it is left out (outer.integral: true with M3/L3 adds it).
base: section_5_4_hover_delay_025.yaml
name: section-5.4-line-delay-025
thesis: Section 5.4, Figures 5.7-5.10, Table 5.1
stop_time: 60.0
components:
  ref:
    parameters:
      trajectory: line
      point: [0.5, 0.5, -1.0]
      end_point: [-0.5, -0.5, -1.0]
      speed: 0.1
      repeat: back_and_forth
  plant:
    parameters:
      p0: [0.5, 0.5, -1.0]
