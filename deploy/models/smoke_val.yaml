suite: smoke_val
entries:
  - {scenario: ../scenarios/t_junction.yaml, seeds: [40002]}
