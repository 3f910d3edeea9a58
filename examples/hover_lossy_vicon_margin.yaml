# How late the lossy Vicon radio of hover_lossy_vicon.yaml may deliver before the Section 3.4 hover is lost: the
# search sets the radio's base delay (both links, one channel) and keeps its packet loss. Measured: margin
# 0.531 s (bracket 0.531 .. 0.538 s), 7 runs, 11 to 14 s on 2 cores. Beyond it the hover does not diverge: the
# saturations hold it in a lasting oscillation (0.42 m at 0.538 s, 1.4 m at 0.75 s), which the criterion rejects.
# The loop's linear-region margin, without the inner loop, motor lag or loss, is 0.762 s (tests/test_examples.py).
name: hover-lossy-vicon-margin
scenario: hover_lossy_vicon.yaml
delay:
  links: ["plant.p -> outer.p", "plant.v -> outer.v"]
  range: [0.0, 1.0]
  tolerance: 0.01
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 3.0             # m, the scenario's own divergence distance
  window: 5.0
  bound: 1.0                     # m: over the final 5 s of the 20 s flight closer than the start (1.47 m) ...
  growth: 1.0                    # ... and not growing: near the margin the envelope's trend decides, not the bound
