add_subdirectory(traffic)
add_subdirectory(lidar)
