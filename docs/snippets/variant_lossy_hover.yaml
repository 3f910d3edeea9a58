# Recipe "scenario variants": the Section 3.4 hover with its Vicon position and velocity over a radio that delays
# them 20 ms and loses 5 % of the packets. Everything else comes from the base file.
base: ../../scenarios/chapter3/section_3_4_hover.yaml
name: section-3.4-hover-lossy-vicon
connections:                          # merged by their `to` end: these two replace the base's links into outer
  - {from: plant.p, to: outer.p, channel: vicon_radio}
  - {from: plant.v, to: outer.v, channel: vicon_radio}
channels:
  vicon_radio: {delay: 0.02, loss: {model: bernoulli, rate: 0.05}}
