# Validation worlds of the learned predictors (docs/models.md): model selection and the
# recorded validation metrics. Seeds 30001-30702, never trained on.
suite: validation
entries:
  - {scenario: ../scenarios/crossroad_signal.yaml, seeds: [30001, 30002]}
  - {scenario: ../scenarios/crossroad_signal_dense.yaml, seeds: [30101, 30102]}
  - {scenario: ../scenarios/crossroad_stop.yaml, seeds: [30201, 30202]}
  - {scenario: ../scenarios/t_junction.yaml, seeds: [30301, 30302]}
  - {scenario: ../scenarios/t_junction_dense.yaml, seeds: [30401, 30402]}
  - {scenario: ../scenarios/roundabout.yaml, seeds: [30501, 30502]}
  - {scenario: ../scenarios/roundabout_dense.yaml, seeds: [30601, 30602]}
