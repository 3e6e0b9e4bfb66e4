# Risk service: prediction (prediction/), the risk field and maps (risk/), the node.
add_subdirectory(prediction)
add_subdirectory(risk)
add_subdirectory(node)
