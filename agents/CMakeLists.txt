add_subdirectory(perception)
add_subdirectory(perception_model)
add_subdirectory(link)
add_subdirectory(node)
