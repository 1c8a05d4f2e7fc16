// actions.jsonl (the arm's actions) and motion_estimates.jsonl (its estimates of the candidates).
#include "aom/recording/recording.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include <aom/errors.hpp>

#include "format_text.hpp"

namespace aom::recording {
using nlohmann::json;

const char* toString(RecordedAction::Type type) {
  return type == RecordedAction::Type::Push ? "push" : "support_change";
}

std::string toJsonLine(const RecordedAction& a) {
  json j;
  j["index"] = a.index;
  j["type"] = toString(a.type);
  j["loop"] = a.loop + 1;
  j["attempt"] = a.attempt;
  j["frames_before"] = a.frames_before;
  j["stamp"] = a.stamp;
  if (a.type == RecordedAction::Type::Push) {
    const auto& p = a.push;
    j["contact_W"] = {p.contact_W.x(), p.contact_W.y(), p.contact_W.z()};
    j["direction_W"] = {p.direction_W.x(), p.direction_W.y(), p.direction_W.z()};
    j["distance"] = p.distance;
    j["object_top"] = p.object_top;
  } else {
    const auto& s = a.support_change;
    j["task"] = s.task.name();
    j["approach"] = toString(s.task.approach);
    j["support"] = toString(s.task.support);
    if (s.task.tip) j["tip"] = true;
    j["obb"] = {{"T_W_B", rowMajor(s.obb.T_W_B)}, {"extents", {s.obb.extents.x(), s.obb.extents.y(), s.obb.extents.z()}}};
  }
  j["success"] = a.result.success;
  j["outcome"] = kSensedOutcome;
  j["message"] = a.result.message;
  j["duration_s"] = a.result.duration_s;
  j["intended_motion_W"] = rowMajor(a.result.intended_motion_W);
  j["call_s"] = a.call_s;
  return j.dump();
}

namespace {

/// Recordings made before the arms reported only what they sensed (no
/// "outcome" key) hold verdicts the simulator read from the object's true
/// state. Those are ignored: the action counts as carried out, and the
/// pipeline judges it from the recorded frames, as it does a live action.
void rederiveTruthVerdict(ActionResult& result) {
  if (result.success) return;
  for (const char* truth_verdict : {"object left the table", "object fell or tipped"})
    if (result.message.rfind(truth_verdict, 0) == 0) {
      result.success = true;
      result.message = "carried out (the recorded verdict '" + result.message +
                       "' came from the simulator's truth, in a recording without \"outcome\"; ignored)";
      return;
    }
}

struct JsonReader {
  const json& j;
  const std::string& where;
  const json& need(const char* key) const {
    if (!j.contains(key)) throw Error(where + "key '" + key + "' missing");
    return j.at(key);
  }
  double real(const char* key) const {
    const json& v = need(key);
    if (!v.is_number()) throw Error(where + key + ": expected a number; got " + v.dump());
    return v.get<double>();
  }
  std::int64_t integer(const char* key, std::int64_t lo) const {
    const json& v = need(key);
    if (!v.is_number_integer() || v.get<std::int64_t>() < lo)
      throw Error(where + key + ": expected a whole number >= " + std::to_string(lo) + "; got " + v.dump());
    return v.get<std::int64_t>();
  }
  std::vector<double> reals(const json& v, const char* key, std::size_t n) const {
    if (!v.is_array() || v.size() != n) throw Error(where + key + ": expected " + std::to_string(n) + " numbers; got " + v.dump());
    std::vector<double> values;
    for (const auto& item : v) {
      if (!item.is_number()) throw Error(where + key + ": '" + item.dump() + "' is not a number");
      values.push_back(item.get<double>());
    }
    return values;
  }
  Eigen::Vector3d vector3(const char* key) const {
    const auto v = reals(need(key), key, 3);
    return {v[0], v[1], v[2]};
  }
  Pose3 pose(const json& v, const char* key) const {
    Pose3 pose;
    std::string problem;
    if (!nearlyRigid(fromRowMajor(reals(v, key, 16)).matrix(), 1e-4, pose, problem)) throw Error(where + key + ": " + problem);
    return pose;
  }
};

}  // namespace

/// Calls `line(where, object)` for each line of the JSON-lines file `path`
/// that is not blank; each must be a JSON object (`rule` says what one holds).
template <class Line>
void forEachJsonLine(const std::string& path, const std::string& rule, Line&& line) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read '" + path + "'");
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = at(path, number);
    json j;
    try {
      j = json::parse(text);
    } catch (const json::exception& e) {
      throw Error(where + "not a JSON object (" + e.what() + "); " + rule);
    }
    if (!j.is_object()) throw Error(where + "not a JSON object; " + rule);
    line(where, j);
  }
}

