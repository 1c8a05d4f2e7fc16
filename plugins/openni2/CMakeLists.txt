# openni2: OpenNI2 RGB-D cameras, built when libopenni2 is found (pkg-config);
# what needs no hardware is in sdk/support/depth_camera.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LIBOPENNI2 QUIET IMPORTED_TARGET libopenni2)
endif()
if(LIBOPENNI2_FOUND)
  aom_add_plugin(aom_openni2 SOURCES openni2.cpp LINK_LIBRARIES aom::depth_camera PkgConfig::LIBOPENNI2)
  message(STATUS "openni2: libopenni2 ${LIBOPENNI2_VERSION} found")
else()
  message(STATUS "openni2 is not built: libopenni2 not found (apt-get install libopenni2-dev)")
endif()
