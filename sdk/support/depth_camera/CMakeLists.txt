# aom_depth_camera (aom::depth_camera): what live RGB-D camera plugins share
# besides their driver calls: raw buffers to RgbdFrame, registration, raw
# dumps, and the DepthCamera base (pose file, raw dump, timeout, stamps).
# Needs no hardware, so it is built always and its tests run everywhere.
add_library(aom_depth_camera STATIC src/depth_sensor.cpp src/depth_camera.cpp)
add_library(aom::depth_camera ALIAS aom_depth_camera)
set_target_properties(aom_depth_camera PROPERTIES EXPORT_NAME depth_camera POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(aom_depth_camera PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aom_depth_camera PUBLIC aom::sdk PRIVATE aom::recording)

install(DIRECTORY include/aom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT sdk)
install(TARGETS aom_depth_camera EXPORT aomDepthCameraTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT sdk)
install(EXPORT aomDepthCameraTargets NAMESPACE aom:: DESTINATION ${AOM_CMAKE_INSTALL_DIR} COMPONENT sdk)
