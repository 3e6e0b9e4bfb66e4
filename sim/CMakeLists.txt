add_subdirectory(traffic)
add_subdirectory(lidar)
add_subdirectory(scenario)
add_subdirectory(world)
