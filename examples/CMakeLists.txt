# Out-of-tree example plugins. Builds inside the aom tree (AOM_BUILD_EXAMPLES)
# and on its own against an installed SDK:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/path/to/aom/prefix
cmake_minimum_required(VERSION 3.20)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(aom_examples VERSION 1.0.0 LANGUAGES CXX)
  find_package(aom 0.1 REQUIRED)
endif()
add_subdirectory(logging_arm)
