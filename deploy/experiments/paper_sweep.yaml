# The paper's two studies on the embedded default scenario (crossroad_signal):
# Table 1 (3 perception modes x 5 predictors, with planners) and Figure 4 (EPA vs
# position noise, heading noise and delay, 5 predictors, one impairment at a time).
#   cooperrisk sweep deploy/experiments/paper_sweep.yaml --output out/sweep
# 15 + 80 runs; measured time on this machine: docs/experiments.md.
base: default.yaml
table1:
  perception: [v2x, single, gt]
  predictors: [cv, lstm, map, cooperrisk_marginal, cooperrisk]
figure4:
  predictors: [cv, lstm, map, cooperrisk_marginal, cooperrisk]
  position_noise_m: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
  heading_noise_deg: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
  delay_s: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
