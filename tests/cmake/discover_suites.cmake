# Writes a ctest include file with one test per GoogleTest suite of a test
# program (run at build time, after linking, like gtest_discover_tests).
# A suite's tests share one process, so a fixture built in SetUpTestSuite is
# built once and the program starts once per suite instead of once per test.
# A suite whose every test skipped exits 77 (tests/support/test_main.cpp),
# which ctest reports as skipped.
#
# cmake -D EXECUTABLE=... -D WORKING_DIRECTORY=... -D PREFIX=... -D LABELS=...
#       -D TIMEOUT=... -D OUTPUT=... -P discover_suites.cmake
execute_process(COMMAND "${EXECUTABLE}" --gtest_list_tests
  WORKING_DIRECTORY "${WORKING_DIRECTORY}" TIMEOUT ${TIMEOUT}
  OUTPUT_VARIABLE listing ERROR_VARIABLE errors RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "listing the tests of ${EXECUTABLE} failed (${status}):\n${listing}${errors}")
endif()
string(REPLACE ";" "\\;" listing "${listing}")  # a parameter's text may hold a ';'
string(REPLACE "\n" ";" lines "${listing}")
set(script "")
set(count 0)
foreach(line IN LISTS lines)
  # A suite line starts in column one and ends with '.', perhaps followed by a
  # "  # TypeParam = ..." comment; test names are indented.
  if(line MATCHES "^([^ #][^ ]*)\\.( .*)?$")
    set(suite "${CMAKE_MATCH_1}")
    set(name "${PREFIX}${suite}")
    string(APPEND script
      "add_test([==[${name}]==] [==[${EXECUTABLE}]==] [==[--gtest_filter=${suite}.*]==])\n"
      "set_tests_properties([==[${name}]==] PROPERTIES WORKING_DIRECTORY [==[${WORKING_DIRECTORY}]==] "
      "ENVIRONMENT AOM_PLUGIN_PATH= LABELS [==[${LABELS}]==] SKIP_RETURN_CODE 77)\n")
    math(EXPR count "${count} + 1")
  endif()
endforeach()
if(count EQUAL 0)
  message(FATAL_ERROR "${EXECUTABLE} lists no test suite:\n${listing}")
endif()
file(WRITE "${OUTPUT}" "${script}")
