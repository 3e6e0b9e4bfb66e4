# The default deployment with mixed vendors, as deploy/docker/compose.yaml: the vehicles
# (CAV agents and their planners) on Cyclone DDS, the roadside (roadside agents, fusion,
# risk service), the world and the recorder on Fast DDS. One host.
# Paths are relative to this file. Run from the repository root (after a build):
#   cooperrisk launch deploy/deployments/mixed_vendor.yaml
# Ctrl-C (or duration_s) stops all: SIGTERM, then SIGKILL after stop_grace_s.
# docs/deployment.md ("cooperrisk launch") describes every key.
dds: ../dds/one_host.yaml
loopback: false
ready_timeout_s: 60
duration_s: 0           # until Ctrl-C; the world itself ends with the scenario (60 s)
stop_grace_s: 10
monitor_bus: fastdds
processes:
  - {name: recorder, role: recorder, config: default/recorder_host.yaml, bus: fastdds, restart: never}
  - {name: cav1, role: agent, config: default/cav1.yaml, bus: cyclone, restart: on-failure, max_restarts: 3}
  - {name: cav2, role: agent, config: default/cav2.yaml, bus: cyclone, restart: on-failure, max_restarts: 3}
  - {name: rsu1, role: agent, config: default/rsu1.yaml, bus: fastdds, restart: on-failure, max_restarts: 3}
  - {name: rsu2, role: agent, config: default/rsu2.yaml, bus: fastdds, restart: on-failure, max_restarts: 3}
  - {name: fusion, role: fusion_server, config: default/fusion.yaml, bus: fastdds, restart: on-failure, max_restarts: 3}
  - {name: risk, role: risk_service, config: default/risk.yaml, bus: fastdds, restart: on-failure, max_restarts: 3}
  - {name: planner_cav1, role: planner, config: default/planner_cav1.yaml, bus: cyclone, restart: on-failure, max_restarts: 3}
  - {name: planner_cav2, role: planner, config: default/planner_cav2.yaml, bus: cyclone, restart: on-failure, max_restarts: 3}
  # The world ends with the scenario (exit 0): never restarted; it ticks in wall time, so
  # the others are ready at its first ticks.
  - {name: world, role: world, config: default/world.yaml, bus: fastdds, restart: never}
