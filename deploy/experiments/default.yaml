# The default experiment: the embedded crossroad_signal scenario, V2X late fusion, the
# map predictor, the planners open loop (CR against the risk-blind baseline).
#   cooperrisk run deploy/experiments/default.yaml
# Every key and its default: cooperrisk config defaults run
name: default
duration_s: 20
perception: v2x
predictor: map
