# Fusion server: late fusion (fusion/), tracking (tracking/), the node and its process.
add_subdirectory(fusion)
add_subdirectory(tracking)
add_subdirectory(node)