std::vector<RecordedAction> readActions(const std::string& path) {
  std::vector<RecordedAction> actions;
  forEachJsonLine(path, "each line of actions.jsonl is one action", [&](const std::string& where, const json& j) {
    const JsonReader r{j, where};
    RecordedAction a;
    const std::string type = r.need("type").is_string() ? r.need("type").get<std::string>() : "";
    if (type == "push") a.type = RecordedAction::Type::Push;
    else if (type == "support_change") a.type = RecordedAction::Type::SupportChange;
    else throw Error(where + "type: expected \"push\" or \"support_change\"; got " + r.need("type").dump());
    a.index = std::size_t(r.integer("index", 0));
    if (a.index != actions.size())
      throw Error(where + "index: expected " + std::to_string(actions.size()) + " (actions are numbered 0, 1, ... in order); got " +
                  std::to_string(a.index));
    a.loop = int(r.integer("loop", 1)) - 1;
    a.attempt = int(r.integer("attempt", 0));
    a.frames_before = std::uint64_t(r.integer("frames_before", 0));
    if (!actions.empty() && a.frames_before < actions.back().frames_before)
      throw Error(where + "frames_before: " + std::to_string(a.frames_before) + " is below the previous action's " +
                  std::to_string(actions.back().frames_before) + "; actions are in capture order");
    a.stamp = r.real("stamp");
    if (a.type == RecordedAction::Type::Push) {
      a.push.contact_W = r.vector3("contact_W");
      a.push.direction_W = r.vector3("direction_W");
      a.push.distance = r.real("distance");
      a.push.object_top = j.contains("object_top") ? r.real("object_top") : 0.0;  // recordings before it: not known
    } else {
      const auto side = [&](const char* key) {
        const json& v = r.need(key);
        const auto parsed = v.is_string() ? parseObbSide(v.get<std::string>()) : std::nullopt;
        if (!parsed) throw Error(where + key + ": expected one of +X, -X, +Y, -Y, +Z, -Z; got " + v.dump());
        return *parsed;
      };
      a.support_change.task = {side("approach"), side("support"), j.contains("tip") && j.at("tip") == true};
      const json& obb = r.need("obb");
      if (!obb.is_object() || !obb.contains("T_W_B") || !obb.contains("extents"))
        throw Error(where + "obb: expected {\"T_W_B\": [16 numbers], \"extents\": [3 numbers]}");
      a.support_change.obb.T_W_B = r.pose(obb.at("T_W_B"), "obb.T_W_B");
      const auto e = r.reals(obb.at("extents"), "obb.extents", 3);
      a.support_change.obb.extents = {e[0], e[1], e[2]};
    }
    const json& success = r.need("success");
    if (!success.is_boolean()) throw Error(where + "success: expected true or false; got " + success.dump());
    a.result.success = success.get<bool>();
    const json& message = r.need("message");
    if (!message.is_string()) throw Error(where + "message: expected a string; got " + message.dump());
    a.result.message = message.get<std::string>();
    a.result.duration_s = r.real("duration_s");
    a.result.intended_motion_W = r.pose(r.need("intended_motion_W"), "intended_motion_W");
    a.call_s = j.contains("call_s") ? r.real("call_s") : 0.0;
    if (!j.contains("outcome")) rederiveTruthVerdict(a.result);
    actions.push_back(std::move(a));
  });
  return actions;
}

std::string toJsonLine(const RecordedEstimate& e) {
  json j;
  j["loop"] = e.loop + 1;
  j["task"] = e.task.name();
  j["reachable"] = e.estimate.reachable;
  j["path_cost"] = e.estimate.path_cost;
  j["reason"] = e.estimate.reason;
  return j.dump();
}

std::vector<RecordedEstimate> readEstimates(const std::string& path) {
  std::vector<RecordedEstimate> estimates;
  forEachJsonLine(path, "each line is one motion estimate", [&](const std::string& where, const json& j) {
    const JsonReader r{j, where};
    RecordedEstimate e;
    e.loop = int(r.integer("loop", 1)) - 1;
    const json& task = r.need("task");
    std::string name = task.is_string() ? task.get<std::string>() : "";
    const bool tip = name.rfind("tip", 0) == 0;
    if (tip) name = name.substr(3);
    const auto approach = parseObbSide(name.substr(0, 2)), support = parseObbSide(name.size() == 4 ? name.substr(2) : "");
    if (!approach || !support)
      throw Error(where + "task: expected a support change like \"+Y+Z\" or a tip like \"tip+X-X\"; got " + task.dump());
    e.task = {*approach, *support, tip};
    const json& reachable = r.need("reachable");
    if (!reachable.is_boolean()) throw Error(where + "reachable: expected true or false; got " + reachable.dump());
    e.estimate.reachable = reachable.get<bool>();
    e.estimate.path_cost = r.real("path_cost");
    if (j.contains("reason") && j.at("reason").is_string()) e.estimate.reason = j.at("reason").get<std::string>();
    estimates.push_back(std::move(e));
  });
  return estimates;
}

}  // namespace aom::recording
