# Tests of `aom sweep` (framework/sweep). Every test is named sweep.* and
# labelled sweep: `ctest -L sweep` or `ctest -R sweep`. The Slurm test is
# also labelled slurm (`ctest -LE slurm` leaves it out); it skips itself
# where it cannot start a cluster (not root, no slurm-wlm/munge).

# aom_sweep_executable(NAME SOURCES... [DEPENDS targets...]): a GoogleTest
# program with the paths of tests/CMakeLists.txt compiled in.
function(aom_sweep_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/../integration/test_support.cpp)
  target_link_libraries(${name} PRIVATE aom_sweep aom_test_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../integration)
  target_compile_definitions(${name} PRIVATE ${test_definitions})
  add_dependencies(${name} aom ${ARG_DEPENDS})
endfunction()

# aom_sweep_test(NAME SOURCES... [DEPENDS targets...] [PER_TEST]): one ctest
# test per GoogleTest suite, or per test with PER_TEST.
function(aom_sweep_test name)
  cmake_parse_arguments(ARG "PER_TEST" "" "" ${ARGN})
  aom_sweep_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  if(ARG_PER_TEST)
    gtest_discover_tests(${name} TEST_PREFIX "sweep." WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT ${AOM_TEST_DISCOVERY_TIMEOUT}
      PROPERTIES ENVIRONMENT "AOM_PLUGIN_PATH=" LABELS sweep SKIP_RETURN_CODE 77)
  else()
    aom_discover_suites(${name} PREFIX "sweep." LABELS sweep)
  endif()
endfunction()

# The cells of the real sweeps run the simulated world and the method's plugins.
set(sweep_plugin_targets)
foreach(plugin_target aom_sim aom_table_cluster aom_opencv_features aom_registration aom_loop_optimizers
                      aom_push_planners aom_grasp_evaluators aom_stability_checkers aom_task_scorers aom_meshers)
  if(TARGET ${plugin_target})
    list(APPEND sweep_plugin_targets ${plugin_target})
  endif()
endforeach()

# Statistics, sweep files, aggregation and the runner (with a stand-in for aom run): seconds.
aom_sweep_test(aom_sweep_tests DEPENDS ${sweep_plugin_targets} SOURCES
  statistics_test.cpp
  sweep_file_test.cpp
  results_test.cpp
  runner_test.cpp
  revision_test.cpp)

if(TARGET aom_pipeline AND TARGET aom_sim)
  # `aom sweep` end to end on tiny real runs (~3 s a cell): resume, kill, crash, determinism.
  aom_sweep_test(aom_sweep_cli_tests PER_TEST DEPENDS ${sweep_plugin_targets} SOURCES sweep_cli_test.cpp)
  # A one-node Slurm cluster on localhost runs the tiny sweep as a job array.
  # One plain test (gtest_discover_tests cannot pass two labels); GTEST_SKIP
  # inside exits 77 (tests/support/test_main.cpp), shown as skipped.
  aom_sweep_executable(aom_sweep_slurm_tests DEPENDS ${sweep_plugin_targets} SOURCES slurm_test.cpp)
  add_test(NAME sweep.SlurmSweep.AJobArrayGivesTheNumbersOfALocalRun COMMAND aom_sweep_slurm_tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep.SlurmSweep.AJobArrayGivesTheNumbersOfALocalRun PROPERTIES
    LABELS "sweep;slurm" ENVIRONMENT "AOM_PLUGIN_PATH=" TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()
