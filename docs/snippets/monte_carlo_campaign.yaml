# Recipe "a Monte-Carlo campaign": the delay margin of the lossy Vicon radio (lossy_vicon_link.yaml) when it
# loses 30 % of the packets in fades of 10 on average, over 8 realisations of the loss. Every delay the search tries runs with the scenario's seed and
# the 7 after it (1 .. 8; the same seeds at every delay: common random numbers), and counts as stable when at
# least 7 of the 8 runs are.
name: docs-monte-carlo
scenario: lossy_vicon_link.yaml
set:
  stop_time: 15.0
  channels.vicon_radio.loss.rate: 0.3
  channels.vicon_radio.loss.burst: 10
delay:
  links: [0, 1]                  # both name channel vicon_radio: the search sets its base delay
  range: [0.0, 1.0]
  tolerance: 0.02
repetitions: {count: 8, stable_fraction: 0.875}
stability:
  signals: ["plant.p - ref.p_d"]
  diverge_above: 2.0
  window: 3.0
  bound: 0.3
  growth: 1.0
