# Base of smoke_sweep.yaml: the embedded default scenario, 6 s.
name: smoke
duration_s: 6
predictor: map
