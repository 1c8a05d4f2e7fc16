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
