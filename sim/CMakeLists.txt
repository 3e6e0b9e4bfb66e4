add_subdirectory(traffic)
