#include "aom/core/pipeline_settings.hpp"

#include "pipeline_settings_table.hpp"

#include <utility>
#include <vector>

namespace aom::core {
namespace {

/// The watchdog's default limit of each kind: far above what the call takes
/// on this machine, so that only a call that will not return reaches it.
struct KindTimeout {
  const char* kind;
  double seconds;
  const char* why;
};
constexpr KindTimeout kDefaultTimeouts[] = {
    {"world", 120, "a simulated world's step"},
    {"camera", 60, "one capture (a simulated frame takes ~0.1 s)"},
    {"arm", 600, "one push or support change (a real arm's, or a person's with the manual arm: set 0 to wait "
                 "as long as it takes)"},
    {"segmenter", 60, "one segmentation"},
    {"features", 120, "one keypoint guess (ASIFT ~0.5 s a frame)"},
    {"registration", 120, "one registration"},
    {"loop_optimizer", 300, "one loop's optimisation"},
    {"push_planner", 60, "one push plan"},
    {"grasp_evaluator", 60, "one grasp check"},
    {"stability_checker", 60, "one stability check"},
    {"task_scorer", 60, "one task score"},
    {"mesher", 900, "the final meshing (the meshers keep their own max_seconds budget, well below this)"},
};

void declareTimeouts(ParamSchema& s) {
  for (const KindTimeout& t : kDefaultTimeouts)
    s.real(std::string("plugin_timeout_s.") + t.kind, t.seconds, "s",
           std::string("watchdog: a call of the ") + t.kind + " plugin longer than this stops the run with the "
               "partial model and a checkpoint to resume (" + t.why + "; 0: not watched)")
        .range(0.0, 86400.0);
}

/// Adds each setting to the schema.
class Declaring {
 public:
  explicit Declaring(ParamSchema& schema) : schema_(schema) {}
  template <class Member>
  ParamSpec& real(const char* key, Member, double value, const char* unit, const char* description) {
    return schema_.real(key, value, unit, description);
  }
  template <class Member>
  ParamSpec& integer(const char* key, Member, std::int64_t value, const char* unit, const char* description) {
    return schema_.integer(key, value, unit, description);
  }
  template <class Member>
  ParamSpec& flag(const char* key, Member, bool value, const char* description) {
    return schema_.flag(key, value, description);
  }
  template <class Member>
  ParamSpec& choice(const char* key, Member, const char* value, std::vector<std::string> choices,
                    const char* description) {
    return schema_.choice(key, value, std::move(choices), description);
  }

 private:
  ParamSchema& schema_;
};

/// Reads each setting from the validated section into its member; the range
/// calls go to a spec that nobody reads (the host checked the values).
class Filling {
 public:
  Filling(const Params& params, PipelineSettings& settings) : params_(params), settings_(settings) {}
  template <class T>
  ParamSpec& real(const char* key, T PipelineSettings::*member, double, const char*, const char*) {
    settings_.*member = params_.real(key);
    return ignored_;
  }
  template <class T>
  ParamSpec& integer(const char* key, T PipelineSettings::*member, std::int64_t, const char*, const char*) {
    settings_.*member = T(params_.integer(key));
    return ignored_;
  }
  ParamSpec& flag(const char* key, bool PipelineSettings::*member, bool, const char*) {
    settings_.*member = params_.flag(key);
    return ignored_;
  }
  ParamSpec& choice(const char* key, std::string PipelineSettings::*member, const char*, const std::vector<std::string>&,
                    const char*) {
    settings_.*member = params_.text(key);
    return ignored_;
  }

 private:
  const Params& params_;
  PipelineSettings& settings_;
  ParamSpec ignored_;
};

}  // namespace

std::map<std::string, double> pluginTimeouts(const Params& pipeline) {
  std::map<std::string, double> limits;
  for (const KindTimeout& t : kDefaultTimeouts) {
    const std::string key = std::string("plugin_timeout_s.") + t.kind;
    limits[t.kind] = pipeline.has(key) ? pipeline.real(key) : t.seconds;
  }
  return limits;
}

const ParamSchema& pipelineSchema() {
  static const ParamSchema schema = [] {
    ParamSchema s;
    Declaring declaring(s);
    declareSettings(declaring);
    declareTimeouts(s);  // plugin_timeout_s.KIND: a map in the config, `pipeline: {plugin_timeout_s: {arm: 120}}`
    return s;
  }();
  return schema;
}

PipelineSettings pipelineSettings(const Params& pipeline) {
  PipelineSettings settings;
  Filling filling(pipeline, settings);
  declareSettings(filling);
  return settings;
}

PipelineSettings defaultPipelineSettings() {
  Params defaults;
  for (const ParamSpec& spec : pipelineSchema().specs())
    if (spec.default_value) defaults.set(spec.key, *spec.default_value);
  return pipelineSettings(defaults);
}

}  // namespace aom::core
