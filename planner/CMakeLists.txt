# The planner (paper Section III-D): the risk-aware MPC library and the planner node.
add_subdirectory(mpc)
add_subdirectory(node)
