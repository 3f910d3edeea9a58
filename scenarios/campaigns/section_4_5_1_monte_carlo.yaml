# Section 4.5.1 over a slower radio, Monte-Carlo: the loop of Figure 4.4 (K = -[2I, 3I], ideal-attitude plant) with
# the predictor (4.14a) designed for D = 0.2 s switched on and off (DLY_PRED_ON), and the Vicon position and
# velocity sent over one radio channel (vicon_radio of section_4_5_1_known_delay_predictor_jitter_loss.yaml), in
# order, with +-0.02 s uniform jitter per packet and Gilbert-Elliott loss in fades of 25 packets (25 ms) on average.
# Its base delay is 0.4 s, twice the one the predictor assumes, near the 0.444 s margin of the loop without the
# predictor: at 0.2 s the loop has so much margin that loss up to 90 % changes nothing measurable (the deviation
# below is the initial transient's tail, 7 mm, at every rate, on and off).
# 2 predictor settings x 10 loss rates, 0 to 0.9, x 500 seeds = 10 000 runs: every seed draws its own jitter and
# loss realisation, and the same seeds run at every loss rate and setting (common random numbers), so the
# results differ by the rate and the predictor, not by the draws.
# What the report gives against the loss rate (report/margins.md, fractions.csv, deviations.csv):
#   * the fraction of the 500 runs that stay stable (bounded within 0.3 m of the hover point over the final 2 s
#     and not growing over the 2 s before);
#   * quantiles (median, 90 %, 99 %, largest) of each run's largest position error |p - p_d| over its final 2 s:
#     how far the vehicle still is from the hover point when held samples grow old. Probed on 3 seeds: without
#     the predictor 23 mm at no loss, 29-32 mm at 50 %, 34-41 mm at 90 %; with it (wrong by 0.2 s) 9, 10-11 and
#     10-12 mm;
#   * the "margin": the largest loss rate below the first one at which fewer than 99 % of the runs are stable.
# Every value runs in one round (multisection with a point at every interior grid value, the ends as extra), so
# the search asks for all 10 000 runs at once and both workers stay busy. Runs are 6 s (the criterion compares
# [4, 6] s with [2, 4] s), on the native twins. Wall time: docs/how-to/monte-carlo-campaign.md. A quick look:
# orchestrator campaign run scenarios/campaigns/section_4_5_1_monte_carlo.yaml --repetitions 10 (200 runs).
name: section-4.5.1-monte-carlo
thesis: Section 4.5.1, Figure 4.4, (4.14a), (4.19); Chapter 6 (networked delay)
description: Fraction of stable runs and hover deviation quantiles against the Gilbert-Elliott loss rate of the
  Section 4.5.1 Vicon radio at 0.4 s +- 0.02 s (25 ms fades), predictor (designed for 0.2 s) on and off, over 500
  jitter and loss seeds per rate.
scenario: ../chapter4/section_4_5_1_known_delay_predictor_jitter_loss.yaml
set:
  implementation: native
  stop_time: 6.0
  channels.vicon_radio.delay: 0.4       # s; the jitter (+-0.02 s uniform) and the in-order delivery as there
  channels.vicon_radio.loss.burst: 25   # packets of 1 ms: radio fades of 25 ms on average
search:
  parameter: channels.vicon_radio.loss.rate
  range: [0.0, 0.9]
  resolution: 0.1
  tolerance: 0.1
  method: multisection
  points: 8                      # the 8 interior rates in the first round ...
  extra: [0.0, 0.9]              # ... and both ends: every rate runs, whatever the verdicts
repetitions: {count: 500, stable_fraction: 0.99}
variations:
  grid:
    predictor:
      - {value: "off", set: {pred.enabled: false}}
      - {value: "on", set: {pred.enabled: true}}
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0
  window: 2.0
  bound: 0.3                     # m, about the initial offset (0.2 m)
  growth: 1.0
  deviation:                     # the largest |p - p_d| over the final 2 s of each run
    signals: ["plant.p[1] - ref.p_d[1]", "plant.p[2] - ref.p_d[2]", "plant.p[3] - ref.p_d[3]"]
    fraction: 0.3333333333333333
