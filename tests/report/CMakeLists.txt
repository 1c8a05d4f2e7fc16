# The report pages (framework/report, the sweep report) and `aom report` /
# `aom compare`. Every test is named report.* (`ctest -R report`). A fixture
# test makes the folders first: a two-cell sweep of about a second a cell.
set(report_fixture ${CMAKE_CURRENT_BINARY_DIR}/fixture)
add_test(NAME report.fixture_folders
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_fixture_folders.sh $<TARGET_FILE:aom> ${report_fixture}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report.fixture_folders PROPERTIES FIXTURES_SETUP report_folders ENVIRONMENT "AOM_PLUGIN_PATH="
                     TIMEOUT 300)

# The fixture's cells run the simulated world and the method's plugins.
set(report_plugin_targets)
foreach(plugin_target aom_sim aom_table_cluster aom_opencv_features aom_registration aom_loop_optimizers
                      aom_push_planners aom_grasp_evaluators aom_stability_checkers aom_task_scorers aom_meshers)
  if(TARGET ${plugin_target})
    list(APPEND report_plugin_targets ${plugin_target})
  endif()
endforeach()

add_executable(aom_report_tests report_cli_test.cpp report_budget_test.cpp
               ${CMAKE_CURRENT_SOURCE_DIR}/../integration/test_support.cpp)
target_include_directories(aom_report_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../integration)
target_link_libraries(aom_report_tests PRIVATE aom_report aom_evaluation aom_test_main nlohmann_json::nlohmann_json)
target_compile_definitions(aom_report_tests PRIVATE ${test_definitions} AOM_REPORT_FIXTURE_DIR="${report_fixture}")
add_dependencies(aom_report_tests aom ${report_plugin_targets})
gtest_discover_tests(aom_report_tests TEST_PREFIX "report." WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT ${AOM_TEST_DISCOVERY_TIMEOUT}
  PROPERTIES ENVIRONMENT "AOM_PLUGIN_PATH=" FIXTURES_REQUIRED report_folders SKIP_RETURN_CODE 77)

# Headless Chromium opens the pages as a reader would (render_in_chromium.py):
# no console error, nothing fetched, a first screen that is not blank, a viewer
# canvas that draws (on the two-loop run's page coloured by loop, both loops'
# colours), no page wider than 1280 px. Skipped without Chromium.
set(cell ${report_fixture}/sweep/cells/default__milk_box_blue__s3/run)
add_test(NAME report.PagesRenderInHeadlessChromium
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/render_in_chromium.py --shots ${CMAKE_CURRENT_BINARY_DIR}/screenshots
          ${cell}/report.html:viewer ${report_fixture}/sweep/sweep_report.html ${report_fixture}/compare.html
          ${report_fixture}/two_loops/report.html:viewer=loop)
set_tests_properties(report.PagesRenderInHeadlessChromium PROPERTIES FIXTURES_REQUIRED report_folders
                     SKIP_RETURN_CODE 77 TIMEOUT 120)
# The checks themselves: each broken page must fail with the problem it names.
set(broken ${CMAKE_CURRENT_SOURCE_DIR}/broken_pages)
file(GLOB broken_pages ${broken}/*.html)
list(REMOVE_ITEM broken_pages ${broken}/viewer_draws_nothing.html ${broken}/loop_colouring_missing.html
     ${broken}/loop_colour_not_drawn.html)
add_test(NAME report.ChromiumChecksCatchBrokenPages
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/render_in_chromium.py --broken ${broken_pages}
          ${broken}/viewer_draws_nothing.html:viewer ${broken}/loop_colouring_missing.html:viewer=loop
          ${broken}/loop_colour_not_drawn.html:viewer=loop)
set_tests_properties(report.ChromiumChecksCatchBrokenPages PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
