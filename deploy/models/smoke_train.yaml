# The CI smoke training (tests/risk/prediction.cmake): one short world each.
suite: smoke_train
entries:
  - {scenario: ../scenarios/crossroad_signal.yaml, seeds: [40001]}
