# Four-arm roundabout (counter-clockwise ring, entries yield to the ring).
name: roundabout
description: roundabout, 50 participants, CAVs south->north and east->south
world: generated
seed: 31
duration_s: 60
layout: {kind: roundabout}
traffic: {target_participants: 50, arrival_rate_per_arm_hz: 0.1}
agents:
  - {id: cav1, kind: cav, from_arm: south, to_arm: north, distance_to_stop_line_m: 60}
  - {id: cav2, kind: cav, from_arm: east, to_arm: south, distance_to_stop_line_m: 70}
  - {id: rsu1, kind: rsu, corner: ne}
  - {id: rsu2, kind: rsu, corner: sw}
