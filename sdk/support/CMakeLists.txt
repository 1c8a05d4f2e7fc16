# Support libraries: installed with the SDK and exported in its CMake package
# (find_package(aom COMPONENTS recording depth_camera box_frame) gives
# aom::recording, aom::depth_camera and aom::box_frame), used by the host and by plugins alike. Unlike the SDK
# they are libraries and may depend on more than std and Eigen, so a plugin
# links one only when it asks for it.
add_subdirectory(recording)
add_subdirectory(depth_camera)
add_subdirectory(box_frame)
