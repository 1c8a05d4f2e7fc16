// The `pipeline:` section is declared once (core/pipeline_settings_table.hpp):
// the schema the host validates and the typed settings the pipeline runs on
// are both built from that list. These tests walk the list and check that
// every key reaches its member, its member alone, with the schema's default,
// and that the planning library's own struct defaults never reach a run.
#include <cmath>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "aom/core/pipeline_settings.hpp"
#include "aom/pipeline/pipeline.hpp"
#include "pipeline_settings_table.hpp"

namespace aom::core {
namespace {

Params defaults() {
  Params params;
  for (const ParamSpec& spec : pipelineSchema().specs())
    if (spec.default_value) params.set(spec.key, *spec.default_value);
  return params;
}

/// Visits the declarations: the default beside each key must be the schema's
/// and the member's in defaultPipelineSettings().
class DefaultsAgree {
 public:
  template <class T>
  ParamSpec& real(const char* key, T PipelineSettings::*member, double value, const char*, const char*) {
    return check(key, double(settings_.*member), value);
  }
  template <class T>
  ParamSpec& integer(const char* key, T PipelineSettings::*member, std::int64_t value, const char*, const char*) {
    return check(key, std::int64_t(settings_.*member), value);
  }
  ParamSpec& flag(const char* key, bool PipelineSettings::*member, bool value, const char*) {
    return check(key, settings_.*member, value);
  }
  ParamSpec& choice(const char* key, std::string PipelineSettings::*member, const char* value,
                    const std::vector<std::string>&, const char*) {
    return check(key, settings_.*member, std::string(value));
  }
  int keys = 0;

 private:
  template <class V>
  ParamSpec& check(const char* key, const V& member, const V& declared) {
    ++keys;
    const ParamSpec* spec = pipelineSchema().find(key);
    EXPECT_NE(spec, nullptr) << key << " is declared but not in the schema";
    if (spec != nullptr && spec->default_value) EXPECT_EQ(std::get<V>(*spec->default_value), declared) << key;
    EXPECT_EQ(member, declared) << key << ": the typed default differs from the declared one";
    return scratch_;
  }
  const PipelineSettings settings_ = defaultPipelineSettings();
  ParamSpec scratch_;
};

TEST(PipelineSettings, EveryDeclaredKeyHasTheSchemasDefaultInItsMember) {
  DefaultsAgree visitor;
  declareSettings(visitor);
  int schema_keys = 0;
  for (const ParamSpec& spec : pipelineSchema().specs())
    if (spec.key.rfind("plugin_timeout_s.", 0) != 0) ++schema_keys;
  EXPECT_EQ(visitor.keys, schema_keys) << "every schema key but the watchdog's is a member of PipelineSettings";
  EXPECT_GT(visitor.keys, 30);
}

/// Counts the members in which two settings differ.
class Differences {
 public:
  Differences(const PipelineSettings& a, const PipelineSettings& b) : a_(a), b_(b) {}
  template <class T, class V>
  ParamSpec& real(const char* key, T PipelineSettings::*m, V, const char*, const char*) { return note(key, m); }
  template <class T, class V>
  ParamSpec& integer(const char* key, T PipelineSettings::*m, V, const char*, const char*) { return note(key, m); }
  template <class T, class V>
  ParamSpec& flag(const char* key, T PipelineSettings::*m, V, const char*) { return note(key, m); }
  template <class T, class V>
  ParamSpec& choice(const char* key, T PipelineSettings::*m, V, const std::vector<std::string>&, const char*) {
    return note(key, m);
  }
  std::vector<std::string> keys;

 private:
  template <class T>
  ParamSpec& note(const char* key, T PipelineSettings::*m) {
    if (!(a_.*m == b_.*m)) keys.push_back(key);
    return scratch_;
  }
  const PipelineSettings& a_;
  const PipelineSettings& b_;
  ParamSpec scratch_;
};

/// Another value the spec accepts.
ParamValue otherValue(const ParamSpec& spec) {
  const ParamValue& value = *spec.default_value;
  if (const bool* b = std::get_if<bool>(&value)) return !*b;
  if (const std::int64_t* i = std::get_if<std::int64_t>(&value))
    return spec.max_value && double(*i + 1) > *spec.max_value ? *i - 1 : *i + 1;
  if (const double* d = std::get_if<double>(&value)) {
    const double lo = spec.min_value.value_or(*d - 1), hi = spec.max_value.value_or(*d + 1);
    return *d == hi ? (lo + hi) / 2 : (*d + hi) / 2;
  }
  for (const std::string& choice : spec.choices)
    if (choice != std::get<std::string>(value)) return choice;
  ADD_FAILURE() << spec.key << ": no other value to try";
  return value;
}

TEST(PipelineSettings, EachKeyChangesItsOwnMemberAndNoOther) {
  const PipelineSettings base = defaultPipelineSettings();
  int tried = 0;
  for (const ParamSpec& spec : pipelineSchema().specs()) {
    if (spec.key.rfind("plugin_timeout_s.", 0) == 0) continue;
    Params params = defaults();
    params.set(spec.key, otherValue(spec));
    Differences differences(base, pipelineSettings(params));
    declareSettings(differences);
    EXPECT_EQ(differences.keys, std::vector<std::string>{spec.key}) << "changing " << spec.key;
    ++tried;
  }
  EXPECT_GT(tried, 30);
}

TEST(PipelineSettings, ThePlanningStructsAreFilledFromTheSectionNotFromTheirOwnDefaults) {
  const pipeline::Settings s = pipeline::settingsFrom(defaults());
  const PipelineSettings declared = defaultPipelineSettings();
  EXPECT_EQ(s.termination.max_loops, declared.max_loops);
  EXPECT_NE(planning::TerminationSettings{}.max_loops, declared.max_loops)
      << "planning's own default differs, so this test shows which one a run gets";
  EXPECT_EQ(s.termination.min_ocplane_voxels, declared.min_ocplane_voxels);
  EXPECT_EQ(s.termination.complete_ocplane_fraction, declared.complete_ocplane_fraction);
  EXPECT_EQ(s.map.voxel, declared.map_voxel);
  EXPECT_EQ(s.map.margin, declared.map_margin);
  EXPECT_EQ(s.map.carve_margin, declared.map_carve_margin);
  EXPECT_NE(planning::VoxelMapSettings{}.carve_margin, declared.map_carve_margin);
  EXPECT_EQ(s.map.max_bytes, declared.map_max_mb << 20);
  EXPECT_EQ(s.candidates.expected_push_deg, declared.expected_push_deg);
  EXPECT_EQ(s.candidates.min_push_width, declared.min_push_width);
  EXPECT_EQ(s.candidates.max_height_ratio, declared.max_height_ratio);
  EXPECT_EQ(s.candidates.tip_friction, declared.tip_friction);
}

}  // namespace
}  // namespace aom::core
