// Costs of the host's start-up path: scanning plugin libraries and resolving
// a config, which every `aom run`, `aom validate` and sweep cell pays.
#include <benchmark/benchmark.h>

#include "aom/core/config.hpp"

namespace {

void BM_ScanBuildPlugins(benchmark::State& state) {
  for (auto _ : state) {
    aom::core::PluginRegistry registry;
    registry.scan({{AOM_PLUGIN_DIR, "build"}});
    benchmark::DoNotOptimize(registry.plugins().size());
  }
}
BENCHMARK(BM_ScanBuildPlugins)->Unit(benchmark::kMillisecond);

void BM_ResolveDefaultConfig(benchmark::State& state) {
  aom::core::ConfigRequest request;
  request.path = AOM_SOURCE_DIR "/configs/default.yaml";
  request.use_default_plugin_paths = false;
  request.extra_plugin_paths = {AOM_PLUGIN_DIR};
  for (auto _ : state) {
    aom::core::PluginRegistry registry;
    aom::core::Problems problems;
    const auto config = aom::core::resolveConfig(request, registry, problems);
    if (!problems.empty()) state.SkipWithError(problems.formatted().front().c_str());
    benchmark::DoNotOptimize(config.instances.size());
  }
}
BENCHMARK(BM_ResolveDefaultConfig)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
