# Bases chain: the lossy hover of variant_lossy_hover.yaml, plus a Vicon freeze at 8 s (events are appended to the
# base's) and the controller's received position recorded (record.variables are appended too).
base: variant_lossy_hover.yaml
name: section-3.4-hover-lossy-vicon-freeze
events:
  - at: 8.0
    fault: {connection: "plant.p -> outer.p", kind: stuck, duration: 0.5}
record:
  variables: [outer.p]
