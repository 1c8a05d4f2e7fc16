// The config loader: YAML -> ConfigNode tree -> extends -> --set -> ${VAR} ->
// the validated ResolvedConfig (the `pipeline:` section against its schema;
// instances against the plugins found, none in this build, so every instance
// is refused by name). Input: main.yaml, then after a line "#--base--" the file
// it may extend (base.yaml), then after "#--set--" one --set override a line.
#include <aom/errors.hpp>

#include "aom/core/config.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aom;
  const auto& dir = fuzz::scratch("config");
  const auto parts = fuzz::split(data, size, "\n#--base--\n");
  std::string_view main = parts[0], base, sets;
  if (parts.size() > 1) {
    const auto rest = fuzz::split(reinterpret_cast<const std::uint8_t*>(parts[1].data()), parts[1].size(), "\n#--set--\n");
    base = rest[0];
    if (rest.size() > 1) sets = rest[1];
  }
  core::ConfigRequest request;
  request.path = fuzz::write(dir / "main.yaml", main);
  fuzz::write(dir / "base.yaml", base);
  request.use_default_plugin_paths = false;
  for (const auto& line : fuzz::split(reinterpret_cast<const std::uint8_t*>(sets.data()), sets.size(), "\n"))
    if (!line.empty()) request.overrides.emplace_back(line);
  core::PluginRegistry registry;
  core::Problems problems;
  try {
    const core::ResolvedConfig config = core::resolveConfig(request, registry, problems);
    if (problems.empty()) (void)config.toYaml();
    // The embedded-text path (aom run without a file) over the same bytes.
    core::Problems more;
    (void)core::loadConfigText(std::string(main), "<fuzz>", more);
  } catch (const Error&) {  // a named error is a correct answer to a bad file
  }
  return 0;
}
