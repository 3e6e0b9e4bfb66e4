# Held-out evaluation suite: the shipped scenarios with seeds no test or training run
# uses. An experiment runs each scenario once per seed (the file's own seed replaced).
suite: heldout
entries:
  - {scenario: crossroad_signal.yaml, seeds: [9101, 9102, 9103, 9104, 9105]}
  - {scenario: crossroad_stop.yaml, seeds: [9201, 9202, 9203, 9204, 9205]}
  - {scenario: t_junction.yaml, seeds: [9301, 9302, 9303, 9304, 9305]}
  - {scenario: roundabout.yaml, seeds: [9401, 9402, 9403, 9404, 9405]}
