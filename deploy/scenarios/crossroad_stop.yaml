# Four-way all-way-stop crossroad: everyone stops, first come first served.
name: crossroad_stop
description: all-way-stop crossroad, 40 participants, CAVs north->south and west->north (left turn)
world: generated
seed: 13
duration_s: 60
layout: {kind: crossroad, control: all_way_stop}
traffic: {target_participants: 40, arrival_rate_per_arm_hz: 0.07}
agents:
  - {id: cav1, kind: cav, from_arm: north, to_arm: south, distance_to_stop_line_m: 60}
  - {id: cav2, kind: cav, from_arm: west, to_arm: north, distance_to_stop_line_m: 40}
  - {id: rsu1, kind: rsu, corner: ne}
  - {id: rsu2, kind: rsu, corner: sw}
