# The normal build's view of the fuzz targets (included by tests/CMakeLists.txt):
# each target's LLVMFuzzerTestOneInput, linked with the framework's own
# libraries and tests/fuzz/replay_main.cpp instead of libFuzzer, fed its seed
# corpus and its findings once (ctest `fuzz.NAME.inputs`). So the targets keep
# compiling with the readers they fuzz, and every input keeps passing, without
# clang; `make fuzz` (AOM_FUZZ, tests/fuzz/CMakeLists.txt) does the fuzzing.
set(fuzz_dir ${PROJECT_SOURCE_DIR}/tests/fuzz)
set(fw ${PROJECT_SOURCE_DIR}/framework)
add_library(aom_fuzz_replay_main STATIC ${fuzz_dir}/replay_main.cpp)

# aom_fuzz_replay(TARGET LINK libraries... [INCLUDE folders...])
function(aom_fuzz_replay name)
  cmake_parse_arguments(ARG "" "" "LINK;INCLUDE" ${ARGN})
  foreach(library ${ARG_LINK})
    if(NOT TARGET ${library})
      return()  # a part of the build that is off (e.g. no MuJoCo, no sim)
    endif()
  endforeach()
  add_executable(${name}_replay ${fuzz_dir}/${name}.cpp)
  target_include_directories(${name}_replay PRIVATE ${fuzz_dir} ${ARG_INCLUDE})
  target_link_libraries(${name}_replay PRIVATE aom_fuzz_replay_main aom::sdk ${ARG_LINK})
  string(REPLACE "fuzz_" "" corpus ${name})
  file(GLOB findings ${fuzz_dir}/regressions/${corpus}_*)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/fuzz_scratch/${name})
  file(MAKE_DIRECTORY ${scratch})
  add_test(NAME fuzz.${name}.inputs COMMAND ${name}_replay ${fuzz_dir}/corpus/${corpus} ${findings})
  # The targets write their files under temp_directory_path(): the build folder, not /tmp.
  set_tests_properties(fuzz.${name}.inputs PROPERTIES ENVIRONMENT "TMPDIR=${scratch};AOM_PLUGIN_PATH=" LABELS fuzz)
endfunction()

find_package(ZLIB REQUIRED)
aom_fuzz_replay(fuzz_config LINK aom::framework)
aom_fuzz_replay(fuzz_sweep_file LINK aom_sweep)
aom_fuzz_replay(fuzz_ply_cloud LINK aom_evaluation aom_report aom_recording INCLUDE ${fw}/report/src)
aom_fuzz_replay(fuzz_recording LINK aom_recording)
aom_fuzz_replay(fuzz_pcd LINK aom_scene)
foreach(format obj stl ply)
  aom_fuzz_replay(fuzz_mesh_${format} LINK aom_sim_core INCLUDE ${PROJECT_SOURCE_DIR}/plugins/sim)
endforeach()
aom_fuzz_replay(fuzz_checkpoint LINK aom_pipeline ZLIB::ZLIB INCLUDE ${fw}/pipeline/src ${fw}/planning/include)
