# aom_recording (aom::recording): recordings in the TUM RGB-D layout (writer
# for `aom run --record`, reader for the replay plugins, camera.yaml for the
# live cameras). Static and position-independent, with hidden symbols, so that
# a plugin library links it without exporting it.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(aom_recording STATIC
  src/camera_file.cpp
  src/images.cpp
  src/image_check.cpp
  src/tum_lists.cpp
  src/actions.cpp
  src/mesh_ply.cpp
  src/writer.cpp
  src/reader.cpp)
add_library(aom::recording ALIAS aom_recording)
set_target_properties(aom_recording PROPERTIES EXPORT_NAME recording POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(aom_recording PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aom_recording
  PUBLIC aom::sdk
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json)

install(DIRECTORY include/aom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT sdk)
install(TARGETS aom_recording EXPORT aomRecordingTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sdk)
install(EXPORT aomRecordingTargets NAMESPACE aom:: DESTINATION ${AOM_CMAKE_INSTALL_DIR} COMPONENT sdk)
