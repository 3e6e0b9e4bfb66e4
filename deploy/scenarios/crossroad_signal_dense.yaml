# Four-way signalised crossroad at saturation: 80+ participants, queues on every arm.
name: crossroad_signal_dense
description: signalised crossroad, long arms, up to 100 participants
world: generated
seed: 12
duration_s: 60
warmup_s: 90
layout: {kind: crossroad, control: signal, approach_length_m: 200}
traffic: {target_participants: 100, arrival_rate_per_arm_hz: 0.5}
agents:
  - {id: cav1, kind: cav, from_arm: west, to_arm: east, distance_to_stop_line_m: 80}
  - {id: cav2, kind: cav, from_arm: north, to_arm: west, distance_to_stop_line_m: 50}
  - {id: rsu1, kind: rsu, corner: nw}
  - {id: rsu2, kind: rsu, corner: se}
