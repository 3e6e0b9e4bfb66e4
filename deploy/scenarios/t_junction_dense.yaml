# T-junction with long arms and heavy demand.
name: t_junction_dense
description: T-junction, 250 m arms, up to 90 participants
world: generated
seed: 22
duration_s: 60
warmup_s: 90
layout: {kind: t_junction, approach_length_m: 250}
traffic: {target_participants: 90, arrival_rate_per_arm_hz: 0.45}
agents:
  - {id: cav1, kind: cav, from_arm: west, to_arm: south, distance_to_stop_line_m: 90}
  - {id: cav2, kind: cav, from_arm: south, to_arm: east, distance_to_stop_line_m: 40}
  - {id: rsu1, kind: rsu, corner: se}
  - {id: rsu2, kind: rsu, corner: n}
