# Live RGB-D cameras. aom_depth_sensor_core holds what needs no hardware (raw
# buffers to RgbdFrame, registration, raw dumps) and is built always, so the
# tests run everywhere; kinect_v1 is built when libfreenect is found.
add_library(aom_depth_sensor_core STATIC depth_sensor.cpp)
target_include_directories(aom_depth_sensor_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aom_depth_sensor_core PUBLIC aom::sdk aom_recording)
set_target_properties(aom_depth_sensor_core PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LIBFREENECT QUIET IMPORTED_TARGET libfreenect)
endif()
if(LIBFREENECT_FOUND)
  aom_add_plugin(aom_kinect SOURCES kinect_v1.cpp LINK_LIBRARIES aom_depth_sensor_core PkgConfig::LIBFREENECT)
  message(STATUS "kinect_v1: libfreenect ${LIBFREENECT_VERSION} found")
else()
  message(STATUS "kinect_v1 is not built: libfreenect not found (apt-get install libfreenect-dev)")
endif()
