# Chapter 4: the unknown-delay predictor (4.30)-(4.31) of Section 4.5.1 (circle with sinusoidal height and yaw)
# for three delay estimates D0: the largest true Vicon delay it tolerates. LMIs (4.38) with K = -[2I, 3I] and
# the printed K~_e guarantee D in [D0 - dD, D0 + dD]; the largest dD they admit (orchestrator lmi unknown-delay
# --d0 D0 --kp 2 --kv 3) is 0.1171 s for D0 = 0.12, 0.0763 s for 0.18 and 0.0369 s for 0.24, so the guaranteed
# upper delays are 0.237, 0.256 and 0.277 s. (The LMI's dD is for the LMI's own optimal gain; the printed K~_e
# admits slightly less.)
name: chapter4-unknown-delay-d0
thesis: Section 4.5.1, Figures 4.5-4.6, (4.30)-(4.31), (4.38)
scenario: ../chapter4/section_4_5_1_unknown_delay.yaml
set:
  stop_time: 40.0
delay:
  links: [0, 1]
  range: [0.0, 1.0]
  tolerance: 0.01
  spot_check: 2
variations:
  grid:
    pred.delay_estimate: [0.12, 0.18, 0.24]
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0
  window: 10.0                   # s, about half a lap of the circle (22 s) and the height sinusoid (15.7 s)
  bound: 0.1                     # m: tracking the circle within 10 cm over the final window
  growth: 1.2                    # a periodic tracking error varies between windows; growth beyond 20 % is not bounded
theory:
  - {when: {pred.delay_estimate: 0.12}, values: {lmi_4_38_upper: 0.2371}}
  - {when: {pred.delay_estimate: 0.18}, values: {lmi_4_38_upper: 0.2563}}
  - {when: {pred.delay_estimate: 0.24}, values: {lmi_4_38_upper: 0.2769}}
