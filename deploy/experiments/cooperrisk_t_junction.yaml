# The learned CooperRisk predictor on the T-junction with a 200 ms, noisier V2X link.
#   cooperrisk run deploy/experiments/cooperrisk_t_junction.yaml --record t_junction.db
#   cooperrisk eval t_junction.db
name: cooperrisk_t_junction
scenario: ../scenarios/t_junction.yaml
duration_s: 20
perception: v2x
predictor: cooperrisk
link:
  latency_fixed_s: 0.2
  position_noise_m: 0.4
  heading_noise_deg: 0.4
