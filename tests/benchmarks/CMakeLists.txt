# Benchmarks (Google Benchmark): `make bench` builds and runs them.
find_package(benchmark REQUIRED)
add_executable(aom_bench_host host_bench.cpp)
target_link_libraries(aom_bench_host PRIVATE aom::framework benchmark::benchmark)
target_compile_definitions(aom_bench_host PRIVATE AOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AOM_PLUGIN_DIR="${AOM_PLUGIN_OUTPUT_DIRECTORY}")
add_dependencies(aom_bench_host aom_fixtures)
