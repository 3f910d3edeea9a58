# Section 4.5.1, known delay (Figure 4.4) over a radio that jitters and drops packets: the same loop as
# section_4_5_1_known_delay_predictor.yaml (D = 0.2 s, predictor (4.14a) ON, K = -[2I, 3I]), with the Vicon
# position and velocity sent together over one channel (`channels: vicon_radio`, one realisation for both links):
#   delay:  0.2 s +- 0.02 s, uniform jitter per packet (the predictor still assumes exactly D = 0.2 s);
#   loss:   5 % of the packets, in bursts of 3 on average (Gilbert-Elliott); the predictor holds the last sample;
#   order:  in order (a late packet never replaces a newer one).
# The thesis assumes a constant delay (Chapter 6 names time-varying delay as future work). Measured: the hover
# converges as in the constant case (position error 5.2 cm at 2 s, 2.6 mm at 5 s, as there), while the
# prediction error z(t - D) - x_D after 5 s is 6e-5 instead of 2e-15: the predictor (4.14a) is exact only for
# the delay it was built for. summary.json "links" reports the realised delays, loss rate (4.7 % here) and the
# longest burst (18 packets).
# Delivered in order at 1 kHz, "0.2 +- 0.02 s" acts as about 0.188 s: a packet is superseded before it arrives
# whenever a later one drew a shorter delay, so 80 % of the packets that are not lost arrive stale and are
# discarded (summary.json links: stale_discarded 15324 of 19068 delivered, mean_age_s 0.1879, delay_s mean 0.185
# over the accepted packets; orchestrator run this file). The predictor still assumes 0.2 s.
base: section_4_5_1_known_delay_predictor.yaml
name: section-4.5.1-known-delay-predictor-jitter-loss
thesis: Section 4.5.1, Figure 4.4, (4.14a), (4.19); Chapter 6 (time-varying delay)
connections:
- {from: plant.p, to: pred.p_D, channel: vicon_radio}
- {from: plant.v, to: pred.v_D, channel: vicon_radio}
channels:
  vicon_radio:
    delay: 0.2
    jitter: {distribution: uniform, spread: 0.02}
    loss: {model: gilbert_elliott, rate: 0.05, burst: 3}
