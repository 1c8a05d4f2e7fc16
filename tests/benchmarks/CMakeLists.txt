# Benchmarks (Google Benchmark): `make bench` builds and runs them.
find_package(benchmark REQUIRED)
add_executable(aom_bench_host host_bench.cpp)
target_link_libraries(aom_bench_host PRIVATE aom::framework benchmark::benchmark)
target_compile_definitions(aom_bench_host PRIVATE AOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AOM_PLUGIN_DIR="${AOM_PLUGIN_OUTPUT_DIRECTORY}")
add_dependencies(aom_bench_host aom_fixtures)

if(TARGET aom_sim_core)
  add_executable(aom-bench-world world_bench.cpp ${PROJECT_SOURCE_DIR}/tests/sim/sim_host.cpp)
  target_include_directories(aom-bench-world PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim)
  target_link_libraries(aom-bench-world PRIVATE aom::framework aom_sim_core)
  target_compile_definitions(aom-bench-world PRIVATE AOM_PLUGIN_DIR="${AOM_PLUGIN_OUTPUT_DIRECTORY}")
  add_dependencies(aom-bench-world aom_sim)
endif()

# aom-bench-perception: our ICP against PCL and Open3D, the four feature
# plugins, and the per-frame perception time, on the same simulated frames.
if(TARGET aom_sim_core AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/perception_bench.cpp)
  find_package(PCL 1.13 REQUIRED COMPONENTS common registration features kdtree search filters)
  find_package(Open3D REQUIRED)
  add_executable(aom-bench-perception perception_bench.cpp
    ${PROJECT_SOURCE_DIR}/tests/sim/sim_host.cpp ${PROJECT_SOURCE_DIR}/tests/perception/perception_support.cpp)
  target_include_directories(aom-bench-perception PRIVATE ${PROJECT_SOURCE_DIR}/tests/sim
    ${PROJECT_SOURCE_DIR}/tests/perception ${PROJECT_SOURCE_DIR}/tests/support ${PCL_INCLUDE_DIRS})
  target_compile_definitions(aom-bench-perception PRIVATE ${PCL_DEFINITIONS} AOM_PLUGIN_DIR="${AOM_PLUGIN_OUTPUT_DIRECTORY}")
  target_link_libraries(aom-bench-perception PRIVATE aom::framework ${PCL_LIBRARIES} Open3D::Open3D)
  foreach(plugin_target aom_sim aom_table_cluster aom_opencv_features aom_registration)
    if(TARGET ${plugin_target})
      add_dependencies(aom-bench-perception ${plugin_target})
    endif()
  endforeach()
endif()

# aom-bench-planning: the five-state voxel map against OctoMap on the same
# rays, and castViews for the candidate support changes at 3 and 1.5 mm.
if(TARGET aom_planning)
  find_package(octomap REQUIRED)
  add_executable(aom-bench-planning planning_bench.cpp)
  target_include_directories(aom-bench-planning PRIVATE ${OCTOMAP_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(aom-bench-planning PRIVATE AOM_PLUGIN_DIR="${AOM_PLUGIN_OUTPUT_DIRECTORY}")
  target_link_libraries(aom-bench-planning PRIVATE aom_planning aom::framework ${OCTOMAP_LIBRARIES})
  foreach(plugin_target aom_grasp_evaluators aom_stability_checkers aom_task_scorers)
    if(TARGET ${plugin_target})
      add_dependencies(aom-bench-planning ${plugin_target})
    endif()
  endforeach()
endif()

# aom-bench-model [MODEL_PLY]: the model's outlier removal against PCL's.
if(TARGET aom_evaluation AND TARGET aom_perception)
  find_package(PCL 1.13 REQUIRED COMPONENTS common kdtree filters)
  add_executable(aom-bench-model model_bench.cpp)
  target_include_directories(aom-bench-model PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PCL_INCLUDE_DIRS})
  target_compile_definitions(aom-bench-model PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(aom-bench-model PRIVATE aom_perception aom_evaluation aom::framework ${PCL_LIBRARIES})
endif()

# aom-bench-mesher MODEL_PLY: the meshers and cgal_poisson's speed keys on
# one model (a run folder's model.ply), with times as ratios of the default.
if(TARGET aom_evaluation)
  add_executable(aom-bench-mesher mesher_bench.cpp)
  target_include_directories(aom-bench-mesher PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(aom-bench-mesher PRIVATE AOM_PLUGIN_DIR="${AOM_PLUGIN_OUTPUT_DIRECTORY}")
  target_link_libraries(aom-bench-mesher PRIVATE aom_evaluation aom::framework)
  if(TARGET aom_meshers)
    add_dependencies(aom-bench-mesher aom_meshers)
  endif()
endif()
