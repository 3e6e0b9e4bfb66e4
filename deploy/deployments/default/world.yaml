# Default deployment (docs/deployment.md): the world process. Publishes v2x/clock and
# v2x/ground_truth of the crossroad scenario at 10 Hz of wall time (real_time_factor 1)
# and drives the CAVs by their planners' v2x/plan (closed loop); exits 0 at the
# scenario's end (60 s). Paths are relative to this file.
scenario: ../../scenarios/crossroad_signal.yaml
duration_s: null
real_time_factor: 1.0
world:
  node_name: world
  rate_hz: 10.0
  closed_loop: true
