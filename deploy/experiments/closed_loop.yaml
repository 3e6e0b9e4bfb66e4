# The CAVs drive the risk-aware plans (closed loop): collisions, progress, comfort.
#   cooperrisk run deploy/experiments/closed_loop.yaml
name: closed_loop
scenario: ../scenarios/roundabout.yaml
duration_s: 30
predictor: map
closed_loop: true
