#include "commands.hpp"
#include "modelling_run.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <aom/kinds.hpp>

#include "aom/core/config.hpp"
#include "aom/core/instances.hpp"
#include "aom/core/param_check.hpp"
#include "aom/core/pipeline_settings.hpp"
#include "aom/core/run_directory.hpp"
#include "aom/core/run_log.hpp"

namespace aom::app {
namespace {

using core::Problems;

core::ConfigRequest makeRequest(const ConfigOptions& options) {
  core::ConfigRequest request;
  request.path = options.config;
  if (options.config.empty()) request.embedded_text = embeddedDefaultConfig();
  request.overrides = options.overrides;
  request.seed = options.seed;
  request.extra_plugin_paths = options.plugin_paths;
  return request;
}

void printProblems(const Problems& problems) {
  for (const auto& line : problems.formatted()) std::cerr << line << "\n";
  std::cerr << problems.size() << (problems.size() == 1 ? " problem" : " problems") << " found\n";
}

/// Left-aligned columns; the last column is not padded.
void printTable(const std::vector<std::vector<std::string>>& rows, std::ostream& out) {
  std::vector<std::size_t> widths;
  for (const auto& row : rows)
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (widths.size() <= c) widths.push_back(0);
      widths[c] = std::max(widths[c], row[c].size());
    }
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c)
      line += c + 1 < row.size() ? row[c] + std::string(widths[c] - row[c].size() + 2, ' ') : row[c];
    out << line << "\n";
  }
}

int kindRank(const std::string& kind) {
  int rank = 0;
  for (const char* known : kAllKinds) {
    if (kind == known) return rank;
    ++rank;
  }
  return rank;
}

void printRefused(const core::PluginRegistry& registry) {
  if (registry.problems().empty()) return;
  std::cerr << "\nrefused or ambiguous (" << registry.problems().size() << "):\n";
  for (const auto& problem : registry.problems())
    std::cerr << "  " << problem.library.string() << ": " << problem.message << "\n";
}

std::string shownDefault(const ParamValue& value) {
  const std::string text = formatValue(value);
  return text.empty() ? "\"\"" : text;
}

}  // namespace

bool resolveOrReport(const ConfigOptions& options, core::PluginRegistry& registry, core::ResolvedConfig& config) {
  Problems problems;
  config = core::resolveConfig(makeRequest(options), registry, problems);
  if (problems.empty()) return true;
  printProblems(problems);
  return false;
}

int validateCommand(const ConfigOptions& options) {
  core::PluginRegistry registry;
  core::ResolvedConfig config;
  if (!resolveOrReport(options, registry, config)) return kExitInvalid;
  std::cout << config.source << ": valid (" << config.instances.size() << " instances";
  for (std::size_t i = 0; i < config.instances.size(); ++i)
    std::cout << (i ? ", " : ": ") << config.instances[i].id << "=" << config.instances[i].plugin->name;
  std::cout << ")\n";
  return kExitOk;
}

namespace {

/// The config of a run to resume is its folder's config.yaml, as resolved
/// then; anything that would change it is refused.
bool prepareResume(RunRequest& request) {
  const std::filesystem::path folder = *request.resume;
  const std::string problem =
      !request.options.config.empty() || !request.options.overrides.empty() || request.options.seed || request.out
          ? "--resume continues RUN_DIR with its own config.yaml and seed; drop CONFIG, --set, --seed and --out"
      : !std::filesystem::is_regular_file(folder / "config.yaml")
          ? "'" + folder.string() + "' is not a run folder (it has no config.yaml); give the folder `aom run` printed"
          : "";
  if (!problem.empty()) {
    std::cerr << "aom run: " << problem << "\n";
    return false;
  }
  request.options.config = (folder / "config.yaml").string();
  return true;
}

}  // namespace

