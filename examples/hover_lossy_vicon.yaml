# The Section 3.4 hover with the Vicon position and velocity arriving over one radio link: 50 ms late, and 10 % of
# the packets lost in fades of 5 packets (5 ms) on average; the controller holds the last sample received.
base: ../scenarios/chapter3/section_3_4_hover.yaml
name: hover-lossy-vicon
channels:
  vicon_radio: {delay: 0.05, loss: {model: gilbert_elliott, rate: 0.1, burst: 5}}
connections:
  - {from: plant.p, to: outer.p, channel: vicon_radio}
  - {from: plant.v, to: outer.v, channel: vicon_radio}
