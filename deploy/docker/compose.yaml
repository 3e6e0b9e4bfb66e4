# The default deployment as containers, one process per container (docs/deployment.md):
# the world, 2 CAV agents and 2 roadside agents, the fusion server, the risk service,
# one planner per CAV and the recorder, on one user-defined bridge network with the
# container DDS profile (UDP only, multicast discovery). Vehicles run Cyclone DDS,
# the roadside and the world Fast DDS: one domain, both vendors.
#
#   docker compose -p cooperrisk -f deploy/docker/compose.yaml up --build   # build and run
#   docker compose -p cooperrisk -f deploy/docker/compose.yaml logs -f fusion
#   docker compose -p cooperrisk -f deploy/docker/compose.yaml down         # SIGTERM: clean stop
#
# Configs (deploy/deployments/default) and DDS profiles (deploy/dds) are bind-mounted
# read-only over the image's copies, so editing them needs no rebuild. The recording
# goes to the named volume `recordings`. No top-level `name:` (docker-compose 1.29, the
# Debian package, rejects it): pass `-p cooperrisk` for the project name.

x-role: &role
  image: cooperrisk:0.1.0
  build:
    context: ../..
    dockerfile: deploy/docker/Dockerfile
  networks: [v2x]
  volumes:
    - type: bind
      source: ../deployments/default
      target: /opt/cooperrisk/deploy/deployments/default
      read_only: true
    - type: bind
      source: ../dds
      target: /opt/cooperrisk/deploy/dds
      read_only: true
  # SIGTERM ends every role cleanly within a second (tests/system/check_roles.py).
  stop_signal: SIGTERM
  stop_grace_period: 10s
  restart: on-failure:3
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]

services:
  cav1:
    <<: *role
    command: [cooperrisk-agent, --config, /opt/cooperrisk/deploy/deployments/default/cav1.yaml,
              --bus, cyclone, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
  cav2:
    <<: *role
    command: [cooperrisk-agent, --config, /opt/cooperrisk/deploy/deployments/default/cav2.yaml,
              --bus, cyclone, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
  rsu1:
    <<: *role
    command: [cooperrisk-agent, --config, /opt/cooperrisk/deploy/deployments/default/rsu1.yaml,
              --bus, fastdds, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
  rsu2:
    <<: *role
    command: [cooperrisk-agent, --config, /opt/cooperrisk/deploy/deployments/default/rsu2.yaml,
              --bus, fastdds, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
  fusion:
    <<: *role
    command: [cooperrisk-fusion, --config, /opt/cooperrisk/deploy/deployments/default/fusion.yaml,
              --bus, fastdds, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
  risk:
    <<: *role
    command: [cooperrisk-risk, --config, /opt/cooperrisk/deploy/deployments/default/risk.yaml,
              --bus, fastdds, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
  planner_cav1:
    <<: *role
    command: [cooperrisk-planner, --config, /opt/cooperrisk/deploy/deployments/default/planner_cav1.yaml,
              --bus, cyclone, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
  planner_cav2:
    <<: *role
    command: [cooperrisk-planner, --config, /opt/cooperrisk/deploy/deployments/default/planner_cav2.yaml,
              --bus, cyclone, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
  recorder:
    <<: *role
    command: [cooperrisk-recorder, --config, /opt/cooperrisk/deploy/deployments/default/recorder.yaml,
              --bus, cyclone, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
    volumes:
      - type: bind
        source: ../deployments/default
        target: /opt/cooperrisk/deploy/deployments/default
        read_only: true
      - type: bind
        source: ../dds
        target: /opt/cooperrisk/deploy/dds
        read_only: true
      - type: volume
        source: recordings
        target: /var/lib/cooperrisk/recordings
    # Never restarted: a second start would find its recording and refuse to replace it.
    restart: "no"
  world:
    <<: *role
    command: [cooperrisk-world, --config, /opt/cooperrisk/deploy/deployments/default/world.yaml,
              --bus, fastdds, --dds, /opt/cooperrisk/deploy/dds/container.yaml]
    # Last to start, so the scenario's first ticks find every subscriber; it exits 0 at
    # the scenario's end and is not restarted (the others keep running until `down`).
    depends_on: [cav1, cav2, rsu1, rsu2, fusion, risk, planner_cav1, planner_cav2, recorder]
    restart: "no"

networks:
  v2x:
    driver: bridge

volumes:
  recordings:
