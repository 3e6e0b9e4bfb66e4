# Four-way signalised crossroad, medium traffic; two CAVs cross it, two roadside units.
name: crossroad_signal
description: signalised crossroad, 50 participants, CAVs south->north and east->south (left turn)
world: generated
seed: 11
duration_s: 60
layout: {kind: crossroad, control: signal, signal: {green_s: 20, yellow_s: 3, all_red_s: 2, offset_s: 8}}
traffic: {target_participants: 50, arrival_rate_per_arm_hz: 0.1}
agents:
  - {id: cav1, kind: cav, from_arm: south, to_arm: north, distance_to_stop_line_m: 70}
  - {id: cav2, kind: cav, from_arm: east, to_arm: south, distance_to_stop_line_m: 60}
  - {id: rsu1, kind: rsu, corner: ne, mast_height_m: 5}
  - {id: rsu2, kind: rsu, corner: sw, mast_height_m: 5}
