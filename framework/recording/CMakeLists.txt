# aom_recording: recordings in the TUM RGB-D layout (writer for `aom run
# --record`, reader for the replay plugins). Static and position-independent,
# with hidden symbols, so that a plugin library links it without exporting it.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(aom_recording STATIC src/recording.cpp src/image_check.cpp)
target_include_directories(aom_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aom_recording
  PUBLIC aom::sdk
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json)
set_target_properties(aom_recording PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
