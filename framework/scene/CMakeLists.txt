# aom_scene: real frames in. The table plane found in the data (PCL RANSAC),
# the table frame it gives or the check of a given calibration, the objects
# above it, the segmentation overlay (OpenCV), and `aom import` of organised
# PCD clouds, TIFF pairs and TUM RGB-D folders into the recording layout.
# PCL stays in table_plane.cpp and pcd_frames.cpp.
find_package(PCL 1.13 REQUIRED COMPONENTS common io sample_consensus segmentation)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)

add_library(aom_scene STATIC
  src/table_plane.cpp
  src/table_frame.cpp
  src/scene_objects.cpp
  src/overlay.cpp
  src/segmentation_view.cpp
  src/pcd_frames.cpp
  src/image_frames.cpp
  src/import.cpp)
target_include_directories(aom_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(aom_scene SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(aom_scene PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(aom_scene PUBLIC aom::sdk
  PRIVATE aom::recording ${PCL_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp)
set_target_properties(aom_scene PROPERTIES POSITION_INDEPENDENT_CODE ON)
# PCL's Eigen code trips GCC 12's -Warray-bounds with false positives.
target_compile_options(aom_scene PRIVATE -Wno-array-bounds)
