#include "aom/sweep/plan.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include <aom/errors.hpp>
#include <aom/whole_file.hpp>

namespace aom::sweep {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kPlanFormat = 1;

std::string cellId(const std::string& variant, const std::string& object, std::uint64_t seed, int repeat, int repeats) {
  std::string id = variant + "__" + object + "__s" + std::to_string(seed);
  if (repeats > 1) id += "__r" + std::to_string(repeat);
  return id;
}

std::vector<std::string> runArguments(const SweepSpec& spec, const Variant& variant, const ObjectChoice& object,
                                      std::uint64_t seed, const std::vector<std::string>& plugin_paths) {
  std::vector<std::string> args{"run", variant.config, "--seed", std::to_string(seed)};
  for (const auto& o : cellOverrides(spec, variant, object)) {
    args.push_back("--set");
    args.push_back(o.text);
  }
  for (const auto& path : plugin_paths) {
    args.push_back("--plugin-path");
    args.push_back(fs::absolute(path).lexically_normal().string());
  }
  return args;
}

json cellToJson(const Cell& c) {
  return {{"index", c.index}, {"id", c.id},         {"variant", c.variant},    {"object", c.object},
          {"seed", c.seed},   {"repeat", c.repeat}, {"arguments", c.arguments}};
}

Cell cellFromJson(const json& j) {
  Cell c;
  c.index = j.at("index").get<std::size_t>();
  c.id = j.at("id").get<std::string>();
  c.variant = j.at("variant").get<std::string>();
  c.object = j.at("object").get<std::string>();
  c.seed = j.at("seed").get<std::uint64_t>();
  c.repeat = j.at("repeat").get<int>();
  c.arguments = j.at("arguments").get<std::vector<std::string>>();
  return c;
}

}  // namespace

const Cell* SweepPlan::find(const std::string& id) const {
  for (const auto& cell : cells)
    if (cell.id == id) return &cell;
  return nullptr;
}

SweepPlan planSweep(const SweepSpec& spec, const std::vector<std::string>& plugin_paths) {
  SweepPlan plan;
  plan.name = spec.name;
  plan.source = spec.source;
  plan.description = spec.description;
  plan.workdir = fs::current_path().string();
  plan.metrics = spec.metrics;
  plan.baseline = spec.baseline;
  plan.bootstrap = spec.bootstrap;
  plan.time_limit_s = spec.time_limit_s;
  for (const auto& v : spec.variants) plan.variants.push_back(v.label);
  for (const auto& o : spec.objects) plan.objects.push_back(o.label);
  for (const auto& variant : spec.variants)
    for (const auto& object : spec.objects)
      for (const std::uint64_t seed : spec.seeds)
        for (int r = 1; r <= spec.repeat; ++r) {
          Cell cell;
          cell.index = plan.cells.size();
          cell.id = cellId(variant.label, object.label, seed, r, spec.repeat);
          cell.variant = variant.label;
          cell.object = object.label;
          cell.seed = seed;
          cell.repeat = r;
          cell.arguments = runArguments(spec, variant, object, seed, plugin_paths);
          plan.cells.push_back(std::move(cell));
        }
  return plan;
}

fs::path defaultOutputFolder(const SweepPlan& plan) { return fs::path("runs") / "sweeps" / plan.name; }

fs::path cellFolder(const fs::path& out, const Cell& cell) { return out / "cells" / cell.id; }

void writeFileAtomically(const fs::path& path, const std::string& text) { writeFileWhole(path.string(), {text}); }

void writePlan(const fs::path& out, const SweepPlan& plan) {
  json j{{"format", kPlanFormat},
         {"name", plan.name},
         {"source", plan.source},
         {"description", plan.description},
         {"workdir", plan.workdir},
         {"variants", plan.variants},
         {"objects", plan.objects},
         {"metrics", plan.metrics},
         {"baseline", plan.baseline},
         {"bootstrap", {{"samples", plan.bootstrap.samples}, {"seed", plan.bootstrap.seed}, {"level", plan.bootstrap.level}}},
         {"time_limit_s", plan.time_limit_s},
         {"cells", json::array()}};
  for (const auto& cell : plan.cells) j["cells"].push_back(cellToJson(cell));
  writeFileAtomically(out / "sweep.json", j.dump(2) + "\n");
}

SweepPlan readPlan(const fs::path& out) {
  const fs::path path = out / "sweep.json";
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path.string() + ": is " + out.string() + " the output folder of an aom sweep?");
  try {
    const json j = json::parse(in);
    if (j.at("format").get<int>() != kPlanFormat)
      throw Error(path.string() + ": plan format " + j.at("format").dump() + ", this aom reads format " +
                  std::to_string(kPlanFormat));
    SweepPlan plan;
    plan.name = j.at("name").get<std::string>();
    plan.source = j.at("source").get<std::string>();
    plan.description = j.value("description", "");
    plan.workdir = j.at("workdir").get<std::string>();
    plan.variants = j.at("variants").get<std::vector<std::string>>();
    plan.objects = j.at("objects").get<std::vector<std::string>>();
    plan.metrics = j.at("metrics").get<std::vector<std::string>>();
    plan.baseline = j.at("baseline").get<std::string>();
    plan.bootstrap.samples = j.at("bootstrap").at("samples").get<int>();
    plan.bootstrap.seed = j.at("bootstrap").at("seed").get<std::uint64_t>();
    plan.bootstrap.level = j.at("bootstrap").at("level").get<double>();
    plan.time_limit_s = j.at("time_limit_s").get<double>();
    for (const auto& c : j.at("cells")) plan.cells.push_back(cellFromJson(c));
    return plan;
  } catch (const json::exception& e) {
    throw Error(path.string() + ": not a sweep plan (" + e.what() + "); it is written by aom sweep, do not edit it");
  }
}

}  // namespace aom::sweep
