# T-junction: east-west major road, stop sign on the southern minor road.
name: t_junction
description: T-junction, 40 participants, CAV turning left out of the minor road, CAV on the major road
world: generated
seed: 21
duration_s: 60
layout: {kind: t_junction}
traffic: {target_participants: 40, arrival_rate_per_arm_hz: 0.08}
agents:
  - {id: cav1, kind: cav, from_arm: south, to_arm: west, distance_to_stop_line_m: 50}
  - {id: cav2, kind: cav, from_arm: east, to_arm: west, distance_to_stop_line_m: 80}
  - {id: rsu1, kind: rsu, corner: sw}
  - {id: rsu2, kind: rsu, corner: n}
