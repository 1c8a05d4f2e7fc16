find_package(GTest REQUIRED)
include(GoogleTest)
# Listing a test program's tests (gtest_discover_tests, at build time): the
# conformance program scans every plugin for its list, which under a
# sanitizer on a busy 2-core machine took more than 60 s.
if(AOM_SANITIZE)
  set(AOM_TEST_DISCOVERY_TIMEOUT 600)
else()
  set(AOM_TEST_DISCOVERY_TIMEOUT 60)
endif()

# Deliberately broken plugin libraries, each in its own folder so that a test
# can load exactly one of them.
set(AOM_BROKEN_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/broken)
set(broken_targets)
foreach(case abi_mismatch no_descriptor missing_symbol duplicate_name bad_schema configure_throws
             peeking_segmenter)
  add_library(broken_${case} MODULE fixtures/broken/${case}.cpp)
  target_link_libraries(broken_${case} PRIVATE aom::sdk)
  set_target_properties(broken_${case} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${AOM_BROKEN_PLUGIN_DIR}/${case})
  list(APPEND broken_targets broken_${case})
endforeach()
# A file that only pretends to be a library.
file(WRITE ${AOM_BROKEN_PLUGIN_DIR}/not_a_library/libnot_a_library.so "this is a text file, not an ELF object\n")

set(test_definitions
  AOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AOM_BINARY="$<TARGET_FILE:aom>"
  AOM_PLUGIN_DIR="${AOM_PLUGIN_OUTPUT_DIRECTORY}"
  AOM_BROKEN_PLUGIN_DIR="${AOM_BROKEN_PLUGIN_DIR}")

# The tests' main (tests/support/test_main.cpp): a run whose every test
# skipped exits 77, reported by ctest as skipped.
add_library(aom_test_main STATIC support/test_main.cpp)
target_link_libraries(aom_test_main PUBLIC GTest::gtest)

# aom_discover_suites(TARGET [PREFIX p] [LABELS l...]): one ctest test per
# GoogleTest suite of TARGET, listed after each link (discover_suites.cmake).
# A suite runs in one process: its SetUpTestSuite fixture is built once, and
# a program of many quick tests starts once per suite, not once per test.
function(aom_discover_suites target)
  cmake_parse_arguments(ARG "" "PREFIX" "LABELS" ${ARGN})
  set(suites_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake)
  set(include_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_include.cmake)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -D EXECUTABLE=$<TARGET_FILE:${target}> -D WORKING_DIRECTORY=${PROJECT_SOURCE_DIR}
            -D PREFIX=${ARG_PREFIX} -D "LABELS=${ARG_LABELS}" -D TIMEOUT=${AOM_TEST_DISCOVERY_TIMEOUT}
            -D OUTPUT=${suites_file} -P ${PROJECT_SOURCE_DIR}/tests/cmake/discover_suites.cmake
    BYPRODUCTS ${suites_file} VERBATIM)
  file(WRITE ${include_file}
    "if(EXISTS [==[${suites_file}]==])\n  include([==[${suites_file}]==])\n"
    "else()\n  add_test(${target}_NOT_BUILT ${target}_NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include_file})
endfunction()

# aom_test(NAME SOURCES... [DEPENDS targets...] [PER_TEST]): a GoogleTest
# executable run from the source folder, with the paths above compiled in;
# one ctest test per suite, or per test with PER_TEST (programs of long,
# independent scenarios, which ctest then spreads over the cores).
function(aom_test name)
  cmake_parse_arguments(ARG "PER_TEST" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE aom::framework aom_test_main)
  target_compile_definitions(${name} PRIVATE ${test_definitions})
  if(ARG_DEPENDS)
    add_dependencies(${name} ${ARG_DEPENDS})
  endif()
  # AOM_PLUGIN_PATH is cleared so that a developer's own plugins do not change the results.
  if(ARG_PER_TEST)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT ${AOM_TEST_DISCOVERY_TIMEOUT}
      PROPERTIES ENVIRONMENT "AOM_PLUGIN_PATH=" SKIP_RETURN_CODE 77)
  else()
    # The program's short name first: suite names are unique only within a program.
    string(REGEX REPLACE "^aom_(.*)_tests$" "\\1." prefix ${name})
    aom_discover_suites(${name} PREFIX ${prefix})
  endif()
