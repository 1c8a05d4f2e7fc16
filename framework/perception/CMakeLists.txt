# aom_perception: model merging, quality figures and inter-loop registration
# (PCL), for the pipeline and the tests. PCL stays inside src/.
find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree search features filters registration)
add_library(aom_perception STATIC src/model.cpp src/inter_loop.cpp src/neighbour_grid.cpp)
target_include_directories(aom_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(aom_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(aom_perception PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(aom_perception PUBLIC aom::sdk PRIVATE ${PCL_LIBRARIES})
set_target_properties(aom_perception PROPERTIES POSITION_INDEPENDENT_CODE ON)
# PCL's Eigen code trips GCC 12's -Warray-bounds with false positives.
target_compile_options(aom_perception PRIVATE -Wno-array-bounds)
