# Roundabout at saturation.
name: roundabout_dense
description: roundabout, 200 m arms, up to 100 participants
world: generated
seed: 32
duration_s: 60
warmup_s: 90
layout: {kind: roundabout, approach_length_m: 200}
traffic: {target_participants: 100, arrival_rate_per_arm_hz: 0.45}
agents:
  - {id: cav1, kind: cav, from_arm: west, to_arm: north, distance_to_stop_line_m: 80}
  - {id: cav2, kind: cav, from_arm: north, to_arm: south, distance_to_stop_line_m: 60}
  - {id: rsu1, kind: rsu, corner: nw}
  - {id: rsu2, kind: rsu, corner: se}