endfunction()

aom_test(aom_unit_tests SOURCES
  unit/diagnostics_test.cpp
  unit/config_tree_test.cpp
  unit/config_record_test.cpp
  unit/param_check_test.cpp
  unit/sdk_types_test.cpp
  unit/parallel_test.cpp
  unit/watchdog_test.cpp)

aom_test(aom_integration_tests DEPENDS aom aom_fixtures ${broken_targets} SOURCES
  integration/test_support.cpp
  integration/config_corpus_test.cpp
  integration/registry_test.cpp
  integration/cli_test.cpp
  integration/whole_file_test.cpp)

aom_test(aom_conformance_tests DEPENDS aom_fixtures aom_stalling_arm aom_faults SOURCES
  conformance/conformance_support.cpp
  conformance/any_plugin_test.cpp
  conformance/sensing_kinds_test.cpp
  conformance/alignment_kinds_test.cpp
  conformance/planning_kinds_test.cpp)

# Installs the whole project to a temporary prefix, builds examples/ there as
# its own CMake project and loads the result through AOM_PLUGIN_PATH with the
# installed aom, far from this tree.
add_test(NAME sdk.install_and_build_example_out_of_tree
  COMMAND ${CMAKE_COMMAND} -E env bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/install_sdk_and_build_example.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(sdk.install_and_build_example_out_of_tree PROPERTIES TIMEOUT 600)

# No SDK header may pull in PCL, OpenCV, CGAL, MuJoCo or Boost.
add_test(NAME sdk.headers_are_light
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/check_sdk_includes.sh ${PROJECT_SOURCE_DIR}/sdk/include)

# Plugins include only their own folder's headers, installed headers (sdk/,
# sdk/support/) and system headers: what an out-of-tree plugin can include too.
add_test(NAME sdk.plugins_include_only_installed_headers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/check_plugin_includes.sh ${PROJECT_SOURCE_DIR})

if(AOM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# The simulated world's own correctness (objects, kinematics, sensor model, physics).
if(TARGET aom_sim_core)
  aom_test(aom_sim_tests DEPENDS aom_sim aom_faults SOURCES
    sim/objects_test.cpp
    sim/faults_test.cpp
    sim/wam_kinematics_test.cpp
    sim/kinect_model_test.cpp
    sim/sim_host.cpp
    sim/world_test.cpp
    sim/mjcf_arm_test.cpp
    sim/resume_state_test.cpp)
  target_link_libraries(aom_sim_tests PRIVATE aom_sim_core)
endif()

# Perception against the simulated world's ground truth.
if(TARGET aom_sim_core)
  aom_test(aom_perception_tests DEPENDS aom_sim SOURCES
    sim/sim_host.cpp
    perception/perception_support.cpp
    perception/segmenter_test.cpp
    perception/features_test.cpp
    perception/registration_test.cpp
    perception/loop_optimizer_test.cpp
    perception/model_test.cpp)
  target_include_directories(aom_perception_tests PRIVATE sim perception support)
  foreach(plugin_target aom_table_cluster aom_opencv_features aom_registration aom_loop_optimizers)
    if(TARGET ${plugin_target})
      add_dependencies(aom_perception_tests ${plugin_target})
    endif()
  endforeach()
  if(TARGET aom_perception)
    target_link_libraries(aom_perception_tests PRIVATE aom_perception)
    # model_test compares the parallel outlier filter with PCL's own.
    find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search filters)
    target_include_directories(aom_perception_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(aom_perception_tests PRIVATE ${PCL_DEFINITIONS})
    target_link_libraries(aom_perception_tests PRIVATE ${PCL_LIBRARIES})
  endif()
endif()

# Planning: OBB, voxel map, simulated views, candidates and the planning plugins.
if(TARGET aom_sim_core AND TARGET aom_planning)
  set(planning_test_sources)
  foreach(source planning/obb_test.cpp planning/voxel_map_test.cpp planning/feasibility_test.cpp
                 planning/push_planner_test.cpp planning/candidates_test.cpp)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
      list(APPEND planning_test_sources ${source})
    endif()
  endforeach()
  if(planning_test_sources)
    aom_test(aom_planning_tests DEPENDS aom_sim SOURCES
      sim/sim_host.cpp perception/perception_support.cpp ${planning_test_sources})
    target_include_directories(aom_planning_tests PRIVATE sim perception planning support)
    target_link_libraries(aom_planning_tests PRIVATE aom_planning aom_perception aom_sim_core)
    foreach(plugin_target aom_table_cluster aom_grasp_evaluators aom_stability_checkers aom_push_planners aom_task_scorers)
      if(TARGET ${plugin_target})
        add_dependencies(aom_planning_tests ${plugin_target})
      endif()
    endforeach()
  endif()
endif()

# Evaluation: surface metrics, pose errors and PLY against analytic answers,
# and the mesher plugins on analytic shapes.
if(TARGET aom_evaluation)
  aom_test(aom_evaluation_tests SOURCES
    evaluation/metrics_test.cpp
    evaluation/mesher_test.cpp)
  target_link_libraries(aom_evaluation_tests PRIVATE aom_evaluation)
  target_include_directories(aom_evaluation_tests PRIVATE support)
  if(TARGET aom_meshers)
    add_dependencies(aom_evaluation_tests aom_meshers)
  endif()
endif()

# The whole method through `aom run` (small and fast; the full run is `make run`).
if(TARGET aom_pipeline AND TARGET aom_sim)
  find_package(nlohmann_json 3 REQUIRED)
  aom_test(aom_end_to_end_tests PER_TEST DEPENDS aom SOURCES integration/test_support.cpp end_to_end/end_to_end_test.cpp
    end_to_end/action_checks_test.cpp
    end_to_end/unseen_objects_test.cpp
    end_to_end/checkpoint_store_test.cpp
    end_to_end/watchdog_test.cpp
    end_to_end/file_faults_test.cpp)
  target_include_directories(aom_end_to_end_tests PRIVATE integration)
  target_link_libraries(aom_end_to_end_tests PRIVATE nlohmann_json::nlohmann_json aom_pipeline aom_perception)
  foreach(plugin_target aom_sim aom_table_cluster aom_opencv_features aom_registration aom_loop_optimizers
                        aom_push_planners aom_grasp_evaluators aom_stability_checkers aom_task_scorers aom_meshers aom_stalling_arm aom_faults)
    if(TARGET ${plugin_target})
      add_dependencies(aom_end_to_end_tests ${plugin_target})
    endif()
  endforeach()
endif()

# aom sweep: statistics, sweep files, runner, end to end, Slurm (labels sweep, slurm).
add_subdirectory(sweep)

# The report pages, `aom report` and `aom compare`, in headless Chromium too.
if(TARGET aom_pipeline AND TARGET aom_sim)
  add_subdirectory(report)
endif()

# Real data and real hardware (issue 8): the recording format, the replay
# plugins, record and replay through `aom run`, the manual arm, calibration
# and the live cameras' conversions (no hardware needed).
if(TARGET aom_recording AND TARGET aom_replay)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
  find_package(nlohmann_json 3 REQUIRED)
  set(hardware_test_sources
    integration/test_support.cpp
    replay/recording_test.cpp
    replay/replay_plugins_test.cpp
    replay/record_replay_end_to_end_test.cpp)
  if(TARGET aom_manual)
    list(APPEND hardware_test_sources hardware/manual_arm_test.cpp)
  endif()
  if(TARGET aom_calibration)
    list(APPEND hardware_test_sources hardware/calibration_test.cpp)
  endif()
  # Landmark sheets rendered by the sim's own renderer and sensor model (aom_sim_core).
  if(TARGET aom_calibration AND TARGET aom_sim_core)
    list(APPEND hardware_test_sources hardware/sheet_calibration_test.cpp)
  endif()
  if(TARGET aom_depth_camera)
    list(APPEND hardware_test_sources hardware/depth_sensor_test.cpp)
  endif()
  aom_test(aom_hardware_tests DEPENDS aom aom_replay aom_fixtures SOURCES ${hardware_test_sources})
  if(TARGET aom_calibration)
    target_link_libraries(aom_hardware_tests PRIVATE aom_calibration)
  endif()
  if(TARGET aom_calibration AND TARGET aom_sim_core)
    target_link_libraries(aom_hardware_tests PRIVATE aom_sim_core)
  endif()
  if(TARGET aom_depth_camera)
    target_link_libraries(aom_hardware_tests PRIVATE aom_depth_camera)
  endif()
  foreach(plugin_target aom_kinect aom_openni2)
    if(TARGET ${plugin_target})
      add_dependencies(aom_hardware_tests ${plugin_target})
    endif()
  endforeach()
  if(TARGET aom_manual)
    add_dependencies(aom_hardware_tests aom_manual)
    target_link_libraries(aom_hardware_tests PRIVATE aom_manual_core opencv_imgproc)
  endif()
  target_include_directories(aom_hardware_tests PRIVATE integration support replay hardware)
  target_link_libraries(aom_hardware_tests PRIVATE aom_recording nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
  foreach(plugin_target aom_sim aom_table_cluster aom_opencv_features aom_registration aom_loop_optimizers
                        aom_push_planners aom_grasp_evaluators aom_stability_checkers aom_task_scorers aom_meshers)
    if(TARGET ${plugin_target})
      add_dependencies(aom_hardware_tests ${plugin_target})
    endif()
  endforeach()
endif()

# The `pipeline:` section declared once: schema and typed settings agree.
if(TARGET aom_pipeline)
  aom_test(aom_settings_tests SOURCES unit/pipeline_settings_test.cpp)
  target_include_directories(aom_settings_tests PRIVATE ${PROJECT_SOURCE_DIR}/framework/core/src)
  target_link_libraries(aom_settings_tests PRIVATE aom_pipeline)
endif()

# What the fuzz targets (tests/fuzz, `make fuzz`) found in the readers, fed again.
if(TARGET aom_pipeline AND TARGET aom_scene AND TARGET aom_report AND TARGET aom_evaluation AND TARGET aom_sim_core)
  aom_test(aom_reader_findings_tests SOURCES unit/reader_findings_test.cpp)
  target_include_directories(aom_reader_findings_tests PRIVATE
    ${PROJECT_SOURCE_DIR}/framework/report/src ${PROJECT_SOURCE_DIR}/framework/pipeline/src)
  target_link_libraries(aom_reader_findings_tests PRIVATE aom_pipeline aom_scene aom_report aom_evaluation aom_recording aom_sim_core aom_sweep)
endif()

# The fuzz targets fed their seed corpora and findings once, without libFuzzer.
include(fuzz/replay.cmake)

# Real frames in (issue 21): aom import, the table plane, aom segment and the
# calibration check, on folders the tests write and on ../shared/data/real.
if(TARGET aom_scene AND TARGET aom_replay AND TARGET aom_table_cluster)
  aom_test(aom_real_frames_tests PER_TEST DEPENDS aom aom_replay aom_table_cluster SOURCES
    integration/test_support.cpp
    real/import_test.cpp
    real/real_frames_test.cpp)
  target_include_directories(aom_real_frames_tests PRIVATE integration support real)
  target_link_libraries(aom_real_frames_tests PRIVATE aom_scene aom_recording opencv_core opencv_imgcodecs)
endif()
