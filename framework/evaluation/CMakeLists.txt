# aom_evaluation: surface metrics of a model against the true mesh (CGAL AABB
# tree and kd-tree), pose errors and PLY files. CGAL stays inside src/ and in
# one translation unit (metrics.cpp), since it compiles slowly.
find_package(CGAL 5.5 REQUIRED)

add_library(aom_evaluation STATIC src/metrics.cpp src/sampling.cpp src/ply.cpp src/ply_read.cpp)
target_include_directories(aom_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aom_evaluation PUBLIC aom::sdk PRIVATE CGAL::CGAL)
set_target_properties(aom_evaluation PROPERTIES POSITION_INDEPENDENT_CODE ON)
