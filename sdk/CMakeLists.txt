# The plugin SDK: headers only (standard library + Eigen), a CMake package
# (find_package(aom)) and the aom_add_plugin() function.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)  # aom/parallel.hpp

add_library(aom_sdk INTERFACE)
add_library(aom::sdk ALIAS aom_sdk)
set_target_properties(aom_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(aom_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(aom_sdk INTERFACE Eigen3::Eigen Threads::Threads)
target_compile_features(aom_sdk INTERFACE cxx_std_17)

include(CMakePackageConfigHelpers)

install(DIRECTORY include/aom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT sdk)
install(TARGETS aom_sdk EXPORT aomTargets COMPONENT sdk)
install(EXPORT aomTargets NAMESPACE aom:: DESTINATION ${AOM_CMAKE_INSTALL_DIR} COMPONENT sdk)
configure_package_config_file(cmake/aomConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/aomConfig.cmake
  INSTALL_DESTINATION ${AOM_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aomConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aomConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/aomConfigVersion.cmake
  cmake/aomPlugin.cmake DESTINATION ${AOM_CMAKE_INSTALL_DIR} COMPONENT sdk)
