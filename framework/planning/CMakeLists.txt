# aom_planning: OBB, five-state voxel map, simulated views and candidate
# support changes, for the pipeline, the tests and the benchmark.
# CGAL (and its -frounding-math) stays in its own library for obb.cpp, so the
# voxel code keeps normal floating-point optimisation.
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# By path: a find_package(CGAL) after the first (sdk/support/box_frame) returns
# before it adds its modules to CMAKE_MODULE_PATH.
include(${CGAL_MODULES_DIR}/CGAL_Eigen3_support.cmake)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/obb.cpp)
  add_library(aom_planning_obb STATIC src/obb.cpp)
  target_include_directories(aom_planning_obb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(aom_planning_obb PUBLIC aom::sdk PRIVATE CGAL::CGAL CGAL::Eigen3_support)
  set_target_properties(aom_planning_obb PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

set(aom_planning_sources src/voxel_map.cpp src/view_casting.cpp src/candidates.cpp)
set(aom_planning_existing)
foreach(source ${aom_planning_sources})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    list(APPEND aom_planning_existing ${source})
  endif()
endforeach()
if(NOT aom_planning_existing)
  return()
endif()
add_library(aom_planning STATIC ${aom_planning_existing})
target_include_directories(aom_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aom_planning PUBLIC aom::sdk)
if(TARGET aom_planning_obb)
  target_link_libraries(aom_planning PUBLIC aom_planning_obb)
endif()
set_target_properties(aom_planning PROPERTIES POSITION_INDEPENDENT_CODE ON)
