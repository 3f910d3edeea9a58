# Section 5.4 (Figures 5.4-5.6): the hover deviation radius against the Vicon delay, with the Section 3.4
# disturbances (wind, sensor noise, rotor torques) so that there is a deviation to measure. The delays
# 0.025, 0.125 and 0.225 s of the experiments are run for the trend (report/deviation_vs_delay.png); the search
# also finds the margin of the disturbed loop. Position and velocity links are delayed together by D (the
# base scenario's extra sample on the velocity is left out here).
name: section-5.4-deviation
thesis: Section 5.4, Figures 5.4-5.6, Table 5.1
scenario: ../chapter5/section_5_4_hover_delay_025_disturbed.yaml
set:
  stop_time: 20.0
delay:
  links: ["sensors.p_meas -> outer.p", "sensors.v_meas -> outer.v"]
  range: [0.0, 1.0]
  tolerance: 0.01
  spot_check: 0
  extra: [0.025, 0.125, 0.225]
variations:
  grid:
    seed: [54]
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0
  window: 5.0
  bound: 0.5
  growth: 1.0                    # not growing window over window
  deviation:
    signals: ["plant.p[1] - ref.p_d[1]", "plant.p[2] - ref.p_d[2]"]
    fraction: 0.5
