# Default deployment (docs/deployment.md): the risk service. Predictions by the learned
# CooperRisk predictor (its weights: deploy/models/cooperrisk.safetensors, found at the
# path compiled into the executable, which the image keeps) and temporal risk maps for
# both egos, uint16-quantised (half the bytes of float32 on the wire).
node_name: risk
scenario: ../../scenarios/crossroad_signal.yaml
predictor: cooperrisk
egos: [cav1, cav2]
risk_map: {encoding: uint16}
