# Section 5.4 tracking the line [0.5, 0.5, -1] <-> [-0.5, -0.5, -1] m at 0.1 m/s with a measurement delay.
# controller (5.4): u = -Sigma2(y2(t - D) + Sigma1(y1(t - D))) in N^psi, y1 = p + v, y2 = v (errors to the
# reference), Table 5.1: M2 = 5.0, M1 = 0.72, L = M (Remark 5.6), hard saturation. D = 0.225 s on the position and
# velocity links (0.025 s is the platform's own Vicon latency, Section 5.4). The analysis of Section 5.3 gives
# a tolerable delay of about 0.14 s for these bounds. The thesis adds an integral term on the platform; with no
# steady disturbance in this simulation it is left out (outer.integral: true with M3/L3 adds it).
base: section_5_4_line_delay_025.yaml
name: section-5.4-line-delay-225
connections:
- {from: plant.p, to: outer.p, delay: 0.225}
- {from: plant.v, to: outer.v, delay: 0.225}
