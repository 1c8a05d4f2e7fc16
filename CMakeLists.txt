cmake_minimum_required(VERSION 3.20)
# An in-source build would overwrite the top-level Makefile (`make run`, `make test`).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "aom does not build in its source folder (it would overwrite the Makefile): "
                      "use `make build`, or `cmake -S . -B build`. Remove the CMakeCache.txt and CMakeFiles/ "
                      "this attempt left here.")
endif()
# C is enabled because PCL's VTK dependency asks for MPI::MPI_C at generate time.
project(aom VERSION 0.1.0 DESCRIPTION "Automatic object modelling: perception + manipulation" LANGUAGES C CXX)

option(AOM_BUILD_TESTS "Build the test suite" ON)
option(AOM_BUILD_BENCHMARKS "Build the benchmarks" OFF)
option(AOM_BUILD_EXAMPLES "Build examples/ in-tree (they also build out of tree against the installed SDK)" ON)
# libFuzzer targets for the readers of outside data (tests/fuzz, `make fuzz`):
# clang only, in their own build folder; builds the readers' sources and
# nothing else (no framework libraries, plugins, examples or tests).
option(AOM_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang; use its own build folder)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(AOM_CCACHE ccache)
if(AOM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${AOM_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${AOM_CCACHE})
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# Where aom_add_plugin puts plugin libraries in this build; the host finds
# them relative to its own location (bin/../lib/aom/plugins).
set(AOM_PLUGIN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/aom/plugins)
set(AOM_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/aom/plugins)
# Where the CMake package (find_package(aom)) is installed: the SDK and the support libraries.
set(AOM_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/aom)

add_compile_options(-Wall -Wextra -Wpedantic)

# Sanitized builds (`make test-asan`, `make test-tsan`), each in its own build
# folder: "address" is AddressSanitizer + UndefinedBehaviorSanitizer, "thread"
# is ThreadSanitizer. Every target (host, plugins, tests) is instrumented; a
# finding aborts the process (-fno-sanitize-recover=all), so a test fails.
set(AOM_SANITIZE "" CACHE STRING "Sanitizers for every target: address (ASan + UBSan) or thread (TSan); empty for none")
if(AOM_SANITIZE STREQUAL "address")
  set(aom_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
elseif(AOM_SANITIZE STREQUAL "thread")
  set(aom_sanitize_flags -fsanitize=thread -fno-omit-frame-pointer)
elseif(NOT AOM_SANITIZE STREQUAL "")
  message(FATAL_ERROR "AOM_SANITIZE='${AOM_SANITIZE}': expected address, thread or nothing")
endif()
if(AOM_SANITIZE STREQUAL "address")
  # LeakSanitizer and libraries unloaded with a plugin. gflags (loaded with
  # glog by Ceres, which the loop_optimizers plugin links) keeps its flag
  # registry, and OpenNI2 (the openni2 plugin) some of its own state, in heap
  # objects that only their own statics point to and that they never free.
  # When the plugin is closed (after `aom plugins`' scan, or its last
  # instance) the library is unmapped with it, and LeakSanitizer, no longer
  # seeing those statics, reports the objects as leaked from an
  # "<unknown module>", which no suppression can name. Linking these
  # libraries into every executable keeps them loaded for the whole process,
  # so the objects stay reachable; the plugins then use these same copies.
  # Nothing of aom changes: only when the libraries are unloaded.
  foreach(resident glog gflags OpenNI2)
    find_library(AOM_RESIDENT_${resident} ${resident})
    if(AOM_RESIDENT_${resident})
      list(APPEND aom_resident_libraries ${AOM_RESIDENT_${resident}})
    endif()
  endforeach()
  if(aom_resident_libraries)
    list(JOIN aom_resident_libraries " " aom_resident_libraries)
    string(APPEND CMAKE_EXE_LINKER_FLAGS " -Wl,--push-state,--no-as-needed ${aom_resident_libraries} -Wl,--pop-state")
  endif()
endif()
if(aom_sanitize_flags)
  # -O1 -g1 (after the build type's flags, so they win): line tables for the
  # reports' stack traces at a fraction of -O2 -g's compile time.
  add_compile_options(-O1 -g1 ${aom_sanitize_flags})
  add_link_options(${aom_sanitize_flags})
endif()

add_subdirectory(sdk)
if(AOM_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
include(sdk/cmake/aomPlugin.cmake)
add_subdirectory(sdk/support)
add_subdirectory(framework)
add_subdirectory(plugins)

if(AOM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(AOM_BUILD_TESTS OR AOM_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
