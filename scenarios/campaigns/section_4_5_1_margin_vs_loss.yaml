# Section 4.5.1 (Figure 4.4's loop, K = -[2I, 3I], ideal-attitude plant): how much Vicon latency the loop
# tolerates when the radio also drops packets. The Vicon position and velocity reach the predictor over one
# channel (vicon_radio: one realisation for both links, the receiver holding the last sample received); the
# delay search sets that channel's base delay, and the grid varies its Gilbert-Elliott loss rate, in fades of
# 25 packets (25 ms) on average. The base scenario's +-0.02 s jitter is switched off, so at loss 0 the channel is
# the plain delay line and the margin the constant-delay one:
#   * predictor off (DLY_PRED_ON = 0): e'' = -2 e(t - D) - 3 e'(t - D), exact linear margin 0.442 s;
#   * predictor on, its internal delay fixed at the design value 0.2 s while the true delay varies (LMI (4.19)
#     guarantees the prediction error up to D_max = 0.300 s when the predictor knows the delay).
# A lost packet makes the held sample older, so the margin falls with the loss rate. Measured (tolerance 2 ms):
#   loss rate         0      0.1    0.2    0.4
#   predictor off     0.444  0.440  0.440  0.431 s
#   predictor on      0.837  0.835  0.831  0.829 s
# (the constant-delay section_4_5_1_known_delay_predictor.yaml under the same search: 0.444 and 0.837 s, as at loss 0).
# Runs are 10 s instead of the scenario's 20 s (the criterion compares the last two 3 s windows): 8 variations
# x 9 runs = 72 runs, 130 s on 2 cores.
name: section-4.5.1-margin-vs-loss
thesis: Section 4.5.1, Figure 4.4, (4.14a), (4.19); Chapter 6 (networked delay)
description: Margin in base delay of the Vicon radio against its Gilbert-Elliott loss rate, predictor on and off.
scenario: ../chapter4/section_4_5_1_known_delay_predictor_jitter_loss.yaml
set:
  stop_time: 10.0
  channels.vicon_radio.jitter: null     # a constant base delay: loss is the only impairment
  channels.vicon_radio.loss.burst: 25   # packets of 1 ms: radio fades of 25 ms on average
delay:
  links: [0, 1]                  # plant.p -> pred.p_D and plant.v -> pred.v_D: both name channel vicon_radio
  range: [0.0, 1.0]
  tolerance: 0.002
variations:
  grid:
    predictor:
      - {value: "off", set: {pred.enabled: false}}
      - {value: "on", set: {pred.enabled: true}}
    channels.vicon_radio.loss.rate: [0.0, 0.1, 0.2, 0.4]
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0
  window: 3.0
  bound: 0.3                     # m, about the initial offset (0.2 m)
  growth: 1.0
theory:
  - {when: {predictor: "off", channels.vicon_radio.loss.rate: 0.0}, values: {exact_linear: 0.4420}}
  - {when: {predictor: "on", channels.vicon_radio.loss.rate: 0.0}, values: {lmi_4_19: 0.3001}}
