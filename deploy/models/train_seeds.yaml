# Training worlds of the learned predictors (docs/models.md): every generated layout,
# seeds 20001-20708. Disjoint from validation_seeds.yaml and from the held-out suite
# (deploy/scenarios/heldout_seeds.yaml, seeds 9101-9405); cooperrisk-train checks the first.
suite: train
entries:
  - {scenario: ../scenarios/crossroad_signal.yaml, seeds: [20001, 20002, 20003, 20004, 20005, 20006, 20007, 20008]}
  - {scenario: ../scenarios/crossroad_signal_dense.yaml, seeds: [20101, 20102, 20103, 20104, 20105, 20106, 20107, 20108]}
  - {scenario: ../scenarios/crossroad_stop.yaml, seeds: [20201, 20202, 20203, 20204, 20205, 20206, 20207, 20208]}
  - {scenario: ../scenarios/t_junction.yaml, seeds: [20301, 20302, 20303, 20304, 20305, 20306, 20307, 20308]}
  - {scenario: ../scenarios/t_junction_dense.yaml, seeds: [20401, 20402, 20403, 20404, 20405, 20406, 20407, 20408]}
  - {scenario: ../scenarios/roundabout.yaml, seeds: [20501, 20502, 20503, 20504, 20505, 20506, 20507, 20508]}
  - {scenario: ../scenarios/roundabout_dense.yaml, seeds: [20601, 20602, 20603, 20604, 20605, 20606, 20607, 20608]}
