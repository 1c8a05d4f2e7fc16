# In the aom tree the example is built for the tests but not installed.
if(NOT CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR OR NOT PROJECT_NAME STREQUAL "aom_examples")
  set(install_flag NO_INSTALL)
endif()
aom_add_plugin(aom_example_logging_arm VERSION 1.0.0 SOURCES logging_arm.cpp ${install_flag})
