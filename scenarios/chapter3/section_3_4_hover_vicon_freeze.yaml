# Section 3.4 hover (the shipped section_3_4_hover.yaml) with a sensor fault: the Vicon position the outer loop
# receives freezes for 0.5 s at t = 8 s (the motion-capture system loses the markers and repeats its last
# sample), while velocity and attitude keep arriving. At 8 s the vehicle is 2 cm from p_d and still closing in;
# the frozen position makes the loop act on a stale error, and the run parts from the shipped hover by at most
# 0.5 mm (near t = 9.7 s), identical before 8 s: the saturated, slow outer loop is forgiving of a short freeze.
# Lengthen it (events[0].fault.duration) to see where it is not. events.csv and the time plots mark the fault.
base: section_3_4_hover.yaml
name: section-3.4-hover-vicon-freeze
events:
- at: 8.0
  description: Vicon position freezes (0.5 s)
  fault: {connection: plant.p -> outer.p, kind: stuck, duration: 0.5}
