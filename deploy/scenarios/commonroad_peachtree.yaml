# Real traffic: the NGSIM recording at Peachtree St., Atlanta (CommonRoad 2020a, 6 s at
# 10 Hz, 9 vehicles). Two CAVs take over recorded vehicles; two roadside units watch
# the intersection.
name: commonroad_peachtree
description: NGSIM Peachtree St. recording replayed; cav1/cav2 are recorded vehicles 560/564
world: commonroad
duration_s: 6
replay:
  path: ../data/commonroad/USA_Peach-4_8_T-1.xml
  agents:
    - {id: cav1, kind: cav, take_over_obstacle_id: 560}
    - {id: cav2, kind: cav, take_over_obstacle_id: 564}
    - {id: rsu1, kind: rsu, x_m: 8.0, y_m: 8.0, yaw_rad: -2.36, mast_height_m: 6}
    - {id: rsu2, kind: rsu, x_m: -10.0, y_m: 32.0, yaw_rad: -0.8, mast_height_m: 6}
