# Default deployment (docs/deployment.md): the risk-aware MPC planner of cav2, over the
# risk maps of the risk service; its plans drive cav2 in the world (closed loop).
node_name: planner_cav2
ego_id: cav2
scenario: ../../scenarios/crossroad_signal.yaml
