# libFuzzer targets for every reader of outside data (AOM_FUZZ=ON, `make fuzz`;
# the normal suite feeds them their inputs once: replay.cmake).
# Only the readers' own sources are compiled here, with
# -fsanitize=fuzzer,address,undefined; nothing else of the framework is built.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AOM_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++, e.g. `make fuzz`")
endif()

find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(ZLIB REQUIRED)
find_package(PCL 1.13 REQUIRED COMPONENTS common io)

set(fw ${PROJECT_SOURCE_DIR}/framework)
set(AOM_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
add_compile_options(${AOM_FUZZ_FLAGS})

# The config loader and what it calls (the sources of aom_framework).
add_library(fuzz_core STATIC
  ${fw}/core/src/diagnostics.cpp ${fw}/core/src/config_tree.cpp ${fw}/core/src/param_check.cpp
  ${fw}/core/src/config.cpp ${fw}/core/src/plugin_registry.cpp ${fw}/core/src/instances.cpp
  ${fw}/core/src/derived_settings.cpp ${fw}/core/src/run_log.cpp ${fw}/core/src/run_directory.cpp
  ${fw}/core/src/pipeline_settings.cpp ${fw}/core/src/watchdog.cpp)
target_include_directories(fuzz_core PUBLIC ${fw}/core/include)
target_compile_definitions(fuzz_core PUBLIC BOOST_DLL_USE_STD_FS PRIVATE AOM_INSTALL_PLUGIN_DIR="/nonexistent")
target_link_libraries(fuzz_core PUBLIC aom::sdk yaml-cpp spdlog::spdlog ${CMAKE_DL_LIBS})

function(aom_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${name}.cpp ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE aom::sdk ${ARG_LINK})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

aom_fuzz_target(fuzz_config LINK fuzz_core)
aom_fuzz_target(fuzz_sweep_file SOURCES ${fw}/sweep/src/sweep_file.cpp ${fw}/sweep/src/statistics.cpp
  LINK fuzz_core nlohmann_json::nlohmann_json)
target_include_directories(fuzz_sweep_file PRIVATE ${fw}/sweep/include)

# The recording's readers (also the recording's object_mesh.ply for fuzz_ply_cloud).
file(GLOB recording_sources ${PROJECT_SOURCE_DIR}/sdk/support/recording/src/*.cpp)
add_library(fuzz_recording_lib STATIC ${recording_sources})
target_include_directories(fuzz_recording_lib PUBLIC ${PROJECT_SOURCE_DIR}/sdk/support/recording/include)
target_link_libraries(fuzz_recording_lib PUBLIC aom::sdk
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json)

aom_fuzz_target(fuzz_ply_cloud SOURCES ${fw}/evaluation/src/ply_read.cpp ${fw}/report/src/ply_file.cpp
  LINK fuzz_recording_lib)
target_include_directories(fuzz_ply_cloud PRIVATE ${fw}/evaluation/include ${fw}/report/src)

aom_fuzz_target(fuzz_recording LINK fuzz_recording_lib)

aom_fuzz_target(fuzz_pcd SOURCES ${fw}/scene/src/pcd_frames.cpp LINK ${PCL_LIBRARIES})
target_include_directories(fuzz_pcd PRIVATE ${fw}/scene/include)
target_include_directories(fuzz_pcd SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(fuzz_pcd PRIVATE ${PCL_DEFINITIONS})

set(sim ${PROJECT_SOURCE_DIR}/plugins/sim)
add_library(fuzz_sim_mesh STATIC ${sim}/mesh_io.cpp ${sim}/mesh_obj.cpp ${sim}/mesh_ply.cpp ${sim}/mesh_stl.cpp
  ${sim}/objects_image.cpp)
target_include_directories(fuzz_sim_mesh PUBLIC ${sim})
target_link_libraries(fuzz_sim_mesh PUBLIC aom::sdk PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
foreach(format obj stl ply)
  aom_fuzz_target(fuzz_mesh_${format} LINK fuzz_sim_mesh)
endforeach()

aom_fuzz_target(fuzz_checkpoint SOURCES ${fw}/pipeline/src/checkpoint.cpp LINK fuzz_core ZLIB::ZLIB)
target_include_directories(fuzz_checkpoint PRIVATE ${fw}/pipeline/include ${fw}/pipeline/src ${fw}/planning/include)
