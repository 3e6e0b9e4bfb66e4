# Default deployment (docs/deployment.md): the risk-aware MPC planner of cav1, over the
# risk maps of the risk service; its plans drive cav1 in the world (closed loop).
node_name: planner_cav1
ego_id: cav1
scenario: ../../scenarios/crossroad_signal.yaml
