# kinect_v1: a Kinect v1 through libfreenect, built when libfreenect is found;
# what needs no hardware is in sdk/support/depth_camera.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LIBFREENECT QUIET IMPORTED_TARGET libfreenect)
endif()
if(LIBFREENECT_FOUND)
  aom_add_plugin(aom_kinect SOURCES kinect_v1.cpp LINK_LIBRARIES aom::depth_camera PkgConfig::LIBFREENECT)
  message(STATUS "kinect_v1: libfreenect ${LIBFREENECT_VERSION} found")
else()
  message(STATUS "kinect_v1 is not built: libfreenect not found (apt-get install libfreenect-dev)")
endif()
