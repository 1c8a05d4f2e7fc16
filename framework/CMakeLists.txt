# The host: libaom_framework (static, linked into the aom binary and the
# tests) and the aom command-line program.
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(aom_framework STATIC
  core/src/diagnostics.cpp
  core/src/config_tree.cpp
  core/src/param_check.cpp
  core/src/config.cpp
  core/src/plugin_registry.cpp
  core/src/instances.cpp
  core/src/derived_settings.cpp
  core/src/run_log.cpp
  core/src/run_directory.cpp
  core/src/pipeline_settings.cpp
  core/src/watchdog.cpp)
add_library(aom::framework ALIAS aom_framework)
target_include_directories(aom_framework PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
# BOOST_DLL_USE_STD_FS: Boost.DLL header-only on std::filesystem.
target_compile_definitions(aom_framework
  PUBLIC BOOST_DLL_USE_STD_FS
  PRIVATE AOM_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${AOM_PLUGIN_INSTALL_DIR}")
target_link_libraries(aom_framework PUBLIC aom::sdk yaml-cpp spdlog::spdlog ${CMAKE_DL_LIBS})
set_target_properties(aom_framework PROPERTIES POSITION_INDEPENDENT_CODE ON)


add_subdirectory(perception)
add_subdirectory(planning)
add_subdirectory(evaluation)
add_subdirectory(report)
add_subdirectory(sweep)
add_subdirectory(calibration)
add_subdirectory(scene)
if(TARGET aom_planning AND TARGET aom_evaluation AND TARGET aom_perception)
  add_subdirectory(pipeline)
endif()

# The embedded default config: `aom run` without a file runs configs/default.yaml.
set(AOM_DEFAULT_CONFIG_FILE ${PROJECT_SOURCE_DIR}/configs/default.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AOM_DEFAULT_CONFIG_FILE})
file(READ ${AOM_DEFAULT_CONFIG_FILE} AOM_DEFAULT_CONFIG_TEXT)
configure_file(app/embedded_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cpp @ONLY)

add_executable(aom
  app/main.cpp
  app/commands.cpp
  app/sim_preview.cpp
  app/modelling_run.cpp
  app/run_evaluation.cpp
  app/sweep_command.cpp
  app/report_command.cpp
  app/import_command.cpp
  app/segment_command.cpp
  app/first_frame_view.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_config.cpp)
target_include_directories(aom PRIVATE app)
target_link_libraries(aom PRIVATE aom::framework aom_sweep aom::recording aom_pipeline aom_evaluation aom_report aom_scene nlohmann_json::nlohmann_json CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs)
# aom calibrate: only when OpenCV's aruco module (libopencv-contrib-dev) is there.
if(TARGET aom_calibration)
  target_sources(aom PRIVATE app/calibrate_command.cpp)
  target_link_libraries(aom PRIVATE aom_calibration)
  target_compile_definitions(aom PRIVATE AOM_HAVE_CALIBRATION)
endif()
install(TARGETS aom RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT host)
