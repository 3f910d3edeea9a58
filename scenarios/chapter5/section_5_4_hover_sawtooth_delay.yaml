# Section 5.4 hovering at [0, 0, -1] m with the N^psi nested-saturation controller (5.4) (Table 5.1: M2 = 5.0,
# M1 = 0.72, L = M, hard saturation) over a sampled network: the Vicon position and velocity reach the
# controller with a sawtooth delay that rises from 0.025 s to 0.225 s at the rate of time and drops back every
# 0.2 s, i.e. a network that delivers a fresh measurement every 0.2 s, 25 ms after it was taken, and holds it in
# between (the time-varying delay d(t) of the sampled-data literature; the thesis' Section 5.3 takes a constant
# D). The receiver sees p(t - d(t)) exactly on the grid. Compare with section_5_4_hover_delay_025/125/225 (the
# constant delays at the sawtooth's bottom, middle and top) and with the tolerable constant delay of Section 5.3
# (about 0.14 s for these bounds).
base: section_5_4_hover_delay_025.yaml
name: section-5.4-hover-sawtooth-delay
thesis: Section 5.4, Table 5.1; Section 5.3 (constant D); Chapter 6 (time-varying delay)
connections:
- {from: plant.p, to: outer.p, channel: vicon_network}
- {from: plant.v, to: outer.v, channel: vicon_network}
channels:
  vicon_network:
    delay:
      sawtooth: {low: 0.025, high: 0.225}
