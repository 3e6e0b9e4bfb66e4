add_subdirectory(metrics)
add_subdirectory(prediction_data)
add_subdirectory(render)
add_subdirectory(pipeline)
