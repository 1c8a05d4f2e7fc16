# One folder per plugin library.
add_subdirectory(fixtures)
add_subdirectory(sim)
add_subdirectory(table_cluster)
add_subdirectory(opencv_features)
add_subdirectory(registration)
add_subdirectory(loop_optimizers)
