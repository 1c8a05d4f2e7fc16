# aom_pipeline: the two loops of the method wired from the config's plugins,
# and the run folder's outputs that come from the pipeline alone.
add_library(aom_pipeline STATIC src/settings.cpp src/pipeline.cpp src/inner_loop.cpp src/loop_closure.cpp src/outer_loop.cpp
  src/run_state.cpp src/action_checks.cpp src/outputs.cpp src/checkpoint.cpp)
target_include_directories(aom_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(ZLIB REQUIRED)  # crc32_z: the checksum of every checkpoint file
target_link_libraries(aom_pipeline PUBLIC aom::framework aom_planning PRIVATE aom_perception aom_evaluation ZLIB::ZLIB)
set_target_properties(aom_pipeline PROPERTIES POSITION_INDEPENDENT_CODE ON)
