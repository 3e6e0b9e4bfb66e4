# A small sweep for a quick look (and the test suite): 2 x 2 Table-1 runs and two
# Figure-4 curves with two levels per impairment, 6 s each.
#   cooperrisk sweep deploy/experiments/smoke_sweep.yaml --output out/smoke_sweep
base: smoke_base.yaml
table1:
  perception: [v2x, single]
  predictors: [cv, map]
figure4:
  predictors: [cv, map]
  position_noise_m: [0.0, 1.0]
  heading_noise_deg: [0.0, 1.0]
  delay_s: [0.0, 0.5]