int runCommand(const RunRequest& original) {
  RunRequest request = original;
  if (request.resume && !prepareResume(request)) return kExitInvalid;
  core::PluginRegistry registry;
  core::ResolvedConfig config;
  if (!resolveOrReport(request.options, registry, config)) return kExitInvalid;
  core::RunLog log;
  std::filesystem::path directory;
  try {  // a folder that cannot be made or written: the command line's problem
    directory = request.resume ? std::filesystem::path(*request.resume) : core::createRunDirectory(config, request.out);
    log.attachFile((directory / "aom.log").string());
  } catch (const std::exception& e) {
    std::cerr << "aom run: " << e.what() << "\n";
    return kExitInvalid;
  }
  if (request.resume) {
    log.info("resuming run folder " + directory.string() + " (" + request.command_line + ")");
  } else {
    try {
      core::writeRunRecord(directory, config, request.command_line);
    } catch (const Error& e) {  // a full disk
      log.error(e.what());
      return kExitFailure;
    }
  }
  log.info("run folder " + directory.string() + " (config " + config.source + ", seed " + std::to_string(config.seed) + ")");

  try {
    core::InstanceSet instances(config, registry, log, directory.string());
    std::vector<std::vector<std::string>> rows{{"instance", "plugin", "kind", "version"}};
    for (const auto& instance : config.instances)
      rows.push_back({instance.id, instance.plugin->name, instance.plugin->kind, instance.plugin->version});
    std::ostringstream table;
    printTable(rows, table);
    log.info("constructed and configured " + std::to_string(config.instances.size()) + " instances:\n" + table.str());
    if (request.dry_run) {
      log.info("dry run: every instance constructed and configured; no modelling. Run folder: " + directory.string());
      return kExitOk;
    }
    ModellingOptions modelling;
    modelling.resume = request.resume.has_value();
    modelling.halt_after_steps = request.halt_after_steps;
    modelling.record = request.record || config.record;  // aom run --record or the config's record: true
    const int code = runModelling(config, instances, log, directory.string(), modelling);
    log.info("run folder: " + directory.string());
    return code;
  } catch (const core::InstanceError& e) {
    const core::Problem problem{e.location(), e.id(), e.what()};
    log.error(problem.format());
    return kExitFailure;
  }
}

void printSchema(const ParamSchema& schema) {
  if (schema.specs().empty()) {
    std::cout << "no parameters\n";
    return;
  }
  std::vector<std::vector<std::string>> rows{{"KEY", "TYPE", "DEFAULT", "UNIT", "RANGE", "DESCRIPTION"}};
  for (const auto& spec : schema.specs())
    rows.push_back({spec.key, toString(spec.type), spec.default_value ? shownDefault(*spec.default_value) : "(required)",
                    spec.unit.empty() ? "-" : spec.unit, core::describeRule(spec).empty() ? "-" : core::describeRule(spec),
                    spec.description});
  printTable(rows, std::cout);
}

int pluginsCommand(const std::string& name, const std::vector<std::string>& plugin_paths) {
  core::PluginRegistry registry;
  std::vector<core::SearchPath> paths;
  for (const auto& path : plugin_paths) paths.push_back({path, "--plugin-path"});
  for (auto& path : core::PluginRegistry::defaultSearchPaths()) paths.push_back(std::move(path));
  registry.scan(paths);

  if (name.empty()) {
    std::vector<const core::PluginEntry*> entries;
    for (const auto& entry : registry.plugins()) entries.push_back(&entry);
    std::stable_sort(entries.begin(), entries.end(), [](const auto* a, const auto* b) {
      return std::make_pair(kindRank(a->kind), a->name) < std::make_pair(kindRank(b->kind), b->name);
    });
    std::vector<std::vector<std::string>> rows{{"NAME", "KIND", "VERSION", "LIBRARY", "SUMMARY"}};
    for (const auto* entry : entries)
      rows.push_back({entry->name, entry->kind, entry->version, entry->library.string(), entry->summary});
    printTable(rows, std::cout);
    std::cout << "\n" << entries.size() << " plugins; searched:";
    for (const auto& path : registry.searchedPaths()) std::cout << "\n  " << path.folder.string() << " (" << path.origin << ")";
    std::cout << "\n";
    printRefused(registry);
    return kExitOk;
  }

  if (name == "pipeline") {
    std::cout << "pipeline (the `pipeline:` section of a config: settings of the modelling loops)\n\n";
    printSchema(core::pipelineSchema());
    return kExitOk;
  }
  const auto found = registry.findAll(name);
  if (found.empty()) {
    std::cerr << "aom plugins: no plugin named '" << name << "'" << core::didYouMean(name, registry.names())
              << "; `aom plugins` lists them\n";
    printRefused(registry);
    return kExitInvalid;
  }
  const core::PluginEntry& entry = *found.front();
  std::cout << entry.name << " (" << entry.kind << " plugin, version " << entry.version << ")\n";
  if (!entry.summary.empty()) std::cout << "  " << entry.summary << "\n";
  std::cout << "  library: " << entry.library.string() << "\n";
  for (std::size_t i = 1; i < found.size(); ++i)
    std::cout << "  also exported by: " << found[i]->library.string() << " (ambiguous: configs naming it are refused)\n";
  std::cout << "\n";
  printSchema(entry.schema);
  return kExitOk;
}

}  // namespace aom::app
