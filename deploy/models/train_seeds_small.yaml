# A third of train_seeds.yaml (the first 3 seeds of every layout): the training worlds of
# the shipped transformers, which had to fit the session's budget (docs/models.md).
suite: train_small
entries:
  - {scenario: ../scenarios/crossroad_signal.yaml, seeds: [20001, 20002, 20003]}
  - {scenario: ../scenarios/crossroad_signal_dense.yaml, seeds: [20101, 20102, 20103]}
  - {scenario: ../scenarios/crossroad_stop.yaml, seeds: [20201, 20202, 20203]}
  - {scenario: ../scenarios/t_junction.yaml, seeds: [20301, 20302, 20303]}
  - {scenario: ../scenarios/t_junction_dense.yaml, seeds: [20401, 20402, 20403]}
  - {scenario: ../scenarios/roundabout.yaml, seeds: [20501, 20502, 20503]}
  - {scenario: ../scenarios/roundabout_dense.yaml, seeds: [20601, 20602, 20603]}
