# The grid measured in docs/experiments.md ("Measured"), on the embedded default
# scenario: Table 1 (3 perception modes x 5 predictors, with planners) and Figure 4 on a
# reduced grid (position noise 0, 0.5, 1 m; heading noise 0, 1 deg; delay 0, 500 ms; one
# impairment at a time). 15 + 25 runs.
#   cooperrisk sweep deploy/experiments/docs_sweep.yaml --output out/docs_sweep
base: default.yaml
table1:
  perception: [v2x, single, gt]
  predictors: [cv, lstm, map, cooperrisk_marginal, cooperrisk]
figure4:
  predictors: [cv, lstm, map, cooperrisk_marginal, cooperrisk]
  position_noise_m: [0.0, 0.5, 1.0]
  heading_noise_deg: [0.0, 1.0]
  delay_s: [0.0, 0.5]
